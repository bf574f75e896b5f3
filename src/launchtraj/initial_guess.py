"""Collocation initial guess from a shooting propagation (seed section 7.2's suggestion).

The seed guessed its Dymos states by linear interpolation between hand-picked phase-end values
and proposed to take the shooting result instead. Here ``launchtraj.shooting.propagate`` flies
a design vector (by default the case's starting design, seed table 7) through the five
guidance-law phases, and every collocation phase gets:

- its initial time and duration from the propagated phase boundaries (guidance plan: phase by
  phase; free-control plans: the vertical rise, then everything after it as one phase);
- its states at its own nodes, evaluated from solve_ivp's dense output at the node times
  (``grid_data.node_ptau`` mapped onto the propagated time span), handed to
  ``phase.set_state_val(..., time_vals=node times)``, whose interpolation onto the state input
  nodes is then exact;
- the free controls at the node times: pitch from the propagated guidance laws, throttle 1;
- the static design parameters (h_lo, delta_theta_lpo, xi, theta_btl0, theta_btl_f).

Even a propagation that misses the target (seed table 7 in our models ends at 253 km) is a
continuous trajectory satisfying the dynamics, unlike the linear sketch: the defects start at
the size of the integration error and IPOPT only has to move the boundary conditions.
"""

from __future__ import annotations

import numpy as np

from launchtraj.physics.aero_tables import DragCoefficientTable
from launchtraj.shooting import DesignParameters, ShootingHistory, SingleStageVehicle, propagate

STATES_2D = ("radius", "longitude", "speed", "flight_path_angle", "mass")
_ROW = {name: i for i, name in enumerate(STATES_2D)}

GUIDANCE_PHASE_MAP = {"liftoff": "vertical_liftoff", "pitch_over": "linear_pitch_over",
                      "decay": "exponential_decay", "gravity_turn": "gravity_turn",
                      "bilinear_tangent": "bilinear_tangent"}
"""Collocation phase -> shooting phase of the guidance plan."""


def design_from_case(case) -> DesignParameters:
    """The shooting design vector (seed eq 6.32) of ``case.design`` (``ascent.SEED_DESIGN``)."""
    d = case.design
    return DesignParameters(d["liftoff_altitude"], d["delta_theta_lpo"],
                            d["pitch_over_duration"], d["decay_duration"], d["xi"],
                            d["delta_theta_btl"], d["pitch_final"], d["propellant_mass"])


def vehicle_from_case(case, drag_table=None) -> SingleStageVehicle:
    """The shooting vehicle of ``case.vehicle`` (full throttle, the case's final mass).

    ``drag_table`` (default ``case.drag_table``); a constant ``case.drag_coefficient`` becomes
    a flat two-point table, which the PCHIP curve holds exactly constant.
    """
    v = case.vehicle
    table = drag_table if drag_table is not None else getattr(case, "drag_table", None)
    cd = getattr(case, "drag_coefficient", None)
    if cd is not None:
        table = DragCoefficientTable([0.0, 50.0], [cd, cd], source="constant Cd")
    dry = case.end_mass if hasattr(case, "end_mass") else v["dry_mass"]
    return SingleStageVehicle(dry_mass=dry, propellant_mass=case.design[
        "propellant_mass"], isp=v["isp"], mass_flow_max=v["mass_flow_max"],
        nozzle_exit_area=v["nozzle_exit_area"], engine_count=v["engine_count"],
        reference_area=v["reference_area"], drag_table=table,
        drag_coefficient_scale=v["drag_coefficient_scale"])


def shooting_unavailable(case) -> str | None:
    """Why the shooting propagation cannot fly ``case`` (None: it can).

    The propagator flies the guidance laws from the pad with the seed's named atmospheres
    (and their sea-level reference pressure) only.
    """
    if getattr(case, "initial_state", None) is not None:
        return "in-flight start: the guidance laws start on the pad"
    if getattr(case, "atmosphere", "standard") == "exponential":
        return "custom exponential atmosphere: the propagator knows the named models only"
    if set(getattr(case, "atmosphere_options", {})) - {"gamma"}:
        return "atmosphere_options: the propagator uses the default model constants"
    return None


def shooting_history(case, design: DesignParameters | None = None, atmosphere=None,
                     drag_table=None, rtol: float = 1e-8) -> ShootingHistory:
    """Propagate ``design`` (default ``design_from_case(case)``) with the case's vehicle.

    ``atmosphere`` / ``drag_table`` default to the case's. Never raises on a propagation
    failure: the returned history has ``ok`` False and ``failure`` set, and the caller falls
    back to another guess.
    """
    design = design if design is not None else design_from_case(case)
    if atmosphere is None:
        atmosphere = getattr(case, "atmosphere", "standard")
    return propagate(design, vehicle_from_case(case, drag_table), case.planet,
                     gravity_turn_altitude=case.gravity_turn_end_altitude,
                     atmosphere_model=atmosphere, rtol=rtol, dense_output=True,
                     raise_on_failure=False)


def node_times(phase, t_initial: float, duration: float) -> np.ndarray:
    """Times of all of a set-up phase's nodes (unique, ascending) for a given time span."""
    ptau = phase.options["transcription"].grid_data.node_ptau
    return np.unique(t_initial + 0.5 * (ptau + 1.0) * duration)


def _set_phase(phase, t0, t1, state_fun, states, controls=None):
    phase.set_time_val(initial=t0, duration=t1 - t0, units="s")
    t = node_times(phase, t0, t1 - t0)
    y = state_fun(t)
    for name in states:
        phase.set_state_val(name, y[_ROW[name]], time_vals=t)
    for name, fun in (controls or {}).items():
        phase.set_control_val(name, fun(t), time_vals=t)
        # The interpolation onto the control nodes can put a value on a bound (throttle 1) one
        # rounding error outside it, which OpenMDAO reports as an infeasible initial design.
        lower, upper = (phase.control_options[name][k] for k in ("lower", "upper"))
        if lower is not None or upper is not None:
            path = f"controls:{name}"
            phase.set_val(path, np.clip(phase.get_val(path), lower, upper))


def set_shooting_guess(traj, case, hist: ShootingHistory):
    """Set every phase of ``traj`` (plan ``case.plan``) from a complete shooting history.

    Call after ``prob.setup()``. The vehicle parameters are not touched (``ascent.set_guess``
    sets them).
    """
    if not hist.ok:
        raise ValueError(f"the shooting history is incomplete: {hist.failure}")
    vertical = hist.phase("vertical_liftoff")
    _set_phase(traj.phases._get_subsystem("liftoff"), vertical.t_start, vertical.t_end,
               vertical.state, ("radius", "speed", "mass"))
    traj.phases.liftoff.set_parameter_val("liftoff_altitude", hist.design.h_lo)
    if case.plan == "guidance":
        for name, shooting_name in GUIDANCE_PHASE_MAP.items():
            if name == "liftoff":
                continue
            ph = hist.phase(shooting_name)
            _set_phase(traj.phases._get_subsystem(name), ph.t_start, ph.t_end, ph.state,
                       STATES_2D)
        traj.set_parameter_val("delta_theta_lpo", hist.design.delta_theta_lpo)
        law = hist.phase("bilinear_tangent").law
        btl = traj.phases.bilinear_tangent
        btl.set_parameter_val("xi", hist.design.xi)
        btl.set_parameter_val("pitch_initial", law.params["pitch_initial"])
        btl.set_parameter_val("pitch_final", hist.design.theta_btl_f)
        return
    controls = {"pitch": hist.pitch}
    if case.plan == "free_pitch_throttle":
        controls["throttle"] = np.ones_like
    # The whole flight after the vertical rise is one phase: the history's whole-flight
    # interpolants take the later phase on boundaries, which only matters for the pitch step
    # into the bilinear tangent phase.
    _set_phase(traj.phases._get_subsystem("ascent"), vertical.t_end, hist.final_time,
               hist.state, STATES_2D, controls)
