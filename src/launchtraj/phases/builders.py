"""One Dymos phase builder per guidance law of the seed (section 6.1, eq 6.5-6.9).

Each builder returns a configured ``dymos.Phase``: ODE and guidance component (``ode``: the
planar 'ascent_2d', or the spherical 'ascent_3d' / 'ascent_3d_hold' of ``odes.wiring``; the
vertical lift-off is 1D in both), states with
scaling from a ``PhaseEstimate`` (itself derived from the vehicle and the target), time options
with the guidance law's ``t_phase`` / ``t_duration`` targets, vehicle quantities and guidance
design parameters as static parameters. Every builder takes ``air``: extra ODE options
(``atmosphere_options``, ``drag_coefficient``; ``odes.forces.declare_force_options``).
Boundary conditions and linkages are the trajectory's business (``trajectory.builder``), so
each phase can also be solved alone.
"""

from __future__ import annotations

import dymos as dm
import numpy as np

from launchtraj.components.guidance.bilinear_tangent import BilinearTangentGuidanceComp
from launchtraj.components.guidance.exponential_decay import ExponentialDecayGuidanceComp
from launchtraj.components.guidance.gravity_turn import GravityTurnGuidanceComp
from launchtraj.components.guidance.linear_pitch_over import LinearPitchOverGuidanceComp
from launchtraj.constants import EARTH, Planet
from launchtraj.odes.vertical_rise import VerticalRiseODE
from launchtraj.phases.common import (
    STATES_VERTICAL,
    PhaseEstimate,
    add_flight_ode,
    add_flight_timeseries,
    add_states,
    add_vehicle_parameters,
    make_transcription,
    time_scaling,
)


def _ode_kwargs(planet, atmosphere, drag_table, air=None):
    """ODE options; ``air`` adds ``atmosphere_options`` / ``drag_coefficient``."""
    return {"planet": planet, "atmosphere": atmosphere, "drag_table": drag_table,
            **(air or {})}


def _phase_2d(estimate, vehicle, guidance, guidance_options, transcription, num_segments,
              order, planet, atmosphere, drag_table, timed, segment_ends=None, air=None,
              ode="ascent_2d"):
    ode_kwargs = _ode_kwargs(planet, atmosphere, drag_table, air)
    ode_kwargs.update(guidance=guidance, guidance_options=guidance_options or {})
    phase = dm.Phase(transcription=make_transcription(transcription, num_segments, order,
                                                      segment_ends))
    states = add_flight_ode(phase, ode, ode_kwargs, estimate)
    time_kwargs = {}
    if timed:
        # The guidance laws take local phase time and the phase duration (docs/phases.md,
        # "Phase builders": handling these by hand gave the seed its noisy bilinear-tangent
        # pitch, seed section 7.2).
        time_kwargs = {"time_phase_targets": ["t_phase"], "t_duration_targets": ["t_duration"]}
    phase.set_time_options(units="s", duration_bounds=estimate.duration_bounds,
                           **time_scaling(estimate), **time_kwargs)
    add_states(phase, states, estimate, planet)
    add_vehicle_parameters(phase, vehicle)
    add_flight_timeseries(phase, ("pitch", "angle_of_attack", "altitude", "dynamic_pressure",
                                  "thrust"), ode)
    return phase


def vertical_liftoff_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                           num_segments: int = 3, order: int = 3, planet: Planet = EARTH,
                           atmosphere: str = "standard", drag_table=None,
                           segment_ends=None, air=None) -> dm.Phase:
    """Vertical lift-off (seed eq 6.5) on the 1D ``VerticalRiseODE``: states radius, speed, mass.

    Pitch and flight-path angle stay at 90 deg, longitude is constant; no time targets (the
    law is time independent). Parameter ``latitude`` (static, rad, default 0: the seed's
    equatorial launch) feeds the centripetal term.
    """
    phase = dm.Phase(ode_class=VerticalRiseODE,
                     ode_init_kwargs=_ode_kwargs(planet, atmosphere, drag_table, air),
                     transcription=make_transcription(transcription, num_segments, order,
                                                                   segment_ends))
    phase.set_time_options(units="s", duration_bounds=estimate.duration_bounds,
                           **time_scaling(estimate))
    add_states(phase, STATES_VERTICAL, estimate, planet)
    add_vehicle_parameters(phase, vehicle)
    phase.add_parameter("latitude", val=estimate.parameters.get("latitude", 0.0), units="rad",
                        opt=False, static_target=True, targets=["latitude"],
                        include_timeseries=False)
    add_flight_timeseries(phase)
    return phase


def _add_delta_theta_lpo(phase, estimate: PhaseEstimate):
    """The pitch-over angle shared by the pitch-over and decay laws (bounds of seed table 5)."""
    phase.add_parameter("delta_theta_lpo", val=estimate.parameters.get("delta_theta_lpo",
                                                                       np.deg2rad(1.5)),
                        units="rad", opt=True, lower=np.deg2rad(0.1), upper=np.deg2rad(8.0),
                        ref=np.deg2rad(2.0), static_target=True, targets=["delta_theta_lpo"])


def linear_pitch_over_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                            num_segments: int = 3, order: int = 3, planet: Planet = EARTH,
                            atmosphere: str = "standard", drag_table=None,
                           segment_ends=None, air=None, ode="ascent_2d") -> dm.Phase:
    """Linear pitch-over (seed eq 6.6): alpha from 0 to -delta_theta_lpo over the phase.

    Parameter ``delta_theta_lpo`` [rad] (static, design variable, bounds 0.1-8 deg as in seed
    table 5); the duration is the seed's delta_t_lpo.
    """
    phase = _phase_2d(estimate, vehicle, LinearPitchOverGuidanceComp, None, transcription,
                      num_segments, order, planet, atmosphere, drag_table, timed=True,
                      segment_ends=segment_ends, air=air, ode=ode)
    _add_delta_theta_lpo(phase, estimate)
    return phase


def exponential_decay_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                            num_segments: int = 3, order: int = 3, planet: Planet = EARTH,
                            atmosphere: str = "standard", drag_table=None, segment_ends=None,
                            air=None, decay_rate: float = 3.0,
                            normalized: bool = True, ode="ascent_2d") -> dm.Phase:
    """Exponential decay of the angle of attack (seed eq 6.7), from -delta_theta_lpo to 0.

    ``normalized=True`` (default) makes alpha reach exactly 0 at the end, so pitch is
    continuous into the gravity turn; ``False`` keeps the seed's 4.98 % jump (k = 3).
    Parameter ``delta_theta_lpo`` [rad] must be the same as the pitch-over phase's (the
    trajectory makes it one shared parameter).
    """
    phase = _phase_2d(estimate, vehicle, ExponentialDecayGuidanceComp,
                      {"decay_rate": decay_rate, "normalized": normalized}, transcription,
                      num_segments, order, planet, atmosphere, drag_table, timed=True,
                      segment_ends=segment_ends, air=air, ode=ode)
    _add_delta_theta_lpo(phase, estimate)
    return phase


def gravity_turn_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                       num_segments: int = 3, order: int = 3, planet: Planet = EARTH,
                       atmosphere: str = "standard", drag_table=None,
                       segment_ends=None, air=None, ode="ascent_2d") -> dm.Phase:
    """Gravity turn (seed eq 6.8): pitch = flight-path angle, no time targets, no parameters.

    Its end is an event (altitude 50 km in the seed): a final boundary constraint on a free
    duration, added by the trajectory.
    """
    return _phase_2d(estimate, vehicle, GravityTurnGuidanceComp, None, transcription,
                     num_segments, order, planet, atmosphere, drag_table, timed=False,
                     segment_ends=segment_ends, air=air, ode=ode)


def bilinear_tangent_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                           num_segments: int = 5, order: int = 3, planet: Planet = EARTH,
                           atmosphere: str = "standard", drag_table=None, segment_ends=None,
                           air=None, amplitude_base: float = 100.0, ode="ascent_2d") -> dm.Phase:
    """Bilinear tangent law (seed eq 6.9) from pitch_initial to pitch_final.

    Parameters (static, design variables): ``xi`` [-] in [-1, 1], ``pitch_initial`` [rad]
    (theta_btl0; the trajectory ties it to the gravity-turn end pitch by a linkage on
    delta_theta_btl), ``pitch_final`` [rad] in [-50, 60] deg (seed table 5).
    """
    phase = _phase_2d(estimate, vehicle, BilinearTangentGuidanceComp,
                      {"amplitude_base": amplitude_base}, transcription, num_segments, order,
                      planet, atmosphere, drag_table, timed=True, segment_ends=segment_ends,
                      air=air, ode=ode)
    par = estimate.parameters
    phase.add_parameter("xi", val=par.get("xi", 0.0), units=None, opt=True, lower=-1.0,
                        upper=1.0, static_target=True, targets=["xi"])
    phase.add_parameter("pitch_initial", val=par.get("pitch_initial", np.deg2rad(20.0)),
                        units="rad", opt=True, lower=np.deg2rad(-80.0), upper=np.deg2rad(85.0),
                        static_target=True, targets=["pitch_initial"])
    phase.add_parameter("pitch_final", val=par.get("pitch_final", np.deg2rad(-30.0)),
                        units="rad", opt=True, lower=np.deg2rad(-50.0), upper=np.deg2rad(60.0),
                        static_target=True, targets=["pitch_final"])
    return phase





def coast_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                num_segments: int = 6, order: int = 3, planet: Planet = EARTH,
                atmosphere: str = "standard", drag_table=None, segment_ends=None,
                air=None, ode="ascent_2d") -> dm.Phase:
    """Coast with the engines off: the 2D ascent ODE with ``engine_count`` 0 (no thrust, no
    mass flow, seed eq 6.22-6.24 with n = 0), drag still acting.

    The pitch is irrelevant without thrust or lift; it follows the flight path (the gravity
    turn law) so the timeseries stay defined. The end (a duration, the apoapsis, an altitude)
    is the trajectory's business.
    """
    phase = _phase_2d(estimate, dict(vehicle, engine_count=0.0), GravityTurnGuidanceComp,
                      None, transcription, num_segments, order, planet, atmosphere,
                      drag_table, timed=False, segment_ends=segment_ends, air=air, ode=ode)
    return phase


PHASE_BUILDERS = {"vertical_liftoff": vertical_liftoff_phase,
                  "linear_pitch_over": linear_pitch_over_phase,
                  "exponential_decay": exponential_decay_phase,
                  "gravity_turn": gravity_turn_phase,
                  "bilinear_tangent": bilinear_tangent_phase,
                  "coast": coast_phase}
"""Phase kind (``launchtraj.mission.plan.PhaseKind``) -> builder; free control is
``phases.free_control.free_control_phase``."""
