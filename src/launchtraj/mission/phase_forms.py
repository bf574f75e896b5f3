"""Checks of what burns and how a phase flies, against the vehicle and the models: the booster
groups' phases and burn times, and what the Cartesian phases do not have yet (run by
``checks``; each raises ``ValueError`` with its location)."""

from __future__ import annotations


def boosters(m) -> None:
    """Every booster group named by a phase is the vehicle's, and every group burns; a group
    burns beside one core stage (its propellant is counted apart from that stage's)."""
    groups = [b.name for b in m.vehicle.boosters]
    for i, p in enumerate(m.plan.phases):
        for k, g in enumerate(p.boosters):
            if g not in groups:
                raise ValueError(f"plan.phases.{i}.boosters.{k}: {g!r} is not a booster group "
                                 f"of the vehicle ({groups})")
    for g in groups:
        burns = m.plan.booster_phases(g)
        if not burns:
            raise ValueError(f"vehicle.boosters: group {g!r} never burns (no phase of "
                             "plan.phases names it in boosters)")
        cores = sorted({m.plan.phases[i].stage for i in burns})
        if len(cores) > 1:
            raise ValueError(f"plan.phases.{burns[0]}.boosters: group {g!r} burns beside "
                             f"stages {cores}: a group burns beside one core stage")
        core = m.vehicle.stage(cores[0])
        booster = m.vehicle.booster(g)
        if not core.propellant_mass_free and booster.burn_time_s > core.burn_time_s:
            raise ValueError(f"vehicle.boosters: group {g!r} burns {booster.burn_time_s:.1f} s, "
                             f"longer than stage {core.name!r} beside it can at full thrust "
                             f"({core.burn_time_s:.1f} s)")
    # groups that ignite together and drop together must burn equally long
    for a in groups:
        for b in groups[groups.index(a) + 1:]:
            pa, pb = m.plan.booster_phases(a), m.plan.booster_phases(b)
            ta, tb = (m.vehicle.booster(x).burn_time_s for x in (a, b))
            if pa and pb and (pa[0], pa[-1]) == (pb[0], pb[-1]) and \
                    abs(ta - tb) > 1e-6 * max(ta, tb):
                raise ValueError(f"vehicle.boosters: groups {a!r} ({ta:.2f} s) and {b!r} "
                                 f"({tb:.2f} s) ignite and are dropped together "
                                 f"(plan.phases.{pa[-1]}) but burn out at different times")


CARTESIAN_ENDS = ("boosters", "burnout", "duration", "free", "altitude", "fairing", "orbit")
"""The end events a Cartesian phase can have (no apoapsis nor transfer insertion yet)."""


def cartesian(m) -> None:
    """What the Cartesian phases do not have yet: the apoapsis and transfer ends, the axial
    acceleration and q alpha limits (their ODE computes neither)."""
    for i, p in enumerate(m.plan.phases):
        if p.frame != "cartesian":
            continue
        if p.end not in CARTESIAN_ENDS:
            raise ValueError(f"plan.phases.{i}.end: {p.end!r} is not available in a Cartesian "
                             f"phase (one of {list(CARTESIAN_ENDS)})")
        for key in ("max_axial_acceleration_g", "max_q_alpha_pa_deg"):
            if getattr(m.path_constraints, key) is not None:
                raise ValueError(f"path_constraints.{key}: not computed in Cartesian phases "
                                 f"(plan.phases.{i}): remove it or fly the phase spherical")
