"""Mission -> Dymos trajectory: one phase per plan entry, linkages, ends, target, parameters.

``build_trajectory(mission, flight, ...)`` reads only the plan: each ``PhaseSpec`` becomes the
phase of its kind (``phases.builders.PHASE_BUILDERS``, ``phases.free_control``) scaled from
the propagated ``flight`` (``shooting.flight``); consecutive ascent phases are linked in time
and every state but the mass (the mass budget links it, with the drops:
``trajectory.mass_budget``); each phase's end event becomes a boundary condition or a fixed
duration; the last phase ends on the target. Every stage's vehicle quantities are trajectory
parameters ``<stage>_<quantity>`` feeding the phases that stage burns (and, for reference area
and drag scale, the coasts it flies).
"""

from __future__ import annotations

import dymos as dm
import numpy as np

from launchtraj.mission.design import resolved
from launchtraj.mission.orbits import final_target
from launchtraj.phases.builders import PHASE_BUILDERS
from launchtraj.phases.common import (
    STATES_2D,
    STATES_VERTICAL,
    VEHICLE_PARAMETERS,
    PhaseEstimate,
    clustered_segment_ends,
)
from launchtraj.phases.free_control import free_control_phase

AERO_PARAMETERS = ("reference_area", "drag_coefficient_scale")
"""Vehicle quantities a coast still uses (drag)."""

DEGENERATE_GUESS_S = 1.0
"""A phase the guess flies for less than this [s] is scaled from its stage's whole burn."""

LAW_END_PARAMETERS = {"linear_pitch_over": "pitch_over_duration_s",
                      "exponential_decay": "decay_duration_s"}


def phase_states(spec) -> tuple[str, ...]:
    """The states of a phase: the vertical rise has no longitude nor flight-path angle."""
    return STATES_VERTICAL if spec.kind == "vertical_liftoff" else STATES_2D


def stage_parameter(stage: str, quantity: str) -> str:
    """Trajectory parameter name of a stage's vehicle quantity (``first_isp``)."""
    return f"{stage}_{quantity}"


def estimates(mission, flight) -> dict[str, PhaseEstimate]:
    """Phase-end values and duration bounds of every ascent phase from the propagation."""
    out = {}
    for spec in mission.plan.phases:
        flown = flight.phases[spec.name]
        t0, t1 = flown.t_start, flown.t_end
        d = max(t1 - t0, 1.0)
        y0, y1 = flown.state(t0)[:, 0], flown.state(t1)[:, 0]
        # below half the propagated duration, so a phase the guess flew for almost no time
        # (a stage that burned out before it) starts inside its bounds
        bounds = (max(1e-3, min(max(0.5, 0.05 * d), 0.5 * (t1 - t0))),
                  max(4.0 * d, d + 100.0))
        if spec.kind == "vertical_liftoff":
            bounds = (0.5, max(60.0, 4.0 * d))
        if t1 - t0 < DEGENERATE_GUESS_S and spec.stage is not None and \
                spec.kind != "vertical_liftoff":
            # flown for no time (its stage burned out before it): its own ends say nothing
            # of the changes it will see; scale it from its stage's whole guessed burn
            burn = [flight.phases[p.name] for p in mission.plan.phases_of(spec.stage)]
            y0 = burn[0].state(burn[0].t_start)[:, 0]
            y1 = burn[-1].state(burn[-1].t_end)[:, 0]
        out[spec.name] = PhaseEstimate(t0, d, dict(zip(STATES_2D, y0)),
                                       dict(zip(STATES_2D, y1)), duration_bounds=bounds)
    return out


def _param_kwargs(spec, key, ref=None) -> dict:
    """``add_parameter`` keywords of a design parameter: bounds, or fixed."""
    value, lower, upper, fixed = resolved(key, spec.design.get(key))
    if fixed:  # no bounds nor scaling on a fixed parameter (Dymos warns they do nothing)
        return {"val": value, "opt": False, "lower": None, "upper": None, "ref": None}
    return {"val": value, "opt": True, "lower": lower, "upper": upper,
            **({} if ref is None else {"ref": ref})}


def _make_phase(mission, i, spec, estimate, transcription, order, segments_factor):
    env = mission.environment.ode_options()
    common = {"transcription": transcription, "order": order, "planet": env["planet"],
              "atmosphere": env["atmosphere"], "drag_table": env["drag_table"],
              "air": {"atmosphere_options": env["atmosphere_options"],
                      "drag_coefficient": env["drag_coefficient"]}}
    n = max(1, int(round(spec.num_segments * segments_factor)))
    ends = None if spec.segment_cluster == 1.0 else clustered_segment_ends(n,
                                                                         spec.segment_cluster)
    values = mission.flying_stage(i).ode_values()
    if spec.kind == "free_control":
        stage = mission.vehicle.stage(spec.stage)
        return free_control_phase(estimate, values, num_segments=n, segment_ends=ends,
                                  throttle=spec.throttle == "free",
                                  throttle_min=stage.engine.throttle_min,
                                  pitch_bounds=(np.deg2rad(spec.pitch_min_deg),
                                                np.deg2rad(spec.pitch_max_deg)), **common)
    return PHASE_BUILDERS[spec.kind](estimate, values, num_segments=n, segment_ends=ends,
                                     **common, **spec.law_options())


def build_trajectory(mission, flight, transcription="radau", order: int = 3,
                     segments_factor: float = 1.0) -> dm.Trajectory:
    """The linked trajectory of ``mission`` (module docstring); ``flight`` from
    ``shooting.flight.propagate_mission`` gives the scaling and duration bounds.

    ``segments_factor`` multiplies every phase's segment count (grid-convergence studies).
    """
    if mission.plan.branches:
        raise NotImplementedError(
            "plan.branches: recovery flights after a separation are represented in the plan "
            "but not flown yet; remove the branches to fly the ascent")
    est = estimates(mission, flight)
    specs = mission.plan.phases
    traj = dm.Trajectory()
    phases = {}
    for i, spec in enumerate(specs):
        phases[spec.name] = traj.add_phase(spec.name, _make_phase(
            mission, i, spec, est[spec.name], transcription, order, segments_factor))
    _vehicle_parameters(traj, mission)
    _start(phases[specs[0].name], specs[0], mission, est[specs[0].name])
    dropped_after = {d.after for d in mission.drops()}
    for i in range(1, len(specs)):
        _link(traj, phases, specs[i - 1], specs[i], with_mass=i - 1 not in dropped_after)
    for i, spec in enumerate(specs):
        _end(traj, phases, mission, i, spec)
    _guidance_parameters(traj, phases, mission)
    return traj


def _vehicle_parameters(traj, mission):
    specs = mission.plan.phases
    for stage in mission.vehicle.stages:
        values = stage.ode_values()
        for q, units in VEHICLE_PARAMETERS.items():
            targets = {}
            for i, spec in enumerate(specs):
                if spec.stage == stage.name or (spec.kind == "coast" and q in AERO_PARAMETERS
                                                and mission.flying_stage(i).name == stage.name):
                    targets[spec.name] = q
            traj.add_parameter(stage_parameter(stage.name, q), val=values[q], units=units,
                               opt=False, static_target=True, targets=targets,
                               desc=f"{q} of stage {stage.name}")


def _start(phase, spec, mission, estimate):
    phase.set_time_options(fix_initial=True, initial_ref=None)
    phase.set_state_options("mass", fix_initial=False, lower=1.0,
                            ref=estimate.initial["mass"])
    if mission.in_flight:
        for state in ("radius", "longitude", "speed", "flight_path_angle"):
            phase.set_state_options(state, fix_initial=True)
    else:
        phase.set_state_options("radius", fix_initial=True)
        phase.set_state_options("speed", fix_initial=True)


def _link(traj, phases, prev, spec, with_mass: bool):
    """Time and states continuous from ``prev`` into ``spec``; the mass too unless something
    is dropped between them (then the mass budget links it)."""
    mass = ["mass"] if with_mass else []
    if prev.kind == "vertical_liftoff":
        # the vertical rise keeps longitude 0 and the flight path at 90 deg
        phases[spec.name].set_state_options("flight_path_angle", fix_initial=True)
        phases[spec.name].set_state_options("longitude", fix_initial=True)
        traj.link_phases([prev.name, spec.name], vars=["time", "radius", "speed", *mass])
        if spec.kind == "free_control":
            phases[spec.name].set_control_options("pitch", fix_initial=True)
        return
    traj.link_phases([prev.name, spec.name],
                     vars=["time", "radius", "longitude", "speed", "flight_path_angle", *mass])


def _end(traj, phases, mission, i, spec):
    """The end event of ascent phase ``i`` (``mission.plan.END_EVENTS``)."""
    phase = phases[spec.name]
    end = spec.end
    if spec.kind == "vertical_liftoff":
        phase.add_parameter("liftoff_altitude", units="m", static_target=True, targets=[],
                            include_timeseries=False,
                            **_param_kwargs(spec, "liftoff_altitude_m", 100.0))
        traj.add_linkage_constraint(spec.name, spec.name, "altitude", "liftoff_altitude",
                                    loc_a="final", loc_b="final", mult_a=1.0, mult_b=-1.0,
                                    units="m", equals=0.0, ref=100.0)
    elif spec.kind in LAW_END_PARAMETERS:
        value, lower, upper, fixed = resolved(LAW_END_PARAMETERS[spec.kind],
                                              spec.design.get(LAW_END_PARAMETERS[spec.kind]))
        if fixed:
            phase.set_time_options(fix_duration=True, duration_bounds=(None, None),
                                   duration_ref=None)
        else:
            phase.set_time_options(duration_bounds=(lower, upper))
    elif end == "altitude":
        phase.add_boundary_constraint("altitude", loc="final", equals=spec.end_altitude_m,
                                      units="m", ref=1.0e4)
    elif end == "duration":
        phase.set_time_options(fix_duration=True, duration_bounds=(None, None),
                               duration_ref=None)
    elif end == "fairing":
        name, value, units = mission.vehicle.fairing.condition
        phase.add_boundary_constraint(name, loc="final", equals=value, units=units,
                                      ref=value if name != "altitude" else 1.0e4)
    elif end == "apoapsis":
        phase.add_boundary_constraint("flight_path_angle", loc="final", equals=0.0,
                                      units="rad", ref=1.0e-2)
    elif end in ("transfer", "orbit"):
        target = final_target(mission) if end == "orbit" else mission.target
        ins = target.insertion(mission.planet)
        for state, ref in (("radius", 1.0e3), ("speed", 10.0), ("flight_path_angle", 1.0e-2)):
            phase.add_boundary_constraint(state, loc="final", equals=ins[state],
                                          units={"radius": "m", "speed": "m/s",
                                                 "flight_path_angle": "rad"}[state], ref=ref)
    _path_constraints(phase, mission, spec)


def _path_constraints(phase, mission, spec):
    pc = mission.path_constraints
    if pc.max_dynamic_pressure_pa is not None:
        phase.add_path_constraint("dynamic_pressure", upper=pc.max_dynamic_pressure_pa,
                                  units="Pa", ref=pc.max_dynamic_pressure_pa)
    if pc.max_axial_acceleration_g is not None:
        limit = pc.max_axial_acceleration_g * 9.80665
        phase.add_path_constraint("axial_acceleration", upper=limit, units="m/s**2",
                                  ref=limit)
    if pc.max_q_alpha_pa_deg is not None and spec.kind != "vertical_liftoff":
        limit = np.deg2rad(pc.max_q_alpha_pa_deg)
        phase.add_path_constraint("dynamic_pressure_angle_of_attack", lower=-limit,
                                  upper=limit, units="Pa*rad", ref=limit)


def _guidance_parameters(traj, phases, mission):
    """The pitch-over angle shared by the pitch-over and decay laws; each bilinear tangent
    phase's xi, final pitch and its initial pitch tied to the previous phase's final pitch by
    the bounded step delta_theta_btl (seed section 6.1.5)."""
    specs = mission.plan.phases
    lpo = [s for s in specs if s.kind in ("linear_pitch_over", "exponential_decay")]
    if lpo:
        # one trajectory parameter feeds the phases' own (then fixed) parameters
        for s in lpo:
            phases[s.name].set_parameter_options("delta_theta_lpo", opt=False, lower=None,
                                                 upper=None, ref=None)
        traj.add_parameter("delta_theta_lpo", units="rad", static_target=True,
                           targets={s.name: "delta_theta_lpo" for s in lpo},
                           **_param_kwargs(lpo[0], "delta_theta_lpo_deg", np.deg2rad(2.0)))
    for i, spec in enumerate(specs):
        if spec.kind != "bilinear_tangent":
            continue
        phase = phases[spec.name]
        for name, key in (("xi", "xi"), ("pitch_final", "pitch_final_deg")):
            kw = _param_kwargs(spec, key)
            phase.set_parameter_options(name, **kw)
        prev = specs[i - 1] if i else None
        if prev is None or prev.kind in ("coast", "vertical_liftoff"):
            continue
        value, lower, upper, fixed = resolved("delta_theta_btl_deg",
                                              spec.design.get("delta_theta_btl_deg"))
        kw = {"equals": value} if fixed else {"lower": lower, "upper": upper}
        traj.add_linkage_constraint(prev.name, spec.name, "pitch", "pitch_initial",
                                    loc_a="final", loc_b="initial", mult_a=-1.0, mult_b=1.0,
                                    units="rad", ref=0.1, **kw)
