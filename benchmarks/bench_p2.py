"""Benchmark P2 (README.md): the two-stage free-pitch ascent, launchtraj vs the CasADi peer.

Both sides solve P2 (the two-stage seed vehicle, free pitch in each stage, separation at
first-stage burnout, minimum gross lift-off mass for a 10 t payload) at the same grid: K
intervals of 3 Radau (LGR) points in each phase, 3K + 1 state nodes per phase (K = 8, 16, 33,
66). The library's mission is ``launchtraj.mission.presets.p2(segments=K)`` solved by
``launchtraj.trajectory.solve.solve(mission, verify=False)``; the peer is
``p2_casadi.solve_p2(K)`` (MX mode). Timed: problem build + solve, imports and one warm-up of
each excluded; medians of ``--repeats`` (3), in one process, alternating per size. Printed per
size: m0 of each side and their relative difference, IPOPT iterations, wall time (and the
library's split into build = problem, setup and propagated guess, and solve = the driver run,
sparsity and coloring included), the wall-time ratio, the time per IPOPT iteration (solve alone
over iterations) and its log-log slope against nodes.

Then the seed TSTO (``presets.seed_tsto()``: the seed's five guidance laws on two stages,
separation at the end of the gravity turn) at its default grid (about 116 timeseries nodes)
and at ``segments_factor`` 1.3 (about 150): build, solve, the kernel re-integration
(``trajectory.verify.verify_flight``, what ``solve()`` runs after the driver), their total,
and, separately, the guess propagation alone (``shooting.flight.guess_flight``, a part of
build).

Run::

    python benchmarks/bench_p2.py                     # ~2-4 min on 2 shared cores
    python benchmarks/bench_p2.py --sizes 8,16 --repeats 1 --no-tsto
    python benchmarks/bench_p2.py --json p2.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import common  # noqa: F401  (OpenMDAO's <problem>_out folders go to a temporary directory)
import numpy as np
from common import load_average, quiet

from launchtraj.mission import presets
from launchtraj.trajectory.solve import solve
from launchtraj.trajectory.verify import verify_flight

TSTO_FACTORS = (1.0, 1.3)
"""segments_factor of the seed TSTO runs: its default grid and about 150 nodes."""


def solve_library(k: int) -> dict:
    t0 = time.perf_counter()
    with quiet():
        res = solve(presets.p2(segments=k), verify=False)
    wall = time.perf_counter() - t0
    return {"objective_kg": res["gross_liftoff_mass"], "iterations": res["ipopt_iterations"],
            "success": res["converged"], "wall_time_s": wall, "solve_time_s": res["wall_time"],
            "build_time_s": wall - res["wall_time"],
            "propellant_kg": {s: p["load"] for s, p in res["propellant"].items()}}


def tsto(factor: float, repeats: int) -> dict:
    """The seed TSTO at ``segments_factor``: build, solve, verification, total (medians)."""
    from launchtraj.shooting.flight import guess_flight

    mission = presets.seed_tsto()
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        with quiet():
            res = solve(mission, segments_factor=factor, verify=False)
        t1 = time.perf_counter()
        ver = verify_flight(res["prob"], mission)
        t2 = time.perf_counter()
        runs.append({"build": t1 - t0 - res["wall_time"], "solve": res["wall_time"],
                     "verify": t2 - t1, "total": t2 - t0,
                     "iterations": res["ipopt_iterations"], "converged": res["converged"],
                     "glow": res["gross_liftoff_mass"], "nodes": res["num_nodes"],
                     "mismatch": ver["worst"], "nfev": ver["nfev"]})
        del res
    prop = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        guess_flight(mission)
        prop.append(time.perf_counter() - t0)
    out = {k: statistics.median(r[k] for r in runs)
           for k in ("build", "solve", "verify", "total")}
    out.update({"factor": factor, "n": len(runs), "propagation": statistics.median(prop),
                "iterations": [r["iterations"] for r in runs],
                "converged": all(r["converged"] for r in runs), "glow": runs[0]["glow"],
                "nodes": runs[0]["nodes"], "mismatch": max(r["mismatch"] for r in runs),
                "nfev": runs[0]["nfev"], "runs": runs})
    return out


def print_tsto(rows: list[dict]) -> None:
    print("\nSeed TSTO (presets.seed_tsto(), five guidance laws, separation at the end of the "
          "gravity turn)")
    head = (f"{'factor':>6} {'nodes':>5} {'n':>2} {'build s':>8} {'(prop. s)':>9} "
            f"{'solve s':>8} {'verify s':>8} {'total s':>8} {'<5 s':>4} {'iters':>9} "
            f"{'GLOW [kg]':>11} {'mismatch':>9} {'nfev':>5} conv")
    print(head)
    print("-" * len(head))
    for r in rows:
        its = "/".join(str(i) for i in r["iterations"])
        build_solve = r["build"] + r["solve"]
        print(f"{r['factor']:6.1f} {r['nodes']:5d} {r['n']:2d} {r['build']:8.2f} "
              f"{r['propagation']:9.2f} {r['solve']:8.2f} {r['verify']:8.2f} "
              f"{r['total']:8.2f} {'yes' if build_solve < 5.0 else 'NO':>4} {its:>9} "
              f"{r['glow']:11.1f} {r['mismatch']:9.1e} {r['nfev']:5d} "
              f"{'yes' if r['converged'] else 'NO'}")
    print("(medians of n; nodes: timeseries rows; build: build_problem incl. the propagated "
          "guess,\n prop.: guess_flight alone; verify: verify_flight, the kernel "
          "re-integration; '<5 s': build + solve)")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", default="8,16,33,66")
    parser.add_argument("--no-tsto", action="store_true", help="P2 only")
    parser.add_argument("--json", help="write the raw figures to this file")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    try:
        from p2_casadi import solve_p2
    except ImportError as exc:  # casadi is a benchmark-only dependency
        raise SystemExit(f"the CasADi peer needs casadi (pip install -r "
                         f"benchmarks/requirements.txt): {exc}") from exc
    solve_p2(4)  # warm-ups: IPOPT plugin, first-call caches
    solve_library(2)
    print(f"P2, library mission launchtraj.mission.presets.p2(segments=K), peer "
          f"p2_casadi.solve_p2(K) (mx); median wall of {args.repeats} repeats; "
          f"{load_average()}\n")
    head = (f"{'K':>3} {'nodes':>5} | {'launchtraj m0 [kg]':>18} {'it':>3} {'build':>6} "
            f"{'solve':>6} {'wall [s]':>8} | {'CasADi m0 [kg]':>15} {'it':>3} {'wall [s]':>8} "
            f"| {'rel diff':>9} {'ratio':>6} {'<3x':>4}")
    print(head)
    print("-" * len(head))
    rows = []
    for k in sizes:
        lib, peer = [], []
        for _ in range(args.repeats):
            lib.append(solve_library(k))
            peer.append(solve_p2(k))
        med = {key: statistics.median(r[key] for r in lib)
               for key in ("wall_time_s", "build_time_s", "solve_time_s")}
        pw = statistics.median(r["wall_time_s"] for r in peer)
        lo, po = lib[0]["objective_kg"], peer[0]["objective_kg"]
        ok = all(r["success"] for r in lib) and all(r["success"] for r in peer)
        lit = statistics.median(r["solve_time_s"] / max(r["iterations"], 1) for r in lib)
        pit = statistics.median(r["solve_time_s"] / max(r["iterations"], 1) for r in peer)
        ratio = med["wall_time_s"] / pw
        rows.append({"k": k, "nodes": 3 * k + 1, "lib_m0": lo, "peer_m0": po,
                     "lib_wall": med["wall_time_s"], "lib_build": med["build_time_s"],
                     "lib_solve": med["solve_time_s"], "peer_wall": pw,
                     "peer_build": statistics.median(r["build_time_s"] for r in peer),
                     "lib_it": [r["iterations"] for r in lib],
                     "peer_it": [r["iterations"] for r in peer], "ok": ok, "lib_per_it": lit,
                     "peer_per_it": pit, "ratio": ratio,
                     "lib_propellant": lib[0]["propellant_kg"],
                     "peer_propellant": {"first": peer[0]["prop1_kg"],
                                         "second": peer[0]["prop2_kg"]}})
        print(f"{k:3d} {3 * k + 1:5d} | {lo:18.3f} {lib[0]['iterations']:3d} "
              f"{med['build_time_s']:6.3f} {med['solve_time_s']:6.3f} {med['wall_time_s']:8.3f} "
              f"| {po:15.3f} {peer[0]['iterations']:3d} {pw:8.3f} | {(lo - po) / po:9.1e} "
              f"{ratio:6.1f} {'yes' if ratio <= 3.0 else 'NO':>4}"
              f"{'' if ok else '  NOT CONVERGED'}", flush=True)
    print("(nodes: state nodes per phase, 3K + 1; build/solve: the library's problem build "
          "with\n its propagated guess / driver run; ratio: library wall / peer wall)")
    print("\nTime per IPOPT iteration (solve only / iterations, median) [ms]")
    for r in rows:
        print(f"{r['k']:3d} {r['nodes']:5d} | launchtraj {1e3 * r['lib_per_it']:7.2f} | "
              f"CasADi {1e3 * r['peer_per_it']:7.2f}")
    slopes = {}
    if len(rows) > 1:
        nodes = np.log([r["nodes"] for r in rows])
        for label, key in (("launchtraj", "lib_per_it"), ("CasADi", "peer_per_it")):
            slopes[label] = float(np.polyfit(nodes, np.log([r[key] for r in rows]), 1)[0])
            print(f"log-log slope of the time per iteration vs nodes, {label}: "
                  f"{slopes[label]:.2f}")
        a, b = rows[-2], rows[-1]
        print(f"relative change of the library's m0 from K = {a['k']} to {b['k']}: "
              f"{(b['lib_m0'] - a['lib_m0']) / b['lib_m0']:+.2e}")
    tsto_rows = [] if args.no_tsto else [tsto(f, args.repeats) for f in TSTO_FACTORS]
    if tsto_rows:
        print_tsto(tsto_rows)
    print(load_average())
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"p2": rows, "slopes": slopes, "tsto": tsto_rows}, f, indent=1,
                      default=float)
    return 0 if all(r["ok"] for r in rows) and all(r["converged"] for r in tsto_rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
