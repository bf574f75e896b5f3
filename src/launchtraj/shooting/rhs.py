"""Right-hand sides of the shooting propagator, built only from the physics kernels.

The wiring is the ODE groups' own, ``launchtraj.odes.wiring.ode_links`` (altitude ->
atmosphere -> Mach -> Cd(Mach) -> dynamic pressure -> drag; pressure -> thrust; mass flow;
point-mass gravity; 2D EOM of seed eq 6.1-6.4), its components' kernels evaluated in order with
``derivs=False`` on shape-(1,) arrays (``odes.wiring.KernelChain``). No OpenMDAO model is run:
a ``run_model`` per call would cost two orders of magnitude more, and the propagator calls the
right-hand side thousands of times per trajectory. The pitch comes from the phase's guidance
law (``PitchLaw``, the guidance kernels) and enters the chain as the free-control input.

The forms are the ODEs of ``odes.wiring.STATES``:

- vertical rise (``vertical``), states (radius, speed, mass): pitch and flight-path angle held at
  90 deg, ``vertical_rise.rates``; starts from rest (speed 0 exactly) since it has no 1/v term;
- planar ascent ('ascent_2d'), states (radius, longitude, speed, flight_path_angle, mass),
  ``eom2d.rates`` with the pitch of the phase's guidance law (``PitchLaw``);
- spherical ascent ('ascent_3d', and 'ascent_3d_hold' with the heading held by the thrust),
  ``eom3d_spherical.rates`` with the same pitch (``steered``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from launchtraj.constants import EARTH, Planet
from launchtraj.odes.wiring import STATES, KernelChain
from launchtraj.physics import guidance
from launchtraj.shooting.vehicle import SingleStageVehicle

STATES_2D = STATES["ascent_2d"]
STATES_VERTICAL = STATES["vertical_rise"]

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
    """Kernel right-hand sides for one vehicle, planet and atmosphere model.

    Parameters
    ----------
    vehicle : SingleStageVehicle
        Propulsion and aerodynamic data (the propellant mass does not enter the rates).
    planet : Planet
        Gravity, radius and rotation rate (``rotation_rate = 0`` for a non-rotating planet).
    atmosphere_model : {'standard', 'exponential_a', 'exponential_b', 'exponential'}
        As the ODE group's ``atmosphere`` option: the exponential models give density and
        pressure, the speed of sound still comes from the standard atmosphere.
    latitude : float
        Launch-site latitude for the vertical rise [rad] (the planar EOM is equatorial: 0).
    atmosphere_options : dict, optional
        As the ODE group's ``atmosphere_options``: ``gamma`` ('standard'), ``rho_ref``,
        ``h_scale``, ``p_ref`` (exponential models; 'exponential' needs the first two).
    drag_coefficient : float, optional
        A constant Cd instead of the vehicle's table (times its drag_coefficient_scale).
    gravity : {'point_mass', 'j2'}
        Gravity of the 3D forms (the planar one is point mass).
    """

    def __init__(self, vehicle: SingleStageVehicle, planet: Planet = EARTH,
                 atmosphere_model: str = "standard", latitude: float = 0.0,
                 atmosphere_options: dict | None = None, drag_coefficient: float | None = None,
                 gravity: str = "point_mass"):
        if atmosphere_model not in ("standard", "exponential_a", "exponential_b",
                                    "exponential"):
            raise ValueError(f"unknown atmosphere model {atmosphere_model!r}")
        self.vehicle = vehicle
        self.planet = planet
        self.atmosphere_model = atmosphere_model
        options = {"planet": planet, "atmosphere": atmosphere_model,
                   "atmosphere_options": dict(atmosphere_options or {}),
                   "drag_table": vehicle.resolved_drag_table(),
                   "drag_coefficient": drag_coefficient, "guidance": None}
        self._options = options
        self._gravity = gravity
        self._chains = {}
        self._planar = KernelChain("ascent_2d", options)
        self._vertical = KernelChain("vertical_rise", options)
        self._static = {"throttle": _a(vehicle.throttle),
                        "engine_count": _a(vehicle.engine_count),
                        "mass_flow_max": _a(vehicle.mass_flow_max), "isp": _a(vehicle.isp),
                        "nozzle_exit_area": _a(vehicle.nozzle_exit_area),
                        "reference_area": _a(vehicle.reference_area),
                        "drag_coefficient_scale": _a(vehicle.drag_coefficient_scale),
                        "latitude": _a(latitude)}
        # The mass flow depends on static inputs only (constant throttle).
        probe = self._planar.evaluate(dict(self._static))
        self.mass_rate = float(probe["mass_rate"][0])

    def forces(self, radius, speed, throttle=None) -> dict:
        """Every variable of the 2D ODE at (radius, speed) (forces, atmosphere, path
        quantities), keyed by the ODE's names; ``throttle`` replaces the constant one."""
        values = dict(self._static, radius=np.atleast_1d(radius), speed=np.atleast_1d(speed))
        if throttle is not None:
            values["throttle"] = np.atleast_1d(throttle)
        return self._planar.evaluate(values)

    def vertical(self, t, y):
        """Vertical rise: y = (radius, speed, mass); returns their rates (shape (3,))."""
        return self._vertical.rates(dict(self._static, radius=y[0:1], speed=y[1:2],
                                         mass=y[2:3]))

    def planar_steered(self, pitch, throttle=None):
        """f(t, y) of the 2D EOM with ``pitch(t, fpa)`` [rad] and an optional ``throttle(t)``
        history (a re-integration of collocated controls)."""
        chain, static = self._planar, self._static

        def f(t, y):
            values = dict(static, radius=y[0:1], longitude=y[1:2], speed=y[2:3],
                          flight_path_angle=y[3:4], mass=y[4:5], pitch=pitch(t, y[3:4]))
            if throttle is not None:
                values["throttle"] = _a(throttle(t))
            return chain.rates(values)

        return f

    def planar(self, law: PitchLaw):
        """Return f(t, y) for y = (radius, longitude, speed, flight_path_angle, mass)."""
        return self.planar_steered(law.pitch)

    def chain(self, form: str, yaw: str = "plane") -> KernelChain:
        """The kernel chain of ODE ``form`` (3D ones with this RHS's gravity)."""
        key = (form, yaw)
        if key not in self._chains:
            opts = dict(self._options)
            if form != "ascent_2d":
                opts.update(gravity=self._gravity, yaw=yaw)
            self._chains[key] = KernelChain(form, opts)
        return self._chains[key]

    def steered(self, form: str, pitch, throttle=None, heading: float | None = None,
                yaw=None):
        """f(t, y) of ODE ``form`` ('ascent_2d', 'ascent_3d', 'ascent_3d_hold'), y its states
        (``STATES[form]``), with ``pitch(t, fpa)`` [rad], an optional ``throttle(t)``, the
        held ``heading`` [rad] of the hold form and an optional thrust azimuth offset from the
        velocity's ``yaw(t)`` [rad]."""
        if form == "ascent_2d" and yaw is None:
            return self.planar_steered(pitch, throttle)
        chain = self.chain(form, "plane" if yaw is None else "free")
        names = STATES[form]
        k_fpa = names.index("flight_path_angle")
        static = dict(self._static)
        if heading is not None:
            static["heading"] = _a(heading)

        def f(t, y):
            values = dict(static, pitch=pitch(t, y[k_fpa:k_fpa + 1]))
            for k, name in enumerate(names):
                values[name] = y[k:k + 1]
            if throttle is not None:
                values["throttle"] = _a(throttle(t))
            if yaw is not None:
                values["yaw_offset"] = _a(yaw(t))
            return chain.rates(values)

        return f

    def cartesian(self, thrust_vector, throttle=None):
        """f(t, y) of the inertial Cartesian EOM, y = (position (3), velocity (3), mass), with
        the thrust along ``thrust_vector(t)`` (3,) and an optional ``throttle(t)``."""
        chain, static = self.chain("ascent_cartesian"), self._static

        def f(t, y):
            values = dict(static, position=y[None, 0:3], velocity=y[None, 3:6], mass=y[6:7],
                          thrust_vector=np.reshape(thrust_vector(t), (1, 3)))
            if throttle is not None:
                values["throttle"] = _a(throttle(t))
            return chain.rates(values)

        return f
