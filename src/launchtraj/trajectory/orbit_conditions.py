"""The node and the perigee of a 3D target: RAAN and argument-of-perigee conditions.

The inclination is a boundary constraint of the insertion phase (``builder._insertion``); the
orbit's angles need the inertial state: at the end of the phase that inserts into the orbit
they carry (the last phase, or the one ending on the transfer orbit), the final state goes
through ``SphericalToCartesianComp`` and ``OrbitalElementsComp`` (one node) to
``AngleErrorComp``, constrained to sin(error) = 0 and cos(error) >= 0, smooth across the wrap.

RAAN is measured by the frames from the inertial x axis through the prime meridian at lift-off
(``physics.frames``); from the equinox it is that plus the Greenwich sidereal angle at
lift-off, theta_0 (``launch_site.launch_sidereal_angle_deg``). With theta_0 free (the launch
window) the node is reached by choosing the launch time: theta_0 = RAAN_target - RAAN_x, no
condition in the NLP (``launch_sidereal_angle``); with theta_0 given, RAAN_x = RAAN_target -
theta_0 is a condition (a dogleg: ``checks``).
"""

from __future__ import annotations

import math

import openmdao.api as om

from launchtraj.components.frames.spherical_to_cartesian import SphericalToCartesianComp
from launchtraj.components.orbit.angle_error import AngleErrorComp
from launchtraj.components.orbit.orbital_elements import OrbitalElementsComp
from launchtraj.mission.orbits import flies_transfer
from launchtraj.trajectory.outputs import timeseries_length

SPHERICAL = ("time", "radius", "longitude", "latitude", "speed", "flight_path_angle", "heading")


def conditions(mission) -> list[tuple[str, str, float]]:
    """(phase, element, target [rad]) of every angle the NLP holds."""
    t, site = mission.target, mission.launch_site
    names = mission.plan.names
    out = []
    if t.argument_of_perigee_deg is not None:
        phase = next(p.name for p in mission.plan.phases if p.end == "transfer") \
            if flies_transfer(mission) else names[-1]
        out.append((phase, "argument_of_perigee", math.radians(t.argument_of_perigee_deg)))
    if t.raan_deg is not None and site.launch_sidereal_angle_deg is not None:
        out.append((names[-1], "raan",
                    math.radians(t.raan_deg - site.launch_sidereal_angle_deg) % (2 * math.pi)))
    return out


def add_orbit_conditions(group, mission, traj) -> None:
    """Add the condition chains and their constraints to ``group`` (module docstring)."""
    planet = mission.planet
    for phase, element, target in conditions(mission):
        sub = om.Group()
        sub.add_subsystem("cartesian", SphericalToCartesianComp(num_nodes=1, planet=planet),
                          promotes=["*"])
        sub.add_subsystem("elements", OrbitalElementsComp(num_nodes=1, planet=planet),
                          promotes=["*"])
        sub.add_subsystem("error", AngleErrorComp(num_nodes=1, target=float(target)),
                          promotes_inputs=[("angle", element)], promotes_outputs=["*"])
        name = f"orbit_{element}"
        group.add_subsystem(name, sub)
        end = timeseries_length(traj, phase) - 1
        for state in SPHERICAL:
            group.connect(f"traj.{phase}.timeseries.{state}", f"{name}.{state}",
                          src_indices=[end], flat_src_indices=True)
        group.add_constraint(f"{name}.sin_error", equals=0.0, ref=1.0e-3)
        group.add_constraint(f"{name}.cos_error", lower=0.0)


def launch_sidereal_angle(mission, raan_x: float) -> float | None:
    """The Greenwich sidereal angle at lift-off [deg]: the given one, or (free, with a RAAN
    target) the one that puts the node reached, ``raan_x`` [deg] from the prime meridian at
    lift-off, at the target's; None without either."""
    site, t = mission.launch_site, mission.target
    if site.launch_sidereal_angle_deg is not None:
        return site.launch_sidereal_angle_deg
    if t.raan_deg is not None:
        return (t.raan_deg - raan_x) % 360.0
    return None
