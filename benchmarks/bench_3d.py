"""Benchmark: what 3D costs. The two-stage seed vehicle flown in 2D and in 3D on the same grid.

Three missions of ``launchtraj.mission.presets``, each solved by
``launchtraj.trajectory.solve.solve(mission, segments_factor=scale, verify=False)`` from the
automatic initial guess, at every phase's segment count times 0.5, 1 and 2 (``--scales``):

- ``2d``: ``seed_tsto()``, planar, equatorial, due east (156 nodes at scale 1);
- ``3d_equatorial``: ``seed_tsto_3d(0, None)``, the same mission in the spherical equations
  (the same optimum: tests/test_mission_3d.py);
- ``3d_inclined``: ``seed_tsto_3d()``, from 28.5 deg N into a 51.6 deg orbit (the launch
  azimuth free, the inclination a constraint).

Per configuration and scale: nodes, IPOPT iterations, build time (``build_problem``: model,
setup, propagated guess, coloring set-up at final_setup), solve time (``solve()['wall_time']``,
the driver), both summed as build + solve, and the time per IPOPT iteration; medians of
``--repeats`` runs (one when the first run takes longer than ``REPEAT_LIMIT``), all
configurations interleaved run by run so the machine's load falls on each alike. The ratios
3D / 2D of the medians on the same grid are what 3D costs.

Run::

    python benchmarks/bench_3d.py                  # scales 0.5 1 2, 3 repeats, ~3 min
    python benchmarks/bench_3d.py --quick          # scale 1, one repeat
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from common import REPEAT_LIMIT, load_average, quiet


def missions():
    from launchtraj.mission import presets

    return {"2d": presets.seed_tsto,
            "3d_equatorial": lambda: presets.seed_tsto_3d(latitude_deg=0.0,
                                                          inclination_deg=None),
            "3d_inclined": presets.seed_tsto_3d}


def run_once(mission, scale: float) -> dict:
    from launchtraj.trajectory.solve import build_problem, solve

    t0 = time.perf_counter()
    with quiet():
        prob, _ = build_problem(mission, segments_factor=scale)
    build = time.perf_counter() - t0
    nodes = sum(int(prob.get_val(f"traj.{p}.timeseries.time").shape[0])
                for p in mission.plan.names)
    with quiet():
        res = solve(mission, segments_factor=scale, verify=False)
    # solve() builds again: its build time is the one measured above, its driver time here
    return {"nodes": nodes, "iterations": res["ipopt_iterations"], "build_s": build,
            "solve_s": res["wall_time"], "converged": res["converged"],
            "objective": res["objective"][1]}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scales", type=float, nargs="*", default=[0.5, 1.0, 2.0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    scales, repeats = ([1.0], 1) if args.quick else (args.scales, args.repeats)
    print(load_average())
    table = {}
    cases = missions()
    for scale in scales:
        runs = {name: [] for name in cases}
        for k in range(repeats):
            for name, make in cases.items():
                if k and runs[name][0]["build_s"] + runs[name][0]["solve_s"] > REPEAT_LIMIT:
                    continue
                runs[name].append(run_once(make(), scale))
        for name, rs in runs.items():
            med = {key: statistics.median(r[key] for r in rs)
                   for key in ("build_s", "solve_s", "iterations")}
            total = statistics.median(r["build_s"] + r["solve_s"] for r in rs)
            table[(name, scale)] = {
                "nodes": rs[0]["nodes"], "runs": len(rs), **med, "total_s": total,
                "per_iteration_ms": 1e3 * statistics.median(r["solve_s"] / r["iterations"]
                                                            for r in rs),
                "converged": all(r["converged"] for r in rs), "objective": rs[0]["objective"]}
    print(f"{'mission':<14} {'scale':>5} {'nodes':>5} {'it':>4} {'build s':>8} {'solve s':>8} "
          f"{'total s':>8} {'ms/it':>7} {'x 2d':>5} conv objective")
    for (name, scale), row in table.items():
        ratio = row["total_s"] / table[("2d", scale)]["total_s"]
        print(f"{name:<14} {scale:>5.2g} {row['nodes']:>5} {row['iterations']:>4.0f} "
              f"{row['build_s']:>8.2f} {row['solve_s']:>8.2f} {row['total_s']:>8.2f} "
              f"{row['per_iteration_ms']:>7.1f} {ratio:>5.2f} {row['converged']!s:>4} "
              f"{row['objective']:.4f}")
    print(load_average())
    print(json.dumps({f"{n}@{s}": r for (n, s), r in table.items()}))
    return table


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
