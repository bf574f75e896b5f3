"""Which orbit the ascent ends on, and what is burned after it: read from target and plan.

A plan with a 'transfer' end flies the circularization itself (a coast to the apoapsis and a
burn): its last phase ends on the circular orbit at the target's apogee. Otherwise the last
phase ends at the target's perigee, and ``circularization = 'impulsive'`` adds the apogee burn
in the mass budget.
"""

from __future__ import annotations

import math


def flies_transfer(mission) -> bool:
    """The plan has a phase ending on the transfer orbit (a finite circularization)."""
    return any(p.end == "transfer" for p in mission.plan.phases)


def free_insertion(mission, end: str) -> bool:
    """The phase ending with ``end`` inserts into the eccentric target anywhere on it
    (``target.insertion_point = 'free'``): the 'transfer' end, or the 'orbit' end of a plan that
    flies no transfer (its final orbit is then the target itself)."""
    if mission.target.insertion_point != "free":
        return False
    return end == "transfer" or (end == "orbit" and not flies_transfer(mission))


def orbit_invariants(target, planet) -> dict:
    """Specific energy -mu / (2 a) [m^2/s^2] and angular momentum sqrt(2 mu r_p r_a / (r_p +
    r_a)) [m^2/s] of the target's orbit: what a free insertion holds."""
    rp = planet.radius + target.perigee_altitude
    ra = planet.radius + target.apogee_altitude
    return {"specific_energy": -planet.mu / (rp + ra),
            "angular_momentum": math.sqrt(2.0 * planet.mu * rp * ra / (rp + ra))}


def final_target(mission):
    """The ``Target`` the last ascent phase ends on."""
    t = mission.target
    return t.circular_at_apogee() if flies_transfer(mission) else t


def impulsive_delta_v(mission) -> float:
    """Delta-v [m/s] of the impulsive circularization after the ascent (0: none)."""
    t = mission.target
    if t.kind != "perigee_apogee" or t.circularization != "impulsive":
        return 0.0
    return t.circularization_delta_v(mission.planet)


def inertial_azimuth(inclination: float, latitude: float, direction: str) -> float:
    """Inertial azimuth [rad, clockwise from north] of an orbit of ``inclination`` [rad] over
    ``latitude`` [rad]: sin(beta_I) = cos(i) / cos(lat) (spherical trigonometry of the orbit
    plane), the northerly root or the southerly one, pi - beta_I. Needs
    |lat| <= i <= pi - |lat| (``checks``)."""
    s = max(-1.0, min(1.0, math.cos(inclination) / math.cos(latitude)))
    beta = math.asin(s)
    return beta if direction == "northerly" else math.pi - beta


def launch_azimuth(mission) -> float:
    """``site_launch_azimuth`` of the mission's site, target and planet."""
    return site_launch_azimuth(mission.launch_site, mission.target, mission.planet)


def site_launch_azimuth(site, target, planet) -> float:
    """Launch azimuth [rad] relative to the rotating planet: the site's given one, else due
    east without a target inclination, else the inertial azimuth of the target plane turned
    into the rotating frame with the orbital speed v_o of the insertion and the pad's
    rotation speed w R cos(lat):

        tan(beta) = (v_o sin(beta_I) - w R cos(lat)) / (v_o cos(beta_I))

    the classical launch-azimuth estimate (the vehicle's own path bends it a little; the
    inclination is a constraint and beta a design variable)."""
    if site.launch_azimuth_deg is not None:
        return math.radians(site.launch_azimuth_deg)
    if target.inclination_deg is None:
        return 0.5 * math.pi
    lat = math.radians(site.latitude_deg)
    beta_i = inertial_azimuth(math.radians(target.inclination_deg), lat, site.launch_direction)
    v_o = target.insertion(planet)["inertial_speed"]
    v_east = v_o * math.sin(beta_i) - planet.rotation_rate * planet.radius * math.cos(lat)
    return math.atan2(v_east, v_o * math.cos(beta_i))


def pad_rotation_gain(mission) -> float:
    """``site_rotation_gain`` of the mission's site, target and planet."""
    return site_rotation_gain(mission.launch_site, mission.target, mission.planet)


def site_rotation_gain(site, target, planet) -> float:
    """The pad's rotation speed [m/s] along the launch direction, w R cos(lat) sin(beta):
    the inertial speed a launch starts with towards its orbit (w R, due east at the
    equator)."""
    return planet.rotation_rate * (planet.radius + site.altitude_m) * math.cos(
        math.radians(site.latitude_deg)) * math.sin(site_launch_azimuth(site, target, planet))


def insertion_delta_v(target, planet, circularize: bool, rotation_gain: float | None = None
                      ) -> float:
    """Delta-v [m/s] to reach the target's perigee state from the pad with no losses: the
    inertial insertion speed raised by the climb to the insertion radius (energy:
    v_eq^2 = v_p^2 + 2 mu (1 / R - 1 / r_p)), less the pad's rotation speed along the launch
    (``rotation_gain``; default w R, due east at the equator); with ``circularize``, plus the
    circularization burn at the apogee."""
    ins = target.insertion(planet)
    v_inertial = ins["inertial_speed"]
    climb = v_inertial ** 2 + 2.0 * planet.mu * (1.0 / planet.radius - 1.0 / ins["radius"])
    gain = planet.rotation_rate * planet.radius if rotation_gain is None else rotation_gain
    dv = math.sqrt(climb) - gain
    if circularize:
        dv += target.circularization_delta_v(planet)
    return dv
