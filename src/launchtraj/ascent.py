"""The seed's SSTO ascent as a linked Dymos trajectory (seed 6.1, 7.2 and 9), three plans.

``plan="guidance"`` (default): five guidance-law phases: vertical lift-off to h_lo, linear
pitch-over, exponential decay, gravity turn to 50 km, bilinear tangent to a circular orbit.
Design variables are the seed's (table 5/10): h_lo, delta_theta_lpo, delta_t_lpo, delta_t_edp,
xi, delta_theta_btl, theta_btl_f and the propellant mass (through the lift-off mass); the
gravity-turn and bilinear-tangent durations are free and fixed by their end events (50 km; all
propellant burned).

``plan="free_pitch"``: the same vertical lift-off, then ONE 2D phase ``ascent`` to orbit
insertion with pitch a dynamic control (seed section 9), full throttle. ``plan=
"free_pitch_throttle"``: the same with throttle a second control in [throttle_min, 1]; the burn
time is then free, not m_p / mdot.

Every plan: final radius, speed and flight-path angle on the target, final mass = dry mass,
objective minimum propellant mass m0 - m_dry (the lift-off mass is free).
"""

from __future__ import annotations

import os
import time as _time
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import dymos as dm
import numpy as np
import openmdao.api as om

from launchtraj.constants import EARTH, G0, Planet
from launchtraj.odes.forces import ATMOSPHERES
from launchtraj.phases import GUIDANCE_PHASE_BUILDERS, PhaseEstimate, set_phase_guess
from launchtraj.phases.common import (
    STATE_UNITS,
    STATES_2D,
    STATES_VERTICAL,
    VEHICLE_PARAMETERS,
    clustered_segment_ends,
)
from launchtraj.phases.free_control import free_control_phase
from launchtraj.physics import orbit
from launchtraj.solvers import make_driver
from launchtraj.solvers import settings
from launchtraj.solvers.settings import CONVERGED_CONSTRAINT_VIOLATION, constraint_violation

PHASES = ("liftoff", "pitch_over", "decay", "gravity_turn", "bilinear_tangent")
"""Phases of the guidance-law plan."""

FREE_PHASES = ("liftoff", "ascent")
"""Phases of the free-control plans."""

PLANS = {"guidance": PHASES, "free_pitch": FREE_PHASES, "free_pitch_throttle": FREE_PHASES}
"""Plan name -> phase names (the last phase ends at orbit insertion)."""

COARSE_SEGMENTS = {"liftoff": 3, "pitch_over": 4, "decay": 6, "gravity_turn": 6,
                   "bilinear_tangent": 10}
"""Default grid: order 3, the long bilinear-tangent phase gets the most segments."""

CLUSTER = {"pitch_over": 2.0, "decay": 2.0, "gravity_turn": 1.5}
"""Phases whose segments crowd towards their start, and how much (``clustered_segment_ends``)."""

SEED_SEGMENTS = {"liftoff": 7, "pitch_over": 7, "decay": 7, "gravity_turn": 7,
                 "bilinear_tangent": 20}
"""Seed section 7.2: LGL order 3, 7 segments per phase, 20 in the bilinear tangent phase."""

FREE_COARSE_SEGMENTS = {"liftoff": 3, "ascent": 20}
"""Default grid of the free-control plans: order 3, the ascent's segments crowd to its start."""

THROTTLE_COARSE_SEGMENTS = {"liftoff": 3, "ascent": 30}
"""Default grid of free_pitch_throttle: the throttle's switch to its floor needs more segments
(20 segments: simulate mismatch 1.6e-3; 30: 1.4e-4)."""

FREE_SEED_SEGMENTS = {"liftoff": 7, "ascent": 48}
"""About the seed grid's node count (48 = 7 + 7 + 7 + 7 + 20) for the single ascent phase."""

FREE_CLUSTER = {"ascent": 1.5}

SEED_SSTO_VEHICLE = {"isp": 400.0, "mass_flow_max": 1990.0, "nozzle_exit_area": 10.0,
                     "engine_count": 1.0, "reference_area": 37.5,
                     "drag_coefficient_scale": 1.0, "dry_mass": 35.0e3}
"""Seed table 4: empty mass 35 t, 1990 kg/s, Isp 400 s, S 37.5 m^2, A_e 10 m^2."""

SEED_DESIGN = {"liftoff_altitude": 212.8, "delta_theta_lpo": np.deg2rad(1.77),
               "pitch_over_duration": 25.33, "decay_duration": 20.0, "xi": -0.01,
               "delta_theta_btl": np.deg2rad(0.9), "pitch_final": np.deg2rad(-36.4),
               "propellant_mass": 438.4e3}
"""Seed table 7/10: the shooting optimum, used as the starting design."""


def circular_relative_speed(altitude: float, planet: Planet = EARTH) -> float:
    """Eastward equatorial speed relative to the rotating planet on a circular orbit [m/s].

    v_rel = sqrt(mu / r) - w r. The seed's 7319.16 m/s (table 3) subtracts the rotation speed
    of the surface (w R) instead of w r, 14.5 m/s too fast for a circular orbit at 200 km.
    """
    r = planet.radius + altitude
    return float(np.sqrt(planet.mu / r) - planet.rotation_rate * r)


DESIGN_BOUNDS = {"liftoff_altitude": (150.0, 300.0),
                 "delta_theta_lpo": (np.deg2rad(0.1), np.deg2rad(8.0)),
                 "pitch_over_duration": (1.0, 40.0), "decay_duration": (1.0, 80.0),
                 "xi": (-1.0, 1.0), "delta_theta_btl": (np.deg2rad(-60.0), np.deg2rad(60.0)),
                 "pitch_final": (np.deg2rad(-50.0), np.deg2rad(60.0)),
                 "propellant_mass": (None, None), "liftoff_mass": (None, None)}
"""Built-in bounds of the guidance design parameters (seed table 5, except the decay duration's
upper bound, 80 s as in the seed's pseudospectral run, table 10) and of the propellant /
lift-off mass (None: unbounded above, and the lift-off mass above half the final mass), in SI
units and rad; ``AscentCase.design_bounds`` overrides them by name."""

INITIAL_STATE_KEYS = ("altitude", "speed", "flight_path_angle")
"""Keys of ``AscentCase.initial_state`` (an in-flight start, SI units and rad)."""


@dataclass
class AscentCase:
    """Vehicle, target orbit, plan, models and starting design of an SSTO ascent.

    ``plan``: 'guidance', 'free_pitch' or 'free_pitch_throttle' (``PLANS``). ``throttle_min``:
    lower bound of the throttle control (free_pitch_throttle only). ``design``: the starting
    design in the guidance-law parameters (seed table 7 by default); it seeds the rough
    estimate (scaling) and the shooting propagation of the default initial guess.

    Models: ``atmosphere`` 'standard' (seed 6.3.2, smoothed), 'exponential_a'/'exponential_b'
    (seed 6.3.1) or 'exponential' with ``atmosphere_options`` rho_ref [kg/m^3], h_scale [m] and
    optionally p_ref [Pa] ('standard' takes gamma). ``drag_table``: Cd(Mach) table object or CSV
    path (None: the shipped table); ``drag_coefficient``: a constant Cd instead of any table
    (times ``vehicle['drag_coefficient_scale']``; no Mach number is computed then).

    ``initial_state``: None starts at rest on the pad with the vertical lift-off phase; a dict
    {altitude [m], speed [m/s], flight_path_angle [rad]} starts in flight (longitude 0, t = 0,
    mass free) with no lift-off phase: the plan's 2D phase alone (free plans only).
    ``final_mass``: the final-mass constraint [kg] (None: ``vehicle['dry_mass']``).
    ``design_bounds``: name -> (lower, upper) overriding ``DESIGN_BOUNDS`` (None keeps a side);
    ``design_fixed``: names of ``DESIGN_BOUNDS`` held at their ``design`` value (the lift-off
    mass at ``final_mass + design['propellant_mass']``).
    """

    vehicle: dict = field(default_factory=lambda: dict(SEED_SSTO_VEHICLE))
    target_altitude: float = 200.0e3
    target_speed: float | None = None
    target_flight_path_angle: float = 0.0
    gravity_turn_end_altitude: float = 50.0e3
    design: dict = field(default_factory=lambda: dict(SEED_DESIGN))
    planet: Planet = EARTH
    plan: str = "guidance"
    throttle_min: float = 0.1
    atmosphere: str = "standard"
    atmosphere_options: dict = field(default_factory=dict)
    drag_table: object | str | None = None
    drag_coefficient: float | None = None
    initial_state: dict | None = None
    final_mass: float | None = None
    design_bounds: dict = field(default_factory=dict)
    design_fixed: frozenset = frozenset()

    def __post_init__(self):
        if self.plan not in PLANS:
            raise ValueError(f"unknown plan {self.plan!r}: use one of {sorted(PLANS)}")
        if self.target_speed is None:
            self.target_speed = circular_relative_speed(self.target_altitude, self.planet)
        if self.atmosphere not in ATMOSPHERES:
            raise ValueError(f"atmosphere: unknown model {self.atmosphere!r}, use one of "
                             f"{list(ATMOSPHERES)}")
        allowed = {"standard": {"gamma"}, "exponential": {"rho_ref", "h_scale", "p_ref"}}.get(
            self.atmosphere, {"p_ref"})
        extra = set(self.atmosphere_options) - allowed
        if extra:
            raise ValueError(f"atmosphere_options: {sorted(extra)} not allowed with atmosphere "
                             f"{self.atmosphere!r} (allowed: {sorted(allowed)})")
        if self.atmosphere == "exponential" and not {"rho_ref", "h_scale"} <= set(
                self.atmosphere_options):
            raise ValueError("atmosphere_options: 'exponential' needs rho_ref and h_scale")
        if self.drag_coefficient is not None and not self.drag_coefficient >= 0.0:
            raise ValueError(f"drag_coefficient must be >= 0, got {self.drag_coefficient}")
        if self.initial_state is not None:
            if self.plan == "guidance":
                raise ValueError("initial_state: an in-flight start needs a free plan "
                                 "('free_pitch' or 'free_pitch_throttle'); the guidance "
                                 "plan starts with the vertical lift-off from the pad")
            keys = set(self.initial_state)
            if keys != set(INITIAL_STATE_KEYS):
                raise ValueError(f"initial_state needs exactly the keys "
                                 f"{list(INITIAL_STATE_KEYS)}, got {sorted(keys)}")
            if not self.initial_state["speed"] > 0.0:
                raise ValueError("initial_state: speed must be > 0 (the 2D EOM divides by it)")
        unknown = (set(self.design_bounds) | set(self.design_fixed)) - set(DESIGN_BOUNDS)
        if unknown:
            raise ValueError(f"design_bounds/design_fixed: unknown names {sorted(unknown)} "
                             f"(use {sorted(DESIGN_BOUNDS)})")
        self.design_fixed = frozenset(self.design_fixed)

    @property
    def phases(self) -> tuple:
        """Phase names in flight order: the plan's, without the lift-off for an in-flight
        start."""
        if self.initial_state is not None:
            return PLANS[self.plan][1:]
        return PLANS[self.plan]

    @property
    def end_mass(self) -> float:
        """The final-mass target [kg]: ``final_mass`` or the vehicle's dry mass."""
        return float(self.vehicle["dry_mass"] if self.final_mass is None else self.final_mass)

    def bounds(self, name: str) -> tuple:
        """(lower, upper) of a design quantity: ``design_bounds`` over ``DESIGN_BOUNDS``."""
        lo, hi = DESIGN_BOUNDS[name]
        lo2, hi2 = self.design_bounds.get(name, (None, None))
        return (lo if lo2 is None else lo2, hi if hi2 is None else hi2)

    def air_options(self) -> dict:
        """The ODE options of the atmosphere and drag models (``odes.ascent_2d``)."""
        return {"atmosphere": self.atmosphere, "drag_table": self.drag_table,
                "air": {"atmosphere_options": dict(self.atmosphere_options),
                        "drag_coefficient": self.drag_coefficient}}


def _sketch(case: AscentCase, t0: float, h0: float, v0: float, gamma0: float, m0: float):
    """Kinematic sketch from (t0, h0, v0, gamma0, m0) to burnout at the target (no ODE).

    Full throttle: m = m0 - mdot (t - t0), burnout at m = ``case.end_mass``. Speed follows the
    ideal rocket equation scaled to reach the target speed at burnout; the flight-path angle
    gamma = gamma0 (1 - x)**p on x = (t - t0) / (t_b - t0) with p chosen so that h' =
    v sin(gamma) reaches the target altitude at burnout. Returns (t, h, gamma, state_at).
    """
    v, pl = case.vehicle, case.planet
    mdot = v["mass_flow_max"] * v["engine_count"]
    t_b = t0 + (m0 - case.end_mass) / mdot
    t = np.linspace(t0, t_b, 2001)
    mass = m0 - mdot * (t - t0)
    dv_ideal = G0 * v["isp"] * np.log(m0 / mass)
    speed = v0 + (case.target_speed - v0) * (dv_ideal - dv_ideal[0]) / (dv_ideal[-1]
                                                                         - dv_ideal[0])
    x = (t - t0) / (t_b - t0)

    def altitude(p):
        rate = speed * np.sin(gamma0 * (1.0 - x) ** p)
        steps = 0.5 * (rate[1:] + rate[:-1]) * np.diff(t)
        return h0 + np.concatenate(([0.0], np.cumsum(steps)))

    lo, hi = 0.05, 20.0
    for _ in range(60):
        p = np.sqrt(lo * hi)
        if altitude(p)[-1] > case.target_altitude:
            lo = p
        else:
            hi = p
    h = altitude(p)
    gamma = gamma0 * (1.0 - x) ** p
    lon_rate = speed * np.cos(gamma) / (pl.radius + h)
    downrange = np.concatenate(([0.0], np.cumsum(0.5 * np.diff(t) * (lon_rate[1:]
                                                                     + lon_rate[:-1]))))

    def state_at(tk):
        return {"radius": pl.radius + np.interp(tk, t, h),
                "longitude": np.interp(tk, t, downrange),
                "speed": np.interp(tk, t, speed),
                "flight_path_angle": np.interp(tk, t, gamma),
                "mass": m0 - mdot * (np.asarray(tk) - t0)}

    return t, h, gamma, state_at


P1_PLANET = Planet(mu=3.986004e14, radius=6378.135e3, rotation_rate=7.2921159e-5)
"""Benchmark P1's planet (shared/BENCHMARKS.md): the seed's GM and radius, rotation 7.2921159e-5
rad/s (``EARTH`` has the sidereal 7.2921151467e-5), no J2 (point-mass gravity)."""


def p1_case(**changes) -> AscentCase:
    """Benchmark P1: the seed SSTO with free pitch from an in-flight start (BENCHMARKS.md).

    Exponential atmosphere b (density and pressure, 8.4 km), constant Cd 0.5, seed vehicle,
    start at r = R, v = 10 m/s, flight-path angle 89.9 deg, longitude 0, free initial mass;
    end on the 200 km circular orbit with 35 t. ``changes`` replace case fields.
    """
    fields = {"vehicle": dict(SEED_SSTO_VEHICLE), "planet": P1_PLANET, "plan": "free_pitch",
              "atmosphere": "exponential_b", "drag_coefficient": 0.5,
              "initial_state": {"altitude": 0.0, "speed": 10.0,
                                "flight_path_angle": float(np.deg2rad(89.9))},
              "final_mass": 35.0e3}
    fields.update(changes)
    return AscentCase(**fields)


def rough_estimate(case: AscentCase) -> dict[str, PhaseEstimate]:
    """Phase-end states from a kinematic sketch of the ascent (``_sketch``, no ODE).

    Mass is exact (full throttle: m = m0 - mdot t). The burn time is the propellant mass over
    the mass flow. The lift-off is a constant-acceleration rise at the pad thrust-to-weight
    ratio; then the flight-path angle falls from 90 deg as in ``_sketch``; the gravity turn
    ends where the sketch's altitude reaches 50 km. An in-flight start (``initial_state``)
    sketches its one 2D phase from that state with m0 = final mass + design propellant mass;
    the estimate's ``sketch`` attribute holds the state function (for a guess at every node).
    """
    v, d, pl = case.vehicle, case.design, case.planet
    mdot = v["mass_flow_max"] * v["engine_count"]
    m0 = case.end_mass + d["propellant_mass"]
    t_b = d["propellant_mass"] / mdot
    if case.initial_state is not None:
        ini = case.initial_state
        _, _, _, state_at = _sketch(case, 0.0, ini["altitude"], ini["speed"],
                                    ini["flight_path_angle"], m0)
        est = PhaseEstimate(0.0, t_b, state_at(0.0), state_at(t_b),
                            duration_bounds=(10.0, 3.0 * t_b),
                            parameters={"pitch_final": d["pitch_final"]})
        est.sketch = state_at
        return {"ascent": est}
    thrust0 = G0 * v["isp"] * mdot - v["engine_count"] * v["nozzle_exit_area"] * 101325.0
    # A vehicle that cannot lift off (thrust-to-weight <= 1) still gets a finite sketch, so
    # the problem can be built and IPOPT reports it infeasible instead of setup failing.
    acc0 = max(thrust0 / m0 - pl.surface_gravity, 0.1 * pl.surface_gravity)
    h_lo = d["liftoff_altitude"]
    t_lo = np.sqrt(2.0 * h_lo / acc0)
    v_lo = acc0 * t_lo
    t, h, _, state_at_2d = _sketch(case, t_lo, h_lo, v_lo, 0.5 * np.pi,
                                   m0 - mdot * t_lo)

    def state_at(tk):
        return {k: float(val) for k, val in state_at_2d(tk).items()}

    t_po = t_lo + d["pitch_over_duration"]
    t_ed = t_po + d["decay_duration"]
    t_gt = np.interp(case.gravity_turn_end_altitude, h, t)
    lift = {"radius": pl.radius, "longitude": 0.0, "speed": 0.0,
            "flight_path_angle": 0.5 * np.pi, "mass": m0}
    at_lo = dict(state_at(t_lo), flight_path_angle=0.5 * np.pi, longitude=0.0)
    at_po, at_ed, at_gt = state_at(t_po), state_at(t_ed), state_at(t_gt)
    at_b = state_at(t_b)
    pitch_gt = at_gt["flight_path_angle"]
    liftoff = PhaseEstimate(0.0, t_lo, lift, dict(at_lo, radius=pl.radius + h_lo),
                            duration_bounds=(1.0, 60.0))
    if case.plan != "guidance":
        # Free throttle may stretch the burn (flow down to throttle_min), hence the wide bound.
        return {"liftoff": liftoff,
                "ascent": PhaseEstimate(t_lo, t_b - t_lo, at_lo, at_b,
                                        duration_bounds=(10.0, 3.0 * t_b),
                                        parameters={"pitch_final": d["pitch_final"]})}
    return {
        "liftoff": liftoff,
        "pitch_over": PhaseEstimate(t_lo, d["pitch_over_duration"], at_lo, at_po,
                                    duration_bounds=(1.0, 40.0),
                                    parameters={"delta_theta_lpo": d["delta_theta_lpo"]}),
        "decay": PhaseEstimate(t_po, d["decay_duration"], at_po, at_ed,
                               duration_bounds=(1.0, 80.0),
                               parameters={"delta_theta_lpo": d["delta_theta_lpo"]}),
        "gravity_turn": PhaseEstimate(t_ed, t_gt - t_ed, at_ed, at_gt,
                                      duration_bounds=(5.0, 400.0)),
        "bilinear_tangent": PhaseEstimate(
            t_gt, t_b - t_gt, at_gt, at_b, duration_bounds=(10.0, 600.0),
            parameters={"xi": d["xi"], "pitch_initial": pitch_gt + d["delta_theta_btl"],
                        "pitch_final": d["pitch_final"]}),
    }


def build_trajectory(case: AscentCase, estimates: dict, transcription="radau",
                     num_segments: dict | int | None = None, order: int = 3,
                     atmosphere: str | None = None, drag_table=None,
                     cluster: dict | None = None, final_mass_constraint: bool = True,
                     objective: bool = True) -> dm.Trajectory:
    """The linked trajectory of ``case`` with its boundary conditions and design variables.

    From the pad (``case.initial_state`` None): the vertical lift-off phase from rest (t = 0,
    r = R, v = 0, free initial mass = the objective), whose end is the event h = h_lo. h_lo is
    the lift-off phase's static parameter ``liftoff_altitude`` (design variable, 150-300 m,
    seed table 5) tied to the lift-off end altitude by a linkage constraint. The first 2D phase
    starts with flight-path angle 90 deg and longitude 0 and is linked in time, radius, speed
    and mass. In flight: the plan's 2D phase alone, t = 0, radius, speed and flight-path angle
    fixed at ``case.initial_state``, longitude 0, initial mass free (the objective), initial
    pitch free. The last phase ends on the target radius, speed and flight-path angle, and
    (``final_mass_constraint``) with mass = ``case.end_mass``.

    Guidance plan: time and all states linked between the 2D phases, delta_theta_lpo one
    trajectory parameter, delta_theta_btl = pitch_initial(btl) - pitch(gravity-turn end) a
    bounded linkage constraint, gravity turn ending at 50 km; bounds and fixed values from
    ``case.bounds`` / ``case.design_fixed`` (``design['delta_theta_btl_fixed']`` still fixes
    delta_theta_btl). Free plans from the pad: one 2D phase ``ascent``
    (``free_control_phase``), its initial pitch fixed at 90 deg (continuous out of the vertical
    rise, as the pitch-over law).

    ``atmosphere`` / ``drag_table`` (deprecated) override the case's fields when not None.
    ``objective=False`` / ``final_mass_constraint=False`` leave those to the caller
    (``launchtraj.group.AscentTrajectoryGroup`` adds them on its outputs).
    """
    case = _with_overrides(case, atmosphere, drag_table)
    plan = case.plan
    inflight = case.initial_state is not None
    if cluster is None:
        cluster = CLUSTER if plan == "guidance" else ({} if inflight else FREE_CLUSTER)
    if num_segments is None:
        num_segments = {"guidance": COARSE_SEGMENTS, "free_pitch": FREE_COARSE_SEGMENTS,
                        "free_pitch_throttle": THROTTLE_COARSE_SEGMENTS}[plan]
    names = case.phases
    segs = num_segments if isinstance(num_segments, dict) else dict.fromkeys(names,
                                                                             num_segments)
    common = {"transcription": transcription, "order": order, "planet": case.planet,
              **case.air_options()}
    traj = dm.Trajectory()
    phases = {}
    for name in names:
        ends = None
        if name in cluster:
            ends = clustered_segment_ends(segs[name], cluster[name])
        if name == "ascent":
            phase = free_control_phase(estimates[name], case.vehicle, num_segments=segs[name],
                                       segment_ends=ends,
                                       throttle=plan == "free_pitch_throttle",
                                       throttle_min=case.throttle_min, **common)
        else:
            phase = GUIDANCE_PHASE_BUILDERS[name](estimates[name], case.vehicle,
                                             num_segments=segs[name], segment_ends=ends,
                                             **common)
        phases[name] = traj.add_phase(name, phase)
    for name, units in VEHICLE_PARAMETERS.items():
        traj.add_parameter(name, val=case.vehicle[name], units=units, opt=False,
                           static_target=True)
    first = phases[names[0]]
    first.set_time_options(fix_initial=True)
    lo, hi = case.bounds("liftoff_mass")
    lo_p, hi_p = case.bounds("propellant_mass")
    lo = max(x for x in (lo, None if lo_p is None else lo_p + case.end_mass, case.end_mass)
             if x is not None)
    hi = min((x for x in (hi, None if hi_p is None else hi_p + case.end_mass) if x is not None),
             default=None)
    fixed_m0 = bool({"liftoff_mass", "propellant_mass"} & case.design_fixed)
    first.set_state_options("mass", fix_initial=fixed_m0, lower=lo, upper=hi,
                            ref=estimates[names[0]].initial["mass"])
    if objective:
        # min m0 - m_final: m_final is fixed, so minimizing the initial mass is the same.
        first.add_objective("mass", loc="initial", ref=1.0e5)
    if inflight:
        for state in ("radius", "longitude", "speed", "flight_path_angle"):
            first.set_state_options(state, fix_initial=True)
    else:
        _liftoff_conditions(traj, phases, case)
        first_2d = names[1]
        phases[first_2d].set_state_options("flight_path_angle", fix_initial=True)
        phases[first_2d].set_state_options("longitude", fix_initial=True)
        traj.link_phases(["liftoff", first_2d], vars=["time", "radius", "speed", "mass"])
    if plan == "guidance":
        _guidance_links(traj, phases, case)
    elif not inflight:
        phases["ascent"].set_control_options("pitch", fix_initial=True)
    _insertion_conditions(phases[names[-1]], case, final_mass_constraint)
    return traj


def _with_overrides(case, atmosphere=None, drag_table=None):
    """The case with the (deprecated) atmosphere / drag_table keywords applied."""
    changes = {k: v for k, v in (("atmosphere", atmosphere), ("drag_table", drag_table))
               if v is not None}
    return replace(case, **changes) if changes else case



def _param_kwargs(case, name, ref):
    """add_parameter keywords of a guidance design parameter: bounds, or fixed."""
    if name in case.design_fixed:
        return {"opt": False}
    lo, hi = case.bounds(name)
    return {"opt": True, "lower": lo, "upper": hi, **({} if ref is None else {"ref": ref})}


def _liftoff_conditions(traj, phases, case):
    lift = phases["liftoff"]
    lift.set_state_options("radius", fix_initial=True)
    lift.set_state_options("speed", fix_initial=True)
    lift.add_parameter("liftoff_altitude", val=case.design["liftoff_altitude"], units="m",
                       static_target=True, targets=[], include_timeseries=False,
                       **_param_kwargs(case, "liftoff_altitude", 100.0))
    traj.add_linkage_constraint("liftoff", "liftoff", "altitude", "liftoff_altitude",
                                loc_a="final", loc_b="final", mult_a=1.0, mult_b=-1.0,
                                units="m", equals=0.0, ref=100.0)


def _guidance_links(traj, phases, case):
    traj.add_parameter("delta_theta_lpo", val=case.design["delta_theta_lpo"], units="rad",
                       static_target=True,
                       targets={"pitch_over": ["delta_theta_lpo"],
                                "decay": ["delta_theta_lpo"]},
                       **_param_kwargs(case, "delta_theta_lpo", np.deg2rad(2.0)))
    for name, phase in (("pitch_over_duration", "pitch_over"), ("decay_duration", "decay")):
        if name in case.design_fixed:
            phases[phase].set_time_options(fix_duration=True, duration_bounds=(None, None))
        else:
            phases[phase].set_time_options(duration_bounds=case.bounds(name))
    btl = phases["bilinear_tangent"]
    for name in ("xi", "pitch_final"):
        btl.set_parameter_options(name, **_param_kwargs(case, name, None))
    traj.link_phases(["pitch_over", "decay", "gravity_turn", "bilinear_tangent"], vars=["*"])
    phases["gravity_turn"].add_boundary_constraint(
        "altitude", loc="final", equals=case.gravity_turn_end_altitude, units="m", ref=1.0e4)
    lo, hi = case.bounds("delta_theta_btl")
    dtb_kw = {"lower": lo, "upper": hi}
    fixed = case.design.get("delta_theta_btl_fixed")
    if "delta_theta_btl" in case.design_fixed:
        fixed = case.design["delta_theta_btl"]
    if fixed is not None:
        dtb_kw = {"equals": fixed}
    traj.add_linkage_constraint("gravity_turn", "bilinear_tangent", "pitch", "pitch_initial",
                                loc_a="final", loc_b="initial", mult_a=-1.0, mult_b=1.0,
                                units="rad", ref=0.1, **dtb_kw)


def _insertion_conditions(phase, case, final_mass_constraint=True):
    phase.add_boundary_constraint("radius", loc="final", units="m", ref=1.0e3,
                                  equals=case.planet.radius + case.target_altitude)
    phase.add_boundary_constraint("speed", loc="final", units="m/s", ref=10.0,
                                  equals=case.target_speed)
    phase.add_boundary_constraint("flight_path_angle", loc="final", units="rad", ref=1.0e-2,
                                  equals=case.target_flight_path_angle)
    if final_mass_constraint:
        phase.add_boundary_constraint("mass", loc="final", units="kg", ref=1.0e3,
                                      equals=case.end_mass)


def set_guess(prob: om.Problem, traj: dm.Trajectory, estimates: dict, case: AscentCase):
    """Rough guess: linear interpolation between the estimated phase-end values (seed 7.2).

    Free-control plans: pitch linear from 90 deg (in flight: the initial flight-path angle)
    to the design's final pitch, throttle 1. An in-flight start gets the sketch's states at
    every node (``rough_estimate``), not only its ends. Also sets the vehicle parameters.
    """
    from launchtraj import initial_guess

    for name in case.phases:
        phase = traj.phases._get_subsystem(name)
        states = STATES_VERTICAL if name == "liftoff" else STATES_2D
        est = estimates[name]
        set_phase_guess(phase, est, states)
        sketch = getattr(est, "sketch", None)
        if sketch is not None:
            t = initial_guess.node_times(phase, est.t_initial, est.duration)
            y = sketch(t)
            for state in states:
                phase.set_state_val(state, y[state], time_vals=t, units=STATE_UNITS[state])
        for pname, val in est.parameters.items():
            if name == "bilinear_tangent" or pname == "latitude":
                phase.set_parameter_val(pname, val)
    if case.initial_state is None:
        traj.phases.liftoff.set_parameter_val("liftoff_altitude",
                                              case.design["liftoff_altitude"])
    if case.plan == "guidance":
        traj.set_parameter_val("delta_theta_lpo", case.design["delta_theta_lpo"])
    else:
        asc = traj.phases.ascent
        pitch0 = (0.5 * np.pi if case.initial_state is None
                  else case.initial_state["flight_path_angle"])
        asc.set_control_val("pitch", [pitch0, case.design["pitch_final"]], units="rad")
        if case.plan == "free_pitch_throttle":
            asc.set_control_val("throttle", [1.0, 1.0])
    for name in VEHICLE_PARAMETERS:
        traj.set_parameter_val(name, case.vehicle[name])


def set_group_guess(prob: om.Problem, group, guess="shooting") -> dict:
    """Set the initial guess of a set-up ``group.AscentTrajectoryGroup`` (``build_problem``).

    ``guess``: 'shooting', 'rough' or a ``ShootingHistory`` (see ``build_problem``). The
    vehicle parameters get the case's values (a connected upstream output overrides them at
    the next run). Returns the guess info dict (kind, history, time).
    """
    from launchtraj import initial_guess

    if isinstance(guess, str) and guess not in ("shooting", "rough"):
        raise ValueError(f"guess must be 'shooting', 'rough' or a ShootingHistory, got "
                         f"{guess!r}")
    case, traj = group.case, group.traj
    t0 = _time.perf_counter()
    info = {"kind": "rough", "history": None}
    set_guess(prob, traj, group.estimates, case)
    if isinstance(guess, str) and guess == "shooting":
        reason = initial_guess.shooting_unavailable(case)
        if reason:
            info = {"kind": f"rough ({reason})", "history": None}
            guess = "rough"
    if not (isinstance(guess, str) and guess == "rough"):
        hist = initial_guess.shooting_history(case) if isinstance(guess, str) else guess
        if hist.ok:
            initial_guess.set_shooting_guess(traj, case, hist)
            info = {"kind": "shooting", "history": hist}
        else:
            info = {"kind": f"rough (shooting failed: {hist.failure})", "history": hist}
    info["time"] = _time.perf_counter() - t0
    return info


def build_problem(case: AscentCase | None = None, transcription="radau",
                  num_segments: dict | int | None = None, order: int = 3, driver_options=None,
                  atmosphere: str | None = None, drag_table=None, plan: str | None = None,
                  guess="shooting", optimizer: str = "ipopt",
                  recorder: str | os.PathLike | None = None, print_level: int = 0):
    """Problem whose model is an ``AscentTrajectoryGroup``, a driver with coloring, the guess.

    Parameters
    ----------
    plan : str, optional
        Overrides ``case.plan`` ('guidance', 'free_pitch', 'free_pitch_throttle').
    guess : 'shooting' (default), 'rough' or a ``launchtraj.shooting.ShootingHistory``
        'shooting' propagates ``case.design`` with ``launchtraj.shooting.propagate`` and
        interpolates it onto every phase's nodes (``launchtraj.initial_guess``); a history
        given here is used as is; 'rough' is the kinematic sketch of ``rough_estimate``.
        If the propagation of ``case.design`` fails, or cannot represent the case (in-flight
        start, custom 'exponential' atmosphere), the rough guess is used and
        ``prob.guess_info['kind']`` says so.
    optimizer : 'ipopt' (default), 'slsqp' or 'pyoptsparse-ipopt'
        ``launchtraj.solvers.make_driver``; ``driver_options`` are that driver's own options.
    recorder : path, optional
        An OpenMDAO SqliteRecorder on the driver (desvars, objective, constraints) writing
        this file (a directory: ``cases.sql`` inside it).
    print_level : int
        IPOPT output (0 silent, 5 the iteration log).
    atmosphere, drag_table :
        Deprecated overrides of the case fields of the same names (None: the case's).

    Returns ``(prob, traj, case)``; ``prob.guess_info`` holds the guess kind, the history (if
    any) and the time spent building it. The trajectory is ``prob.model.traj``; the model's
    vehicle inputs (``isp``, ..., ``dry_mass``) are promoted to the top.
    """
    from launchtraj.group import AscentTrajectoryGroup

    if isinstance(guess, str) and guess not in ("shooting", "rough"):
        raise ValueError(f"guess must be 'shooting', 'rough' or a ShootingHistory, got "
                         f"{guess!r}")
    case = _with_overrides(case or AscentCase(), atmosphere, drag_table)
    if plan is not None and plan != case.plan:
        case = replace(case, plan=plan)
    model = AscentTrajectoryGroup(case=case, transcription=transcription,
                                  num_segments=num_segments, order=order)
    prob = om.Problem(model=model, reports=False)
    prob.driver = make_driver(optimizer, **settings.driver_options(optimizer, print_level,
                                                           driver_options))
    # Total sparsity from one full jacobian: OpenMDAO fills the sub-jacobians with random
    # values while detecting it (randomize_subjacs), so a second or third pass (the default
    # is 3) only repeats the same structure; at 400 nodes each pass costs ~1 s (benchmarks/).
    prob.driver.declare_coloring(num_full_jacs=1, show_summary=print_level > 0)
    if recorder is not None:
        prob.recorder_path = settings.add_recorder(prob.driver, recorder)
    # Forward mode: the total coloring is then a column coloring only. In 'auto' OpenMDAO also
    # computes the reverse and the bidirectional colorings to pick the best, in pure Python:
    # at 400 nodes that took 5.7 s of an 8.1 s P1 solve, for 14 colors either way.
    prob.setup(mode="fwd")
    prob.guess_info = set_group_guess(prob, model, guess)
    with warnings.catch_warnings():
        # OpenMDAO counts design variables against responses to judge the mode, not colors:
        # the forward choice above is deliberate (the colored solve count is what matters).
        warnings.filterwarnings("ignore", message="Inefficient choice of derivative mode",
                                category=om.DerivativesWarning)
        prob.final_setup()
    return prob, model.traj, case


def final_state(prob_or_sim, phase="bilinear_tangent", prefix="traj"):
    """Final states of a phase (SI) read from its timeseries."""
    out = {}
    for name in STATES_2D if phase != "liftoff" else STATES_VERTICAL:
        out[name] = float(prob_or_sim.get_val(f"{prefix}.{phase}.timeseries.{name}")[-1, 0])
    out["time"] = float(prob_or_sim.get_val(f"{prefix}.{phase}.timeseries.time")[-1, 0])
    return out


def simulate_mismatch(prob, traj, case: AscentCase) -> dict:
    """Largest relative mismatch of the states at every phase end, collocation vs solve_ivp.

    ``traj.simulate()`` integrates each phase from its collocated initial state with the
    collocated controls (cubic interpolation) and parameters. Mismatches are relative to the
    change of the state over the whole ascent (radius: target altitude; speed: target speed;
    flight-path angle: 90 deg; mass: propellant mass; longitude: its final value), so a state
    that ends near zero is not divided by zero.

    Returns ``final`` (per state, last phase end = orbit insertion) and ``final_worst``,
    ``phase_ends`` (per phase, per state) and ``phase_ends_worst`` (over every phase end),
    ``worst`` (= phase_ends_worst, which includes the final point), ``per_phase`` (alias of
    ``phase_ends``) and ``sim`` (the simulation problem).
    """
    names = case.phases
    sim = traj.simulate(times_per_seg=None, rtol=1e-10, atol=1e-10)
    m0 = float(prob.get_val(f"traj.{names[0]}.timeseries.mass")[0, 0])
    lon_f = float(prob.get_val(f"traj.{names[-1]}.timeseries.longitude")[-1, 0])
    scale = {"radius": case.target_altitude, "speed": case.target_speed,
             "flight_path_angle": 0.5 * np.pi, "mass": m0 - case.end_mass,
             "longitude": max(lon_f, 1e-6)}
    per_phase = {}
    for phase in names:
        a = final_state(prob, phase)
        b = final_state(sim, phase)
        per_phase[phase] = {k: abs(a[k] - b[k]) / scale[k] for k in a if k != "time"}
    worst = max(max(v.values()) for v in per_phase.values())
    final = per_phase[names[-1]]
    return {"worst": worst, "final": final, "final_worst": max(final.values()),
            "phase_ends": per_phase, "phase_ends_worst": worst, "per_phase": per_phase,
            "sim": sim}


def _scalar(prob, path):
    return float(np.ravel(prob.get_val(path))[0])


DESIGN_KEYS = ("liftoff_altitude", "delta_theta_lpo", "pitch_over_duration", "decay_duration",
               "gravity_turn_duration", "bilinear_tangent_duration", "xi", "pitch_initial",
               "pitch_final", "delta_theta_btl", "ascent_duration")
"""Keys of ``solve()['design']`` for every plan (NaN where a plan has no such variable)."""

CONVERGED_TOLERANCES = {"radius": 1.0, "speed": 1.0e-2, "flight_path_angle": 1.0e-5,
                        "mass": 1.0}
"""Final-state errors [m, m/s, rad, kg] within which a successful run counts as converged."""



def _design(prob, case):
    d = dict.fromkeys(DESIGN_KEYS, float("nan"))
    if case.initial_state is None:
        d["liftoff_altitude"] = _scalar(prob, "traj.liftoff.parameter_vals:liftoff_altitude")
    if case.plan == "guidance":
        btl = "traj.bilinear_tangent.parameter_vals:"
        d.update({
            "delta_theta_lpo": _scalar(prob, "traj.parameter_vals:delta_theta_lpo"),
            "pitch_over_duration": _scalar(prob, "traj.pitch_over.t_duration"),
            "decay_duration": _scalar(prob, "traj.decay.t_duration"),
            "gravity_turn_duration": _scalar(prob, "traj.gravity_turn.t_duration"),
            "bilinear_tangent_duration": _scalar(prob, "traj.bilinear_tangent.t_duration"),
            "xi": _scalar(prob, btl + "xi"),
            "pitch_initial": _scalar(prob, btl + "pitch_initial"),
            "pitch_final": _scalar(prob, btl + "pitch_final"),
            "delta_theta_btl": (_scalar(prob, btl + "pitch_initial")
                                - float(prob.get_val("traj.gravity_turn.timeseries.pitch")
                                        [-1, 0])),
        })
    else:
        pitch = prob.get_val("traj.ascent.timeseries.pitch")[:, 0]
        d.update({"ascent_duration": _scalar(prob, "traj.ascent.t_duration"),
                  "pitch_initial": float(pitch[0]), "pitch_final": float(pitch[-1])})
    return d


def final_orbit(final: dict, planet: Planet = EARTH) -> dict:
    """Osculating orbit of a final 2D state (``physics.orbit.planar``): perigee and apogee
    altitude [m], eccentricity, semi-major axis [m]."""
    state = {k: np.array([final[k]]) for k in ("radius", "speed", "flight_path_angle")}
    elements, _ = orbit.planar(state, False, planet.mu, planet.radius, planet.rotation_rate)
    return {k: float(elements[k][0]) for k in ("perigee_altitude", "apogee_altitude",
                                               "eccentricity", "semi_major_axis")}


def solve(case: AscentCase | None = None, transcription="radau",
          num_segments: dict | int | None = None, order: int = 3, simulate: bool = True,
          driver_options=None, plan: str | None = None, guess="shooting",
          atmosphere: str | None = None, drag_table=None, optimizer: str = "ipopt",
          recorder: str | os.PathLike | None = None, print_level: int = 0) -> dict:
    """Build, solve with IPOPT and (optionally) simulate; return the honest figures.

    The same keys for every plan: ``plan``, ``guess`` (kind), ``guess_time``, ``success``
    (IPOPT status 0/1), ``converged`` (success and the final state within
    ``CONVERGED_TOLERANCES`` of the target and every constraint within
    ``CONVERGED_CONSTRAINT_VIOLATION``), ``ipopt_status``, ``ipopt_message``,
    ``ipopt_iterations``, ``wall_time`` (run_driver), ``propellant_mass``, ``liftoff_mass``,
    ``burn_time``, ``final``, ``final_altitude``, ``final_errors``, ``design`` (``DESIGN_KEYS``),
    ``throttle_range`` (min, max over the nodes), ``max_dynamic_pressure``, ``num_nodes``,
    ``orbit`` (``final_orbit``), ``phases`` (names in flight order), ``phase_times``
    ({phase: (t_start, t_end)} [s]), ``constraint_violation`` (largest violation of any
    driver constraint in driver-scaled units at the end, 0 when all hold), ``derivatives``
    (the IPOPT driver's total-derivative path: ``method`` 'feedforward' or 'openmdao', the
    ``reason`` for OpenMDAO's, ``colors``, ``jacobian_nonzeros``), ``simulate``
    (``simulate_mismatch``, None when ``simulate=False`` or IPOPT failed),
    ``prob``, ``traj``, ``case``. A failing IPOPT run does not raise. Keywords as
    ``build_problem``. With an in-flight start, ``liftoff_mass`` is the initial mass and
    ``design['liftoff_altitude']`` NaN. ``propellant_mass`` is the initial mass minus
    ``case.end_mass``; ``final_errors['mass']`` is against ``case.end_mass``. The IPOPT-specific
    keys are None with another optimizer.
    """
    prob, traj, case = build_problem(case, transcription, num_segments, order, driver_options,
                                     atmosphere, drag_table, plan=plan, guess=guess,
                                     optimizer=optimizer, recorder=recorder,
                                     print_level=print_level)
    names = case.phases
    t0 = _time.perf_counter()
    # The driver alone: dm.run_problem would add grid refinement (not used) and a solution
    # database in the work directory (seconds of setup recording on large grids).
    result = prob.run_driver()
    wall = _time.perf_counter() - t0
    drv = prob.driver
    m0 = float(prob.get_val(f"traj.{names[0]}.timeseries.mass")[0, 0])
    fin = final_state(prob, names[-1])
    success = bool(result.success) if hasattr(result, "success") else not result
    errors = {"radius": fin["radius"] - case.planet.radius - case.target_altitude,
              "speed": fin["speed"] - case.target_speed,
              "flight_path_angle": fin["flight_path_angle"] - case.target_flight_path_angle,
              "mass": fin["mass"] - case.end_mass}
    within = all(abs(errors[k]) <= tol for k, tol in CONVERGED_TOLERANCES.items())
    if case.plan == "free_pitch_throttle":
        thr = prob.get_val("traj.ascent.timeseries.throttle")[:, 0]
        throttle_range = (float(thr.min()), float(thr.max()))
    else:
        throttle_range = (1.0, 1.0)
    q = np.concatenate([prob.get_val(f"traj.{p}.timeseries.dynamic_pressure")[:, 0]
                        for p in names])
    violation = constraint_violation(drv)
    out = {
        "plan": case.plan, "guess": prob.guess_info["kind"],
        "guess_time": prob.guess_info["time"],
        "success": success,
        "converged": success and within and violation <= CONVERGED_CONSTRAINT_VIOLATION,
        "ipopt_status": getattr(drv, "ipopt_status", None),
        "ipopt_message": getattr(drv, "ipopt_message", None),
        "ipopt_iterations": getattr(drv, "ipopt_iterations", None), "wall_time": wall,
        "propellant_mass": m0 - case.end_mass, "liftoff_mass": m0,
        "burn_time": fin["time"], "final": fin,
        "final_altitude": fin["radius"] - case.planet.radius, "final_errors": errors,
        "design": _design(prob, case), "throttle_range": throttle_range,
        "max_dynamic_pressure": float(q.max()),
        "num_nodes": sum(int(prob.get_val(f"traj.{p}.timeseries.time").shape[0])
                         for p in names),
        "orbit": final_orbit(fin, case.planet), "phases": names,
        "phase_times": {p: (float(prob.get_val(f"traj.{p}.timeseries.time")[0, 0]),
                            float(prob.get_val(f"traj.{p}.timeseries.time")[-1, 0]))
                        for p in names},
        "constraint_violation": violation,
        "derivatives": {"method": getattr(drv, "totals_method", None),
                        "reason": getattr(drv, "totals_reason", None),
                        "colors": getattr(drv, "num_colors", None),
                        "jacobian_nonzeros": getattr(drv, "jac_nnz", None)},
        "simulate": None, "prob": prob, "traj": traj, "case": case,
    }
    if simulate and success:
        out["simulate"] = simulate_mismatch(prob, traj, case)
    return out
