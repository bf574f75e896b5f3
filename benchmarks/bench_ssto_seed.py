"""Benchmark: the seed's SSTO case, guidance-law collocation (IPOPT) vs single shooting (COBYLA).

Collocation: the mission ``launchtraj.mission.presets.seed_ssto(plan, grid)`` through
``launchtraj.trajectory.solve.build_problem`` / ``solve`` exactly as a user calls them, from
their automatic initial guess (the plan propagated; no hand tuning), for Radau and
Gauss-Lobatto, on the coarse grid (``grid='coarse'``, the library's default segments per phase
kind) and the seed's grid (``grid='seed'``, ``presets.SEED_GRID``). Plan 'guidance' (the five
laws) by default; ``--plans`` adds 'free_pitch' and 'free_pitch_throttle'. Reported per
configuration:

- build [s]: wall time of ``build_problem`` (problem, driver, setup, and the initial guess:
  one propagation of the plan);
- solve [s]: ``solve()["wall_time"]`` (the driver run: IPOPT including the total sparsity and
  coloring); verify [s]: the kernel re-integration of the optimum
  (``trajectory.verify.verify_flight``, what ``solve()`` runs after the driver; timed on its
  own, ``solve(..., verify=False)`` then ``verify_flight``); total [s]: ``solve()`` without
  verification plus the verification, i.e. the whole ``solve(mission)`` call;
- IPOPT iterations, status, propellant mass, nodes (rows of the phases' timeseries), the kind
  of initial guess, and the verification mismatch: largest relative difference between the
  collocated and the re-integrated states at orbit insertion (``verification['final']``) and at
  every phase end (``verification['worst']``), and the right-hand-side evaluations (``nfev``).

Shooting reference: one ``propagate`` of the seed's table 7 design, and one COBYLA run from
table 5 with the tight final conditions of ``examples/ssto_seed/shooting.py`` (2 km, 1 m/s,
0.1 deg; maxiter 3000, rhobeg 0.1, tol 1e-6).

Timings are medians of 3 repeats when one run takes < 20 s, else of 1 run (column ``n``).
Run from any directory (OpenMDAO's '*_out' folders go to a temporary OPENMDAO_WORKDIR)::

    python benchmarks/bench_ssto_seed.py            # full, ~2-4 min on 2 shared cores
    python benchmarks/bench_ssto_seed.py --quick    # smoke run: 1 repeat, Radau coarse grid,
                                                    # one propagation, no COBYLA
    python benchmarks/bench_ssto_seed.py --plans guidance free_pitch free_pitch_throttle
    python benchmarks/bench_ssto_seed.py --json out.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from common import REPEAT_LIMIT, load_average, quiet

PLANS = ("guidance", "free_pitch", "free_pitch_throttle")


def repeat(fn, repeats: int, limit: float = REPEAT_LIMIT):
    """Run ``fn`` up to ``repeats`` times (once if the first run takes >= limit s).

    Returns (list of elapsed times, list of results).
    """
    times, results = [], []
    for i in range(repeats):
        t0 = time.perf_counter()
        results.append(fn())
        times.append(time.perf_counter() - t0)
        if i == 0 and times[0] >= limit:
            break
    return times, results


def median(values):
    return statistics.median(values) if values else float("nan")


def bench_collocation(transcription: str, grid: str, repeats: int,
                      plan: str = "guidance") -> dict:
    from launchtraj.mission import presets
    from launchtraj.trajectory.solve import build_problem, solve
    from launchtraj.trajectory.verify import verify_flight

    mission = presets.seed_ssto(plan, grid)

    def build():
        with quiet():
            return build_problem(mission, transcription=transcription)

    build_times, _ = repeat(build, repeats)

    def run():
        with quiet():
            res = solve(mission, transcription=transcription, verify=False)
        t0 = time.perf_counter()
        res["verification"] = verify_flight(res["prob"], mission) if res["success"] else None
        res["verify_time"] = time.perf_counter() - t0
        return res

    totals, results = repeat(run, repeats)
    walls = [r["wall_time"] for r in results]
    verify_times = [r["verify_time"] for r in results]
    r0 = results[0]
    drv = r0["prob"].driver
    nan = float("nan")
    return {
        "plan": plan, "transcription": transcription, "grid": grid, "n": len(results),
        "n_build": len(build_times),
        "build": median(build_times), "solve": median(walls), "verify": median(verify_times),
        "total": median(totals),
        "solve_all": walls, "build_all": build_times, "total_all": totals,
        "verify_all": verify_times,
        "iterations": [r["ipopt_iterations"] for r in results],
        "status": [r["ipopt_status"] for r in results],
        "success": [r["success"] for r in results],
        "propellant_mass": [r["propellant"]["ssto"]["load"] for r in results],
        "mismatch": [r["verification"]["worst"] if r["verification"] else nan
                     for r in results],
        "mismatch_final": [max(r["verification"]["final"].values()) if r["verification"]
                           else nan for r in results],
        "nfev": [r["verification"]["nfev"] if r["verification"] else 0 for r in results],
        "guess": r0["guess"]["kind"], "guess_time": r0["guess"]["time"],
        "converged": [r["converged"] for r in results],
        "nodes": r0["num_nodes"],
        "design_vars": int(len(drv.jac_cols) and (max(drv.jac_cols) + 1)),
        "jac_nnz": int(drv.jac_nnz),
    }


def bench_shooting(repeats: int, cobyla: bool) -> dict:
    from launchtraj.shooting import SEED_TABLE5_GUESS, SEED_TABLE7_OPTIMUM, optimize, propagate
    from launchtraj.shooting.optimize import FinalConditions
    from launchtraj.shooting.propagate import DEG

    prop_times, hists = repeat(lambda: propagate(SEED_TABLE7_OPTIMUM), max(repeats, 3))
    out = {"propagate": median(prop_times), "propagate_all": prop_times,
           "propagate_n": len(prop_times),
           "table7_final_mass": hists[0].final_state["mass"]}
    if cobyla:
        tight = FinalConditions.circular_orbit(200e3, tol_speed=1.0,
                                               tol_flight_path_angle=0.1 * DEG)

        def run():
            return optimize(SEED_TABLE5_GUESS, target=tight, maxiter=3000, rhobeg=0.1,
                            tol=1e-6)

        times, res = repeat(run, repeats)
        out.update({"cobyla": median(times), "cobyla_all": times, "cobyla_n": len(times),
                    "cobyla_wall_reported": [r.wall_time for r in res],
                    "cobyla_nfev": [r.nfev for r in res],
                    "cobyla_converged": [r.converged for r in res],
                    "cobyla_propellant_mass": [r.design.m_p for r in res]})
    return out


def _fmt_list(vals, fmt):
    uniq = sorted(set(vals))
    return fmt.format(uniq[0]) if len(uniq) == 1 else "/".join(fmt.format(v) for v in vals)


def print_table(rows: list[dict], shoot: dict) -> None:
    print("\nCollocation (presets.seed_ssto(plan, grid), IPOPT from the automatic guess)")
    hdr = (f"{'plan':19s} {'transcription':14s} {'grid':6s} {'nodes':>5s} {'n':>2s} "
           f"{'build s':>8s} {'solve s':>8s} {'verify s':>8s} {'total s':>8s} {'iters':>9s} "
           f"{'m_p t':>9s} {'mism.end':>9s} {'mism.all':>9s} {'nfev':>5s} status guess")
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        mp = median(r["propellant_mass"]) / 1e3
        print(f"{r['plan']:19s} {r['transcription']:14s} {r['grid']:6s} {r['nodes']:5d} "
              f"{r['n']:2d} {r['build']:8.2f} {r['solve']:8.2f} {r['verify']:8.2f} "
              f"{r['total']:8.2f} {_fmt_list(r['iterations'], '{:d}'):>9s} {mp:9.3f} "
              f"{max(r['mismatch_final']):9.2e} {max(r['mismatch']):9.2e} "
              f"{max(r['nfev']):5d} {_fmt_list(r['status'], '{:d}'):>6s} {r['guess']}")
    print("(build, solve, verify, total: medians of n runs; total = solve(mission) with its "
          "verification;\n mism.end: verification mismatch of the final states, mism.all: of "
          "every phase end;\n worst of the n runs; build includes the initial guess)")
    print("\nSingle shooting reference (seed section 7.1)")
    print(f"  one propagation of table 7: {shoot['propagate'] * 1e3:8.1f} ms "
          f"(median of {shoot['propagate_n']}), final mass {shoot['table7_final_mass']:.1f} kg")
    if "cobyla" in shoot:
        print(f"  COBYLA, tight target:       {shoot['cobyla']:8.2f} s (median of "
              f"{shoot['cobyla_n']}), nfev {shoot['cobyla_nfev']}, converged "
              f"{shoot['cobyla_converged']}, m_p "
              f"{[round(m / 1e3, 3) for m in shoot['cobyla_propellant_mass']]} t")
        ref = [r for r in rows if r["grid"] == "coarse" and r["transcription"] == "radau"
               and r["plan"] == "guidance"]
        if ref:
            print(f"  ratio COBYLA / Radau coarse-grid solve: "
                  f"{shoot['cobyla'] / ref[0]['solve']:.1f}")


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fast smoke run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--plans", nargs="+", choices=PLANS, default=["guidance"],
                    help="seed_ssto plans to run (default: guidance)")
    ap.add_argument("--json", help="write the raw figures to this file")
    args = ap.parse_args(argv)

    repeats = 1 if args.quick else args.repeats
    configs = [("radau", "coarse")]
    if not args.quick:
        configs += [("gauss-lobatto", "coarse"), ("radau", "seed"), ("gauss-lobatto", "seed")]
    t_import = time.perf_counter()
    import launchtraj.trajectory.solve  # noqa: F401  (import time excluded from every figure)
    print(f"import launchtraj.trajectory.solve: {time.perf_counter() - t_import:.2f} s; "
          f"{load_average()}")
    rows = []
    for plan in args.plans:
        for tx, grid in configs:
            print(f"running {plan} / {tx} / {grid} ...", flush=True)
            rows.append(bench_collocation(tx, grid, repeats, plan))
    print("running shooting ...", flush=True)
    shoot = bench_shooting(repeats, cobyla=not args.quick)
    print_table(rows, shoot)
    print(load_average())
    out = {"collocation": rows, "shooting": shoot}
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1, default=float)
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
