"""The inertial Cartesian free-control phase: the thrust direction a unit-vector control.

States position and velocity (inertial vectors) and mass; controls ``thrust_vector`` (3,),
whose direction the thrust takes (normalized in the ODE, ``eom3d_cartesian.thrust_axis``; its
squared norm held in ``NORM_BAND`` at every node, away from zero), and, optionally,
``throttle``. Scaling: position by the planet
radius, velocity by the larger of the phase's estimated end speeds (inertial), the mass and
time as the other phases (``phases.common``).
"""

from __future__ import annotations

import dymos as dm

from launchtraj.constants import EARTH, Planet
from launchtraj.odes.ascent_cartesian import AscentCartesianODE
from launchtraj.odes.forces import PATH_OUTPUTS
from launchtraj.phases.common import (
    PhaseEstimate,
    add_vehicle_parameters,
    make_transcription,
    state_scaling,
    time_scaling,
)

NORM_BAND = (0.8, 1.25)
"""Bounds on the control vector's squared norm: its length is free (only the direction acts),
the band keeps it away from zero."""

TIMESERIES = {"thrust_direction": None, "radius": "m", "altitude": "m", "speed": "m/s",
              "dynamic_pressure": "Pa", "thrust": "N", "mass_flow": "kg/s",
              "free_molecular_heat_flux": PATH_OUTPUTS["free_molecular_heat_flux"]}
"""ODE outputs every Cartesian phase reports."""


def cartesian_phase(estimate: PhaseEstimate, vehicle: dict, num_segments: int = 20,
                    order: int = 3, transcription="radau", planet: Planet = EARTH,
                    atmosphere="standard", drag_table=None, segment_ends=None,
                    throttle: bool = False, throttle_min: float = 0.5, air=None,
                    speed_scale: float = 7.8e3) -> dm.Phase:
    """A Cartesian free-control phase (module docstring). ``speed_scale`` [m/s]: the velocity
    states' ref (the largest inertial speed of the phase); ``air``: extra ODE options
    (``atmosphere_options``, ``drag_coefficient``, ``gravity``)."""
    phase = dm.Phase(transcription=make_transcription(transcription, num_segments, order,
                                                      segment_ends))
    phase.options["ode_class"] = AscentCartesianODE
    phase.options["ode_init_kwargs"] = {"planet": planet, "atmosphere": atmosphere,
                                        "drag_table": drag_table, **(air or {})}
    phase.set_time_options(units="s", duration_bounds=estimate.duration_bounds,
                           **time_scaling(estimate))
    r_ref, v_ref = planet.radius, max(speed_scale, 100.0)
    phase.add_state("position", shape=(3,), units="m", rate_source="position_rate",
                    ref=r_ref, defect_ref=r_ref * 1e-2)
    phase.add_state("velocity", shape=(3,), units="m/s", rate_source="velocity_rate",
                    ref=v_ref, defect_ref=v_ref * 1e-1)
    phase.add_state("mass", units="kg", rate_source="mass_rate", lower=1.0,
                    **state_scaling("mass", estimate, planet))
    add_vehicle_parameters(phase, vehicle)
    phase.add_control("thrust_vector", shape=(3,), units=None, opt=True, lower=-1.5,
                      upper=1.5, ref=1.0, continuity=True, rate_continuity=True,
                      targets=["thrust_vector"])
    phase.add_path_constraint("thrust_vector_norm", lower=NORM_BAND[0], upper=NORM_BAND[1])
    if throttle:
        if not 0.0 <= throttle_min < 1.0:
            raise ValueError(f"throttle_min must be in [0, 1), got {throttle_min}")
        phase.add_control("throttle", units=None, opt=True, lower=throttle_min, upper=1.0,
                          ref=1.0, continuity=True, rate_continuity=True,
                          targets=["throttle"])
    for name, units in TIMESERIES.items():
        phase.add_timeseries_output(name, units=units)
    return phase

