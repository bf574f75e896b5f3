"""Single shooting of the seed's SSTO case (seed section 7.1, tables 3-8).

Flies the seed's table 7 optimum with this library's models, then runs COBYLA from the seed's
table 5 initial guess for three sets of final conditions:

- table 3 as printed (2 km, 500 m/s, 15 deg) around the 200 km circular orbit's relative speed;
- the same with the seed's speed target 7319.16 m/s;
- tight tolerances (2 km, 1 m/s, 0.1 deg), close to the seed's reported end state (table 8);
- the same with the seed's integration and guidance settings: 1 s maximum step and the
  unnormalized exponential decay of seed eq 6.7 (a 4.98 % pitch jump into the gravity turn).

Run: python examples/ssto_seed/shooting.py [--quick]  (--quick: only the first case).
"""

from __future__ import annotations

import sys

import numpy as np

from launchtraj.constants import EARTH
from launchtraj.shooting import (
    SEED_TABLE5_GUESS,
    SEED_TABLE7_OPTIMUM,
    FinalConditions,
    optimize,
    propagate,
)
from launchtraj.shooting.propagate import DEG, final_orbit

TIGHT = FinalConditions.circular_orbit(200e3, tol_speed=1.0, tol_flight_path_angle=0.1 * DEG)
CASES = {
    "table 3, orbit speed": (FinalConditions.circular_orbit(200e3), {}),
    "table 3, seed speed 7319.16": (
        FinalConditions.circular_orbit(200e3, speed_convention="seed"), {}),
    "tight (2 km, 1 m/s, 0.1 deg)": (TIGHT, {}),
    "tight, seed settings (max step 1 s, eq 6.7 unnormalized)": (
        TIGHT, {"max_step": 1.0, "normalized_decay": False}),
}


def _state(hist) -> str:
    fs, orb = hist.final_state, final_orbit(hist)
    return (f"h {(fs['radius'] - EARTH.radius) / 1e3:8.3f} km, v {fs['speed']:8.2f} m/s, "
            f"fpa {np.rad2deg(fs['flight_path_angle']):7.3f} deg, "
            f"lon {np.rad2deg(fs['longitude']):6.3f} deg, m {fs['mass'] / 1e3:7.3f} t; "
            f"orbit {orb['perigee_altitude'] / 1e3:.1f} x {orb['apogee_altitude'] / 1e3:.1f} km")


def main(quick: bool = False) -> dict:
    hist = propagate(SEED_TABLE7_OPTIMUM)
    print("seed table 7 design flown with launchtraj models:")
    print("  " + _state(hist))
    for p in hist.phases:
        print(f"  {p.name:18s} {p.t_start:7.2f} -> {p.t_end:7.2f} s")
    results = {}
    for name, (target, options) in CASES.items():
        res = optimize(SEED_TABLE5_GUESS, target=target, maxiter=3000, rhobeg=0.1, tol=1e-6,
                       propagate_options=options)
        results[name] = res
        print(f"\nCOBYLA, {name} (target v = {target.speed:.2f} m/s):")
        print(f"  converged {res.converged} (COBYLA: {res.message})")
        print(f"  {res.nfev} evaluations, {res.wall_time:.1f} s wall")
        print(f"  m_p = {res.design.m_p / 1e3:.3f} t (seed: 438.4 t)")
        print("  " + _state(res.history))
        print("  design: " + ", ".join(f"{k} {v:.4g}" for k, v in
                                       res.design.seed_units().items()))
        if quick:
            break
    return results


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
