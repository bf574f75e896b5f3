"""Shared pieces of the guidance-law phase builders: estimates, scaling, transcriptions."""

from __future__ import annotations

from dataclasses import dataclass, field

import dymos as dm
import numpy as np

from launchtraj.constants import EARTH, Planet
from launchtraj.odes.ascent_2d import Ascent2DODE
from launchtraj.odes.ascent_3d import Ascent3DODE
from launchtraj.odes.wiring import STATE_UNITS, STATES

STATES_2D = STATES["ascent_2d"]
STATES_VERTICAL = STATES["vertical_rise"]

# Vehicle quantities every ODE takes as static inputs (seed table 4 plus the Cd scale factor).
VEHICLE_PARAMETERS = {"isp": "s", "mass_flow_max": "kg/s", "nozzle_exit_area": "m**2",
                      "engine_count": None, "reference_area": "m**2",
                      "drag_coefficient_scale": None}

LATITUDE_LIMIT = np.deg2rad(88.0)
"""Bound on the latitude state [rad]: the spherical EOM are singular at the poles (lon' and
psi' scale with 1 / cos(lat)), so no iterate may reach them."""

# Smallest state spans used for scaling: below these a phase's change is noise, and a span of
# zero (a state that stays constant in the estimate) must not give an infinite scaler. Latitude
# (3D) changes little in many phases, none at all due east over the equator: with a span of
# 1e-3 rad the equatorial 3D TSTO took 119 IPOPT iterations at 312 nodes, with 0.05 rad 40 (the
# 2D form: 51); measured over 5 spans of latitude and heading on four 3D missions
# (benchmarks/RESULTS.md), 0.05 / 0.05 rad gave the fewest iterations in all.
_MIN_SPAN = {"radius": 100.0, "longitude": 1.0e-3, "latitude": 0.05, "speed": 10.0,
             "flight_path_angle": 0.05, "heading": 0.05, "mass": 1.0e3}


@dataclass
class PhaseEstimate:
    """Rough values at both ends of a phase: the source of its scaling and initial guess.

    Attributes
    ----------
    t_initial, duration : float
        Phase start time and duration [s].
    initial, final : dict
        State values at the ends, SI units (keys from ``STATE_UNITS``).
    duration_bounds : tuple
        Bounds on the free duration [s].
    parameters : dict
        Guidance-law parameter guesses in SI units (rad for angles).
    """

    t_initial: float
    duration: float
    initial: dict
    final: dict
    duration_bounds: tuple = (1.0, 1000.0)
    parameters: dict = field(default_factory=dict)


def clustered_segment_ends(num_segments: int, power: float = 2.0) -> np.ndarray:
    """Segment ends on [-1, 1] crowded towards the phase start (``power`` > 1).

    Right after lift-off the speed is low and the flight-path angle turns fastest
    (gamma' ~ -g cos(gamma) / v), so the early phases need their short segments first.
    """
    return -1.0 + 2.0 * np.linspace(0.0, 1.0, num_segments + 1) ** power


def make_transcription(transcription, num_segments, order, segment_ends=None):
    """A Dymos transcription from a name ('radau', 'gauss-lobatto') or a ready instance."""
    if isinstance(transcription, dm.transcriptions.pseudospectral.pseudospectral_base
                  .PseudospectralBase):
        return transcription
    name = str(transcription).lower().replace("_", "-")
    kwargs = {"num_segments": num_segments, "order": order, "compressed": True}
    if segment_ends is not None:
        kwargs["segment_ends"] = np.asarray(segment_ends, dtype=float)
    if name in ("radau", "radau-ps"):
        return dm.Radau(**kwargs)
    if name in ("gauss-lobatto", "gl", "lgl"):
        if order % 2 == 0:
            raise ValueError(f"Gauss-Lobatto needs an odd order, got {order}")
        return dm.GaussLobatto(**kwargs)
    raise ValueError(f"unknown transcription {transcription!r}: use 'radau' or 'gauss-lobatto'")


def state_scaling(name: str, estimate: PhaseEstimate, planet: Planet = EARTH) -> dict:
    """ref0/ref/defect_ref of a state from the span of its estimate over the phase.

    Scaled states run over about [0, 1] inside the phase; the defect (state units) is scaled by
    the same span, so a unit scaled defect is an error the size of the phase's own change.
    Radius is offset by the planet radius so the scaled value is an altitude fraction.
    """
    a, b = estimate.initial[name], estimate.final[name]
    span = max(abs(b - a), _MIN_SPAN[name])
    if name == "radius":
        low = min(a, b) - planet.radius
        span = max(max(a, b) - planet.radius - low, _MIN_SPAN[name])
        return {"ref0": planet.radius + low, "ref": planet.radius + low + span,
                "defect_ref": span}
    if name == "mass":
        return {"ref0": 0.0, "ref": max(a, b), "defect_ref": span}
    if name == "speed":
        return {"ref0": 0.0, "ref": max(abs(a), abs(b), _MIN_SPAN[name]), "defect_ref": span}
    return {"ref0": 0.0, "ref": max(abs(a), abs(b), span), "defect_ref": span}


def add_states(phase: dm.Phase, names, estimate: PhaseEstimate, planet: Planet = EARTH):
    """Add the states with units, rate sources (ODE-tagged) and scaling from the estimate."""
    for name in names:
        kwargs = state_scaling(name, estimate, planet)
        lower = {"radius": planet.radius - 1.0, "mass": 1.0, "speed": 0.0,
                 "latitude": -LATITUDE_LIMIT}.get(name)
        upper = LATITUDE_LIMIT if name == "latitude" else None
        phase.add_state(name, units=STATE_UNITS[name], rate_source=f"{name}_rate"
                        if name != "mass" else "mass_rate", lower=lower, upper=upper,
                        **kwargs)


def add_flight_ode(phase: dm.Phase, ode: str, ode_kwargs: dict, estimate: PhaseEstimate):
    """Give ``phase`` the flight ODE ``ode`` ('ascent_2d', 'ascent_3d', 'ascent_3d_hold');
    the hold form gets its ``heading`` parameter (the launch azimuth, set by the trajectory).
    Returns the phase's states."""
    if ode == "ascent_2d":
        phase.options["ode_class"], kwargs = Ascent2DODE, dict(ode_kwargs)
    elif ode in ("ascent_3d", "ascent_3d_hold"):
        phase.options["ode_class"] = Ascent3DODE
        kwargs = dict(ode_kwargs, hold=ode == "ascent_3d_hold")
    else:
        raise ValueError(f"unknown flight ODE {ode!r}: 'ascent_2d', 'ascent_3d' or "
                         "'ascent_3d_hold'")
    phase.options["ode_init_kwargs"] = kwargs
    if ode == "ascent_3d_hold":
        phase.add_parameter("heading", val=estimate.parameters.get("heading", 0.5 * np.pi),
                            units="rad", opt=False, static_target=False, targets=["heading"],
                            include_timeseries=True)
    return STATES[ode]


def add_vehicle_parameters(phase: dm.Phase, vehicle: dict):
    """Vehicle quantities as fixed static parameters (a trajectory may override them)."""
    for name, units in VEHICLE_PARAMETERS.items():
        phase.add_parameter(name, val=vehicle.get(name, 1.0), units=units, opt=False,
                            static_target=True, targets=[name], include_timeseries=False)


def add_flight_timeseries(phase: dm.Phase, names=("altitude", "dynamic_pressure", "thrust"),
                          ode: str = "ascent_2d"):
    """Timeseries outputs every phase reports: ``names`` and the path quantities
    (``odes.forces.PATH_OUTPUTS``: axial acceleration, q alpha, free-molecular heat flux);
    a 3D phase also its inertial speed and the cosine of its orbit's inclination."""
    from launchtraj.odes.forces import PATH_OUTPUTS

    if ode != "ascent_2d":
        names = (*names, "inertial_speed", "cos_inclination")
    for name in names:
        phase.add_timeseries_output(name, units=_TIMESERIES_UNITS[name])
    for name, units in PATH_OUTPUTS.items():
        phase.add_timeseries_output(name, units=units)


_TIMESERIES_UNITS = {"altitude": "m", "dynamic_pressure": "Pa", "thrust": "N",
                     "inertial_speed": "m/s", "cos_inclination": None,
                     "mass_flow": "kg/s", "pitch": "rad", "angle_of_attack": "rad"}


def set_phase_guess(phase: dm.Phase, estimate: PhaseEstimate, state_names):
    """Linear interpolation between the estimate's end values (call after ``setup``)."""
    phase.set_time_val(initial=estimate.t_initial, duration=estimate.duration, units="s")
    for name in state_names:
        phase.set_state_val(name, [estimate.initial[name], estimate.final[name]],
                            units=STATE_UNITS[name])


def time_scaling(estimate: PhaseEstimate) -> dict:
    """Time option scaling: refs of the size of the estimated start time and duration."""
    return {"initial_ref": max(estimate.t_initial, 10.0),
            "duration_ref": max(estimate.duration, 1.0)}
