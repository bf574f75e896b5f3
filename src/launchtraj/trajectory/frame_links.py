"""Linkage between phases of different forms: inertial Cartesian and spherical.

Dymos links two phase variables of one name; a Cartesian phase's position and velocity and a
spherical phase's radius, longitude, latitude, speed, flight-path angle and heading are the
same state in two frames, related by ``physics.frames`` at the phase boundary's time. At
every boundary where the form changes, the earlier phase's end goes through one node of the
frame conversion (``CartesianToSphericalComp`` or ``SphericalToCartesianComp``) and an
``EQConstraintComp`` holds it equal to the later phase's start, state by state (time and mass
are linked as between any phases: ``builder._link``, ``mass_budget``). A vertical rise before a
Cartesian phase holds its position at the site and its flight path vertical: those enter the
conversion as constants. The last phase, when Cartesian, gets the same one-node spherical view
of its end for the final-state figures (``outputs.FlightFiguresComp``).
"""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from launchtraj.components.frames.cartesian_to_spherical import CartesianToSphericalComp
from launchtraj.components.frames.spherical_to_cartesian import SphericalToCartesianComp
from launchtraj.odes.wiring import STATE_UNITS, STATES
from launchtraj.physics import frames
from launchtraj.trajectory.outputs import timeseries_length

SPHERICAL = frames.SPHERICAL_STATES
LINK_REFS = {"radius": 1.0e2, "longitude": 1.0e-5, "latitude": 1.0e-5, "speed": 1.0,
             "flight_path_angle": 1.0e-4, "heading": 1.0e-4, "position": 1.0e2,
             "velocity": 1.0}
"""Constraint refs of the frame linkages (state units): 100 m, 1 m/s, 1e-4 rad."""


def _end(group, traj, phase, name, target, width=1):
    """Connect the end node of ``traj.<phase>.timeseries.<name>`` to ``target``."""
    end = timeseries_length(traj, phase) - 1
    group.connect(f"traj.{phase}.timeseries.{name}", target,
                  src_indices=[end * width + k for k in range(width)], flat_src_indices=True)


def spherical_view(group, mission, traj, phase: str) -> str:
    """A one-node spherical view of Cartesian ``phase``'s end; returns its path."""
    name = f"spherical_end_{phase}"
    group.add_subsystem(name, CartesianToSphericalComp(num_nodes=1, planet=mission.planet))
    _end(group, traj, phase, "time", f"{name}.time")
    for vec in ("position", "velocity"):
        _end(group, traj, phase, vec, f"{name}.{vec}", width=3)
    return name


def add_frame_links(group, mission, traj) -> dict:
    """Every form change along the ascent (module docstring); returns {phase: path of its
    end's spherical view} for the Cartesian phases that have one."""
    specs, plan, views = mission.plan.phases, mission.plan, {}
    for i in range(1, len(specs)):
        a, b = specs[i - 1].name, specs[i].name
        cart_a, cart_b = (plan.ode(k) == "ascent_cartesian" for k in (i - 1, i))
        if cart_a == cart_b:
            continue
        eq = om.EQConstraintComp()
        if cart_a:
            views[a] = spherical_view(group, mission, traj, a)
            names = [n for n in STATES[plan.ode(i)] if n != "mass"]
            sources = {n: f"{views[a]}.{n}" for n in names}
        else:
            conv = f"cartesian_end_{a}"
            group.add_subsystem(conv, SphericalToCartesianComp(num_nodes=1,
                                                                planet=mission.planet))
            _end(group, traj, a, "time", f"{conv}.time")
            for n in SPHERICAL:
                if n in STATES[plan.ode(i - 1)]:
                    _end(group, traj, a, n, f"{conv}.{n}")
            _held_at_the_site(group, mission, conv, plan.ode(i - 1))
            names = ["position", "velocity"]
            sources = {n: f"{conv}.{n}" for n in names}
        link = f"frame_link_{a}_{b}"
        for n in names:
            shape = (3,) if n in ("position", "velocity") else (1,)
            eq.add_eq_output(n, eq_units=STATE_UNITS[n], shape=shape, normalize=False,
                             add_constraint=True, ref=LINK_REFS[n])
        group.add_subsystem(link, eq)
        for n in names:
            group.connect(sources[n], f"{link}.lhs:{n}")
            width = 3 if n in ("position", "velocity") else 1
            group.connect(f"traj.{b}.timeseries.{n}", f"{link}.rhs:{n}",
                          src_indices=list(range(width)), flat_src_indices=True)
    last = specs[-1].name
    if plan.ode(len(specs) - 1) == "ascent_cartesian":
        views[last] = spherical_view(group, mission, traj, last)
    return views


def _held_at_the_site(group, mission, conv, ode):
    """The vertical rise's held quantities as the conversion's constant inputs: the site's
    longitude and latitude, a vertical flight path (the heading then has no effect)."""
    if ode != "vertical_rise":
        return
    site = mission.launch_site
    held = {"longitude": np.deg2rad(site.longitude_deg), "latitude": np.deg2rad(site.latitude_deg),
            "flight_path_angle": 0.5 * np.pi, "heading": 0.5 * np.pi}
    for n, val in held.items():
        group.set_input_defaults(f"{conv}.{n}", val=val, units="rad")


def phase_spherical(prob, mission, i, prefix="traj") -> dict:
    """Every node's spherical states of ascent phase ``i`` ({state: (n,)}, and ``time``): its
    timeseries, converted when the phase is Cartesian."""
    spec = mission.plan.phases[i]
    ts = f"{prefix}.{spec.name}.timeseries"
    t = np.ravel(prob.get_val(f"{ts}.time"))
    if mission.plan.ode(i) != "ascent_cartesian":
        out = {"time": t}
        for n in (*SPHERICAL, "mass"):
            try:
                out[n] = np.ravel(prob.get_val(f"{ts}.{n}"))
            except KeyError:
                pass
        return out
    out = frames.spherical_of_nodes(t, prob.get_val(f"{ts}.position"),
                                    prob.get_val(f"{ts}.velocity"), mission.planet.rotation_rate)
    out["time"], out["mass"] = t, np.ravel(prob.get_val(f"{ts}.mass"))
    return out
