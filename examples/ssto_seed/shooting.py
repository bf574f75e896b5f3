"""Single shooting of the seed's SSTO case (seed section 7.1, tables 3-8).

The case is the mission ``launchtraj.mission.presets.seed_ssto()`` (vehicle, planet, 200 km
circular target); the shooting method (``launchtraj.shooting``) flies its single stage with
the seed's eq 6.32 design vector. Flies the seed's table 7 optimum with this library's models,
once with ``shooting.propagate`` and once as the mission's own propagated plan
(``shooting.flight.guess_flight``: the collocation's automatic initial guess, whose default
guidance values are table 7's), then runs COBYLA from the seed's table 5 initial guess for
these final conditions:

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

from launchtraj.mission import presets
from launchtraj.shooting import (
    SEED_TABLE5_GUESS,
    SEED_TABLE7_OPTIMUM,
    FinalConditions,
    optimize,
    propagate,
)
from launchtraj.shooting.flight import guess_flight
from launchtraj.shooting.propagate import DEG, final_orbit
from launchtraj.shooting.vehicle import SingleStageVehicle

MISSION = presets.seed_ssto()
PLANET = MISSION.planet
ALTITUDE = MISSION.target.altitude_m


def shooting_vehicle(mission) -> SingleStageVehicle:
    """The mission's single stage as the shooting method's vehicle (its table 4 values)."""
    (stage,) = mission.vehicle.stages
    v = stage.ode_values()
    return SingleStageVehicle(dry_mass=stage.dry_mass_kg,
                              propellant_mass=stage.propellant_mass_kg, isp=v["isp"],
                              mass_flow_max=v["mass_flow_max"],
                              nozzle_exit_area=v["nozzle_exit_area"],
                              engine_count=v["engine_count"], reference_area=v["reference_area"],
                              drag_coefficient_scale=v["drag_coefficient_scale"])


VEHICLE = shooting_vehicle(MISSION)
TIGHT = FinalConditions.circular_orbit(ALTITUDE, PLANET, tol_speed=1.0,
                                       tol_flight_path_angle=0.1 * DEG)
CASES = {
    "table 3, orbit speed": (FinalConditions.circular_orbit(ALTITUDE, PLANET), {}),
    "table 3, seed speed 7319.16": (
        FinalConditions.circular_orbit(ALTITUDE, PLANET, speed_convention="seed"), {}),
    "tight (2 km, 1 m/s, 0.1 deg)": (TIGHT, {}),
    "tight, seed settings (max step 1 s, eq 6.7 unnormalized)": (
        TIGHT, {"max_step": 1.0, "normalized_decay": False}),
}


def _final(fs: dict, orb: dict) -> str:
    return (f"h {(fs['radius'] - PLANET.radius) / 1e3:8.3f} km, v {fs['speed']:8.2f} m/s, "
            f"fpa {np.rad2deg(fs['flight_path_angle']):7.3f} deg, "
            f"lon {np.rad2deg(fs['longitude']):6.3f} deg, m {fs['mass'] / 1e3:7.3f} t; "
            f"orbit {orb['perigee_altitude'] / 1e3:.1f} x {orb['apogee_altitude'] / 1e3:.1f} km")


def _state(hist) -> str:
    return _final(hist.final_state, final_orbit(hist, PLANET))


def mission_flight_state(mission) -> tuple[str, dict]:
    """The mission's propagated plan (its collocation guess): final state text and values."""
    from launchtraj.trajectory.verify import planar_orbit

    flight = guess_flight(mission)
    last = flight.phases[mission.plan.names[-1]]
    y = last.end_state
    fs = dict(zip(("radius", "longitude", "speed", "flight_path_angle", "mass"),
                  map(float, y), strict=True))
    return _final(fs, planar_orbit(fs, mission.planet)), fs


def main(quick: bool = False) -> dict:
    hist = propagate(SEED_TABLE7_OPTIMUM, VEHICLE, PLANET)
    print(f"seed table 7 design flown with launchtraj models (mission {MISSION.name}):")
    print("  shooting.propagate:  " + _state(hist))
    text, _ = mission_flight_state(MISSION)
    print("  mission propagation: " + text)
    for p in hist.phases:
        print(f"  {p.name:18s} {p.t_start:7.2f} -> {p.t_end:7.2f} s")
    results = {}
    for name, (target, options) in CASES.items():
        res = optimize(SEED_TABLE5_GUESS, VEHICLE, PLANET, target=target, maxiter=3000,
                       rhobeg=0.1, tol=1e-6, propagate_options=options)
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
