"""Gravity kernels: point mass (seed eq 6.10) and J2 oblateness.

Frames: spherical quantities use geocentric latitude; the Cartesian form uses the planet-centred
inertial frame with z along the rotation axis. ``gravity`` is the magnitude of the downward
radial acceleration (the seed's g, positive); ``gravity_north`` is the signed northward
component of the gravitational acceleration (J2 pulls towards the equator, so it is negative in
the northern hemisphere).

J2 potential: U = mu/r [1 - J2 (R/r)^2 P2(sin lat)], P2(s) = (3 s^2 - 1)/2, acceleration = grad U
(Vallado, Fundamentals of Astrodynamics, sec. 8.6).
"""

import numpy as np


def point_mass(inputs, derivs, mu):
    """g = mu / r^2 (seed eq 6.10)."""
    r = inputs["radius"]
    g = mu / r**2
    out = {"gravity": g}
    if not derivs:
        return out, None
    return out, {("gravity", "radius"): -2.0 * g / r}


def j2_spherical(inputs, derivs, mu, radius_ref, j2):
    """Radial and northward J2 gravity at (radius, latitude).

    g_r = mu/r^2 [1 - 1.5 J2 (R/r)^2 (3 sin^2 lat - 1)]   (downward positive)
    g_n = -3 mu/r^2 J2 (R/r)^2 sin lat cos lat
    """
    r = inputs["radius"]
    lat = inputs["latitude"]
    s, c = np.sin(lat), np.cos(lat)
    k = j2 * radius_ref**2
    g0 = mu / r**2
    f = 1.0 - 1.5 * k / r**2 * (3.0 * s**2 - 1.0)
    gr = g0 * f
    gn = -3.0 * g0 * k / r**2 * s * c
    out = {"gravity": gr, "gravity_north": gn}
    if not derivs:
        return out, None
    jac = {
        # d/dr of mu/r^2 - 1.5 mu k (3s^2-1)/r^4
        ("gravity", "radius"): -2.0 * g0 / r + 6.0 * g0 * k / r**3 * (3.0 * s**2 - 1.0),
        ("gravity", "latitude"): -1.5 * g0 * k / r**2 * 6.0 * s * c,
        ("gravity_north", "radius"): -4.0 * gn / r,
        ("gravity_north", "latitude"): -3.0 * g0 * k / r**2 * (c**2 - s**2),
    }
    return out, jac


def cartesian(inputs, derivs, mu, radius_ref, j2):
    """Inertial gravitational acceleration vector at position (x, y, z), point mass + J2.

    a = -mu r_vec / r^3 - 1.5 J2 mu R^2 / r^5 [x (1 - 5 z^2/r^2), y (1 - 5 z^2/r^2),
    z (3 - 5 z^2/r^2)]; j2 = 0 gives the point-mass field.
    """
    p = inputs["position"]
    r2 = np.sum(p * p, axis=-1, keepdims=True)
    r = np.sqrt(r2)
    z = p[..., 2:3]
    k = 1.5 * j2 * mu * radius_ref**2
    w = 5.0 * z**2 / r2
    fac = np.concatenate([1.0 - w, 1.0 - w, 3.0 - w], axis=-1)
    acc = -mu * p / r**3 - k / r**5 * p * fac
    out = {"gravity_acceleration": acc}
    if not derivs:
        return out, None
    eye = np.eye(3)
    # Point mass: d(-mu p / r^3)/dp = -mu (I / r^3 - 3 p p^T / r^5)
    outer = p[..., :, None] * p[..., None, :]
    d_pm = -mu * (eye / r[..., None] ** 3 - 3.0 * outer / r[..., None] ** 5)
    # J2 term: a_i = -k p_i fac_i / r^5, fac_i = c_i - w, w = 5 z^2 / r^2
    dw = (-2.0 * w / r2) * p  # dw/dp_j, from r^2
    dw = dw + np.concatenate([0 * z, 0 * z, 10.0 * z / r2], axis=-1)
    dinv_r5 = -5.0 * p / r**7  # d(r^-5)/dp_j
    d_j2 = -k * (
        (fac / r**5)[..., :, None] * eye
        + (p * fac)[..., :, None] * dinv_r5[..., None, :]
        - (p / r**5)[..., :, None] * dw[..., None, :]
    )
    return out, {("gravity_acceleration", "position"): d_pm + d_j2}
