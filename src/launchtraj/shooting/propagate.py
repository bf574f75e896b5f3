"""Propagation of the seed's phase sequence (seed sections 6.1 and 6.8.1) with ``solve_ivp``.

Phases, all at full throttle from lift-off (t = 0) to burnout t_b = m_p / mdot:

1. ``vertical_liftoff``: vertical rise from rest (speed 0 exactly, states radius, speed, mass,
   ``vertical_rise.rates``), pitch 90 deg, until the altitude reaches h_lo (event);
2. ``linear_pitch_over``: 2D EOM, alpha from 0 to -delta_theta_lpo over delta_t_lpo;
3. ``exponential_decay``: alpha from -delta_theta_lpo back to 0 over delta_t_edp (normalized
   law by default, see ``physics.guidance.exponential_decay``);
4. ``gravity_turn``: alpha = 0 until the altitude reaches ``gravity_turn_altitude`` (50 km in
   the seed, an input parameter; event);
5. ``bilinear_tangent``: from theta_btl0 = pitch at the end of the gravity turn +
   delta_theta_btl to theta_btl_f, lasting t_b - t_start until the propellant is exhausted.

The 2D phases start with longitude 0 and flight-path angle 90 deg (the vertical rise keeps both).
States are continuous across phases. Every 2D phase also has a terminal ground-impact event
(altitude 0) and the gravity turn an apogee event (radius rate 0 below the 50 km altitude):
either ends the propagation with a ``failure`` instead of integrating a meaningless trajectory.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from launchtraj.constants import EARTH, Planet
from launchtraj.mission.design import DESIGN_PARAMETERS
from launchtraj.physics import orbit
from launchtraj.shooting.rhs import STATES_2D, AscentRHS, PitchLaw
from launchtraj.shooting.vehicle import SEED_SSTO, SingleStageVehicle

DEG = np.pi / 180.0

ATOL = np.array([1e-4, 1e-11, 1e-6, 1e-10, 1e-4])
"""Absolute tolerances per state (radius m, longitude rad, speed m/s, fpa rad, mass kg)."""

PHASE_NAMES = ("vertical_liftoff", "linear_pitch_over", "exponential_decay", "gravity_turn",
               "bilinear_tangent")


DESIGN_KEYS = tuple(DESIGN_PARAMETERS)
"""The guidance design parameters of seed eq 6.32 as declared (``launchtraj.mission.design``,
in the equation's order), the first seven entries of the shooting's design vector."""

SEED_TABLE7_PROPELLANT_KG = 438.4e3
"""The propellant mass of the seed's table 7 optimum (the eighth entry, the stage's)."""


@dataclass(frozen=True)
class DesignParameters:
    """Design vector of seed eq 6.32, SI units (angles in rad).

    h_lo [m], delta_theta_lpo [rad] (> 0 tilts downrange), delta_t_lpo [s], delta_t_edp [s],
    xi [-], delta_theta_btl [rad], theta_btl_f [rad], m_p [kg]: the declared parameters
    ``DESIGN_KEYS`` (their units and SI factors from the declaration), then the propellant mass.
    """

    h_lo: float
    delta_theta_lpo: float
    delta_t_lpo: float
    delta_t_edp: float
    xi: float
    delta_theta_btl: float
    theta_btl_f: float
    m_p: float

    NAMES = ("h_lo", "delta_theta_lpo", "delta_t_lpo", "delta_t_edp", "xi", "delta_theta_btl",
             "theta_btl_f", "m_p")
    KEYS = (*DESIGN_KEYS, "propellant_mass_kg")
    """The declaration's key of each name (the last: the stage's propellant mass)."""
    _SEED_UNITS = (*(DESIGN_PARAMETERS[k].factor for k in DESIGN_KEYS), 1e3)

    @classmethod
    def from_seed_units(cls, h_lo, delta_theta_lpo, delta_t_lpo, delta_t_edp, xi,
                        delta_theta_btl, theta_btl_f, m_p) -> DesignParameters:
        """From the units of seed tables 5 and 7: m, deg, s, s, -, deg, deg, tonnes."""
        vals = (h_lo, delta_theta_lpo, delta_t_lpo, delta_t_edp, xi, delta_theta_btl,
                theta_btl_f, m_p)
        return cls(*(float(v) * u for v, u in zip(vals, cls._SEED_UNITS)))

    def seed_units(self) -> dict:
        """Values in the units of seed tables 5 and 7 (m, deg, s, s, -, deg, deg, t)."""
        return {n: getattr(self, n) / u for n, u in zip(self.NAMES, self._SEED_UNITS)}

    def as_array(self) -> np.ndarray:
        return np.array([getattr(self, n) for n in self.NAMES])

    @classmethod
    def from_array(cls, x) -> DesignParameters:
        return cls(*(float(v) for v in x))


assert len(DesignParameters.NAMES) == len(DesignParameters.KEYS), "eq 6.32 has 8 entries"

SEED_TABLE5_GUESS = DesignParameters.from_seed_units(222.45, 1.47, 20.32, 18.4, -0.01, -1.66,
                                                     -33.56, 472.6)
"""Initial guess of seed table 5 (the seed's shooting start; the declaration's starting values
are table 7's)."""
SEED_TABLE7_OPTIMUM = DesignParameters.from_seed_units(
    *(DESIGN_PARAMETERS[k].default for k in DESIGN_KEYS), SEED_TABLE7_PROPELLANT_KG / 1e3)
"""Optimum of seed table 7 (found with the seed's own drag and atmosphere data): the declared
starting values of ``launchtraj.mission.design`` and table 7's propellant mass."""


class ShootingFailure(RuntimeError):
    """A propagation that cannot complete the phase sequence; ``history`` holds what was flown."""

    def __init__(self, phase: str, reason: str, history: ShootingHistory | None = None):
        super().__init__(f"shooting propagation failed in phase {phase!r}: {reason}")
        self.phase = phase
        self.reason = reason
        self.history = history


@dataclass
class PhaseHistory:
    """One propagated phase.

    Attributes
    ----------
    name : str
        Phase name (``PHASE_NAMES``).
    t : ndarray (n,)
        Absolute times of the integrator steps [s] (0 at lift-off).
    states : ndarray (5, n)
        radius [m], longitude [rad], speed [m/s], flight_path_angle [rad], mass [kg] at ``t``
        (the vertical rise fills longitude and flight-path angle with their constant values).
    law : PitchLaw
        The guidance law of the phase (``law.pitch(t, fpa)``).
    sol : OdeSolution or None
        solve_ivp's dense output (on the phase's own state vector) if requested.
    """

    name: str
    t: np.ndarray
    states: np.ndarray
    law: PitchLaw
    sol: object = None
    _fill: tuple = ()

    @property
    def t_start(self) -> float:
        return float(self.t[0])

    @property
    def t_end(self) -> float:
        return float(self.t[-1])

    def state(self, t) -> np.ndarray:
        """States (5, len(t)) at times inside the phase, from the dense output."""
        if self.sol is None:
            raise ValueError("propagated without dense_output; use .t/.states")
        t = np.atleast_1d(np.asarray(t, dtype=float))
        y = self.sol(t)
        if y.shape[0] == 5:
            return y
        lon, phi = self._fill
        return np.vstack([y[0], np.full_like(t, lon), y[1], np.full_like(t, phi), y[2]])

    def pitch(self, t=None) -> np.ndarray:
        """Pitch [rad] at the step times (default) or at ``t`` (dense output)."""
        if t is None:
            return self.law.pitch(self.t, self.states[3])
        return self.law.pitch(t, self.state(t)[3])


@dataclass
class ShootingHistory:
    """Result of ``propagate``: the phases flown, the final state and any failure."""

    design: DesignParameters
    phases: list = field(default_factory=list)
    failure: ShootingFailure | None = None
    nfev: int = 0

    @property
    def ok(self) -> bool:
        return self.failure is None

    @property
    def final_state(self) -> dict:
        """Last state reached, keyed by state name (SI units)."""
        y = self.phases[-1].states[:, -1]
        return dict(zip(STATES_2D, (float(v) for v in y)))

    @property
    def final_time(self) -> float:
        return self.phases[-1].t_end

    def phase(self, name: str) -> PhaseHistory:
        for p in self.phases:
            if p.name == name:
                return p
        raise KeyError(f"phase {name!r} was not flown")

    def state(self, t) -> np.ndarray:
        """States (5, len(t)) at absolute times over the whole flight (dense output).

        A time on a phase boundary is taken from the later phase (the states are continuous,
        the pitch is not at the start of the bilinear tangent phase).
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        idx = self._phase_index(t)
        out = np.empty((5, t.size))
        for k in np.unique(idx):
            sel = idx == k
            out[:, sel] = self.phases[k].state(t[sel])
        return out

    def pitch(self, t) -> np.ndarray:
        """Pitch [rad] at absolute times over the whole flight (later phase on boundaries)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        idx = self._phase_index(t)
        out = np.empty(t.size)
        for k in np.unique(idx):
            sel = idx == k
            out[sel] = self.phases[k].pitch(t[sel])
        return out

    def _phase_index(self, t):
        starts = np.array([p.t_start for p in self.phases])
        if np.any(t < starts[0]) or np.any(t > self.final_time):
            raise ValueError(f"times outside the flight [{starts[0]}, {self.final_time}] s")
        return np.searchsorted(starts, t, side="right") - 1

    def concatenated(self):
        """(t, states) of all phases joined (phase boundaries appear twice)."""
        return (np.concatenate([p.t for p in self.phases]),
                np.hstack([p.states for p in self.phases]))


def _event(fun, terminal=True, direction=0.0):
    fun.terminal = terminal
    fun.direction = direction
    return fun


def propagate(design: DesignParameters, vehicle: SingleStageVehicle = SEED_SSTO,
              planet: Planet = EARTH, gravity_turn_altitude: float = 50.0e3,
              atmosphere_model: str = "standard", decay_rate: float = 3.0,
              normalized_decay: bool = True, amplitude_base: float = 100.0,
              rtol: float = 1e-8, atol=ATOL, max_step: float = np.inf,
              dense_output: bool = True, raise_on_failure: bool = True,
              rhs: AscentRHS | None = None) -> ShootingHistory:
    """Fly the seed's five phases for ``design``; return a ``ShootingHistory``.

    Parameters
    ----------
    design : DesignParameters
        Seed eq 6.32 vector; ``design.m_p`` overrides the vehicle's propellant mass.
    vehicle, planet, atmosphere_model
        Model data (see ``AscentRHS``).
    gravity_turn_altitude : float
        Altitude ending the gravity turn [m] (seed: 50 km, an input parameter).
    decay_rate, normalized_decay, amplitude_base
        Guidance options (k of eq 6.7 and its normalization; a of eq 6.9).
    rtol, atol, max_step
        solve_ivp RK45 settings; ``atol`` per state (radius, longitude, speed, fpa, mass).
    dense_output : bool
        Keep solve_ivp's interpolants (``PhaseHistory.state``) for plotting and interpolation.
    raise_on_failure : bool
        Raise ``ShootingFailure`` (True) or return the partial history with ``failure`` set.
    rhs : AscentRHS, optional
        Reuse a right-hand-side object (must match vehicle and planet).
    """
    rhs = rhs or AscentRHS(vehicle, planet, atmosphere_model)
    atol = np.broadcast_to(np.asarray(atol, dtype=float), (5,))
    hist = ShootingHistory(design=design)
    mdot = -rhs.mass_rate
    m0 = vehicle.dry_mass + design.m_p
    t_b = design.m_p / mdot
    r0 = planet.radius
    ivp = {"method": "RK45", "rtol": rtol, "max_step": max_step, "dense_output": dense_output}

    def fail(phase, reason):
        hist.failure = ShootingFailure(phase, reason, hist)
        if raise_on_failure:
            raise hist.failure
        return hist

    if not design.m_p > 0.0:
        return fail("vertical_liftoff", f"propellant mass must be positive, got {design.m_p}")
    if not design.h_lo > 0.0:
        return fail("vertical_liftoff", f"h_lo must be positive, got {design.h_lo}")
    for name in ("delta_t_lpo", "delta_t_edp"):
        if not getattr(design, name) > 0.0:
            return fail("linear_pitch_over", f"{name} must be positive")

    # 1. vertical rise from rest
    y0 = np.array([r0, 0.0, m0])
    acc0 = rhs.vertical(0.0, y0)[1]
    if not acc0 > 0.0:
        return fail("vertical_liftoff", f"no lift-off: initial acceleration {acc0:.3g} m/s^2 "
                    "(thrust-to-weight ratio <= 1 at the pad)")
    h_lo = design.h_lo
    ev_lo = _event(lambda t, y: y[0] - r0 - h_lo, True, 1.0)
    res = solve_ivp(rhs.vertical, (0.0, t_b), y0, events=[ev_lo],
                    atol=atol[[0, 2, 4]], **ivp)
    hist.nfev += res.nfev
    n = res.t.size
    lon0, phi0 = 0.0, 0.5 * np.pi
    states = np.vstack([res.y[0], np.full(n, lon0), res.y[1], np.full(n, phi0), res.y[2]])
    law = PitchLaw("vertical_liftoff")
    hist.phases.append(PhaseHistory("vertical_liftoff", res.t, states, law, res.sol,
                                    (lon0, phi0)))
    if res.status == -1:
        return fail("vertical_liftoff", f"integration failed: {res.message}")
    if res.status != 1:
        return fail("vertical_liftoff", f"altitude h_lo = {h_lo:.1f} m not reached before "
                    f"burnout (t = {t_b:.1f} s, altitude {res.y[0, -1] - r0:.1f} m)")

    ev_ground = _event(lambda t, y: y[0] - r0, True, -1.0)

    def run(name, law, t0, t1, y, events=()):
        res = solve_ivp(rhs.planar(law), (t0, t1), y, events=[ev_ground, *events],
                        atol=atol, **ivp)
        hist.nfev += res.nfev
        hist.phases.append(PhaseHistory(name, res.t, res.y, law, res.sol))
        return res

    dth = design.delta_theta_lpo
    # 2-3. pitch-over and decay: fixed durations
    t = res.t[-1]
    y = states[:, -1].copy()
    for name, dt, opts in (("linear_pitch_over", design.delta_t_lpo, {}),
                           ("exponential_decay", design.delta_t_edp,
                            {"decay_rate": decay_rate, "normalized": normalized_decay})):
        if t + dt > t_b:
            return fail(name, f"phase would end at {t + dt:.1f} s, after burnout at "
                        f"{t_b:.1f} s")
        law = PitchLaw(name, t, dt, {"delta_theta_lpo": dth}, opts)
        res = run(name, law, t, t + dt, y)
        if res.status == -1:
            return fail(name, f"integration failed: {res.message}")
        if res.status == 1:
            return fail(name, f"ground impact at t = {res.t[-1]:.1f} s")
        t, y = res.t[-1], res.y[:, -1].copy()

    # 4. gravity turn until the altitude threshold
    h_gt = gravity_turn_altitude
    ev_alt = _event(lambda t, y: y[0] - r0 - h_gt, True, 1.0)
    ev_apogee = _event(lambda t, y: np.sin(y[3]), True, -1.0)  # radius rate = v sin(fpa)
    law = PitchLaw("gravity_turn", t)
    res = run("gravity_turn", law, t, t_b, y, (ev_alt, ev_apogee))
    if res.status == -1:
        return fail("gravity_turn", f"integration failed: {res.message}")
    if res.status == 0:
        return fail("gravity_turn", f"altitude {h_gt / 1e3:g} km not reached before burnout "
                    f"(t = {t_b:.1f} s, altitude {(res.y[0, -1] - r0) / 1e3:.2f} km)")
    if res.t_events[0].size or res.t_events[2].size:
        what = "ground impact" if res.t_events[0].size else "apogee"
        return fail("gravity_turn", f"{what} at t = {res.t[-1]:.1f} s, altitude "
                    f"{(res.y[0, -1] - r0) / 1e3:.2f} km, below {h_gt / 1e3:g} km")
    t, y = res.t[-1], res.y[:, -1].copy()
    if not t_b - t > 0.0:
        return fail("bilinear_tangent", "no propellant left for the bilinear tangent phase")

    # 5. bilinear tangent until burnout
    pitch_gt = float(law.pitch(t, y[3:4])[0])
    law = PitchLaw("bilinear_tangent", t, t_b - t,
                   {"xi": design.xi, "pitch_initial": pitch_gt + design.delta_theta_btl,
                    "pitch_final": design.theta_btl_f}, {"amplitude_base": amplitude_base})
    res = run("bilinear_tangent", law, t, t_b, y)
    if res.status == -1:
        return fail("bilinear_tangent", f"integration failed: {res.message}")
    if res.status == 1:
        return fail("bilinear_tangent", f"ground impact at t = {res.t[-1]:.1f} s")
    return hist


def final_orbit(hist: ShootingHistory, planet: Planet = EARTH) -> dict:
    """Osculating orbit of the final state (``physics.orbit.planar``): perigee and apogee
    altitude [m], eccentricity, semi-major axis [m]."""
    s = hist.final_state
    out, _ = orbit.planar({k: np.array([s[k]]) for k in ("radius", "speed",
                                                         "flight_path_angle")},
                          False, planet.mu, planet.radius, planet.rotation_rate)
    return {k: float(out[k][0]) for k in ("perigee_altitude", "apogee_altitude",
                                          "eccentricity", "semi_major_axis")}


def summary(hist: ShootingHistory, planet: Planet = EARTH) -> dict:
    """Final altitude [km], speed [m/s], fpa [deg], longitude [deg], mass [t], time [s]."""
    s = hist.final_state
    return {"altitude_km": (s["radius"] - planet.radius) / 1e3, "speed": s["speed"],
            "flight_path_angle_deg": np.rad2deg(s["flight_path_angle"]),
            "longitude_deg": np.rad2deg(s["longitude"]), "mass_t": s["mass"] / 1e3,
            "time": hist.final_time, "ok": hist.ok, "design": asdict(hist.design)}
