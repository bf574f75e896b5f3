"""Guidance-law kernels: pitch and angle of attack per phase (seed section 6.1, eq 6.5-6.9).

Each law is a function of the local phase time ``t_phase`` (0 at the start of the phase), the
phase duration ``t_duration`` and static design parameters (seed eq 6.32); ``tau`` is
``t_phase / t_duration`` in [0, 1]. Every kernel returns ``pitch`` and ``angle_of_attack``
(= pitch - flight_path_angle).

Sign convention (deliberate deviation from the seed, whose eq 6.6 is printed with + and eq 6.7
with -): the pitch-over tilts the thrust axis downrange, *below* the velocity, so the angle of
attack is negative. With delta_theta_lpo > 0 the linear pitch-over ends at alpha =
-delta_theta_lpo and the exponential decay starts from exactly that value, so pitch is
continuous across the pitch-over -> decay boundary.

The kernels are called per node by the components and with shape-(1,) arrays by the shooting
propagator; constant partials are returned as Python floats (they broadcast) to keep them cheap.
"""

import numpy as np

HALF_PI = 0.5 * np.pi


def vertical_liftoff(inputs, derivs):
    """theta = 90 deg (seed eq 6.5); alpha = pi/2 - phi."""
    phi = inputs["flight_path_angle"]
    out = {"pitch": 0.0 * phi + HALF_PI, "angle_of_attack": HALF_PI - phi}
    if not derivs:
        return out, None
    return out, {("angle_of_attack", "flight_path_angle"): -1.0}


def linear_pitch_over(inputs, derivs):
    """theta = phi - dtheta_lpo * t / dt (seed eq 6.6 with the pitch-over sign, see module doc)."""
    t, dt = inputs["t_phase"], inputs["t_duration"]
    dth, phi = inputs["delta_theta_lpo"], inputs["flight_path_angle"]
    tau = t / dt
    alpha = -dth * tau
    out = {"pitch": phi + alpha, "angle_of_attack": alpha}
    if not derivs:
        return out, None
    d_t = -dth / dt
    d_dt = dth * tau / dt
    d_dth = -tau
    jac = {
        ("pitch", "flight_path_angle"): 1.0,
        ("pitch", "t_phase"): d_t,
        ("pitch", "t_duration"): d_dt,
        ("pitch", "delta_theta_lpo"): d_dth,
        ("angle_of_attack", "t_phase"): d_t,
        ("angle_of_attack", "t_duration"): d_dt,
        ("angle_of_attack", "delta_theta_lpo"): d_dth,
    }
    return out, jac


def exponential_decay(inputs, derivs, decay_rate=3.0, normalized=True):
    """Angle of attack decaying from -dtheta_lpo towards zero (seed eq 6.7).

    Seed law (``normalized=False``): alpha = -dtheta exp(-k tau), k = 3, which ends at
    -dtheta exp(-k) (4.98 % of dtheta for k = 3), so pitch jumps by that amount into the gravity
    turn. Normalized law (default): alpha = -dtheta (exp(-k tau) - exp(-k)) / (1 - exp(-k)),
    equal to -dtheta at tau = 0 and exactly 0 at tau = 1.
    """
    t, dt = inputs["t_phase"], inputs["t_duration"]
    dth, phi = inputs["delta_theta_lpo"], inputs["flight_path_angle"]
    tau = t / dt
    ex = np.exp(-decay_rate * tau)
    if normalized:
        e1 = np.exp(-decay_rate)
        f = (ex - e1) / (1.0 - e1)
        df = -decay_rate * ex / (1.0 - e1)
    else:
        f = ex
        df = -decay_rate * ex
    alpha = -dth * f
    out = {"pitch": phi + alpha, "angle_of_attack": alpha}
    if not derivs:
        return out, None
    d_tau = -dth * df
    d_t = d_tau / dt
    d_dt = -d_tau * tau / dt
    jac = {
        ("pitch", "flight_path_angle"): 1.0,
        ("pitch", "t_phase"): d_t,
        ("pitch", "t_duration"): d_dt,
        ("pitch", "delta_theta_lpo"): -f,
        ("angle_of_attack", "t_phase"): d_t,
        ("angle_of_attack", "t_duration"): d_dt,
        ("angle_of_attack", "delta_theta_lpo"): -f,
    }
    return out, jac


def gravity_turn(inputs, derivs):
    """theta = phi, alpha = 0 (seed eq 6.8)."""
    phi = inputs["flight_path_angle"]
    out = {"pitch": phi, "angle_of_attack": 0.0 * phi}
    if not derivs:
        return out, None
    return out, {("pitch", "flight_path_angle"): 1.0}


def bilinear_tangent(inputs, derivs, amplitude_base=100.0):
    """Bilinear tangent law (seed eq 6.9).

    tan theta = (A tan th0 + (tan thf - A tan th0) tau) / (A + (1 - A) tau), A = a^xi.

    The denominator A (1 - tau) + tau is positive on [0, 1] (A > 0), so theta =
    arctan(num / den) is the arctan2(num, den) branch and covers pitch in (-90, 90) deg; arctan
    is used because numpy's arctan2 rejects complex-step arguments. tan theta is a Moebius map
    of tau with d(tan theta)/dtau = A (tan thf - tan th0) / den^2, so theta is monotone from th0
    (tau = 0) to thf (tau = 1) for every xi.
    """
    t, dt = inputs["t_phase"], inputs["t_duration"]
    xi, phi = inputs["xi"], inputs["flight_path_angle"]
    th0, thf = inputs["pitch_initial"], inputs["pitch_final"]
    tau = t / dt
    amp = np.exp(xi * np.log(amplitude_base))
    tan0, tanf = np.tan(th0), np.tan(thf)
    num = amp * tan0 + (tanf - amp * tan0) * tau
    den = amp + (1.0 - amp) * tau
    theta = np.arctan(num / den)
    out = {"pitch": theta, "angle_of_attack": theta - phi}
    if not derivs:
        return out, None
    # d arctan(num/den) = (den dnum - num dden) / (num^2 + den^2)
    inv = 1.0 / (num * num + den * den)
    d_tau = amp * (tanf - tan0) * inv
    d_amp = tau * (1.0 - tau) * (tan0 - tanf) * inv
    d_xi = d_amp * amp * np.log(amplitude_base)
    d_th0 = den * amp * (1.0 - tau) * (1.0 + tan0 * tan0) * inv
    d_thf = den * tau * (1.0 + tanf * tanf) * inv
    d_t = d_tau / dt
    d_dt = -d_tau * tau / dt
    jac = {}
    for name in ("pitch", "angle_of_attack"):
        jac[name, "t_phase"] = d_t
        jac[name, "t_duration"] = d_dt
        jac[name, "xi"] = d_xi
        jac[name, "pitch_initial"] = d_th0
        jac[name, "pitch_final"] = d_thf
    jac["angle_of_attack", "flight_path_angle"] = -1.0
    return out, jac


def bilinear_tangent_initial_pitch(inputs, derivs):
    """theta_btl0 = theta at the end of the gravity turn + dtheta_btl (seed section 6.1.5)."""
    out = {"pitch_initial": inputs["pitch_gravity_turn_end"] + inputs["delta_theta_btl"]}
    if not derivs:
        return out, None
    return out, {("pitch_initial", "pitch_gravity_turn_end"): 1.0,
                 ("pitch_initial", "delta_theta_btl"): 1.0}
