"""Cross-section checks of a parsed mission: can this vehicle, flying this plan, reach the target?

These are necessary conditions, tuned to reject only hopeless missions: the loss allowance is
the low end of real ascents, the ideal delta-v uses the most propellant the config allows, and
the planet's rotation is credited in full along the launch direction.
"""

from __future__ import annotations

import math

import numpy as np

from launchtraj.config.reader import Collector
from launchtraj.config.schema import (
    DELTA_V_LOSS_ALLOWANCE_M_S,
    MIN_ORBIT_ALTITUDE_M,
    MissionConfig,
)
from launchtraj.constants import G0, SEA_LEVEL_PRESSURE
from launchtraj.physics.atmosphere import layered_standard_atmosphere
from launchtraj.physics.propulsion import sea_level_thrust_positive

__all__ = ["MIN_ORBIT_ALTITUDE_M", "cross_checks", "ideal_delta_v", "required_delta_v",
           "start_pressure"]


def start_pressure(config: MissionConfig) -> float:
    """Ambient pressure at the initial altitude in the configured atmosphere model [Pa]."""
    h = config.initial_state.altitude_m
    atm = config.atmosphere
    if atm.model == "standard":
        return float(layered_standard_atmosphere(np.array([h]))["pressure"][0]) if h else \
            SEA_LEVEL_PRESSURE
    return atm.pressure_ref_pa * math.exp(-h / atm.scale_height_m)


def required_delta_v(config: MissionConfig) -> dict:
    """Delta-v the reachability check asks for [m/s], and its parts.

    Inertial speed at the insertion point (perigee, vis-viva) + ``DELTA_V_LOSS_ALLOWANCE_M_S``
    - the planet's rotation along the launch direction. Launching on azimuth A from latitude
    phi into inclination i (sin A = cos i / cos phi) the surface moves w R cos(phi) sin A =
    w R cos(i) along the track; without a given inclination the launch is due east, i = |phi|.
    """
    pl, tg = config.planet, config.target
    rp = pl.radius + tg.perigee_altitude_m
    a = pl.radius + 0.5 * (tg.perigee_altitude_m + tg.apogee_altitude_m)
    v_insertion = math.sqrt(pl.mu * (2.0 / rp - 1.0 / a))
    incl = tg.inclination_deg if tg.inclination_deg is not None else abs(
        config.launch_site.latitude_deg)
    rotation = pl.rotation_rate * pl.radius * math.cos(math.radians(incl))
    total = v_insertion + DELTA_V_LOSS_ALLOWANCE_M_S - rotation
    return {"total": total, "insertion": v_insertion, "losses": DELTA_V_LOSS_ALLOWANCE_M_S,
            "rotation": rotation}


def _propellant_upper(stage):
    """Most propellant the config lets a stage carry, or None when unbounded."""
    if not stage.propellant_mass_free:
        return stage.propellant_mass_kg
    return stage.propellant_mass_max_kg


def ideal_delta_v(config: MissionConfig) -> tuple[float, str] | None:
    """Rocket-equation delta-v with vacuum Isp and the most propellant allowed [m/s], and how
    that propellant was chosen; None when a stage's propellant is unbounded.

    Serial stages, each burning down to its dry mass (the last one to ``final_mass_kg`` when
    that is given). A free first-stage propellant mass without an upper bound is bounded on the
    pad by lift-off: the lift-off weight must stay below the sea-level thrust.
    """
    stages = config.stages
    props = [_propellant_upper(s) for s in stages]
    how = "with the most propellant the config allows"
    if props[0] is None and config.initial_state.kind == "pad" and None not in props[1:]:
        thrust = stages[0].thrust_n(start_pressure(config))
        above = sum(s.dry_mass_kg + p for s, p in zip(stages[1:], props[1:]))
        m0_max = thrust / config.planet.surface_gravity
        props[0] = m0_max - above - config.payload.mass_kg - stages[0].dry_mass_kg
        how = f"with a lift-off mass up to {m0_max:.6g} kg, where thrust = weight"
        if props[0] <= 0.0:
            return 0.0, how
    if None in props:
        return None
    dv = 0.0
    for k, (stage, prop) in enumerate(zip(stages, props)):
        m0 = sum(s.dry_mass_kg + p for s, p in zip(stages[k:], props[k:])) + config.payload.mass_kg
        mf = m0 - prop
        if k == len(stages) - 1 and config.target.final_mass_kg is not None:
            mf = max(mf, config.target.final_mass_kg)
        if mf < m0:
            dv += G0 * stage.isp_vacuum_s * math.log(m0 / mf)
    return dv, how


def cross_checks(config: MissionConfig, col: Collector, engine_keys: dict[int, str]) -> None:
    """Checks that need several sections; issues go to ``col`` (errors and warnings)."""
    site, tg, plan, stages = config.launch_site, config.target, config.plan, config.stages
    last = stages[-1]
    empty = last.dry_mass_kg + config.payload.mass_kg

    if tg.final_mass_kg is not None:
        if tg.final_mass_kg < empty:
            col.error("target.final_mass_kg", f"below the last stage's dry mass + payload "
                                              f"({empty:g} kg): the vehicle cannot end lighter "
                                              "than empty", tg.final_mass_kg)
        elif not last.propellant_mass_free and tg.final_mass_kg > empty + last.propellant_mass_kg:
            col.error("target.final_mass_kg", f"above the last stage's full mass "
                                              f"({empty + last.propellant_mass_kg:g} kg, "
                                              "propellant fixed)", tg.final_mass_kg)

    lat = abs(site.latitude_deg)
    if tg.inclination_deg is not None and not lat <= tg.inclination_deg <= 180.0 - lat:
        col.error("target.inclination_deg", f"unreachable from launch_site.latitude_deg = "
                                            f"{site.latitude_deg:g}: a direct ascent reaches "
                                            f"inclinations {lat:g} to {180.0 - lat:g} deg only "
                                            "(a dogleg plane change is not modelled)",
                  tg.inclination_deg)

    if plan.kind == "guidance" and plan.gravity_turn_end_altitude_m >= tg.perigee_altitude_m:
        col.error("plan.gravity_turn_end_altitude_m", f"cannot reach orbit: the gravity turn "
                                                      f"must end below the target altitude "
                                                      f"{tg.perigee_altitude_m:g} m",
                  plan.gravity_turn_end_altitude_m)

    # Lift-off: the first stage must push at the start altitude, and on the pad beat gravity.
    first, key = stages[0], engine_keys[0]
    p0 = start_pressure(config)
    thrust = first.thrust_n(p0)
    if config.initial_state.altitude_m == 0.0 and not sea_level_thrust_positive(
            first.isp_vacuum_s, first.mass_flow_max_kg_s, first.nozzle_exit_area_m2, 1.0,
            pressure=p0):
        col.error(f"{key}.nozzle_exit_area_m2" if len(first.engines) == 1 else key,
                  f"vehicle cannot lift off: sea-level thrust {thrust:.6g} N <= 0 (vacuum "
                  f"thrust {first.thrust_vacuum_n:.6g} N - exit area "
                  f"{first.nozzle_exit_area_m2:g} m^2 x {p0:g} Pa)",
                  first.engines[0].nozzle_exit_area_m2 if len(first.engines) == 1 else
                  "<engines>")
        return
    if config.initial_state.kind == "pad":
        props = [s.propellant_mass_kg if s.propellant_mass_kg is not None
                 else (s.propellant_mass_min_kg or 0.0) for s in stages]
        m0 = sum(s.dry_mass_kg for s in stages) + sum(props) + config.payload.mass_kg
        ratio = thrust / (m0 * config.planet.surface_gravity)
        if ratio <= 1.0:
            col.error("stages[0]", f"vehicle cannot lift off: thrust-to-weight ratio "
                                   f"{ratio:.4g} <= 1 (sea-level thrust {thrust:.6g} N, "
                                   f"lift-off mass {m0:.6g} kg)")
            return

    dv = ideal_delta_v(config)
    need = required_delta_v(config)
    if dv is not None and dv[0] < need["total"]:
        col.error("stages", f"cannot reach orbit: ideal delta-v {dv[0]:.0f} m/s (rocket "
                            f"equation, vacuum Isp, {dv[1]}) is below the "
                            f"{need['total']:.0f} m/s needed (insertion speed "
                            f"{need['insertion']:.0f} m/s + {need['losses']:.0f} m/s losses - "
                            f"{need['rotation']:.0f} m/s planet rotation)")

    if len(stages) > 1:
        col.warn("stages", f"{len(stages)} stages: the ascent solver (launchtraj.ascent) flies a "
                           "single stage for now")
    if site.latitude_deg != 0.0 or tg.inclination_deg not in (None, 0.0):
        col.warn("launch_site.latitude_deg", "the 2D ascent is equatorial and eastward: "
                                             "latitude and inclination are not used by the "
                                             "solver yet", site.latitude_deg)
