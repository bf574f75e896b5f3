"""Verification of a solved mission by explicit integration, phase by phase, on the kernels.

Each ascent phase is re-integrated with ``solve_ivp`` (DOP853) from its collocated initial
state, with its collocated steering: the guidance law with the optimized parameters and
duration, or the free controls interpolated in time (cubic splines through the node values),
and the vehicle quantities the model has. The right-hand sides are the kernel ones of
``shooting.rhs`` (no OpenMDAO ``run_model`` per call: Dymos ``simulate()`` cost 20 s of a 26 s
seed solve this way), the same equations the components wrap. Mismatches at each phase end are
relative to the state's change over the ascent (radius: the target altitude; speed: the
insertion speed; flight-path angle: 90 deg; mass: the propellant burned; longitude: its
change from the site over the flight; latitude: its change from the site, at least 1e-3 rad;
heading: 90 deg), so a state near zero is not divided by zero.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import make_interp_spline

from launchtraj.odes.wiring import FULL_STATES, STATES
from launchtraj.phases.common import VEHICLE_PARAMETERS
from launchtraj.physics import frames, orbit
from launchtraj.shooting.flight import VERTICAL, Form, stage_rhs
from launchtraj.shooting.rhs import PitchLaw
from launchtraj.trajectory.builder import phase_parameter
from launchtraj.trajectory.frame_links import phase_spherical


def planar_orbit(final: dict, planet) -> dict:
    """Osculating orbit of a final 2D state (``physics.orbit.planar``): perigee and apogee
    altitude [m], eccentricity, semi-major axis [m]."""
    state = {k: np.array([final[k]]) for k in ("radius", "speed", "flight_path_angle")}
    elements, _ = orbit.planar(state, False, planet.mu, planet.radius, planet.rotation_rate)
    return {k: float(elements[k][0]) for k in ("perigee_altitude", "apogee_altitude",
                                               "eccentricity", "semi_major_axis")}


def spherical_orbit(final: dict, planet, time: float) -> dict:
    """Osculating orbit of a final 3D state at ``time`` (``physics.frames`` to the inertial
    Cartesian state, v_I = v_rel + w x r, then ``physics.orbit.cartesian``): perigee and
    apogee altitude [m], eccentricity, semi-major axis [m], inclination, RAAN and argument of
    perigee [deg] (RAAN from the x axis through the prime meridian at t = 0)."""
    state = {k: np.array([final[k]]) for k in ("radius", "longitude", "latitude", "speed",
                                               "flight_path_angle", "heading")}
    state["time"] = np.array([time])
    cart, _ = frames.spherical_to_cartesian(state, False, planet.rotation_rate)
    el, _ = orbit.cartesian(cart, False, planet.mu, planet.radius)
    out = {k: float(el[k][0]) for k in ("perigee_altitude", "apogee_altitude", "eccentricity",
                                        "semi_major_axis")}
    for k in ("inclination", "raan", "argument_of_perigee"):
        out[f"{k}_deg"] = float(np.degrees(el[k][0]))
    return out


def _series(prob, path):
    return np.ravel(prob.get_val(path))


def _spline(t, values):
    tu, idx = np.unique(t, return_index=True)
    k = min(3, tu.size - 1)
    return make_interp_spline(tu, values[idx], k=k)


def _steering(prob, spec, ts, t0, duration):
    """(pitch(t, fpa), throttle(t) or None, yaw(t) or None) of a phase as collocated."""
    name = spec.name
    if spec.kind == "free_control":
        t = _series(prob, f"{ts}.time")
        pitch = _spline(t, _series(prob, f"{ts}.pitch"))
        throttle = yaw = None
        if spec.throttle == "free":
            throttle = _spline(t, _series(prob, f"{ts}.throttle"))
        if spec.yaw == "free":
            yaw = _spline(t, _series(prob, f"{ts}.yaw_offset"))
        return (lambda tt, phi: np.atleast_1d(pitch(tt)) + 0.0 * phi), throttle, yaw
    law = "gravity_turn" if spec.kind == "coast" else spec.kind
    params = {}
    if law in ("linear_pitch_over", "exponential_decay"):
        params["delta_theta_lpo"] = float(_series(prob, "traj.parameter_vals:delta_theta_lpo")[0])
    if law == "bilinear_tangent":
        for p in ("xi", "pitch_initial", "pitch_final"):
            params[p] = float(_series(prob, f"traj.{name}.parameter_vals:{p}")[0])
    timed = law in ("linear_pitch_over", "exponential_decay", "bilinear_tangent")
    pl = PitchLaw(law, t0, duration if timed else None, params, spec.law_options())
    return pl.pitch, None, None


def verify_flight(prob, mission, rtol: float = 1e-10) -> dict:
    """Re-integrate every ascent phase (module docstring). Returns ``worst`` (largest relative
    mismatch at any phase end), ``per_phase`` ({phase: {state: relative mismatch}}),
    ``final`` (the last phase's), ``histories`` ({phase: (t, full states (n_states, n))},
    ``odes.wiring.FULL_STATES`` rows), ``nfev``."""
    names = mission.plan.names
    target = mission.target
    last = f"traj.{names[-1]}.timeseries"
    m0 = float(_series(prob, f"traj.{names[0]}.timeseries.mass")[0])
    m_f = float(_series(prob, f"{last}.mass")[-1])
    end = phase_spherical(prob, mission, len(names) - 1)
    lon_f = float(end["longitude"][-1])
    ins = target.insertion(mission.planet)
    lon_0 = np.deg2rad(mission.launch_site.longitude_deg) if mission.plan.dimensions == 3 \
        else 0.0
    scale = {"radius": target.apogee_altitude, "speed": ins["speed"],
             "flight_path_angle": 0.5 * np.pi, "heading": 0.5 * np.pi,
             "mass": max(m0 - m_f, 1.0), "longitude": max(abs(lon_f - lon_0), 1e-6)}
    if mission.plan.dimensions == 3:
        lat = end["latitude"]
        scale["latitude"] = max(abs(lat[-1] - np.deg2rad(mission.launch_site.latitude_deg)),
                                1e-3)
    full = FULL_STATES[mission.plan.dimensions]
    site = {"longitude": np.deg2rad(mission.launch_site.longitude_deg)
            if mission.plan.dimensions == 3 else 0.0,
            "latitude": np.deg2rad(mission.launch_site.latitude_deg)}
    per_phase, histories, nfev = {}, {}, 0
    for i, spec in enumerate(mission.plan.phases):
        ts = f"traj.{spec.name}.timeseries"
        values = {q: float(_series(prob, "traj.parameter_vals:"
                                   f"{phase_parameter(mission, i, q)}")[0])
                  for q in VEHICLE_PARAMETERS}
        rhs = stage_rhs(mission, values, spec.kind == "coast")
        if spec.frame == "cartesian":
            t_int, states, per_phase[spec.name], n = _cartesian(prob, mission, i, rhs, rtol,
                                                                scale)
            histories[spec.name] = (t_int, states)
            nfev += n
            continue
        t = _series(prob, f"{ts}.time")
        t0, t1 = float(t[0]), float(t[-1])
        ode = mission.plan.ode(i)
        names_here = STATES[ode]
        y0 = np.array([_series(prob, f"{ts}.{s}")[0] for s in names_here])
        y_end = {s: float(_series(prob, f"{ts}.{s}")[-1]) for s in names_here}
        held = {}
        if ode == "vertical_rise":
            fun = rhs.vertical
            held = {n: site[n] for n in ("longitude", "latitude") if n in full}
            held["flight_path_angle"] = VERTICAL
        else:
            pitch, throttle, yaw = _steering(prob, spec, ts, t0, t1 - t0)
            heading = None
            if ode == "ascent_3d_hold":
                heading = float(_series(prob, "traj.parameter_vals:launch_azimuth")[0])
            fun = rhs.steered(ode, pitch, throttle, heading=heading, yaw=yaw)
        if "heading" in full and "heading" not in names_here:
            held["heading"] = float(_series(prob, "traj.parameter_vals:launch_azimuth")[0])
        res = solve_ivp(fun, (t0, t1), y0, method="DOP853", rtol=rtol, atol=1e-9,
                        dense_output=False)
        nfev += res.nfev
        histories[spec.name] = (res.t, Form(full, ode, held).full(res.y))
        per_phase[spec.name] = {s: abs(float(res.y[k, -1]) - y_end[s]) / scale[s]
                                for k, s in enumerate(names_here)}
    worst = max(max(v.values()) for v in per_phase.values())
    return {"worst": worst, "per_phase": per_phase, "final": per_phase[names[-1]],
            "histories": histories, "nfev": nfev}


def _cartesian(prob, mission, i, rhs, rtol, scale):
    """Re-integrate Cartesian phase ``i`` on the kernels with its collocated thrust vector
    (and throttle); the mismatch of its end's spherical view against the collocated one's.
    Returns (t, full spherical states, {state: relative mismatch}, nfev)."""
    spec = mission.plan.phases[i]
    ts = f"traj.{spec.name}.timeseries"
    t = _series(prob, f"{ts}.time")
    pos, vel = (np.reshape(prob.get_val(f"{ts}.{v}"), (-1, 3)) for v in ("position", "velocity"))
    mass = _series(prob, f"{ts}.mass")
    direction = _spline(t, np.reshape(prob.get_val(f"{ts}.thrust_vector"), (-1, 3)))
    throttle = _spline(t, _series(prob, f"{ts}.throttle")) if spec.throttle == "free" else None
    y0 = np.concatenate([pos[0], vel[0], mass[:1]])
    res = solve_ivp(rhs.cartesian(direction, throttle), (float(t[0]), float(t[-1])), y0,
                    method="DOP853", rtol=rtol, atol=1e-9)
    flown = frames.spherical_of_nodes(res.t, res.y[0:3].T, res.y[3:6].T,
                                      mission.planet.rotation_rate)
    flown["mass"] = res.y[6]
    colloc = phase_spherical(prob, mission, i)
    full = FULL_STATES[3]
    mismatch = {s: abs(float(flown[s][-1]) - float(colloc[s][-1])) / scale[s] for s in full}
    return res.t, np.array([flown[s] for s in full]), mismatch, res.nfev
