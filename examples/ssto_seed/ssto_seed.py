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

(b)-(d) are the missions ``launchtraj.mission.presets.seed_ssto(plan, grid)`` solved by
``launchtraj.trajectory.solve.solve``; every optimum is re-integrated on the model kernels
(``trajectory.verify.verify_flight``, what ``solve()`` runs after the driver, timed here on
its own). Run:

    python examples/ssto_seed/ssto_seed.py                # seed grid, PNGs into out/
    python examples/ssto_seed/ssto_seed.py --out DIR      # seed grid, PNGs into DIR
    python examples/ssto_seed/ssto_seed.py --write-docs   # seed grid, PNGs into docs/results/
                                                          # (the tracked figures)
    python examples/ssto_seed/ssto_seed.py --quick        # coarse grid, short COBYLA, prints
                                                          # only (PNGs too with --out DIR)
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from launchtraj import plots
from launchtraj.constants import EARTH
from launchtraj.mission import presets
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
from launchtraj.trajectory import report
from launchtraj.trajectory.solve import solve
from launchtraj.trajectory.verify import verify_flight

RESULTS = Path(__file__).parents[2] / "docs" / "results"  # tracked: only with --write-docs
DEFAULT_OUT = Path("out")  # relative to the working directory (ignored by git)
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
            "ipopt_time": None, "verify_time": None,
            "propellant_mass": res.design.m_p, "final_altitude": fs["radius"] - EARTH.radius,
            "final_speed": fs["speed"], "final_flight_path_angle": fs["flight_path_angle"],
            "perigee_altitude": orb["perigee_altitude"], "apogee_altitude": orb["apogee_altitude"],
            "mismatch": None,
            # the optimizer keeps no dense output: fly the optimum once more for the plots
            "history": plots.shooting_history(propagate(res.design),
                                              AscentRHS(SEED_SSTO, EARTH, "standard"),
                                              EARTH.radius)}


def verification_history(ver: dict, mission) -> dict:
    """The re-integrated states (``verify_flight``'s ``histories``) as a ``plots`` history;
    the vertical rise holds longitude and flight-path angle (90 deg)."""
    names = list(mission.plan.names)
    times, cols = [], {k: [] for k in ("radius", "longitude", "speed", "flight_path_angle",
                                       "mass")}
    lon = 0.0
    for name in names:
        t, y = ver["histories"][name]
        times.append(t)
        if y.shape[0] == 3:  # vertical rise: radius, speed, mass
            rows = {"radius": y[0], "longitude": np.full_like(t, lon), "speed": y[1],
                    "flight_path_angle": np.full_like(t, 0.5 * np.pi), "mass": y[2]}
        else:
            rows = dict(zip(cols, y, strict=True))
            lon = float(y[1, -1])
        for k in cols:
            cols[k].append(rows[k])
    r_p = float(mission.planet.radius)
    out = {k: np.concatenate(v) for k, v in cols.items()}
    out["time"] = np.concatenate(times)
    out["altitude"] = out.pop("radius") - r_p
    out["planet_radius"] = r_p
    out["downrange"] = r_p * out["longitude"]
    out["phase_ends"] = [float(t[-1]) for t in times]
    return out


def collocation(key: str, quick: bool) -> dict:
    label, plan = PLANS[key]
    # full run: the seed's grid (7 segments a phase, 20 in the bilinear tangent phase; 48 for a
    # free-control ascent); quick: the library's default coarse grid
    mission = presets.seed_ssto(plan, grid="coarse" if quick else "seed")
    t0 = time.perf_counter()
    res = solve(mission, verify=False)
    t1 = time.perf_counter()
    ver = verify_flight(res["prob"], mission) if res["success"] else None
    t2 = time.perf_counter()
    res["verification"] = ver
    fin, r_p = res["final"], float(mission.planet.radius)
    row = {"label": f"({key}) {label}", "converged": res["converged"],
           "iterations": res["ipopt_iterations"], "iteration_kind": "IPOPT iterations",
           "wall_time": t2 - t0, "ipopt_time": res["wall_time"], "verify_time": t2 - t1,
           "build_time": res["guess"]["time"], "solve_time": t1 - t0,
           "propellant_mass": res["propellant"]["ssto"]["load"],
           "final_altitude": fin["radius"] - r_p, "final_speed": fin["speed"],
           "final_flight_path_angle": fin["flight_path_angle"],
           "perigee_altitude": res["orbit"]["perigee_altitude"],
           "apogee_altitude": res["orbit"]["apogee_altitude"],
           "mismatch": None if ver is None else ver["worst"], "num_nodes": res["num_nodes"],
           "history": report.history(res, mission), "result": res, "mission": mission}
    if ver is not None:
        row["reintegrated"] = verification_history(ver, mission)
    return row


def table(rows: list[dict]) -> str:
    head = ("| variant | converged | iterations | wall [s] | IPOPT [s] | verification [s] | "
            "propellant [t] | final h [km] | final v [m/s] | final fpa [deg] | orbit [km] | "
            "re-integration mismatch |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for r in rows:
        mism = "-" if r["mismatch"] is None else f"{r['mismatch']:.1e}"
        ipopt = "-" if r["ipopt_time"] is None else f"{r['ipopt_time']:.2f}"
        ver = "-" if r["verify_time"] is None else f"{r['verify_time']:.2f}"
        lines.append(
            f"| {r['label']} | {'yes' if r['converged'] else 'NO'} | {r['iterations']} "
            f"{r['iteration_kind']} | {r['wall_time']:.1f} | {ipopt} | {ver} | "
            f"{r['propellant_mass'] / 1e3:.2f} | "
            f"{r['final_altitude'] / 1e3:.3f} | {r['final_speed']:.2f} | "
            f"{np.rad2deg(r['final_flight_path_angle']):.3f} | "
            f"{r['perigee_altitude'] / 1e3:.1f} x {r['apogee_altitude'] / 1e3:.1f} | {mism} |")
    return head + "\n".join(lines) + "\n"


def main(quick: bool = False, out_dir=None) -> list[dict]:
    """Solve the variants and print the table; write the PNGs into ``out_dir``.

    ``out_dir`` None: ``out/`` for a full run, no PNGs for a quick one.
    """
    labels = list(SHOOTING)[:1] if quick else list(SHOOTING)
    rows = [shooting(label, quick) for label in labels] + [collocation(k, quick) for k in PLANS]
    print(table(rows))
    for r in rows[len(labels):]:
        print(f"{r['label']}: {r['num_nodes']} nodes; build (problem, setup, propagated "
              f"guess) {r['build_time']:.2f} s, IPOPT {r['ipopt_time']:.2f} s, verification "
              f"{r['verify_time']:.2f} s")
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
            hists = {"collocation": r["history"]}
            if "reintegrated" in r:
                hists["re-integration"] = r["reintegrated"]
            plots.plot_histories(hists, out_dir / f"ssto_seed_{key}.png", r["label"])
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
