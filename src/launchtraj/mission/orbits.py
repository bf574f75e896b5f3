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


def insertion_delta_v(target, planet, circularize: bool) -> float:
    """Delta-v [m/s] to reach the target's perigee state from the pad with no losses: the
    inertial insertion speed raised by the climb to the insertion radius (energy:
    v_eq^2 = v_p^2 + 2 mu (1 / R - 1 / r_p)), less the pad's rotation speed; with
    ``circularize``, plus the circularization burn at the apogee."""
    ins = target.insertion(planet)
    v_inertial = ins["speed"] + planet.rotation_rate * ins["radius"]
    climb = v_inertial ** 2 + 2.0 * planet.mu * (1.0 / planet.radius - 1.0 / ins["radius"])
    dv = math.sqrt(climb) - planet.rotation_rate * planet.radius
    if circularize:
        dv += target.circularization_delta_v(planet)
    return dv
