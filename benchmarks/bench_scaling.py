"""Benchmark: growth of the time per IPOPT iteration with the number of collocation nodes.

The seed's guidance-law SSTO mission (``launchtraj.mission.presets.seed_ssto('guidance')``, the
coarse grid) is solved by ``launchtraj.trajectory.solve.solve(mission, segments_factor=scale,
verify=False)`` (automatic initial guess) with every phase's segment count multiplied by 1, 2,
4 and 8 (``--scales``); ``--mission tsto`` runs the two-stage ``presets.seed_tsto()`` instead.
At each size:

- nodes: sum over the phases of the transcription grid's nodes (``grid_data.num_nodes``:
  segments x (order + 1) for Radau, segments x order for Gauss-Lobatto; segment-boundary nodes
  counted once per segment, i.e. twice per interior boundary); also the collocation (defect)
  nodes ``subset_num_nodes['col']`` and the ODE evaluation points per model run (Radau: all
  nodes; Gauss-Lobatto: state discretization + collocation nodes). All are proportional to the
  segment count, so the fitted exponent is the same whichever is used;
- NLP size from the driver: design variables (size of the design-variable vector),
  constraints (total size of the constraint values), jacobian non-zeros ``jac_nnz``;
- IPOPT iterations, model evaluations (``driver.iter_count``), solve wall time
  (``solve()['wall_time']``), the time of the total sparsity + coloring inside it (the
  driver's ``sparsity_time + coloring_time`` with its feed-forward totals, else the OpenMDAO
  coloring's metadata), and the time per iteration ``wall / iterations`` and
  ``(wall - coloring) / iterations``;
- at the optimum: one model evaluation (``prob.run_model()``) and one total-derivative
  evaluation as the driver makes it in every IPOPT iteration (feed-forward: linearize + colored
  chain rule; else ``driver._compute_totals`` with its ordered nonlinear responses and design
  variables), medians of 11, and the number of colors (forward seeds) per total derivative;
  ``model x evals + totals x (iterations + 1)`` estimates the share of the wall time spent in
  OpenMDAO's model and derivative evaluations (``per_iter_om`` per iteration), the rest is
  IPOPT (MUMPS, L-BFGS) and driver
  overhead.

The log-log slope of the time per iteration against nodes is fitted by least squares over all
sizes and also between consecutive sizes. ``--profile SCALE`` runs one solve at that scale
under cProfile and prints the top 15 functions by cumulative time.

Run::

    python benchmarks/bench_scaling.py                 # scales 1 2 4 8, Radau, ~5-10 min
    python benchmarks/bench_scaling.py --quick         # scales 1 2, one repeat
    python benchmarks/bench_scaling.py --transcription gauss-lobatto
    python benchmarks/bench_scaling.py --mission tsto  # the two-stage seed vehicle
    python benchmarks/bench_scaling.py --profile 8 --scales   # profile only
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import pstats
import statistics
import sys
import time

import numpy as np
from common import REPEAT_LIMIT, load_average, quiet

MISSIONS = ("ssto", "tsto")


def _time(fn, repeats=11):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def mission_of(name: str):
    """The benchmarked mission: the seed SSTO ('ssto') or its two-stage version ('tsto')."""
    from launchtraj.mission import presets

    return presets.seed_ssto("guidance") if name == "ssto" else presets.seed_tsto()


def node_counts(traj, mission, transcription: str) -> dict:
    """Nodes of the plan's phase grids (see the module docstring)."""
    total = col = disc = segs = 0
    for name in mission.plan.names:
        gd = traj.phases._get_subsystem(name).options["transcription"].grid_data
        total += int(gd.num_nodes)
        col += int(gd.subset_num_nodes["col"])
        disc += int(gd.subset_num_nodes["state_disc"])
        segs += int(gd.num_segments)
    ode = total if transcription == "radau" else disc + col
    return {"nodes": total, "col_nodes": col, "ode_points": ode, "segments": segs}


def _coloring_time(driver) -> float:
    """Sparsity + coloring time inside the driver run (feed-forward or OpenMDAO's coloring)."""
    if getattr(driver, "totals_method", "") == "feedforward":
        return float(driver.sparsity_time + driver.coloring_time)
    try:
        meta = driver._coloring_info.coloring._meta
        return float(meta.get("sparsity_time", 0.0) + meta.get("coloring_time", 0.0))
    except AttributeError:
        return float("nan")


def _colors(driver) -> int:
    """Forward seeds (or linear solves) per colored total derivative."""
    if getattr(driver, "totals_method", "") == "feedforward":
        return int(driver.num_colors)
    try:
        return int(driver._coloring_info.coloring.total_solves())
    except AttributeError:
        return -1


def _totals_fn(prob):
    """One total derivative as the driver computes it in every IPOPT iteration."""
    drv = prob.driver
    if getattr(drv, "totals_method", "") == "feedforward":
        return drv._feedforward_totals
    if hasattr(drv, "_nl_of") and hasattr(drv, "_dv_names"):
        return lambda: drv._compute_totals(of=drv._nl_of, wrt=drv._dv_names,
                                           return_format="array")
    return lambda: prob.compute_totals(return_format="array", driver_scaling=True)


def one_size(scale: int, transcription: str, repeats: int, name: str = "ssto") -> dict:
    from launchtraj.trajectory.solve import solve

    mission = mission_of(name)
    runs = []
    for i in range(repeats):
        with quiet():
            t0 = time.perf_counter()
            res = solve(mission, transcription=transcription, segments_factor=scale,
                        verify=False)
            total = time.perf_counter() - t0
        drv = res["prob"].driver
        runs.append({"wall": res["wall_time"], "total": total,
                     "iterations": int(drv.ipopt_iterations), "evals": int(drv.iter_count),
                     "status": drv.ipopt_status, "coloring": _coloring_time(drv),
                     "propellant_mass": sum(p["load"] for p in res["propellant"].values()),
                     "guess": res["guess"]["kind"]})
        if i == 0 and res["wall_time"] >= REPEAT_LIMIT:
            break
        if i < repeats - 1:
            del res  # free the previous problem before the next build

    prob, traj = res["prob"], res["group"].traj
    drv = prob.driver
    with quiet():
        t_model = _time(prob.run_model)
        t_totals = _time(_totals_fn(prob))
    n_dv = int(sum(np.size(v) for v in drv.get_design_var_values().values()))
    n_con = int(sum(np.size(v) for v in drv.get_constraint_values().values()))
    med = {k: statistics.median(r[k] for r in runs)
           for k in ("wall", "total", "coloring", "iterations", "evals")}
    per_iter = [r["wall"] / max(r["iterations"], 1) for r in runs]
    per_iter_nc = [(r["wall"] - r["coloring"]) / max(r["iterations"], 1) for r in runs]
    est = t_model * med["evals"] + t_totals * (med["iterations"] + 1)
    per_iter_om = est / max(med["iterations"], 1)
    return {
        "scale": scale, **node_counts(traj, mission, transcription), "design_vars": n_dv,
        "constraints": n_con, "jac_nnz": int(drv.jac_nnz), "colors": _colors(drv),
        "n": len(runs), "runs": runs,
        "iterations": [r["iterations"] for r in runs], "evals": med["evals"],
        "status": [r["status"] for r in runs], "wall": med["wall"], "build": med["total"]
        - med["wall"], "coloring": med["coloring"], "per_iter": statistics.median(per_iter),
        "per_iter_no_coloring": statistics.median(per_iter_nc), "t_model": t_model,
        "t_totals": t_totals, "per_iter_om": per_iter_om,
        "om_share": est / (med["wall"] - med["coloring"]),
        "propellant_mass": statistics.median(r["propellant_mass"] for r in runs),
        "guess": runs[0]["guess"],
    }


def slope(x, y) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def print_table(rows: list[dict], transcription: str, name: str = "ssto") -> dict:
    print(f"\nScaling, {mission_of(name).name}, {transcription}, order 3, segments = coarse "
          f"grid x scale, guess: {rows[0]['guess']}")
    hdr = (f"{'scale':>5s} {'nodes':>5s} {'col':>5s} {'nvar':>5s} {'ncon':>5s} {'nnz':>6s} "
           f"{'colors':>6s} {'n':>2s} {'iters':>8s} {'evals':>5s} {'wall s':>7s} {'color s':>7s} "
           f"{'ms/it':>7s} {'ms/it-c':>7s} {'model ms':>8s} {'totals ms':>9s} {'OM %':>5s} "
           f"{'m_p t':>8s}")
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        its = "/".join(str(i) for i in r["iterations"])
        print(f"{r['scale']:5d} {r['nodes']:5d} {r['col_nodes']:5d} {r['design_vars']:5d} "
              f"{r['constraints']:5d} {r['jac_nnz']:6d} {r['colors']:6d} {r['n']:2d} {its:>8s} "
              f"{r['evals']:5.0f} {r['wall']:7.2f} {r['coloring']:7.2f} "
              f"{r['per_iter'] * 1e3:7.1f} {r['per_iter_no_coloring'] * 1e3:7.1f} "
              f"{r['t_model'] * 1e3:8.2f} {r['t_totals'] * 1e3:9.2f} "
              f"{100 * r['om_share']:5.0f} {r['propellant_mass'] / 1e3:8.3f}")
    print("(wall, color: medians of n solves; ms/it = wall / iterations; ms/it-c excludes the "
          "coloring;\n model, totals: one evaluation at the optimum, median of 11; OM % = "
          "(model x evals + totals x (iters + 1)) / (wall - coloring); m_p: total propellant "
          "load)")
    fits = {}
    if len(rows) >= 2:
        nodes = [r["nodes"] for r in rows]
        for key, label in (("per_iter", "time per iteration"),
                           ("per_iter_no_coloring", "time per iteration, no coloring"),
                           ("per_iter_om", "model + totals per iteration"),
                           ("wall", "solve wall time"), ("coloring", "coloring time"),
                           ("t_model", "one model evaluation"),
                           ("t_totals", "one total derivative")):
            vals = [r[key] for r in rows]
            fits[key] = {"all": slope(nodes, vals),
                         "steps": [slope(nodes[i:i + 2], vals[i:i + 2])
                                   for i in range(len(rows) - 1)]}
            steps = ", ".join(f"{s:.2f}" for s in fits[key]["steps"])
            print(f"log-log slope vs nodes, {label:32s}: {fits[key]['all']:5.2f}"
                  f"  (consecutive: {steps})")
    return fits


def profile(scale: int, transcription: str, top: int = 15, name: str = "ssto") -> str:
    from launchtraj.trajectory.solve import solve

    mission = mission_of(name)
    pr = cProfile.Profile()
    with quiet():
        pr.enable()
        solve(mission, transcription=transcription, segments_factor=scale, verify=False)
        pr.disable()
    buf = io.StringIO()
    pstats.Stats(pr, stream=buf).sort_stats("cumulative").print_stats(top)
    text = buf.getvalue()
    print(f"\ncProfile of one solve at scale {scale} ({transcription}), top {top} cumulative:")
    print(text)
    return text


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scales", type=int, nargs="*", default=None)
    ap.add_argument("--transcription", default="radau", choices=["radau", "gauss-lobatto"])
    ap.add_argument("--mission", default="ssto", choices=MISSIONS,
                    help="ssto: presets.seed_ssto('guidance'); tsto: presets.seed_tsto()")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="scales 1 2, one repeat")
    ap.add_argument("--profile", type=int, default=None, metavar="SCALE",
                    help="also profile one solve at this scale (cProfile, top 15 cumulative)")
    ap.add_argument("--json", help="write the raw figures to this file")
    args = ap.parse_args(argv)
    scales = args.scales if args.scales is not None else ([1, 2] if args.quick else [1, 2, 4, 8])
    repeats = 1 if args.quick else args.repeats

    import launchtraj.trajectory.solve  # noqa: F401  (import time excluded)

    print(load_average())
    rows = []
    for s in scales:
        print(f"running scale {s} ...", flush=True)
        rows.append(one_size(s, args.transcription, repeats, args.mission))
    out = {"mission": args.mission, "transcription": args.transcription, "rows": rows}
    if rows:
        out["fits"] = print_table(rows, args.transcription, args.mission)
    if args.profile is not None:
        out["profile"] = profile(args.profile, args.transcription, name=args.mission)
    print(load_average())
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1, default=float)
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
