"""Checks of a mission's sections against each other (run by ``Mission``'s validator).

Each raises ``ValueError`` with the location in the message (pydantic reports it as an error of
the mission, with that text; a mission file's loader moves the leading key path into the
location); ``warnings(mission)`` lists what is legal but likely to fail.
"""

from __future__ import annotations

import math

from launchtraj.constants import SEA_LEVEL_PRESSURE
from launchtraj.mission import phase_forms
from launchtraj.mission.design import DESIGN_PARAMETERS, LAW_PARAMETERS, resolved

DELTA_V_LOSS_ALLOWANCE_M_S = 1200.0
"""Gravity + drag + steering losses added to the ideal insertion delta-v in the reachability
check [m/s]. Real ascents lose 1.2-2 km/s (the seed SSTO about 1.9 km/s); the low end is used
so the check rejects only missions no plan can fly, never a marginal but feasible one."""

FLYABLE_LIFTOFF_THRUST_TO_WEIGHT = 1.1
"""Lowest lift-off thrust-to-weight ratio to which the reachability check lets a free
first-stage load grow (its largest flyable load). At 1 the vehicle only hovers on the pad;
launchers lift off at about 1.15 to 1.5 (the seed SSTO at 1.46 with its table 7 load). Counting
the delta-v of a load that lifts off below 1.1 as reachable would pass missions no plan flies
(the seed SSTO directly into a 36 000 km circular orbit: 11.71 km/s at thrust-to-weight 1,
11.34 km/s at 1.1, 11.49 km/s needed)."""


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
    phase_forms.boosters(m)
    drops = {s for d in m.drops() for s in d.stages}
    for b in m.plan.branches:
        after = m.plan.names.index(b.after)
        here = {s for d in m.drops() if d.after == after for s in d.stages}
        if b.stage not in here:
            raise ValueError(f"plan.branches.{b.name}: stage {b.stage!r} does not separate at "
                             f"the end of {b.after!r} (separations there: {sorted(here)}; "
                             f"anywhere: {sorted(drops)})")


INCLINATION_MARGIN_DEG = 0.1
"""A target inclination closer than this to the site latitude is flown due east (the
inclination constraint would sit at its extremum, where it has no gradient)."""


def _planar_only(m) -> None:
    """What only the 3D model flies: a site off the equator, an inclination, J2."""
    site, target = m.launch_site, m.target
    if site.latitude_deg != 0.0 or site.altitude_m != 0.0:
        raise ValueError("launch_site: the planar (plan.dimensions = 2) model flies from the "
                         "equator at sea level: latitude_deg and altitude_m must be 0 (or "
                         "plan.dimensions = 3)")
    if site.longitude_deg != 0.0:
        raise ValueError(f"launch_site.longitude_deg: {site.longitude_deg:g} deg needs "
                         "plan.dimensions = 3 (the planar model's longitude starts at 0)")
    if "launch_direction" in site.model_fields_set:
        raise ValueError("launch_site.launch_direction needs plan.dimensions = 3 and "
                         "target.inclination_deg (the planar model flies due east)")
    if target.inclination_deg not in (None, 0.0):
        raise ValueError(f"target.inclination_deg: {target.inclination_deg:g} deg needs "
                         "plan.dimensions = 3 (the planar model flies the equator, 0 deg)")
    for key in ("raan_deg", "argument_of_perigee_deg"):
        if getattr(target, key) is not None:
            raise ValueError(f"target.{key} needs plan.dimensions = 3 (the planar model's "
                             "orbit is equatorial)")
    if site.launch_sidereal_angle_deg is not None:
        raise ValueError("launch_site.launch_sidereal_angle_deg needs plan.dimensions = 3")
    if site.launch_azimuth_deg not in (None, 90.0):
        raise ValueError(f"launch_site.launch_azimuth_deg: {site.launch_azimuth_deg:g} deg "
                         "needs plan.dimensions = 3 (the planar model flies due east)")
    if m.environment.gravity != "point_mass":
        raise ValueError(f"environment.gravity: {m.environment.gravity!r} needs "
                         "plan.dimensions = 3 (J2 has a northward component)")


def _three_d(m) -> None:
    """A 3D target inclination must be reachable from the site's latitude by a launch in the
    plane (|lat| <= i <= 180 - |lat|) unless a phase has free yaw (a dogleg)."""
    site, target = m.launch_site, m.target
    inc = target.inclination_deg
    _node_and_perigee(m)
    if inc is None:
        if "launch_direction" in site.model_fields_set:
            raise ValueError("launch_site.launch_direction chooses between the two azimuths "
                             "to target.inclination_deg, which is not set (the launch goes "
                             "due east, or at launch_azimuth_deg)")
        return
    dogleg = any(p.out_of_plane for p in m.plan.phases)
    if site.launch_azimuth_deg is not None and not dogleg:
        raise ValueError(f"launch_site.launch_azimuth_deg: a fixed azimuth and "
                         f"target.inclination_deg = {inc:g} over-constrain an ascent in the "
                         "plane: give one (or add a phase with yaw = 'free')")
    lat = abs(site.latitude_deg)
    low, high = lat + INCLINATION_MARGIN_DEG, 180.0 - lat - INCLINATION_MARGIN_DEG
    if not dogleg and not low <= inc <= high:
        raise ValueError(
            f"target.inclination_deg: {inc:g} deg is not reachable from latitude "
            f"{site.latitude_deg:g} deg by a launch in the orbit plane (it needs "
            f"{lat:g} < i < {180.0 - lat:g} deg, {INCLINATION_MARGIN_DEG:g} deg clear of "
            "either end; at the low end leave inclination_deg out and launch due east): add a "
            "free_control phase with yaw = 'free' to fly a dogleg")


NODE_MIN_INCLINATION_DEG = 0.1
"""Below this inclination the node (and so RAAN and argument of perigee) is undefined."""


def _free_insertion(m) -> None:
    """A free insertion needs the 3D model and an eccentric target (on a circular orbit the
    angular momentum held is its largest for the energy: a condition with no gradient)."""
    t = m.target
    if t.insertion_point != "free":
        return
    if m.plan.dimensions != 3:
        raise ValueError("target.insertion_point = 'free' needs plan.dimensions = 3")
    if not t.apogee_altitude - t.perigee_altitude > 1.0e3:
        raise ValueError("target.insertion_point = 'free' needs an eccentric target (apogee at "
                         "least 1 km above the perigee): on a circular orbit insert at it, the "
                         "default 'perigee'")


def _node_and_perigee(m) -> None:
    """A RAAN or argument-of-perigee target needs an inclined plane, the argument of perigee
    an eccentric orbit; a RAAN with a fixed launch time needs free yaw (the plane in the
    ascent is set by the site, the azimuth and the time)."""
    site, target = m.launch_site, m.target
    wants = [k for k in ("raan_deg", "argument_of_perigee_deg") if getattr(target, k) is not None]
    if not wants:
        return
    if target.inclination_deg is None or target.inclination_deg < NODE_MIN_INCLINATION_DEG or \
            target.inclination_deg > 180.0 - NODE_MIN_INCLINATION_DEG:
        raise ValueError(f"target.{wants[0]} needs target.inclination_deg between "
                         f"{NODE_MIN_INCLINATION_DEG:g} and {180 - NODE_MIN_INCLINATION_DEG:g} "
                         "deg (an equatorial orbit has no node)")
    if target.argument_of_perigee_deg is not None and not \
            target.apogee_altitude - target.perigee_altitude > 1.0e3:
        raise ValueError("target.argument_of_perigee_deg needs an eccentric target (apogee at "
                         "least 1 km above the perigee): a circular orbit has no perigee")
    dogleg = any(p.out_of_plane for p in m.plan.phases)
    if target.raan_deg is not None and site.launch_sidereal_angle_deg is not None and \
            not dogleg:
        raise ValueError("target.raan_deg with a fixed launch_site.launch_sidereal_angle_deg: "
                         "an ascent in the plane cannot move the node; leave the sidereal "
                         "angle out (the launch time is then chosen) or add a free_control "
                         "phase with yaw = 'free'")


def start_and_site(m) -> None:
    """The planar model's site is on the equator at sea level (``_planar_only``), a 3D target
    inclination reachable from the site (``_three_d``); a pad start begins with the vertical
    lift-off, an in-flight start with a flight phase."""
    _free_insertion(m)
    if m.plan.dimensions == 2:
        _planar_only(m)
    else:
        _three_d(m)
    first = m.plan.phases[0]
    if m.in_flight and first.kind == "vertical_liftoff":
        raise ValueError("plan.phases.0: an in-flight start has no vertical lift-off")
    if not m.in_flight and first.kind != "vertical_liftoff" and first.frame != "cartesian":
        raise ValueError("plan.phases.0: a start at rest on the pad needs the vertical "
                         "lift-off first (the 2D and spherical equations divide by the "
                         "speed), or a free_control phase with frame = 'cartesian'")
    phase_forms.cartesian(m)
    if not m.in_flight:
        weight = m.vehicle.gross_mass_kg * m.planet.surface_gravity
        thrust = m.liftoff_thrust_n()
        if not thrust > weight:
            raise ValueError(f"vehicle.stages.0: lift-off thrust {thrust / 1e3:.0f} kN does not "
                             f"exceed the weight {weight / 1e3:.0f} kN at the starting masses "
                             f"(thrust-to-weight {thrust / weight:.2f})")
        g = m.planet.surface_gravity
        for k, s in enumerate(m.vehicle.stages):
            hi = s.propellant_mass_max_kg
            if not s.propellant_mass_free or hi is None:
                continue
            heaviest = m.vehicle.gross_mass_kg - s.propellant_mass_kg + hi
            if thrust < heaviest * g:
                most = thrust / g - (m.vehicle.gross_mass_kg - s.propellant_mass_kg)
                raise ValueError(
                    f"vehicle.stages.{k}.propellant_mass_max_kg: the upper bound {hi:.0f} kg "
                    f"makes the lift-off mass {heaviest / 1e3:.1f} t, whose weight "
                    f"{heaviest * g / 1e3:.0f} kN exceeds the lift-off thrust "
                    f"{thrust / 1e3:.0f} kN (thrust-to-weight {thrust / (heaviest * g):.2f} < "
                    f"1): the vehicle cannot lift off there; at most {most:.0f} kg lifts off")


def objective_has_freedom(m) -> None:
    """Minimum propellant / GLOW needs a free propellant load; maximum payload a payload that
    is free (always: its starting value is vehicle.payload_mass_kg)."""
    free = [s.name for s in m.vehicle.stages if s.propellant_mass_free]
    if m.objective in ("min_propellant", "min_gross_mass") and not free:
        raise ValueError(f"objective = {m.objective!r} needs a stage with "
                         "propellant_mass_free = true")


def design_values(m) -> None:
    """Every guidance design parameter's starting value lies within its bounds: the phase's
    ``design`` table over the declaration (``mission.design``), as the builder will resolve
    it (a value given without bounds, or bounds without a value, can leave it outside)."""
    for where, phases in _chains(m):
        for i, p in enumerate(phases):
            for key in LAW_PARAMETERS[p.kind]:
                given = p.design.get(key)
                try:
                    resolved(key, given)
                except ValueError:
                    d = DESIGN_PARAMETERS[key]
                    value = d.default if given is None or given.value is None else given.value
                    lo = d.lower if given is None or given.lower is None else given.lower
                    hi = d.upper if given is None or given.upper is None else given.upper
                    raise ValueError(
                        f"{where}.{i}.design.{key}: starting value {value:g} is outside its "
                        f"bounds [{lo:g}, {hi:g}] (unset values and bounds are the "
                        "declaration's, docs/config.md)") from None


def _chains(m):
    yield "plan.phases", m.plan.phases
    for b in m.plan.branches:
        yield f"plan.branches.{m.plan.branches.index(b)}.phases", b.phases


def flyable_delta_v(m) -> float:
    """The largest ideal delta-v [m/s] the vehicle can fly with: ``Mission.ideal_delta_v`` with
    a free first-stage load on the pad held to a lift-off thrust-to-weight of at least
    ``FLYABLE_LIFTOFF_THRUST_TO_WEIGHT`` (the weight equal to the thrust only hovers)."""
    v = m.vehicle
    first = v.stages[0]
    if m.in_flight or not first.propellant_mass_free:
        return m.ideal_delta_v()
    above = v.payload_mass_kg + (v.fairing.mass_kg if v.fairing else 0.0)
    for s in v.stages[1:]:
        load = s.propellant_mass_kg
        if s.propellant_mass_free:
            load = s.propellant_bounds[1]
            if load is None:
                return math.inf
        above += s.dry_mass_kg + load
    above += sum(b.gross_mass_kg for b in v.boosters)
    thrust = m.liftoff_thrust_n()
    most = thrust / (FLYABLE_LIFTOFF_THRUST_TO_WEIGHT * m.planet.surface_gravity) - above - \
        first.dry_mass_kg
    hi = first.propellant_mass_max_kg
    bound = max(most, 0.0) if hi is None else max(min(hi, most), 0.0)
    stages = [first.model_copy(update={"propellant_mass_max_kg": bound}), *v.stages[1:]]
    return m.model_copy(update={"vehicle": v.model_copy(update={"stages": stages})}
                        ).ideal_delta_v()


def reachable(m) -> None:
    """The vehicle's largest flyable ideal delta-v (``flyable_delta_v``) covers the target's
    (energy included) plus the lowest plausible losses; and no ascent phase is to end at an
    altitude above the target orbit's apogee (the last phase ends on that orbit)."""
    top = m.target.apogee_altitude
    for i, p in enumerate(m.plan.phases):
        if p.end == "altitude" and p.end_altitude_m > top:
            raise ValueError(f"plan.phases.{i}.end_altitude_m: {p.end_altitude_m:g} m is above "
                             f"the target orbit's apogee altitude {top:g} m, and the ascent "
                             "ends on that orbit: the phase must end below it")
    need = m.required_delta_v() + DELTA_V_LOSS_ALLOWANCE_M_S
    have = flyable_delta_v(m)
    if have < need:
        hover = m.ideal_delta_v()
        more = "" if hover == have else (
            f" (lift-off thrust-to-weight {FLYABLE_LIFTOFF_THRUST_TO_WEIGHT:g}; "
            f"{hover / 1e3:.2f} km/s at thrust-to-weight 1, where it only hovers)")
        raise ValueError(
            f"target: unreachable: it needs {need / 1e3:.2f} km/s of ideal delta-v (insertion "
            f"{m.required_delta_v() / 1e3:.2f} km/s with the climb to the orbit, plus "
            f"{DELTA_V_LOSS_ALLOWANCE_M_S / 1e3:.1f} km/s of losses) and the vehicle has "
            f"{have / 1e3:.2f} km/s at its largest flyable propellant loads{more}")


def _dogleg(m) -> list[str]:
    """The cost of a target inclination below the site latitude, flown with free yaw: the
    plane turns by at least lat - i, which at the orbital speed v costs 2 v sin(di / 2)."""
    inc, lat = m.target.inclination_deg, abs(m.launch_site.latitude_deg)
    if m.plan.dimensions != 3 or inc is None:
        return []
    turn = max(lat - inc, inc - (180.0 - lat), 0.0)
    if turn <= 0.0:
        return []
    v = m.target.insertion(m.planet)["inertial_speed"]
    dv = 2.0 * v * math.sin(math.radians(turn) / 2.0)
    return [f"target.inclination_deg: {inc:g} deg from latitude {m.launch_site.latitude_deg:g} "
            f"deg is a dogleg (yaw = 'free'): the orbit plane turns by at least {turn:.2f} deg, "
            f"up to {dv:.0f} m/s of delta-v if turned at the orbital speed (less, turned "
            "earlier in the ascent); measured costs in docs/flight_3d.md, dogleg"]


def warnings(m) -> list[str]:
    """What is legal but likely to fail, one message each (``launchtraj check`` prints them).

    The automatic initial guess propagates the plan at its starting values
    (``launchtraj.shooting.flight.guess_flight``); when that flight fails (ground impact, an end
    event never reached) the plan may not be flyable as given.
    """
    from launchtraj.shooting.flight import guess_flight

    out = []
    if m.plan.branches:
        out.append(f"plan.branches: {[b.name for b in m.plan.branches]} are represented but "
                   "not flown yet (stage recovery is a later step): `launchtraj solve` "
                   "rejects the mission; remove them to fly the ascent")
    out += _dogleg(m)
    flight = guess_flight(m)
    if flight.failure:
        out.append(
            f"the automatic initial guess (the plan propagated at its starting values) fails: "
            f"{flight.failure}; the plan may not be flyable as given: the optimizer starts from "
            "a broken flight and may not converge. What can change: a coast phase (kind = "
            "'coast', e.g. to the apoapsis) before an insertion burn, a free throttle "
            "(kind = 'free_control', throttle = 'free', engine throttle_min < 1), the design "
            "parameters' starting values and bounds (plan.phases[].design), or the propellant "
            "loads")
    return out
