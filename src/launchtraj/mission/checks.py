"""Checks of a mission's sections against each other (run by ``Mission``'s validator).

Each raises ``ValueError`` with the location in the message (pydantic reports it as an error of
the mission, with that text); ``warnings(mission)`` lists what is legal but likely to fail.
"""

from __future__ import annotations

from launchtraj.constants import SEA_LEVEL_PRESSURE

DELTA_V_LOSS_ALLOWANCE_M_S = 1200.0
"""Gravity + drag + steering losses added to the ideal insertion delta-v in the reachability
check [m/s]. Real ascents lose 1.2-2 km/s (the seed SSTO about 1.9 km/s); the low end is used
so the check rejects only missions no plan can fly, never a marginal but feasible one."""


def plan_against_vehicle(m) -> None:
    """Every burning phase names a stage of the vehicle; stages burn in firing order; each
    stage burns; the fairing and the transfer ends match the vehicle and the target."""
    names = [s.name for s in m.vehicle.stages]
    last = -1
    for i, p in enumerate(m.plan.phases):
        if p.stage is None:
            continue
        if p.stage not in names:
            raise ValueError(f"plan.phases.{i}.stage: {p.stage!r} is not a stage of the "
                             f"vehicle ({names})")
        k = names.index(p.stage)
        if k < last:
            raise ValueError(f"plan.phases.{i}.stage: {p.stage!r} burns after "
                             f"{names[last]!r}, which fires later (stages burn in order)")
        last = k
    burning = {p.stage for p in m.plan.phases}
    idle = [n for n in names if n not in burning]
    if idle:
        raise ValueError(f"vehicle.stages: {idle} never burn in plan.phases")
    fairing_ends = [i for i, p in enumerate(m.plan.phases) if p.end == "fairing"]
    if m.vehicle.fairing is not None and len(fairing_ends) != 1:
        raise ValueError(f"vehicle.fairing: exactly one phase must end with end = 'fairing' "
                         f"(found {len(fairing_ends)})")
    if m.vehicle.fairing is None and fairing_ends:
        raise ValueError(f"plan.phases.{fairing_ends[0]}.end: 'fairing' but the vehicle has "
                         "no fairing")
    transfer = [i for i, p in enumerate(m.plan.phases) if p.end == "transfer"]
    if transfer and m.target.kind != "perigee_apogee":
        raise ValueError(f"plan.phases.{transfer[0]}.end: 'transfer' needs a perigee_apogee "
                         "target")
    if len(transfer) > 1:
        raise ValueError("plan.phases: only one phase can end with end = 'transfer'")
    drops = {s for d in m.drops() for s in d.stages}
    for b in m.plan.branches:
        after = m.plan.names.index(b.after)
        here = {s for d in m.drops() if d.after == after for s in d.stages}
        if b.stage not in here:
            raise ValueError(f"plan.branches.{b.name}: stage {b.stage!r} does not separate at "
                             f"the end of {b.after!r} (separations there: {sorted(here)}; "
                             f"anywhere: {sorted(drops)})")


def start_and_site(m) -> None:
    """The planar model's site is on the equator at sea level; a pad start begins with the
    vertical lift-off, an in-flight start with a 2D phase."""
    site = m.launch_site
    if m.plan.dimensions == 2 and (site.latitude_deg != 0.0 or site.altitude_m != 0.0):
        raise ValueError("launch_site: the planar (plan.dimensions = 2) model flies from the "
                         "equator at sea level: latitude_deg and altitude_m must be 0")
    first = m.plan.phases[0]
    if m.in_flight and first.kind == "vertical_liftoff":
        raise ValueError("plan.phases.0: an in-flight start has no vertical lift-off")
    if not m.in_flight and first.kind != "vertical_liftoff":
        raise ValueError("plan.phases.0: a start at rest on the pad needs the vertical "
                         "lift-off first (the 2D equations divide by the speed)")
    if not m.in_flight:
        stage = m.vehicle.stage(first.stage)
        weight = m.vehicle.gross_mass_kg * m.planet.surface_gravity
        thrust = stage.engine.thrust_n(SEA_LEVEL_PRESSURE)
        if not thrust > weight:
            raise ValueError(f"vehicle.stages.0: lift-off thrust {thrust / 1e3:.0f} kN does not "
                             f"exceed the weight {weight / 1e3:.0f} kN at the starting masses "
                             f"(thrust-to-weight {thrust / weight:.2f})")


def objective_has_freedom(m) -> None:
    """Minimum propellant / GLOW needs a free propellant load; maximum payload a payload that
    is free (always: its starting value is vehicle.payload_mass_kg)."""
    free = [s.name for s in m.vehicle.stages if s.propellant_mass_free]
    if m.objective in ("min_propellant", "min_gross_mass") and not free:
        raise ValueError(f"objective = {m.objective!r} needs a stage with "
                         "propellant_mass_free = true")


def reachable(m) -> None:
    """The vehicle's largest ideal delta-v covers the target's (energy included) plus the
    lowest plausible losses."""
    need = m.required_delta_v() + DELTA_V_LOSS_ALLOWANCE_M_S
    have = m.ideal_delta_v()
    if have < need:
        raise ValueError(
            f"target: unreachable: it needs {need / 1e3:.2f} km/s of ideal delta-v (insertion "
            f"{m.required_delta_v() / 1e3:.2f} km/s with the climb to the orbit, plus "
            f"{DELTA_V_LOSS_ALLOWANCE_M_S / 1e3:.1f} km/s of losses) and the vehicle has "
            f"{have / 1e3:.2f} km/s at its largest propellant loads")
