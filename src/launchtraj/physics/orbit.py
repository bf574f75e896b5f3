"""Orbital elements of the osculating Keplerian orbit (point-mass planet, mu).

One set of relations: ``conic`` gives the in-plane elements from invariants of the inertial
state, radius r, squared inertial speed v^2, radial velocity v_r and angular momentum h
(Vallado, Fundamentals of Astrodynamics, sec. 2.2 and algorithm 9):

    eps = v^2/2 - mu/r,   a = -mu/(2 eps),
    e_vec = (h^2/(mu r) - 1) e_r - (v_r h/mu) e_t  (in-plane radial/transverse components),
    e^2 = |e_vec|^2,   p = h^2/mu,   r_p = p/(1 + e),   r_a = p/(1 - e).

e^2 is the squared norm of the eccentricity vector rather than 1 + 2 eps h^2/mu^2: the latter
cancels to ~1e-16 at a circular orbit and its square root would give e ~ 1e-8; the vector form
gives e ~ 1e-16. r_p = p/(1 + e) stays regular through eps = 0 (parabola).

``cartesian`` (inertial position/velocity, adds inclination, RAAN, argument of perigee) and
``planar`` (the 2D equatorial state of seed eq 6.1-6.4, speed relative to the rotating planet)
only compute (r, v^2, v_r, h) and chain through ``conic``. v^2 = v_r^2 + h^2/r^2 is passed
separately so a and eps do not carry rounding noise in structurally zero derivatives (e.g.
da/dphi on a non-rotating planet).

Singular derivatives (the values are fine, their gradients are not): e = sqrt(e^2) and hence
r_p, r_a at e = 0; inclination at i = 0 or 180 deg; RAAN at i = 0 or 180 deg; argument of
perigee at e = 0 or i = 0. The smooth quantities specific_energy, angular_momentum,
eccentricity_squared (and cos_inclination) are the ones to constrain near those points.
"""

import numpy as np

from launchtraj.physics.frames import atan2

TWO_PI = 2.0 * np.pi


def _angle_0_2pi(angle):
    """Shift an arctan2 angle from (-pi, pi] to [0, 2 pi) (a constant offset, no derivative)."""
    return angle + TWO_PI * (angle.real < 0.0)


def conic(r, v2, vr, h, mu, radius_ref, derivs):
    """In-plane elements from radius, squared speed, radial velocity and angular momentum.

    Returns ``(values, partials)``; partials maps ``(output, var)`` with var in
    ``('r', 'v2', 'vr', 'h')`` (v2 = vr^2 + h^2/r^2 is assumed, not enforced).
    """
    eps = 0.5 * v2 - mu / r
    a = -0.5 * mu / eps
    er = h * h / (mu * r) - 1.0
    et = -vr * h / mu
    e2 = er * er + et * et
    e = np.sqrt(e2)
    p = h * h / mu
    rp = p / (1.0 + e)
    ra = p / (1.0 - e)
    out = {
        "specific_energy": eps,
        "angular_momentum": h,
        "semi_major_axis": a,
        "eccentricity_squared": e2,
        "eccentricity": e,
        "perigee_altitude": rp - radius_ref,
        "apogee_altitude": ra - radius_ref,
    }
    if not derivs:
        return out, None
    # eps depends on (r, v2), e^2 on (r, vr, h), p on h only
    d_eps = {"r": mu / (r * r), "v2": 0.5}
    jac = {}
    for k, d in d_eps.items():
        jac["specific_energy", k] = d
        jac["semi_major_axis", k] = 0.5 * mu / (eps * eps) * d
    d_e2 = {"r": -2.0 * er * h * h / (mu * r * r), "vr": -2.0 * et * h / mu,
            "h": 4.0 * er * h / (mu * r) - 2.0 * et * vr / mu}
    for k, d in d_e2.items():
        de = d / (2.0 * e)
        dp = 2.0 * h / mu if k == "h" else 0.0
        jac["eccentricity_squared", k] = d
        jac["eccentricity", k] = de
        jac["perigee_altitude", k] = dp / (1.0 + e) - rp / (1.0 + e) * de
        jac["apogee_altitude", k] = dp / (1.0 - e) + ra / (1.0 - e) * de
    jac["angular_momentum", "h"] = 1.0
    return out, jac


def _chain(core_jac, d_core, wrt_names):
    """Chain (output, core var) partials with d core var / d input."""
    jac = {}
    for (name, k), d in core_jac.items():
        for wrt in wrt_names:
            dk = d_core[k].get(wrt)
            if dk is None:
                continue
            # scalar-per-node partial times a vector-input row: add the input axis
            term = d[..., None] * dk if 0 < np.ndim(d) < np.ndim(dk) else d * dk
            jac[name, wrt] = jac[name, wrt] + term if (name, wrt) in jac else term
    return jac


def _cross(u, w):
    return np.stack([u[..., 1] * w[..., 2] - u[..., 2] * w[..., 1],
                     u[..., 2] * w[..., 0] - u[..., 0] * w[..., 2],
                     u[..., 0] * w[..., 1] - u[..., 1] * w[..., 0]], axis=-1)


def _skew(u):
    """[u]_x with [u]_x w = u x w, shape (..., 3, 3)."""
    z = 0.0 * u[..., 0]
    return np.stack([np.stack([z, -u[..., 2], u[..., 1]], axis=-1),
                     np.stack([u[..., 2], z, -u[..., 0]], axis=-1),
                     np.stack([-u[..., 1], u[..., 0], z], axis=-1)], axis=-2)


def cartesian(inputs, derivs, mu, radius_ref):
    """Orbital elements from the inertial position (nn, 3) [m] and velocity (nn, 3) [m/s].

    Adds to ``conic``: inclination i = atan2(sqrt(hx^2 + hy^2), hz), cos_inclination = hz/h,
    raan = atan2(hx, -hy) (node vector n = z x h), argument of perigee = angle from n to the
    eccentricity vector in the direction of motion. RAAN and argument of perigee in [0, 2 pi).
    """
    pos, vel = inputs["position"], inputs["velocity"]
    r = np.sqrt(np.sum(pos * pos, axis=-1))
    s = np.sum(pos * vel, axis=-1)
    vr = s / r
    hv = _cross(pos, vel)
    hx, hy, hz = hv[..., 0], hv[..., 1], hv[..., 2]
    hxy2 = hx * hx + hy * hy
    hxy = np.sqrt(hxy2)
    h = np.sqrt(hxy2 + hz * hz)
    v2 = np.sum(vel * vel, axis=-1)
    out, core_jac = conic(r, v2, vr, h, mu, radius_ref, derivs)

    c = v2 - mu / r
    ev = (c[..., None] * pos - s[..., None] * vel) / mu
    ex, ey, ez = ev[..., 0], ev[..., 1], ev[..., 2]
    # argp = atan2(y, x): x = n.e, y = h_hat.(n x e) = Y / h, n = (-hy, hx, 0)
    x = hx * ey - hy * ex
    big_y = hxy2 * ez - hz * (hx * ex + hy * ey)
    y = big_y / h
    out["inclination"] = atan2(hxy, hz)
    out["cos_inclination"] = hz / h
    out["raan"] = _angle_0_2pi(atan2(hx, -hy))
    out["argument_of_perigee"] = _angle_0_2pi(atan2(y, x))
    if not derivs:
        return out, None

    hhat = hv / h[..., None]
    d_core = {
        "r": {"position": pos / r[..., None]},
        "v2": {"velocity": 2.0 * vel},
        "vr": {"position": vel / r[..., None] - (s / r**3)[..., None] * pos,
               "velocity": pos / r[..., None]},
        "h": {"position": _cross(vel, hhat), "velocity": _cross(hhat, pos)},
    }
    jac = _chain(core_jac, d_core, ("position", "velocity"))

    # d hvec / d pos = -[vel]_x, d hvec / d vel = [pos]_x; rows of (..., 3 h, 3 input)
    dh_dpos, dh_dvel = -_skew(vel), _skew(pos)

    def through_h(d_hvec):
        """Row vector d/dhvec (..., 3) -> (d/dpos, d/dvel)."""
        return (np.einsum("...i,...ij->...j", d_hvec, dh_dpos),
                np.einsum("...i,...ij->...j", d_hvec, dh_dvel))

    zero = 0.0 * hx
    h2 = h * h
    di_dh = np.stack([hz * hx / (hxy * h2), hz * hy / (hxy * h2), -hxy / h2], axis=-1)
    jac["inclination", "position"], jac["inclination", "velocity"] = through_h(di_dh)
    dci_dh = -hz[..., None] * hv / h[..., None] ** 3 + np.stack([zero, zero, 1.0 / h], axis=-1)
    jac["cos_inclination", "position"], jac["cos_inclination", "velocity"] = through_h(dci_dh)
    draan_dh = np.stack([-hy / hxy2, hx / hxy2, zero], axis=-1)
    jac["raan", "position"], jac["raan", "velocity"] = through_h(draan_dh)

    # argp: d = (x dy - y dx) / (x^2 + y^2), y = Y / h
    dx_dh = np.stack([ey, -ex, zero], axis=-1)
    dx_de = np.stack([-hy, hx, zero], axis=-1)
    dY_dh = np.stack([2.0 * hx * ez - hz * ex, 2.0 * hy * ez - hz * ey,
                      -(hx * ex + hy * ey)], axis=-1)
    dY_de = np.stack([-hz * hx, -hz * hy, hxy2], axis=-1)
    dy_dh = dY_dh / h[..., None] - (big_y / h**3)[..., None] * hv
    dy_de = dY_de / h[..., None]
    g = 1.0 / (x * x + y * y)
    dw_dh = (g * x)[..., None] * dy_dh - (g * y)[..., None] * dx_dh
    dw_de = (g * x)[..., None] * dy_de - (g * y)[..., None] * dx_de
    # e_vec = (c pos - s vel)/mu, c = v^2 - mu/r, s = pos.vel
    eye = np.eye(3)
    de_dpos = (c[..., None, None] * eye + (mu / r**3)[..., None, None]
               * pos[..., :, None] * pos[..., None, :]
               - vel[..., :, None] * vel[..., None, :]) / mu
    de_dvel = (2.0 * pos[..., :, None] * vel[..., None, :] - s[..., None, None] * eye
               - vel[..., :, None] * pos[..., None, :]) / mu
    wp, wv = through_h(dw_dh)
    jac["argument_of_perigee", "position"] = wp + np.einsum("...i,...ij->...j", dw_de, de_dpos)
    jac["argument_of_perigee", "velocity"] = wv + np.einsum("...i,...ij->...j", dw_de, de_dvel)
    return out, jac


def planar(inputs, derivs, mu, radius_ref, rotation_rate):
    """In-plane elements from the 2D equatorial state (seed eq 6.1-6.4).

    The speed and flight-path angle are relative to the planet rotating at ``rotation_rate``;
    the launch is eastward in the equatorial plane, so the inertial velocity has radial part
    v sin(phi) and horizontal part v cos(phi) + w r. angular_momentum h = r (v cos phi + w r)
    is the signed polar component (positive for prograde motion).
    """
    r, v, phi = inputs["radius"], inputs["speed"], inputs["flight_path_angle"]
    sp, cp = np.sin(phi), np.cos(phi)
    vr = v * sp
    vt = v * cp + rotation_rate * r
    h = r * vt
    # |v_inertial|^2 = v^2 + 2 v cos(phi) w r + (w r)^2, written so w = 0 gives exactly v^2
    wr = rotation_rate * r
    v2 = v * v + wr * (2.0 * v * cp + wr)
    out, core_jac = conic(r, v2, vr, h, mu, radius_ref, derivs)
    if not derivs:
        return out, None
    d_core = {
        "r": {"radius": 1.0},
        "v2": {"radius": 2.0 * rotation_rate * vt, "speed": 2.0 * (v + wr * cp)},
        "vr": {"speed": sp, "flight_path_angle": v * cp},
        "h": {"radius": v * cp + 2.0 * rotation_rate * r, "speed": r * cp,
              "flight_path_angle": -r * v * sp},
    }
    if rotation_rate != 0.0:
        # a and eps do not depend on phi on a non-rotating planet: no partial declared then
        d_core["v2"]["flight_path_angle"] = -2.0 * wr * v * sp
    return out, _chain(core_jac, d_core, ("radius", "speed", "flight_path_angle"))
