"""Solve a prepared mission and write its results: summary.json, cases.sql, plots, report.

``run(prepared, out_dir)`` solves a ``launchtraj.config.to_case.Prepared`` mission (collocation
with ``launchtraj.ascent.solve`` or single shooting with ``launchtraj.shooting.optimize``) and
writes into ``out_dir``:

- ``summary.json`` (``SUMMARY_KEYS`` at least; SI units in the key names, angles in degrees,
  ``null`` for what a method does not produce), written last and atomically;
- ``cases.sql``: the OpenMDAO ``SqliteRecorder`` on the driver (design variables, objective,
  constraints per iteration), collocation with ``record`` only; single shooting has no
  OpenMDAO driver, so no ``cases.sql`` (the summary's ``files.cases`` is null and
  ``recording`` says why);
- ``histories.png``: altitude, speed, flight-path angle, pitch, angle of attack, mass, thrust,
  dynamic pressure and throttle (``plots.plot_histories``), collocation and its ``simulate()``
  re-integration overlaid (shooting: the propagated optimum);
- ``report.txt``: the summary as a short table.

``clear_outputs(out_dir)`` removes those files, so that a failed or rejected run never leaves a
previous run's summary claiming success.
"""

from __future__ import annotations

import contextlib
import inspect
import json
import math
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SUMMARY_NAME = "summary.json"
CASES_NAME = "cases.sql"
PLOT_NAME = "histories.png"
REPORT_NAME = "report.txt"
OUTPUT_NAMES = (SUMMARY_NAME, CASES_NAME, PLOT_NAME, REPORT_NAME)
"""Every file ``run`` writes (and ``clear_outputs`` removes)."""

SUMMARY_KEYS = (
    "converged", "status", "message", "method", "plan", "optimizer", "iterations",
    "iterations_kind", "wall_time_s", "objective", "objective_name", "gross_liftoff_mass_kg",
    "propellant_mass_kg", "payload_mass_kg", "final_mass_kg", "final_altitude_m",
    "final_speed_m_s", "final_flight_path_angle_deg", "burn_time_s", "target", "final_errors",
    "orbit", "max_dynamic_pressure_Pa", "simulate_max_rel_error", "phases", "config",
    "mission", "launchtraj_version", "ipopt_status", "ipopt_message", "files", "recording")
"""Keys every summary.json has (tests/test_cli.py checks them)."""

INCLINATION_NOTE = ("the ascent model is 2D and equatorial (launch from the equator due east), "
                    "so the orbit's inclination is 0 by construction")

SHOOTING_PHASES = {"vertical_liftoff": "liftoff", "linear_pitch_over": "pitch_over",
                   "exponential_decay": "decay", "gravity_turn": "gravity_turn",
                   "bilinear_tangent": "bilinear_tangent"}
"""Shooting phase names -> the collocation plan's names (the same phases)."""

_DESIGN_UNITS = {  # solve()['design'] key -> (summary key, factor from SI/rad)
    "liftoff_altitude": ("liftoff_altitude_m", 1.0),
    "delta_theta_lpo": ("delta_theta_lpo_deg", 180.0 / math.pi),
    "pitch_over_duration": ("pitch_over_duration_s", 1.0),
    "decay_duration": ("decay_duration_s", 1.0),
    "gravity_turn_duration": ("gravity_turn_duration_s", 1.0),
    "bilinear_tangent_duration": ("bilinear_tangent_duration_s", 1.0),
    "ascent_duration": ("ascent_duration_s", 1.0),
    "xi": ("xi", 1.0),
    "pitch_initial": ("pitch_initial_deg", 180.0 / math.pi),
    "pitch_final": ("pitch_final_deg", 180.0 / math.pi),
    "delta_theta_btl": ("delta_theta_btl_deg", 180.0 / math.pi),
}


def clear_outputs(out_dir) -> list[Path]:
    """Remove the files ``run`` writes from ``out_dir`` (nothing else); return those removed."""
    removed = []
    for name in OUTPUT_NAMES:
        p = Path(out_dir) / name
        if p.is_file() or p.is_symlink():
            p.unlink()
            removed.append(p)
    return removed


def _clean(value):
    """JSON-safe: numpy scalars to Python, non-finite floats to None, tuples to lists."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, Path):
        return str(value)
    if value is None or isinstance(value, str):
        return value
    return str(value)


@dataclass
class Outcome:
    """A finished run: the summary (JSON-ready), the histories to plot, the files written."""

    summary: dict
    histories: dict = field(default_factory=dict)


@contextlib.contextmanager
def _openmdao_workdir():
    """OpenMDAO writes ``<problem>_out`` folders (coloring, reports) into its work directory:
    keep them in a temporary folder instead of the user's working directory."""
    old = os.environ.get("OPENMDAO_WORKDIR")
    tmp = tempfile.mkdtemp(prefix="launchtraj_om_")
    os.environ["OPENMDAO_WORKDIR"] = tmp
    try:
        yield tmp
    finally:
        if old is None:
            os.environ.pop("OPENMDAO_WORKDIR", None)
        else:
            os.environ["OPENMDAO_WORKDIR"] = old
        shutil.rmtree(tmp, ignore_errors=True)


def _base_summary(prepared) -> dict:
    from launchtraj import __version__

    config = prepared.config
    tg = config.target
    case = prepared.case
    return {
        "config": None if config.source is None else str(Path(config.source).resolve()),
        "mission": config.mission.name, "launchtraj_version": __version__,
        "method": prepared.method, "plan": config.plan.kind,
        "payload_mass_kg": config.payload.mass_kg,
        "target": {"kind": tg.kind, "perigee_altitude_m": tg.perigee_altitude_m,
                   "apogee_altitude_m": tg.apogee_altitude_m,
                   "insertion_speed_m_s": case.target_speed,
                   "speed_note": "relative to the rotating planet, horizontal, at perigee",
                   "flight_path_angle_deg": 0.0},
        "warnings": [w.message for w in config.warnings],
    }


def _orbit(orbit: dict) -> dict:
    return {"perigee_altitude_m": orbit["perigee_altitude"],
            "apogee_altitude_m": orbit["apogee_altitude"],
            "eccentricity": orbit["eccentricity"], "semi_major_axis_m": orbit["semi_major_axis"],
            "inclination_deg": 0.0, "inclination_note": INCLINATION_NOTE}


def run_collocation(prepared, out_dir: Path, record: bool, progress: bool, log) -> Outcome:
    """``ascent.solve`` with the recorder and IPOPT's iteration log (print_level 5)."""
    from launchtraj import ascent, plots

    settings = prepared.settings
    kw = settings.solve_kwargs()
    level = 5 if progress else 0
    if settings.optimizer == "pyoptsparse-ipopt":
        kw["driver_options"]["opt_settings"]["print_level"] = level
        kw["driver_options"]["print_results"] = progress
    kw["print_level"] = level
    cases_path = out_dir / CASES_NAME
    recording = "off (output.record = false or --no-record)"
    if record:
        kw["recorder"] = str(cases_path.resolve())
        recording = ("OpenMDAO SqliteRecorder on the driver: design variables, objective and "
                     "constraints at every iteration")
    log(f"solving {prepared.config.mission.name!r}: plan {prepared.config.plan.kind}, "
        f"{settings.transcription} order {settings.order}, grid {settings.grid} "
        f"{settings.num_segments}, {settings.optimizer} (max_iter {settings.max_iter}, "
        f"tol {settings.tol:g})")
    sys.stdout.flush()
    res = ascent.solve(prepared.case, **kw)
    sys.stdout.flush()
    case = res["case"]
    fin = res["final"]
    sim = res["simulate"]
    names = tuple(res["phases"])
    prob = res["prob"]
    phase_times = res.get("phase_times")
    if phase_times is None:
        phase_times = {}
        for p in names:
            t = np.ravel(prob.get_val(f"traj.{p}.timeseries.time"))
            phase_times[p] = (float(t[0]), float(t[-1]))
    iterations, message = res["ipopt_iterations"], res["ipopt_message"]
    if iterations is None:  # not the IpoptDriver: scipy's result (ScipyOptimizeDriver)
        scipy_result = getattr(prob.driver, "_scipy_optimize_result", None)
        iterations = getattr(scipy_result, "nit", None)
        message = None if scipy_result is None else str(scipy_result.message)
    design = {}
    for k, v in res["design"].items():
        name, factor = _DESIGN_UNITS.get(k, (k, 1.0))
        design[name] = v * factor
    summary = {
        "converged": bool(res["converged"]),
        "optimizer": settings.optimizer, "transcription": settings.transcription,
        "grid": settings.grid, "num_segments": settings.num_segments, "order": settings.order,
        "num_nodes": res["num_nodes"], "guess": res["guess"],
        "iterations": iterations, "iterations_kind": "optimizer iterations",
        "wall_time_s": res["wall_time"],
        "objective": res["propellant_mass"],
        "objective_name": "propellant_mass_kg (minimized as the lift-off mass; the final mass "
                          "is fixed)",
        "gross_liftoff_mass_kg": res["liftoff_mass"],
        "propellant_mass_kg": res["propellant_mass"], "final_mass_kg": fin["mass"],
        "final_altitude_m": res["final_altitude"], "final_speed_m_s": fin["speed"],
        "final_flight_path_angle_deg": math.degrees(fin["flight_path_angle"]),
        "final_longitude_deg": math.degrees(fin["longitude"]), "burn_time_s": fin["time"],
        "final_errors": {"altitude_m": res["final_errors"]["radius"],
                         "speed_m_s": res["final_errors"]["speed"],
                         "flight_path_angle_deg": math.degrees(
                             res["final_errors"]["flight_path_angle"]),
                         "mass_kg": res["final_errors"]["mass"]},
        "orbit": _orbit(res["orbit"]),
        "max_dynamic_pressure_Pa": res["max_dynamic_pressure"],
        "throttle_range": res["throttle_range"],
        "simulate_max_rel_error": None if sim is None else sim["worst"],
        "simulate_final_rel_error": None if sim is None else sim["final_worst"],
        "simulate_note": ("largest relative mismatch of the states at every phase end, "
                          "collocation vs solve_ivp (launchtraj.ascent.simulate_mismatch)"
                          if sim is not None else
                          "not run (solver.simulate = false, or the optimizer failed)"),
        "constraint_violation": res.get("constraint_violation"),
        "derivatives": res.get("derivatives"),
        "phases": {p: {"start_time_s": phase_times[p][0], "end_time_s": phase_times[p][1]}
                   for p in names},
        "design": design,
        "ipopt_status": res["ipopt_status"], "ipopt_message": res["ipopt_message"],
        "optimizer_message": message,
        "recording": recording,
        "cases_file": str(cases_path) if record and "recorder" in kw else None,
    }
    histories = {"collocation": plots.collocation_history(prob, names,
                                                          planet_radius=case.planet.radius)}
    if sim is not None:
        histories["simulate()"] = plots.collocation_history(sim["sim"], names,
                                                            planet_radius=case.planet.radius)
    return Outcome(summary, histories)


def run_shooting(prepared, progress: bool, log, every: int = 10) -> Outcome:
    """``shooting.optimize`` (COBYLA), a progress line every ``every`` trajectory evaluations."""
    from launchtraj import plots
    from launchtraj.shooting import FinalConditions, optimize, propagate
    from launchtraj.shooting.propagate import final_orbit
    from launchtraj.shooting.rhs import AscentRHS

    setup = prepared.shooting
    kw = dict(setup.kwargs)
    target = kw["target"]
    catol = kw.get("catol", inspect.signature(optimize).parameters["catol"].default)
    count = [0]

    class LoggedConditions(FinalConditions):
        """The same final conditions, logging a line per batch of evaluations."""

        def constraints(self, final_state):
            c = FinalConditions.constraints(self, final_state)
            count[0] += 1
            if progress and count[0] % every == 0:
                log(f"COBYLA evaluation {count[0]:5d}: final altitude "
                    f"{(final_state['radius'] - planet.radius) / 1e3:9.3f} km, speed "
                    f"{final_state['speed']:9.2f} m/s, flight-path angle "
                    f"{math.degrees(final_state['flight_path_angle']):8.3f} deg, worst "
                    f"violation {max(0.0, -float(np.min(c))):.3g} tolerances")
            return c

    planet = kw["planet"]
    kw["target"] = LoggedConditions(**{f: getattr(target, f) for f in (
        "radius", "speed", "flight_path_angle", "tol_radius", "tol_speed",
        "tol_flight_path_angle")})
    log(f"solving {prepared.config.mission.name!r} by single shooting: COBYLA over the eq 6.32 "
        f"design vector, at most {kw['maxiter']} trajectory evaluations, final conditions "
        f"within {target.tol_radius:g} m / {target.tol_speed:g} m/s / "
        f"{math.degrees(target.tol_flight_path_angle):g} deg")
    res = optimize(**kw)
    vehicle = kw["vehicle"]
    popts = kw["propagate_options"]
    # the optimizer keeps no dense output: fly the optimum once more for the plots
    hist = propagate(res.design, vehicle, planet,
                     gravity_turn_altitude=popts["gravity_turn_altitude"],
                     atmosphere_model=popts["atmosphere_model"], raise_on_failure=False)
    rhs = AscentRHS(vehicle, planet, popts["atmosphere_model"])
    h = plots.shooting_history(hist, rhs, planet.radius)
    fs = res.final_state
    d = res.design
    summary = {
        "converged": bool(res.converged), "optimizer": "cobyla",
        "iterations": res.nfev, "iterations_kind": "trajectory evaluations (COBYLA)",
        "wall_time_s": res.wall_time,
        "objective": d.m_p, "objective_name": "propellant_mass_kg (seed eq 6.33)",
        "gross_liftoff_mass_kg": vehicle.dry_mass + d.m_p, "propellant_mass_kg": d.m_p,
        "final_mass_kg": fs["mass"],
        "final_altitude_m": fs["radius"] - planet.radius, "final_speed_m_s": fs["speed"],
        "final_flight_path_angle_deg": math.degrees(fs["flight_path_angle"]),
        "final_longitude_deg": math.degrees(fs["longitude"]), "burn_time_s": hist.final_time,
        "final_errors": {"altitude_m": fs["radius"] - target.radius,
                         "speed_m_s": fs["speed"] - target.speed,
                         "flight_path_angle_deg": math.degrees(fs["flight_path_angle"]
                                                               - target.flight_path_angle),
                         "mass_kg": fs["mass"] - vehicle.dry_mass},
        # COBYLA accepts a violation of catol (a fraction of each tolerance): the band it
        # actually meets is tolerance x (1 + catol)
        "final_condition_tolerances": {
            "altitude_m": target.tol_radius * (1.0 + catol),
            "speed_m_s": target.tol_speed * (1.0 + catol),
            "flight_path_angle_deg": math.degrees(target.tol_flight_path_angle) * (1.0 + catol)},
        "orbit": _orbit(final_orbit(hist, planet)),
        "max_dynamic_pressure_Pa": float(np.max(h["dynamic_pressure"])),
        "throttle_range": [1.0, 1.0],
        "simulate_max_rel_error": None,
        "simulate_note": "single shooting integrates the ODE itself (RK45): nothing to "
                         "re-integrate",
        "phases": {SHOOTING_PHASES[p.name]: {"start_time_s": p.t_start, "end_time_s": p.t_end}
                   for p in hist.phases},
        "design": {"liftoff_altitude_m": d.h_lo,
                   "delta_theta_lpo_deg": math.degrees(d.delta_theta_lpo),
                   "pitch_over_duration_s": d.delta_t_lpo, "decay_duration_s": d.delta_t_edp,
                   "xi": d.xi, "delta_theta_btl_deg": math.degrees(d.delta_theta_btl),
                   "pitch_final_deg": math.degrees(d.theta_btl_f)},
        "ipopt_status": None, "ipopt_message": None,
        "optimizer_message": res.message,
        "constraints_satisfied": bool(res.constraints_satisfied),
        "recording": "no cases.sql: single shooting (scipy COBYLA) has no OpenMDAO driver to "
                     "record; the evaluations are summarized here",
        "cases_file": None,
    }
    return Outcome(summary, {"single shooting": h})


def report_text(summary: dict) -> str:
    """A short human-readable table of a summary."""
    def f(v, fmt):
        return "-" if v is None else format(v, fmt)

    o = summary["orbit"]
    lines = [
        f"mission             {summary['mission']} ({summary['config']})",
        (f"method              {summary['method']}, plan {summary['plan']}, optimizer "
        f"{summary['optimizer']}"),
        (f"converged           {'yes' if summary['converged'] else 'NO'}: "
        f"{summary['message']}"),
        f"iterations          {summary['iterations']} {summary['iterations_kind']}",
        f"wall time           {f(summary['wall_time_s'], '.1f')} s",
        f"lift-off mass       {f(summary['gross_liftoff_mass_kg'], '.1f')} kg",
        f"propellant mass     {f(summary['propellant_mass_kg'], '.1f')} kg",
        f"payload mass        {f(summary['payload_mass_kg'], '.1f')} kg",
        f"final mass          {f(summary['final_mass_kg'], '.1f')} kg",
        f"final altitude      {f(summary['final_altitude_m'], '.2f')} m",
        f"final speed         {f(summary['final_speed_m_s'], '.3f')} m/s (relative)",
        f"final fpa           {f(summary['final_flight_path_angle_deg'], '.5f')} deg",
        (f"orbit               {f(o['perigee_altitude_m'], '.0f')} x "
        f"{f(o['apogee_altitude_m'], '.0f')} m, e = {f(o['eccentricity'], '.2e')}, i = 0 deg"),
        f"max dynamic press.  {f(summary['max_dynamic_pressure_Pa'], '.0f')} Pa",
        f"simulate mismatch   {f(summary['simulate_max_rel_error'], '.2e')}",
        "phases              " + ", ".join(
            f"{p} {f(t['start_time_s'], '.1f')}-{f(t['end_time_s'], '.1f')} s"
            for p, t in summary["phases"].items()),
    ]
    return "\n".join(lines) + "\n"


def _write_json(path: Path, data: dict):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(_clean(data), indent=2, allow_nan=False) + "\n")
    tmp.replace(path)


def run(prepared, out_dir, *, record: bool | None = None, plots: bool | None = None,
        report: bool | None = None, progress: bool = True, log=None) -> dict:
    """Solve ``prepared`` and write the results into ``out_dir``; return the summary.

    ``record`` / ``plots`` / ``report`` default to the config's ``[output]`` options.
    ``log`` (default: print to stdout) receives the progress lines.
    """
    from launchtraj import plots as plotting

    out = prepared.config.output
    record = out.record if record is None else record
    plots = out.plots if plots is None else plots
    report = out.report if report is None else report
    log = log or (lambda line: print(line, flush=True))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    clear_outputs(out_dir)
    t0 = time.perf_counter()
    with _openmdao_workdir():
        if prepared.method == "shooting":
            outcome = run_shooting(prepared, progress, log)
        else:
            outcome = run_collocation(prepared, out_dir, record, progress, log)
    summary = {**_base_summary(prepared), **outcome.summary}
    summary["total_wall_time_s"] = time.perf_counter() - t0
    summary["status"] = "converged" if summary["converged"] else "not converged"
    if summary["converged"] and prepared.method == "shooting":
        tol = summary["final_condition_tolerances"]
        summary["message"] = (f"converged: COBYLA success and the final state within "
                              f"{tol['altitude_m']:g} m / {tol['speed_m_s']:g} m/s / "
                              f"{tol['flight_path_angle_deg']:g} deg of the target")
    elif summary["converged"]:
        summary["message"] = ("converged: optimizer success, constraints satisfied and the "
                              "final state on the target")
    else:
        summary["message"] = (f"NOT converged: {summary['optimizer']} reports "
                              f"{summary['optimizer_message']!r}; final errors "
                              f"{_clean(summary['final_errors'])}")
    files = {"summary": SUMMARY_NAME, "cases": None, "plots": [], "report": None}
    cases = summary.pop("cases_file")
    if cases is not None and Path(cases).is_file():
        files["cases"] = CASES_NAME
    if plots:
        title = (f"{prepared.config.mission.name}: {summary['method']}, plan "
                 f"{summary['plan']} ({summary['status']})")
        plotting.plot_histories(outcome.histories, out_dir / PLOT_NAME, title)
        files["plots"].append(PLOT_NAME)
    summary["files"] = files
    if report:
        files["report"] = REPORT_NAME
        (out_dir / REPORT_NAME).write_text(report_text(summary))
    first = ("converged", "status", "message")
    summary = {**{k: summary[k] for k in first},
               **{k: v for k, v in summary.items() if k not in first}}
    _write_json(out_dir / SUMMARY_NAME, summary)
    return _clean(summary)
