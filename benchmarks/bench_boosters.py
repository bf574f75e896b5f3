"""The Delta III-like booster ascent (examples/delta3_gto): launchtraj vs the CasADi peer.

Both sides solve the published benchmark (core stage with 6 + 3 strap-on boosters dropped at
burnout, upper stage, 28.5 deg N to a GTO given by its five elements, maximum final mass) at
K intervals of 3 Radau (LGR) points in each of the four burning phases (3K + 1 state points
per phase, K = 7, 13, 27). The library solves two mission files with every free-control phase
on K segments: ``delta3_gto.toml`` in spherical states, with a short vertical lift-off (3
segments) and the thrust holding the launch azimuth until the first drop, and
``delta3_gto_cartesian.toml``, the published inertial Cartesian form from the pad, the same
problem as the peer's (``delta3_casadi.solve_delta3(K)``). Timed: build + solve from each
side's automatic guess, imports and one warm-up excluded; medians of ``--repeats`` (3),
alternating per size.

Run::

    python benchmarks/bench_boosters.py               # ~2 min on 2 shared cores
    python benchmarks/bench_boosters.py --sizes 13 --repeats 1
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import common  # noqa: F401  (OpenMDAO's <problem>_out folders go to a temporary directory)
from common import load_average, quiet

from launchtraj.mission.files import load
from launchtraj.trajectory.solve import solve

EXAMPLES = Path(__file__).parents[1] / "examples" / "delta3_gto"
FORMS = {"spherical": (EXAMPLES / "delta3_gto.toml", 20),
         "cartesian": (EXAMPLES / "delta3_gto_cartesian.toml", 13)}
"""Form -> (mission file, its free-control phases' segment count)."""


def solve_library(k: int, form: str = "spherical") -> dict:
    path, segments = FORMS[form]
    mission = load(path).mission
    t0 = time.perf_counter()
    with quiet():
        res = solve(mission, segments_factor=k / segments, verify=False)
    wall = time.perf_counter() - t0
    return {"objective_kg": res["objective"][1], "iterations": res["ipopt_iterations"],
            "converged": res["converged"], "wall_time_s": wall,
            "solve_time_s": res["wall_time"], "build_time_s": wall - res["wall_time"],
            "nodes": res["num_nodes"]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", default="7,13,27")
    args = parser.parse_args(argv)
    from delta3_casadi import PUBLISHED_FINAL_MASS, solve_delta3

    solve_delta3(4)  # warm-ups
    solve_library(7)
    print(f"Delta III-like booster ascent; published optimum {PUBLISHED_FINAL_MASS:.3f} kg; "
          f"medians of {args.repeats}; {load_average()}")
    head = (f"{'form':>9} {'K':>3} {'lib nodes':>9} {'lib m_f kg':>11} {'iters':>5} {'build s':>7} "
            f"{'solve s':>7} {'total s':>7} {'peer m_f kg':>11} {'iters':>5} {'peer s':>6} "
            f"{'ratio':>6} conv")
    print(head)
    print("-" * len(head))
    for k, form in ((int(s), f) for s in args.sizes.split(",") for f in FORMS):
        lib, peer = [], []
        for _ in range(args.repeats):
            lib.append(solve_library(k, form))
            peer.append(solve_delta3(k))
        med = {q: statistics.median(r[q] for r in lib) for q in
               ("build_time_s", "solve_time_s", "wall_time_s")}
        p_wall = statistics.median(r["wall_time_s"] for r in peer)
        conv = all(r["converged"] for r in lib) and all(r["success"] for r in peer)
        print(f"{form:>9} {k:3d} {lib[0]['nodes']:9d} {lib[0]['objective_kg']:11.3f} "
              f"{lib[0]['iterations']:5d} {med['build_time_s']:7.2f} {med['solve_time_s']:7.2f} "
              f"{med['wall_time_s']:7.2f} {peer[0]['final_mass_kg']:11.3f} "
              f"{peer[0]['iterations']:5d} {p_wall:6.2f} {med['wall_time_s'] / p_wall:6.1f} "
              f"{'yes' if conv else 'NO'}")
    print("(lib nodes: timeseries rows, the vertical lift-off included; ratio: library total "
          "over the peer's build + solve)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
