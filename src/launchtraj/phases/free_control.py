"""Free-control 2D ascent phase: pitch (and optionally throttle) as Dymos dynamic controls.

The seed's section 9 flies the SSTO with pitch and throttle as dynamic controls instead of the
guidance laws of section 6.1. This phase is the ``Ascent2DODE`` without a guidance component,
so its ``pitch`` input is the control target; ``throttle`` (an input defaulting to 1) becomes
a second control when asked for. It follows the vertical lift-off phase, where the speed is
already about 50 m/s, so the 2D EOM's 1/v terms stay finite.
"""

from __future__ import annotations

import dymos as dm
import numpy as np

from launchtraj.constants import EARTH, Planet
from launchtraj.phases.common import (
    PhaseEstimate,
    add_flight_ode,
    add_flight_timeseries,
    add_states,
    add_vehicle_parameters,
    make_transcription,
    time_scaling,
)

PITCH_BOUNDS = (np.deg2rad(-90.0), np.deg2rad(90.0))
"""Pitch control bounds [rad]: thrust never points backwards nor past the local vertical."""


YAW_OFFSET_LIMIT = 0.5 * np.pi
"""Bound on the thrust's azimuth offset from the velocity's [rad]: a thrust pointing
backwards in the horizontal is never useful in an ascent, and the bound keeps the control
from winding through a full turn (``physics.steering``)."""


def free_control_phase(estimate: PhaseEstimate, vehicle: dict, transcription="radau",
                       num_segments: int = 20, order: int = 3, planet: Planet = EARTH,
                       atmosphere: str = "standard", drag_table=None, segment_ends=None,
                       throttle: bool = False, throttle_min: float = 0.1,
                       pitch_bounds=PITCH_BOUNDS, air=None, ode="ascent_2d",
                       yaw: bool = False) -> dm.Phase:
    """2D ascent phase (seed eq 6.1-6.4) steered by a free pitch history.

    Controls
    --------
    pitch [rad]
        Bounded by ``pitch_bounds`` (default -90..90 deg), continuity and rate continuity
        enforced at segment boundaries, ``ref`` 1 rad (pitch spans about 90 deg -> -40 deg).
    throttle [-] (only with ``throttle=True``)
        In [throttle_min, 1], continuity and rate continuity enforced. The thrust is
        G0 Isp mdot - n A_e p_a, negative at sea level below a throttle of about 0.13 with the
        seed vehicle, hence a non-zero default floor; ``throttle=False`` keeps the ODE's
        default of 1 (full throttle, as in the guidance-law phases).

    yaw_offset [rad] (only with ``yaw=True``, 3D ``ode='ascent_3d'``)
        The thrust azimuth less the velocity's, clockwise, within +-``YAW_OFFSET_LIMIT``,
        continuity and rate continuity enforced (a dogleg); without it the thrust stays in
        the velocity's vertical plane.

    ``air``: extra ODE options (``atmosphere_options``, ``drag_coefficient``, ``gravity``);
    ``ode``: 'ascent_2d', 'ascent_3d' or 'ascent_3d_hold' (``phases.common.add_flight_ode``).
    The scaling of states and time comes from ``estimate`` (``phases.common``); the control
    guess is the caller's (``set_control_val`` or ``launchtraj.trajectory.guess``).
    """
    ode_kwargs = {"planet": planet, "atmosphere": atmosphere, "drag_table": drag_table,
                  "guidance": None, **(air or {})}
    if yaw:
        if ode != "ascent_3d":
            raise ValueError(f"a yaw control needs the 3D ODE with a heading state, not {ode!r}")
        ode_kwargs["yaw"] = "free"
    phase = dm.Phase(transcription=make_transcription(transcription, num_segments, order,
                                                      segment_ends))
    states = add_flight_ode(phase, ode, ode_kwargs, estimate)
    phase.set_time_options(units="s", duration_bounds=estimate.duration_bounds,
                           **time_scaling(estimate))
    add_states(phase, states, estimate, planet)
    add_vehicle_parameters(phase, vehicle)
    phase.add_control("pitch", units="rad", opt=True, lower=pitch_bounds[0],
                      upper=pitch_bounds[1], ref=1.0, continuity=True, rate_continuity=True,
                      targets=["pitch"])
    if throttle:
        if not 0.0 <= throttle_min < 1.0:
            raise ValueError(f"throttle_min must be in [0, 1), got {throttle_min}")
        phase.add_control("throttle", units=None, opt=True, lower=throttle_min, upper=1.0,
                          ref=1.0, continuity=True, rate_continuity=True,
                          targets=["throttle"])
    if yaw:
        phase.add_control("yaw_offset", units="rad", opt=True, lower=-YAW_OFFSET_LIMIT,
                          upper=YAW_OFFSET_LIMIT, ref=1.0, continuity=True,
                          rate_continuity=True, targets=["yaw_offset"])
    add_flight_timeseries(phase, ("angle_of_attack", "altitude", "dynamic_pressure", "thrust",
                                  "mass_flow"), ode)
    return phase
