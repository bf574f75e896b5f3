"""Propagation of a mission's plan, phase by phase and stage by stage, from the kernels.

The automatic initial guess of every plan (and the scaling of its phases): each ascent phase
of ``mission.plan`` is flown with ``solve_ivp`` (RK45) on the kernel right-hand sides of
``launchtraj.shooting.rhs`` with the burning stage's engines (a coast: none), its guidance law
at the starting design values (``launchtraj.mission.design``), until its end event:

- ``law``: the lift-off altitude h_lo (an event), or the law's duration (pitch-over, decay);
- ``altitude`` / ``fairing``: the altitude, dynamic pressure or free-molecular heat flux
  0.5 rho v^3 reaching its value (events; the last two falling);
- ``apoapsis``: the flight-path angle falling through zero; ``duration``: the fixed one;
- ``transfer`` / ``orbit``: the osculating semi-major axis reaching the transfer orbit's / the
  target's (the orbit's energy), or burnout if first;
- ``burnout``, ``free`` (without a starting ``duration_s``): the burning stage's propellant
  exhausted at full throttle.

A free-control phase is flown with the seed's laws in sequence (pitch-over and decay at the
starting design values if it starts vertical, gravity turn to 50 km, then the bilinear tangent
to its end; an upper stage's to ``UPPER_STAGE_FINAL_PITCH``), so its pitch history is a
continuous, flyable guess. With a separation, the pitch-over angle is chosen automatically
(``guess_flight``). At each separation the stage's
dry mass and unburned propellant are dropped; at the fairing end, the fairing.
The propagation never raises: ``failure`` says where it stopped being meaningful (ground impact,
an event not reached), and the later phases are then given short stand-still estimates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from launchtraj.mission.design import DESIGN_PARAMETERS, resolved
from launchtraj.mission.orbits import final_target
from launchtraj.mission.plan import PhaseSpec
from launchtraj.physics import orbit
from launchtraj.shooting.rhs import AscentRHS, PitchLaw
from launchtraj.shooting.vehicle import SingleStageVehicle

ATOL = np.array([1e-4, 1e-11, 1e-6, 1e-10, 1e-4])
"""Absolute tolerances (radius m, longitude rad, speed m/s, fpa rad, mass kg)."""
VERTICAL = 0.5 * math.pi
FREE_CONTROL_TURN_ALTITUDE = 50.0e3
"""Altitude where a free-control phase's guess leaves the gravity turn (the seed's 50 km)."""
SEPARATION_FLIGHT_PATH_ANGLE = 30.0
"""Flight-path angle [deg] at the first stage separation that the guess aims for (about what
two-stage launchers fly: 25-35 deg at first-stage burnout)."""
DECAY_DEFAULTS = {"decay_rate": PhaseSpec.model_fields["decay_rate"].default,
                  "normalized": PhaseSpec.model_fields["normalized_decay"].default}
"""The decay law's options a free-control guess flies: the phase options' defaults."""
UPPER_STAGE_FINAL_PITCH = -10.0
"""Final pitch [deg] of the bilinear tangent law a free-control upper-stage phase is guessed
with (the seed's -36.4 deg suits its single stage, which burns from the ground; an upper stage
lit near 80 km and 30 deg with it dives into the atmosphere)."""
PITCH_OVER_SPEED = 46.0
"""Speed [m/s] at which a free-control guess starting near vertical pitches over: the seed
vehicle's speed at the end of its vertical lift-off (h_lo = 212.8 m)."""


@dataclass
class Piece:
    """One ``solve_ivp`` run: times, states (5, n), dense output, pitch law."""

    t: np.ndarray
    states: np.ndarray
    sol: object
    law: PitchLaw
    vertical: bool = False
    fill: tuple = ()

    def state(self, t):
        y = self.sol(t)
        if not self.vertical:
            return y
        lon, phi = self.fill
        return np.vstack([y[0], np.full_like(t, lon), y[1], np.full_like(t, phi), y[2]])


@dataclass
class FlownPhase:
    """An ascent phase as flown: its pieces, its design values, how its end was reached."""

    name: str
    pieces: list = field(default_factory=list)
    params: dict = field(default_factory=dict)
    end_state: np.ndarray | None = None

    @property
    def t_start(self) -> float:
        return float(self.pieces[0].t[0])

    @property
    def t_end(self) -> float:
        return float(self.pieces[-1].t[-1])

    def _split(self, t):
        starts = np.array([p.t[0] for p in self.pieces])
        return np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self.pieces) - 1)

    def state(self, t) -> np.ndarray:
        """States (radius, longitude, speed, flight_path_angle, mass) at times ``t``."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), self.t_start, self.t_end)
        idx, out = self._split(t), np.empty((5, t.size))
        for k in np.unique(idx):
            out[:, idx == k] = self.pieces[k].state(t[idx == k])
        return out

    def pitch(self, t) -> np.ndarray:
        """Pitch [rad] at times ``t`` from the laws flown."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), self.t_start, self.t_end)
        idx, out = self._split(t), np.empty(t.size)
        y = self.state(t)
        for k in np.unique(idx):
            sel = idx == k
            out[sel] = self.pieces[k].law.pitch(t[sel], y[3, sel])
        return out


@dataclass
class MissionFlight:
    """The propagated plan: one ``FlownPhase`` per ascent phase, and any failure."""

    phases: dict
    failure: str | None = None
    nfev: int = 0

    @property
    def ok(self) -> bool:
        return self.failure is None


def _event(fun, direction):
    fun.terminal, fun.direction = True, direction
    return fun


def stage_rhs(mission, values: dict, coast: bool = False) -> AscentRHS:
    """Kernel right-hand sides for the vehicle quantities ``values`` (``Stage.ode_values``;
    a coast: no engines) in the mission's models."""
    env = mission.environment
    aero = env.aerodynamics
    vehicle = SingleStageVehicle(
        isp=values["isp"], mass_flow_max=values["mass_flow_max"],
        nozzle_exit_area=values["nozzle_exit_area"],
        engine_count=0.0 if coast else values["engine_count"],
        reference_area=values["reference_area"], drag_table=aero.drag_table,
        drag_coefficient_scale=values["drag_coefficient_scale"])
    atm = env.atmosphere.ode_options()
    return AscentRHS(vehicle, env.planet.planet, atm["atmosphere"],
                     atmosphere_options=atm["atmosphere_options"],
                     drag_coefficient=aero.drag_coefficient)


def _design(spec, key):
    return resolved(key, spec.design.get(key))[0]


def vehicle_values(mission) -> dict:
    """The vehicle quantities a propagation flies with: per stage its ODE values
    (``Stage.ode_values``) plus ``dry_mass`` and ``propellant_mass`` [kg]; ``payload_mass``,
    ``fairing_mass`` [kg]. A model's own values (an MDAO sizing model's) replace these through
    ``values=`` of ``guess_flight`` / ``propagate_mission``."""
    v = mission.vehicle
    stages = {s.name: {**s.ode_values(), "dry_mass": s.dry_mass_kg,
                       "propellant_mass": s.propellant_mass_kg} for s in v.stages}
    return {"stages": stages, "payload_mass": v.payload_mass_kg,
            "fairing_mass": v.fairing.mass_kg if v.fairing else 0.0}


def guess_flight(mission, rtol: float = 1e-8, values: dict | None = None) -> MissionFlight:
    """The propagation that seeds a mission's collocation (module docstring).

    When the plan has a pitch-over whose angle the mission leaves to the default and a stage
    separates, the angle is chosen (bisection within its bounds) so that the flight-path angle
    at the first separation is ``SEPARATION_FLIGHT_PATH_ANGLE``: the seed's 1.77 deg suits the
    seed vehicle's thrust-to-weight only, and a lofted first stage leaves an upper stage no
    propellant to reach orbit with.
    """
    lpo = [p for p in mission.plan.phases if p.kind == "linear_pitch_over"]
    drops = [d for d in mission.drops() if d.stages]
    given = lpo and (lpo[0].design.get("delta_theta_lpo_deg") is not None
                     and lpo[0].design["delta_theta_lpo_deg"].value is not None)
    if not lpo or given or not drops:
        return propagate_mission(mission, rtol, values=values)
    stop = drops[0].after
    target = math.radians(SEPARATION_FLIGHT_PATH_ANGLE)
    _, lo, hi, _ = resolved("delta_theta_lpo_deg", lpo[0].design.get("delta_theta_lpo_deg"))
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        f = propagate_mission(mission, rtol, lpo=mid, stop_after=stop, values=values)
        end = f.phases[mission.plan.phases[stop].name].end_state
        if f.failure or end is None or end[3] < target:
            hi = mid
        else:
            lo = mid
    return propagate_mission(mission, rtol, lpo=0.5 * (lo + hi), values=values)


def propagate_mission(mission, rtol: float = 1e-8, lpo: float | None = None,
                      stop_after: int | None = None, values: dict | None = None) -> MissionFlight:
    """Fly ``mission``'s ascent plan at its starting values (module docstring); ``lpo``
    [rad] replaces the pitch-over angle; ``stop_after`` ends after that phase index."""
    pl = mission.planet
    r0 = pl.radius
    vals = values or vehicle_values(mission)
    sv = vals["stages"]
    left = {name: sv[name]["propellant_mass"] for name in sv}
    glow = vals["payload_mass"] + vals["fairing_mass"] + sum(
        x["dry_mass"] + x["propellant_mass"] for x in sv.values())
    drops = {d.after: d for d in mission.drops()}
    flight = MissionFlight({})
    if mission.in_flight:
        s0 = mission.initial_state
        y = np.array([r0 + s0.altitude_m, 0.0, s0.speed_m_s,
                      math.radians(s0.flight_path_angle_deg), glow])
    else:
        y = np.array([r0, 0.0, 0.0, VERTICAL, glow])
    t = 0.0
    ground = _event(lambda t, y: y[0] - r0 + 1.0, -1.0)
    last_pitch = VERTICAL
    for i, spec in enumerate(mission.plan.phases):
        if stop_after is not None and i > stop_after:
            break
        flown = FlownPhase(spec.name)
        flight.phases[spec.name] = flown
        if flight.failure:  # stand-still estimate after a failure
            law = PitchLaw("gravity_turn", t)
            tt = np.array([t, t + 10.0])
            flown.pieces.append(Piece(tt, np.column_stack([y, y]),
                                      lambda s, y=y: np.repeat(y[:, None], np.size(s), 1), law))
            t += 10.0
            continue
        coast = spec.kind == "coast"
        stage = mission.flying_stage(i)
        rhs = stage_rhs(mission, sv[stage.name], coast)
        mdot = -rhs.mass_rate
        t_burnout = t + left[stage.name] / mdot if not coast and mdot > 0 else math.inf
        events, t_stop = _end_events(mission, spec, rhs, t, t_burnout)

        ended = False
        for law, t_to, extra, vertical, n_end in _laws(mission, spec, flown, t, y, t_burnout,
                                                       t_stop, events, last_pitch, lpo):
            res, states = _run(rhs, law, t, t_to, y, [ground, *extra], vertical, rtol)
            flight.nfev += res.nfev
            flown.pieces.append(Piece(res.t, states, res.sol, law, vertical,
                                      (y[1], VERTICAL)))
            t, y = float(res.t[-1]), states[:, -1].copy()
            if res.t_events[0].size:
                flight.failure = f"phase {spec.name!r}: ground impact at t = {t:.1f} s"
                break
            ended = any(res.t_events[k].size for k in range(1, 1 + n_end))
            if ended or t >= min(t_stop, t_burnout) - 1e-9:
                break
        last_pitch = float(flown.pitch(t)[0])
        if not coast:
            left[stage.name] -= flown.pieces[0].states[4, 0] - y[4]
        needs_event = spec.end in ("altitude", "fairing", "apoapsis", "transfer") or \
            spec.kind == "vertical_liftoff"
        if needs_event and not ended and not flight.failure:
            flight.failure = (f"phase {spec.name!r}: end event {spec.end!r} not reached by "
                              f"t = {t:.1f} s (burnout or the time limit came first)")
        flown.end_state = y.copy()
        if i in drops:
            d = drops[i]
            y[4] -= sum(sv[s]["dry_mass"] + left[s] for s in d.stages)
            if d.fairing:
                y[4] -= vals["fairing_mass"]
    return flight


def _run(rhs, law, t_from, t_to, y_from, events, vertical, rtol):
    """One solve_ivp run; returns the result and the full state history (5, n)."""
    if vertical:
        fun, y_in, atol = rhs.vertical, y_from[[0, 2, 4]], ATOL[[0, 2, 4]]
    else:
        fun, y_in, atol = rhs.planar(law), y_from, ATOL
    res = solve_ivp(fun, (t_from, t_to), y_in, events=events, atol=atol, method="RK45",
                    rtol=rtol, dense_output=True)
    states = res.y
    if vertical:
        n = res.t.size
        states = np.vstack([res.y[0], np.full(n, y_from[1]), res.y[1], np.full(n, VERTICAL),
                            res.y[2]])
    return res, states


def _end_events(mission, spec, rhs, t0, t_burnout):
    """Terminal events and the stop time of a phase's end."""
    pl = mission.planet
    r0 = pl.radius
    end = spec.end
    if end == "altitude":
        h = spec.end_altitude_m
        return [_event(lambda t, y: y[0] - r0 - h, 1.0)], t_burnout
    if end == "fairing":
        what, value, _ = mission.vehicle.fairing.condition
        if what == "altitude":
            return [_event(lambda t, y: y[0] - r0 - value, 1.0)], t_burnout

        def fall(t, y):
            f = rhs.forces(y[0:1], y[2:3])
            q = f["dynamic_pressure"][0]
            x = q if what == "dynamic_pressure" else 0.5 * f["density"][0] * y[2] ** 3
            return x - value
        return [_event(fall, -1.0)], t_burnout
    if end == "apoapsis":
        return [_event(lambda t, y: np.sin(y[3]), -1.0)], t0 + 3.0e4
    if end in ("transfer", "orbit"):
        target = final_target(mission) if end == "orbit" else mission.target
        a = pl.radius + 0.5 * (target.perigee_altitude + target.apogee_altitude)

        def energy(t, y):
            st = {"radius": y[0:1], "speed": y[2:3], "flight_path_angle": y[3:4]}
            el, _ = orbit.planar(st, False, pl.mu, pl.radius, pl.rotation_rate)
            return el["semi_major_axis"][0] - a
        return [_event(energy, 1.0)], t_burnout
    if end == "duration" or (end == "free" and spec.duration_s):
        return [], t0 + spec.duration_s
    return [], t_burnout


def _laws(mission, spec, flown, t, y, t_burnout, t_stop, events, last_pitch, lpo=None):
    """(law, end time, events, vertical, stop on event) of each piece of a phase."""
    kind = spec.kind
    cap = min(t_stop, t_burnout)
    if kind == "vertical_liftoff":
        h_lo = _design(spec, "liftoff_altitude_m")
        flown.params["liftoff_altitude"] = h_lo
        r0 = mission.planet.radius
        yield PitchLaw("vertical_liftoff"), cap, [_event(lambda t, y: y[0] - r0 - h_lo, 1.0)], \
            True, 1
        return
    if kind in ("linear_pitch_over", "exponential_decay"):
        key = "pitch_over_duration_s" if kind == "linear_pitch_over" else "decay_duration_s"
        # a law the stage's burnout cuts short is flown as the law of that shorter duration:
        # the collocation phase, whose duration it sets, then flies the same law
        dt = max(min(_design(spec, key), t_burnout - t), 1e-3)  # burnt out: an instant
        dth = lpo or _shared_lpo(mission)
        flown.params.update({"delta_theta_lpo": dth, "duration": dt})
        yield PitchLaw(kind, t, dt, {"delta_theta_lpo": dth}, spec.law_options()), \
            min(t + dt, cap), [], \
            False, 0
        return
    if kind == "gravity_turn" or kind == "coast":
        yield PitchLaw("gravity_turn", t), t_stop if kind == "coast" else cap, events, False, \
            len(events)
        return
    if kind == "bilinear_tangent":
        p0 = last_pitch + _design(spec, "delta_theta_btl_deg")
        params = {"xi": _design(spec, "xi"), "pitch_initial": p0,
                  "pitch_final": _design(spec, "pitch_final_deg")}
        flown.params.update(params)
        yield PitchLaw("bilinear_tangent", t, max(t_burnout - t, 1.0), params,
                       spec.law_options()), cap, events, False, len(events)
        return
    # free control: the seed's laws in sequence (module docstring)
    d = DESIGN_PARAMETERS
    if y[3] > math.radians(85.0):
        if y[2] < PITCH_OVER_SPEED:  # thrust vertically up to the pitch-over speed
            fast = _event(lambda t, y: y[2] - PITCH_OVER_SPEED, 1.0)
            yield PitchLaw("vertical_liftoff"), cap, [*events, fast], False, len(events)
            t = flown.t_end
        dth = lpo or _shared_lpo(mission)
        for law, dt in (("linear_pitch_over", d["pitch_over_duration_s"].default),
                        ("exponential_decay", d["decay_duration_s"].default)):
            opts = DECAY_DEFAULTS if law == "exponential_decay" else {}
            yield PitchLaw(law, t, dt, {"delta_theta_lpo": dth}, opts), min(t + dt, cap), \
                events, False, len(events)
            t = flown.t_end
    r0 = mission.planet.radius
    h_turn = FREE_CONTROL_TURN_ALTITUDE
    if flown.pieces:
        y = flown.pieces[-1].states[:, -1]
    if y[0] - r0 < h_turn:
        turn = _event(lambda t, y: y[0] - r0 - h_turn, 1.0)
        yield PitchLaw("gravity_turn", t), cap, [*events, turn], False, len(events)
        t = flown.t_end
    pitch0 = float(flown.pitch(t)[0]) if flown.pieces else float(y[3])
    # an upper stage (a free-control phase that starts in flight) ends nearly horizontal
    final = UPPER_STAGE_FINAL_PITCH if spec.stage != mission.plan.phases[0].stage else \
        d["pitch_final_deg"].default
    params = {"xi": d["xi"].default, "pitch_initial": pitch0 + math.radians(0.9),
              "pitch_final": math.radians(final)}
    yield PitchLaw("bilinear_tangent", t, max(t_burnout - t, 1.0), params,
                   {"amplitude_base": 100.0}), cap, events, False, len(events)


def _shared_lpo(mission) -> float:
    """The pitch-over angle of the plan's pitch-over phase (or the declared default)."""
    for p in mission.plan.phases:
        if p.kind == "linear_pitch_over":
            return _design(p, "delta_theta_lpo_deg")
    return DESIGN_PARAMETERS["delta_theta_lpo_deg"].default * DESIGN_PARAMETERS[
        "delta_theta_lpo_deg"].factor
