"""Benchmark P1 (README.md): launchtraj (Dymos Radau + IpoptDriver) vs a CasADi + IPOPT peer.

Both solve the seed SSTO with free pitch from the same in-flight start with the same models, at
the same grid: K intervals of 3 Radau (LGR) collocation points, 3K + 1 state nodes
(K = 16, 33, 66, 133 for about 50, 100, 200, 400 nodes). Timed: problem build + solve, imports
and a warm-up excluded (the peer's warm-up loads the IPOPT plugin, the library's imports
dymos). The library's mission is ``launchtraj.mission.presets.p1(segments=K)`` (one
free-control phase of K uniform segments), solved by ``launchtraj.trajectory.solve.solve``
without its verification (``verify=False``); ``--file PATH`` reads the mission from a mission
file instead (``launchtraj.mission.files.load``, its one phase's segments set to K).
Also printed: the time per IPOPT iteration of each side (the solve alone over its iterations;
the library's solve includes its sparsity and coloring) and its log-log slope against nodes.

Run: python benchmarks/bench_p1.py [--repeats 3] [--sizes 16,33,66,133] [--file p1.toml]
"""

from __future__ import annotations

import argparse
import statistics
import time

import common  # noqa: F401  (OpenMDAO's <problem>_out folders go to a temporary directory)
import numpy as np
from common import load_average

from launchtraj.mission import presets
from launchtraj.trajectory.solve import solve


def with_segments(mission, k: int):
    """``mission`` with every phase on ``k`` segments (the model validated again)."""
    data = mission.model_dump(exclude_unset=True)
    for phase in data["plan"]["phases"]:
        phase["segments"] = k
    return type(mission).model_validate(data)


def library_mission(k: int, path=None):
    """P1 with K segments: ``presets.p1(K)``, or the mission file ``path`` regridded."""
    if path is None:
        return presets.p1(segments=k)
    from launchtraj.mission.files import load

    return with_segments(load(path).mission, k)


def solve_library(k: int, path=None) -> dict:
    t0 = time.perf_counter()
    res = solve(library_mission(k, path), verify=False)
    wall = time.perf_counter() - t0
    return {"objective_kg": res["gross_liftoff_mass"], "iterations": res["ipopt_iterations"],
            "success": res["converged"], "wall_time_s": wall, "solve_time_s": res["wall_time"]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", default="16,33,66,133")
    parser.add_argument("--file", default=None,
                        help="mission file of P1 (default: launchtraj.mission.presets.p1)")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    try:
        from p1_casadi import solve_p1
    except ImportError as exc:  # casadi is a benchmark-only dependency
        raise SystemExit(f"the CasADi peer needs casadi (pip install -r "
                         f"benchmarks/requirements.txt): {exc}") from exc
    source = args.file or "launchtraj.mission.presets.p1(segments=K)"
    solve_p1(7, num_intervals=2)  # warm-ups: IPOPT plugin, first-call caches
    solve_library(2, args.file)
    print(f"P1, library mission {source}; median wall of {args.repeats} repeats; "
          f"{load_average()}\n")
    head = (f"{'K':>4} {'nodes':>5} | {'launchtraj m0 [kg]':>18} {'it':>3} {'wall [s]':>8} | "
            f"{'CasADi m0 [kg]':>15} {'it':>3} {'wall [s]':>8} | {'rel diff':>9} {'ratio':>6}")
    print(head)
    print("-" * len(head))
    rows = []
    for k in sizes:
        lib = [solve_library(k, args.file) for _ in range(args.repeats)]
        peer = [solve_p1(3 * k + 1, num_intervals=k) for _ in range(args.repeats)]
        lw = statistics.median(r["wall_time_s"] for r in lib)
        pw = statistics.median(r["wall_time_s"] for r in peer)
        lo, po = lib[0]["objective_kg"], peer[0]["objective_kg"]
        ok = all(r["success"] for r in lib) and all(r["success"] for r in peer)
        # time per IPOPT iteration: the solve alone (library: the driver run, including the
        # sparsity and coloring; peer: nlpsol's call), over the iterations
        lit = statistics.median(r["solve_time_s"] / max(r["iterations"], 1) for r in lib)
        pit = statistics.median(r["solve_time_s"] / max(r["iterations"], 1) for r in peer)
        rows.append((k, lo, po, lw, pw, ok, lit, pit))
        print(f"{k:4d} {3 * k + 1:5d} | {lo:18.3f} {lib[0]['iterations']:3d} {lw:8.3f} | "
              f"{po:15.3f} {peer[0]['iterations']:3d} {pw:8.3f} | {(lo - po) / po:9.1e} "
              f"{lw / pw:6.1f}{'' if ok else '  NOT CONVERGED'}", flush=True)
    print("\nTime per IPOPT iteration (solve only / iterations, median) [ms]")
    for k, *_, lit, pit in rows:
        print(f"{k:4d} {3 * k + 1:5d} | launchtraj {1e3 * lit:7.2f} | CasADi {1e3 * pit:7.2f}")
    if len(rows) > 1:
        nodes = np.log([3 * r[0] + 1 for r in rows])
        for label, idx in (("launchtraj", 6), ("CasADi", 7)):
            slope = np.polyfit(nodes, np.log([r[idx] for r in rows]), 1)[0]
            print(f"log-log slope of the time per iteration vs nodes, {label}: {slope:.2f}")
    print(load_average())
    return 0 if all(r[5] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
