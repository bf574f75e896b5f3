"""Right-hand sides of the shooting propagator, built only from the physics kernels.

The wiring is the one of ``launchtraj.odes.ascent_2d.Ascent2DODE`` (altitude -> atmosphere ->
Mach -> Cd(Mach) -> dynamic pressure -> drag; pressure -> thrust; mass flow; point-mass gravity;
guidance -> pitch; 2D EOM of seed eq 6.1-6.4), each relation evaluated by its kernel with
``derivs=False`` on shape-(1,) arrays. No OpenMDAO is involved: a ``run_model`` per call would
cost two orders of magnitude more, and the propagator calls the right-hand side thousands of
times per trajectory. tests/test_shooting.py checks that both wirings give the same rates.

Two forms:

- vertical rise (``vertical``), states (radius, speed, mass): pitch and flight-path angle held at
  90 deg, ``vertical_rise.rates``; starts from rest (speed 0 exactly) since it has no 1/v term;
- planar ascent (``planar``), states (radius, longitude, speed, flight_path_angle, mass),
  ``eom2d.rates`` with the pitch of the phase's guidance law (``PitchLaw``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from launchtraj.constants import EARTH, Planet
from launchtraj.physics import (
    aerodynamics,
    atmosphere,
    eom2d,
    frames,
    gravity,
    guidance,
    propulsion,
    vertical_rise,
)
from launchtraj.shooting.vehicle import SingleStageVehicle

STATES_2D = ("radius", "longitude", "speed", "flight_path_angle", "mass")
STATES_VERTICAL = ("radius", "speed", "mass")

_LAWS = {
    "vertical_liftoff": (guidance.vertical_liftoff, ()),
    "linear_pitch_over": (guidance.linear_pitch_over, ("delta_theta_lpo",)),
    "exponential_decay": (guidance.exponential_decay, ("delta_theta_lpo",)),
    "gravity_turn": (guidance.gravity_turn, ()),
    "bilinear_tangent": (guidance.bilinear_tangent, ("xi", "pitch_initial", "pitch_final")),
}
_TIMED = ("linear_pitch_over", "exponential_decay", "bilinear_tangent")


def _a(x) -> np.ndarray:
    return np.array([float(x)])


@dataclass
class PitchLaw:
    """One guidance law of seed section 6.1 with its phase timing and static parameters.

    Parameters
    ----------
    law : str
        'vertical_liftoff', 'linear_pitch_over', 'exponential_decay', 'gravity_turn' or
        'bilinear_tangent' (kernels of ``physics.guidance``).
    t_start : float
        Absolute time at which the phase starts [s]; ``t_phase = t - t_start``.
    duration : float or None
        Phase duration [s] (``t_duration``), needed by the time-dependent laws.
    params : dict
        Static inputs of the kernel in SI units: ``delta_theta_lpo`` [rad]; ``xi`` [-],
        ``pitch_initial``, ``pitch_final`` [rad].
    options : dict
        Keyword parameters of the kernel (``decay_rate``, ``normalized``, ``amplitude_base``).
    """

    law: str
    t_start: float = 0.0
    duration: float | None = None
    params: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.law not in _LAWS:
            raise ValueError(f"unknown guidance law {self.law!r}; one of {sorted(_LAWS)}")
        self._kernel, needed = _LAWS[self.law]
        missing = [p for p in needed if p not in self.params]
        if missing:
            raise ValueError(f"guidance law {self.law!r} needs parameters {missing}")
        self._inputs = {p: _a(self.params[p]) for p in needed}
        self.timed = self.law in _TIMED
        if self.timed:
            if self.duration is None or not self.duration > 0.0:
                raise ValueError(f"guidance law {self.law!r} needs a positive duration, got "
                                 f"{self.duration!r}")
            self._inputs["t_duration"] = _a(self.duration)

    def pitch(self, t, flight_path_angle) -> np.ndarray:
        """Pitch [rad] at absolute time ``t`` (scalar or array) and flight-path angle [rad]."""
        inputs = dict(self._inputs)
        phi = np.asarray(flight_path_angle, dtype=float)
        inputs["flight_path_angle"] = phi
        if self.timed:
            inputs["t_phase"] = np.asarray(t, dtype=float) - self.t_start
        out, _ = self._kernel(inputs, False, **self.options)
        return out["pitch"] + 0.0 * phi


class AscentRHS:
    """Kernel-built right-hand sides for one vehicle, planet and atmosphere model.

    Parameters
    ----------
    vehicle : SingleStageVehicle
        Propulsion and aerodynamic data (the propellant mass does not enter the rates).
    planet : Planet
        Gravity, radius and rotation rate (``rotation_rate = 0`` for a non-rotating planet).
    atmosphere_model : {'standard', 'exponential_a', 'exponential_b', 'exponential'}
        As the ODE group's ``atmosphere`` option: the exponential models give density and
        pressure, the speed of sound still comes from the standard atmosphere.
    atmosphere_options : dict, optional
        As the ODE group's ``atmosphere_options``: ``gamma`` ('standard'), ``rho_ref``,
        ``h_scale``, ``p_ref`` (exponential models; 'exponential' needs the first two).
    latitude : float
        Launch-site latitude for the vertical rise [rad]; the planar EOM is equatorial, so 0.
    """

    def __init__(self, vehicle: SingleStageVehicle, planet: Planet = EARTH,
                 atmosphere_model: str = "standard", latitude: float = 0.0,
                 atmosphere_options: dict | None = None):
        if atmosphere_model not in ("standard", "exponential_a", "exponential_b",
                                    "exponential"):
            raise ValueError(f"unknown atmosphere model {atmosphere_model!r}")
        self.vehicle = vehicle
        self.planet = planet
        self.atmosphere_model = atmosphere_model
        opts = dict(atmosphere_options or {})
        self._gamma = {"gamma": opts.pop("gamma")} if "gamma" in opts else {}
        self._exp = None
        if atmosphere_model != "standard":
            named = atmosphere.EXPONENTIAL_MODELS.get(atmosphere_model[-1], {})
            self._exp = {**named, **opts}
        self._table = vehicle.resolved_drag_table()
        self._cd_in = {"drag_coefficient_scale": _a(vehicle.drag_coefficient_scale)}
        self._area = _a(vehicle.reference_area)
        self._prop_in = {"throttle": _a(vehicle.throttle),
                         "engine_count": _a(vehicle.engine_count),
                         "mass_flow_max": _a(vehicle.mass_flow_max),
                         "isp": _a(vehicle.isp),
                         "nozzle_exit_area": _a(vehicle.nozzle_exit_area)}
        # The mass flow depends on static inputs only (constant throttle): one kernel call.
        flow, _ = propulsion.mass_flow(self._prop_in, False)
        self.mass_rate = float(flow["mass_rate"][0])
        self._zero = _a(0.0)
        self._latitude = _a(latitude)
        self._mu = planet.mu
        self._r_ref = planet.radius
        self._w = planet.rotation_rate

    # ------------------------------------------------------------------ shared force models
    def forces(self, radius, speed, throttle=None):
        """Altitude, thrust, drag, gravity (and the intermediate values) at (radius, speed).

        Arrays of any common shape; returns a dict of arrays keyed by the ODE's output names.
        ``throttle`` (array) replaces the vehicle's constant throttle.
        """
        prop = self._prop_in if throttle is None else dict(self._prop_in, throttle=throttle)
        alt = frames.altitude({"radius": radius}, False, self._r_ref)[0]["altitude"]
        atm = atmosphere.standard_atmosphere({"altitude": alt}, False, **self._gamma)[0]
        if self._exp is not None:
            exp = atmosphere.exponential_atmosphere({"altitude": alt}, False, **self._exp)[0]
            density, pressure = exp["density"], exp["pressure"]
        else:
            density, pressure = atm["density"], atm["pressure"]
        mach = atmosphere.mach_number({"speed": speed,
                                       "speed_of_sound": atm["speed_of_sound"]}, False)[0]["mach"]
        cd = aerodynamics.drag_coefficient({"mach": mach, **self._cd_in}, False,
                                           self._table)[0]["drag_coefficient"]
        q = aerodynamics.dynamic_pressure({"density": density, "speed": speed},
                                          False)[0]["dynamic_pressure"]
        drag = aerodynamics.drag_force({"dynamic_pressure": q, "drag_coefficient": cd,
                                        "reference_area": self._area}, False)[0]["drag"]
        thrust = propulsion.thrust({"pressure": pressure, **prop}, False)[0]["thrust"]
        g = gravity.point_mass({"radius": radius}, False, self._mu)[0]["gravity"]
        return {"altitude": alt, "density": density, "pressure": pressure, "mach": mach,
                "drag_coefficient": cd, "dynamic_pressure": q, "drag": drag,
                "thrust": thrust, "gravity": g}

    # ------------------------------------------------------------------ right-hand sides
    def vertical(self, t, y):
        """Vertical rise: y = (radius, speed, mass); returns their rates (shape (3,))."""
        r, v, m = y[0:1], y[1:2], y[2:3]
        f = self.forces(r, v)
        out, _ = vertical_rise.rates({"radius": r, "speed": v, "mass": m, "thrust": f["thrust"],
                                      "drag": f["drag"], "gravity": f["gravity"],
                                      "latitude": self._latitude}, False, self._w)
        return np.array([out["radius_rate"][0], out["speed_rate"][0], self.mass_rate])

    def planar_rates(self, t, radius, speed, flight_path_angle, mass, law: PitchLaw):
        """Rates of the 2D EOM (and pitch, forces) for arrays of states; dict of arrays."""
        f = self.forces(radius, speed)
        pitch = law.pitch(t, flight_path_angle)
        out, _ = eom2d.rates({"radius": radius, "speed": speed,
                              "flight_path_angle": flight_path_angle, "mass": mass,
                              "thrust": f["thrust"], "drag": f["drag"],
                              "lift": self._zero, "pitch": pitch,
                              "gravity": f["gravity"]}, False, self._w)
        out["mass_rate"] = self.mass_rate + 0.0 * mass
        out["pitch"] = pitch
        out.update(f)
        return out

    def planar_steered(self, pitch, throttle=None):
        """f(t, y) of the 2D EOM with ``pitch(t, fpa)`` [rad] and an optional ``throttle(t)``
        history (a re-integration of collocated controls)."""
        w, zero, forces, rates = self._w, self._zero, self.forces, eom2d.rates

        def f(t, y):
            r, v, phi, m = y[0:1], y[2:3], y[3:4], y[4:5]
            thr = None if throttle is None else _a(throttle(t))
            fo = forces(r, v, thr)
            out, _ = rates({"radius": r, "speed": v, "flight_path_angle": phi, "mass": m,
                            "thrust": fo["thrust"], "drag": fo["drag"], "lift": zero,
                            "pitch": pitch(t, phi), "gravity": fo["gravity"]}, False, w)
            mdot = self.mass_rate
            if thr is not None:
                mdot = propulsion.mass_flow({**self._prop_in, "throttle": thr},
                                            False)[0]["mass_rate"][0]
            return np.array([out["radius_rate"][0], out["longitude_rate"][0],
                             out["speed_rate"][0], out["flight_path_angle_rate"][0], mdot])

        return f

    def planar(self, law: PitchLaw):
        """Return f(t, y) for y = (radius, longitude, speed, flight_path_angle, mass)."""
        w = self._w
        mdot = self.mass_rate
        zero = self._zero
        forces = self.forces
        pitch = law.pitch
        rates = eom2d.rates

        def f(t, y):
            r, v, phi, m = y[0:1], y[2:3], y[3:4], y[4:5]
            fo = forces(r, v)
            out, _ = rates({"radius": r, "speed": v, "flight_path_angle": phi, "mass": m,
                            "thrust": fo["thrust"], "drag": fo["drag"], "lift": zero,
                            "pitch": pitch(t, phi), "gravity": fo["gravity"]}, False, w)
            return np.array([out["radius_rate"][0], out["longitude_rate"][0],
                             out["speed_rate"][0], out["flight_path_angle_rate"][0], mdot])

        return f
