"""The seed report's SSTO case solved four ways (seed sections 7.1, 7.2 and 9).

Vehicle of seed table 4 (35 t empty, 1990 kg/s, Isp 400 s, S 37.5 m^2, A_e 10 m^2), launch from
the equator due east, target a 200 km circular orbit (final radius, relative speed
sqrt(mu/r) - w r, flight-path angle 0), minimum propellant mass:

(a) single shooting: the five guidance-law phases propagated with RK45, COBYLA over the eq 6.32
    design vector from the seed's table 5 guess (final conditions 2 km / 1 m/s / 0.1 deg), and
    (a') from table 7 with tolerances small enough to compare with collocation;
(b) the same guidance-law phases in Dymos (Radau), IPOPT, automatic initial guess;
(c) free pitch control after the vertical rise, IPOPT;
(d) free pitch and throttle, IPOPT.

Every collocation result is re-integrated with Dymos ``simulate()``. Run:

    python examples/ssto_seed/ssto_seed.py                # full grids, PNGs into out/
    python examples/ssto_seed/ssto_seed.py --out DIR      # full grids, PNGs into DIR
    python examples/ssto_seed/ssto_seed.py --write-docs   # full grids, PNGs into docs/results/
                                                          # (the tracked figures)
    python examples/ssto_seed/ssto_seed.py --quick        # coarse grids, no COBYLA, prints
                                                          # only (PNGs too with --out DIR)
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from launchtraj import plots
from launchtraj.ascent import FREE_SEED_SEGMENTS, SEED_SEGMENTS, AscentCase, solve
from launchtraj.constants import EARTH
from launchtraj.shooting import (
    SEED_TABLE5_GUESS,
    SEED_TABLE7_OPTIMUM,
    FinalConditions,
    optimize,
    propagate,
)
from launchtraj.shooting.propagate import DEG, final_orbit
from launchtraj.shooting.rhs import AscentRHS
from launchtraj.shooting.vehicle import SEED_SSTO

RESULTS = Path(__file__).parents[2] / "docs" / "results"  # tracked: only with --write-docs
DEFAULT_OUT = Path("out")  # relative to the working directory (ignored by git)
FULL_GRIDS = {"guidance": SEED_SEGMENTS, "free_pitch": FREE_SEED_SEGMENTS,
              "free_pitch_throttle": FREE_SEED_SEGMENTS}
PLANS = {"b": ("guidance-law phases, IPOPT", "guidance"),
         "c": ("free pitch, IPOPT", "free_pitch"),
         "d": ("free pitch and throttle, IPOPT", "free_pitch_throttle")}


SHOOTING = {
    # the seed's radius band (table 3) with tight speed and angle tolerances, from table 5
    "(a) single shooting, COBYLA, 2 km / 1 m/s / 0.1 deg": (
        SEED_TABLE5_GUESS, {"tol_speed": 1.0, "tol_flight_path_angle": 0.1 * DEG}),
    # tolerances small enough to compare with collocation's equalities, from table 7
    "(a') single shooting, COBYLA, 50 m / 0.5 m/s / 0.01 deg": (
        SEED_TABLE7_OPTIMUM, {"tol_radius": 50.0, "tol_speed": 0.5,
                                  "tol_flight_path_angle": 0.01 * DEG}),
}


def shooting(label: str, quick: bool) -> dict:
    start, tolerances = SHOOTING[label]
    target = FinalConditions.circular_orbit(200e3, **tolerances)
    res = optimize(start, target=target, maxiter=60 if quick else 3000, rhobeg=0.1, tol=1e-6)
    fs, orb = res.final_state, final_orbit(res.history)
    return {"label": label, "converged": res.converged,
            "iterations": res.nfev, "iteration_kind": "evaluations", "wall_time": res.wall_time,
            "propellant_mass": res.design.m_p, "final_altitude": fs["radius"] - EARTH.radius,
            "final_speed": fs["speed"], "final_flight_path_angle": fs["flight_path_angle"],
            "perigee_altitude": orb["perigee_altitude"], "apogee_altitude": orb["apogee_altitude"],
            "simulate": None,
            # the optimizer keeps no dense output: fly the optimum once more for the plots
            "history": plots.shooting_history(propagate(res.design),
                                              AscentRHS(SEED_SSTO, EARTH, "standard"),
                                              EARTH.radius)}


def collocation(key: str, quick: bool) -> dict:
    label, plan = PLANS[key]
    case = AscentCase(plan=plan)
    t0 = time.perf_counter()
    # full run: the seed's grid (7 segments a phase, 20 in the bilinear tangent phase; 48 for a
    # free-control ascent); quick: the library's default coarse grids
    res = solve(case, num_segments=None if quick else FULL_GRIDS[plan])
    wall = time.perf_counter() - t0
    fin = res["final"]
    sim = res["simulate"]
    return {"label": f"({key}) {label}", "converged": res["success"],
            "iterations": res["ipopt_iterations"], "iteration_kind": "IPOPT iterations",
            "wall_time": wall, "propellant_mass": res["propellant_mass"],
            "final_altitude": res["final_altitude"], "final_speed": fin["speed"],
            "final_flight_path_angle": fin["flight_path_angle"],
            "perigee_altitude": res["orbit"]["perigee_altitude"],
            "apogee_altitude": res["orbit"]["apogee_altitude"],
            "simulate": sim["worst"], "num_nodes": res["num_nodes"],
            "history": plots.collocation_history(res["prob"], res["phases"],
                                                 planet_radius=EARTH.radius),
            "simulated": plots.collocation_history(sim["sim"], res["phases"],
                                                   planet_radius=EARTH.radius)}


def table(rows: list[dict]) -> str:
    head = ("| variant | converged | iterations | wall [s] | propellant [t] | final h [km] | "
            "final v [m/s] | final fpa [deg] | orbit [km] | simulate mismatch |\n"
            "|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for r in rows:
        sim = "-" if r["simulate"] is None else f"{r['simulate']:.1e}"
        lines.append(
            f"| {r['label']} | {'yes' if r['converged'] else 'NO'} | {r['iterations']} "
            f"{r['iteration_kind']} | {r['wall_time']:.1f} | {r['propellant_mass'] / 1e3:.2f} | "
            f"{r['final_altitude'] / 1e3:.3f} | {r['final_speed']:.2f} | "
            f"{np.rad2deg(r['final_flight_path_angle']):.3f} | "
            f"{r['perigee_altitude'] / 1e3:.1f} x {r['apogee_altitude'] / 1e3:.1f} | {sim} |")
    return head + "\n".join(lines) + "\n"


def main(quick: bool = False, out_dir=None) -> list[dict]:
    """Solve the variants and print the table; write the PNGs into ``out_dir``.

    ``out_dir`` None: ``out/`` for a full run, no PNGs for a quick one.
    """
    labels = list(SHOOTING)[:1] if quick else list(SHOOTING)
    rows = [shooting(label, quick) for label in labels] + [collocation(k, quick) for k in PLANS]
    print(table(rows))
    if out_dir is None and not quick:
        out_dir = DEFAULT_OUT
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        # the table goes into docs/results/ssto_seed.md by hand, with the reading of it
        plots.plot_histories({r["label"]: r["history"] for r in rows},
                             out_dir / "ssto_seed_all.png",
                             "Seed SSTO, 200 km circular: the four variants")
        for r in rows[len(labels):]:
            key = r["label"][1]
            plots.plot_histories({"collocation": r["history"], "simulate()": r["simulated"]},
                                 out_dir / f"ssto_seed_{key}.png", r["label"])
        print(f"plots written to {out_dir}")
    return rows


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="coarse grids, one short COBYLA run; no PNGs unless --out is given")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--out", type=Path, help=f"directory for the PNGs (default: {DEFAULT_OUT}/)")
    where.add_argument("--write-docs", action="store_true",
                       help=f"write the PNGs into {RESULTS} (the tracked figures)")
    args = ap.parse_args()
    rows = main(quick=args.quick, out_dir=RESULTS if args.write_docs else args.out)
    sys.exit(0 if all(r["converged"] for r in rows) else 1)
