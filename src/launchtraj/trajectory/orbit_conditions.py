"""The node and the perigee of a 3D target: RAAN and argument-of-perigee conditions.

The inclination is a boundary constraint of the insertion phase (``builder._insertion``); the
orbit's angles need the inertial state: at the end of the phase that inserts into the orbit
they carry (the last phase, or the one ending on the transfer orbit), the final state goes
through ``SphericalToCartesianComp`` and ``OrbitalElementsComp`` (one node) to
``AngleErrorComp``, constrained to sin(error) = 0 and cos(error) >= 0, smooth across the wrap.
A free insertion (``target.insertion_point = 'free'``) holds the orbit's specific energy and angular
momentum there instead of the perigee state: with the inclination, a, e and i anywhere on the
orbit (both are smooth where e > 0).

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
from launchtraj.mission.orbits import final_target, flies_transfer, orbit_invariants
from launchtraj.physics import frames
from launchtraj.trajectory.outputs import timeseries_length

SPHERICAL = ("time", *frames.SPHERICAL_STATES)


INVARIANT_REFS = {"specific_energy": 1.0e5, "angular_momentum": 1.0e7, "cos_inclination": 1.0e-3}
"""Constraint refs of the elements held directly (not through ``AngleErrorComp``): a free or
Cartesian insertion's invariants [m^2/s^2, m^2/s] (of ~3e7 and ~5e10) and a Cartesian
insertion's cos(i). The invariants' refs are the
changes that the perigee insertion's refs (1 km of radius, 10 m/s of speed) make in them,
dE = v dv + mu / r^2 dr ~ 1e5 and dh = v dr + r dv ~ 7e7, so that neither form weighs the
orbit more than the other. With 1e3 / 1e4 the Delta III-like GTO ascent started 9e5 (scaled)
from feasibility and stopped locally infeasible."""


def conditions(mission) -> list[tuple[str, str, float]]:
    """(phase, element, target) of every element the NLP holds: angles [rad] (RAAN, argument
    of perigee) and, for a free insertion, the orbit's invariants (``orbits.orbit_invariants``)."""
    t, site = mission.target, mission.launch_site
    names = mission.plan.names
    insertion = next(p.name for p in mission.plan.phases if p.end == "transfer") \
        if flies_transfer(mission) else names[-1]
    out = []
    if t.argument_of_perigee_deg is not None:
        out.append((insertion, "argument_of_perigee", math.radians(t.argument_of_perigee_deg)))
    if t.raan_deg is not None and site.launch_sidereal_angle_deg is not None:
        out.append((names[-1], "raan",
                    math.radians(t.raan_deg - site.launch_sidereal_angle_deg) % (2 * math.pi)))
    cartesian = mission.plan.ode(mission.plan.names.index(insertion)) == "ascent_cartesian"
    if t.insertion_point == "free" or cartesian:
        # a Cartesian insertion always holds the invariants (its perigee: the radius too,
        # ``add_orbit_conditions``), and the inclination by its cosine
        orbit = final_target(mission) if cartesian else t
        for element, value in orbit_invariants(orbit, mission.planet).items():
            out.append((insertion, element, value))
    if cartesian and t.inclination_deg is not None:
        out.append((insertion, "cos_inclination", math.cos(math.radians(t.inclination_deg))))
    return out


def add_orbit_conditions(group, mission, traj) -> None:
    """Add the condition chains and their constraints to ``group`` (module docstring): one
    chain per phase end, the angles through ``AngleErrorComp``, the invariants directly."""
    planet = mission.planet
    by_phase = {}
    for phase, element, target in conditions(mission):
        by_phase.setdefault(phase, []).append((element, target))
    for phase, wanted in by_phase.items():
        sub = om.Group()
        cartesian = mission.plan.ode(mission.plan.names.index(phase)) == "ascent_cartesian"
        if not cartesian:
            sub.add_subsystem("cartesian", SphericalToCartesianComp(num_nodes=1, planet=planet),
                              promotes=["*"])
        sub.add_subsystem("elements", OrbitalElementsComp(num_nodes=1, planet=planet),
                          promotes=["*"])
        name = f"orbit_at_{phase}"
        constraints = []
        for element, target in wanted:
            if element in INVARIANT_REFS:
                constraints.append((element, {"equals": target,
                                              "ref": INVARIANT_REFS[element]}))
                continue
            sub.add_subsystem(f"{element}_error", AngleErrorComp(num_nodes=1,
                                                                 target=float(target)),
                              promotes_inputs=[("angle", element)],
                              promotes_outputs=[("sin_error", f"{element}_sin_error"),
                                                ("cos_error", f"{element}_cos_error")])
            constraints += [(f"{element}_sin_error", {"equals": 0.0, "ref": 1.0e-3}),
                            (f"{element}_cos_error", {"lower": 0.0})]
        group.add_subsystem(name, sub)
        end = timeseries_length(traj, phase) - 1
        if cartesian:
            for vec in ("position", "velocity"):
                group.connect(f"traj.{phase}.timeseries.{vec}", f"{name}.{vec}",
                              src_indices=[3 * end + k for k in range(3)],
                              flat_src_indices=True)
            _cartesian_perigee(group, mission, phase, end)
        else:
            for state in SPHERICAL:
                group.connect(f"traj.{phase}.timeseries.{state}", f"{name}.{state}",
                              src_indices=[end], flat_src_indices=True)
        for output, kw in constraints:
            group.add_constraint(f"{name}.{output}", **kw)


def _cartesian_perigee(group, mission, phase, end) -> None:
    """A Cartesian insertion at the perigee of an eccentric target: the radius there (with the
    invariants, the state is the perigee's). A circular target's invariants alone fix it."""
    t = final_target(mission)
    if t.insertion_point == "free" or t.perigee_altitude == t.apogee_altitude:
        return
    group.add_constraint(f"traj.{phase}.timeseries.radius", indices=[end], flat_indices=True,
                         equals=mission.planet.radius + t.perigee_altitude, ref=1.0e3)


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
