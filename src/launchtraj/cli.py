"""The ``launchtraj`` command line (also ``python -m launchtraj``).

    launchtraj check CONFIG              validate a TOML mission file (docs/config.md)
    launchtraj solve CONFIG [--out DIR]  solve it; write DIR/summary.json, cases.sql, plots
    launchtraj demo                      evaluate the seed SSTO vehicle's models, print a table

Exit codes: 0 success (``solve``: converged), 1 ``solve`` did not converge (the summary says
``"converged": false``), 2 bad input (invalid config, or an option the solver cannot honour;
nothing is written and a previous run's results in DIR are removed), 3 internal error.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
import warnings
from pathlib import Path

EXIT_OK, EXIT_NOT_CONVERGED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def _prepare(path: str):
    """(prepared, None) or (None, error messages) for a mission file."""
    from launchtraj.config import ConfigError, load
    from launchtraj.config.to_case import prepare

    try:
        return prepare(load(path)), None
    except ConfigError as exc:
        return None, exc.messages


def _print_errors(path, messages):
    n = len(messages)
    print(f"{path}: {n} error{'s' if n != 1 else ''} in mission config", file=sys.stderr)
    for m in messages:
        print(f"  {m}", file=sys.stderr)


def _load_mission(path: str):
    """(MissionFile, None) or (None, error messages) for a mission-model file."""
    from launchtraj.config import ConfigError
    from launchtraj.mission.files import load

    try:
        return load(path), None
    except ConfigError as exc:
        return None, exc.messages


def _check_mission(args) -> int:
    mf, errors = _load_mission(args.config)
    if errors:
        _print_errors(args.config, errors)
        return EXIT_BAD_INPUT
    m = mf.mission
    stages = ", ".join(s.name for s in m.vehicle.stages)
    print(f"OK: {args.config}: mission {m.name!r}, stages {stages}, phases "
          f"{', '.join(m.plan.names)}, objective {m.objective}")
    return EXIT_OK


def _solve_mission(args) -> int:
    from launchtraj.trajectory import report
    from launchtraj.trajectory.solve import solve

    mf, errors = _load_mission(args.config)
    if errors:
        _print_errors(args.config, errors)
        print("nothing written: fix the config and run again", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = (Path(args.out) if args.out is not None
           else Path(args.config).parent / mf.output.directory)
    problem = _unusable_output_directory(out)
    if problem:
        print(f"output directory {out}: {problem}; nothing written", file=sys.stderr)
        return EXIT_BAD_INPUT
    for name in (report.SUMMARY_NAME, report.REPORT_NAME, report.PLOT_NAME, report.CASES_NAME):
        (out / name).unlink(missing_ok=True)
    st = mf.solver
    record = mf.output.record if args.record is None else args.record
    plot = mf.output.plots if args.plots is None else args.plots
    out.mkdir(parents=True, exist_ok=True)
    try:
        res = solve(mf.mission, st.transcription, st.order, st.segments_factor, st.optimizer,
                    {"max_iter": st.max_iter, "tol": st.tol} if st.optimizer == "ipopt" else
                    None, recorder=out / report.CASES_NAME if record else None,
                    print_level=0 if args.quiet else 5, verify=st.verify)
        summary = report.write(res, mf.mission, out, plot=plot)
    except Exception:  # noqa: BLE001 - reported, with the traceback, as an internal error
        traceback.print_exc()
        print(f"internal error while solving {args.config}", file=sys.stderr)
        return EXIT_INTERNAL
    print(report.report_text(summary), end="")
    print(f"wrote {out}")
    if not summary["converged"]:
        print(f'"converged": false: {summary["message"]}', file=sys.stderr)
        return EXIT_NOT_CONVERGED
    return EXIT_OK


def cmd_check(args) -> int:
    from launchtraj.mission.files import is_mission_file

    if is_mission_file(args.config):
        return _check_mission(args)
    prepared, errors = _prepare(args.config)
    if errors:
        _print_errors(args.config, errors)
        return EXIT_BAD_INPUT
    c = prepared.config
    for w in c.warnings:
        print(f"warning: {w.message}", file=sys.stderr)
    how = (f"{c.solver.method}, {c.solver.optimizer}" if c.solver.method == "shooting" else
           f"{c.solver.method}, {c.solver.transcription} order {c.solver.order}, grid "
           f"{c.solver.grid}, {c.solver.optimizer}")
    print(f"OK: {args.config}: mission {c.mission.name!r}, plan {c.plan.kind} "
          f"({', '.join(c.plan.phases)}), {how}")
    return EXIT_OK


def _unusable_output_directory(out: Path) -> str:
    """Why ``out`` cannot be the output directory ('' if it can): a file, or unwritable."""
    if out.exists() and not out.is_dir():
        return "exists and is not a directory"
    parent = next((p for p in (out, *out.parents) if p.exists()), None)
    if parent is None or not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        return f"cannot create or write it (no write access to {parent})"
    return ""


def cmd_solve(args) -> int:
    from launchtraj import results
    from launchtraj.mission.files import is_mission_file

    if is_mission_file(args.config):
        if args.out is not None and _unusable_output_directory(Path(args.out)):
            print(f"--out {args.out}: {_unusable_output_directory(Path(args.out))}; nothing "
                  "written", file=sys.stderr)
            return EXIT_BAD_INPUT
        return _solve_mission(args)
    if args.out is not None:
        problem = _unusable_output_directory(Path(args.out))
        if problem:
            print(f"--out {args.out}: {problem}; nothing written", file=sys.stderr)
            return EXIT_BAD_INPUT
        # Whatever happens next, no earlier summary may be left in DIR claiming success.
        results.clear_outputs(args.out)
    prepared, errors = _prepare(args.config)
    if errors:
        _print_errors(args.config, errors)
        print("nothing written: fix the config and run again", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.out) if args.out is not None else prepared.config.output.directory
    problem = _unusable_output_directory(out)
    if problem:
        print(f"output directory {out}: {problem}; nothing written", file=sys.stderr)
        return EXIT_BAD_INPUT
    results.clear_outputs(out)
    for w in prepared.config.warnings:
        print(f"warning: {w.message}", file=sys.stderr)
    try:
        summary = results.run(prepared, out, record=args.record, plots=args.plots,
                              progress=not args.quiet)
    except Exception:  # noqa: BLE001 - reported, with the traceback, as an internal error
        traceback.print_exc()
        results.clear_outputs(out)
        print(f"internal error while solving {args.config}: nothing written to {out}",
              file=sys.stderr)
        return EXIT_INTERNAL
    print(results.report_text(summary), end="")
    written = [f for f in (summary["files"]["summary"], summary["files"]["cases"],
                           *summary["files"]["plots"], summary["files"]["report"]) if f]
    print(f"wrote {', '.join(str(out / f) for f in written)}")
    if not summary["converged"]:
        print(f'"converged": false: {summary["message"]}', file=sys.stderr)
        return EXIT_NOT_CONVERGED
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="launchtraj", description="Launch-vehicle ascent trajectories on OpenMDAO/Dymos.",
        epilog="exit codes: 0 ok/converged, 1 not converged, 2 bad input, 3 internal error")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("demo", help="evaluate the physical models of the seed SSTO vehicle and "
                                "print a table")
    p_check = sub.add_parser("check", help="validate a TOML mission file: print OK or the "
                                           "located errors (exit 0 / 2)")
    p_check.add_argument("config", help="mission file (docs/config.md)")
    p_solve = sub.add_parser("solve", help="solve a mission file and write summary.json, "
                                           "cases.sql and plots")
    p_solve.add_argument("config", help="mission file (docs/config.md)")
    p_solve.add_argument("--out", metavar="DIR", default=None,
                         help="results folder (default: the config's output.directory)")
    p_solve.add_argument("--record", action=argparse.BooleanOptionalAction, default=None,
                         help="write DIR/cases.sql (default: the config's output.record)")
    p_solve.add_argument("--plots", action=argparse.BooleanOptionalAction, default=None,
                         help="write the state-history PNG (default: output.plots)")
    p_solve.add_argument("--quiet", action="store_true",
                         help="no optimizer progress (IPOPT log / COBYLA lines)")
    args = parser.parse_args(argv)
    if args.command in ("check", "solve"):
        # Library noise a command-line user can do nothing about (OpenMDAO's deprecation of
        # its own INF_BOUND, which Dymos imports; Dymos' notes on ignored options of fixed
        # parameters). Set after importing OpenMDAO, which installs its filters on import.
        import openmdao.api  # noqa: F401

        warnings.filterwarnings("ignore", message=".*The INF_BOUND sentinel")
        import dymos  # noqa: F401

        warnings.filterwarnings("ignore", message="Invalid options for non-optimal parameter")
        warnings.filterwarnings("ignore", message="Phase time options have no effect")
    if args.command == "demo":
        from launchtraj import demo

        return demo.main()
    if args.command == "check":
        return cmd_check(args)
    if args.command == "solve":
        return cmd_solve(args)
    return EXIT_BAD_INPUT  # pragma: no cover - argparse rejects unknown commands


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
