"""Conversions between the spherical rotating state and the inertial Cartesian state.

Spherical state (rotating planet): radius r, east longitude lon (rotating frame), geocentric
latitude lat, Earth-relative speed V, flight-path angle gam (above the local horizontal), heading
psi (clockwise from north). Cartesian state: inertial position p and inertial velocity v in the
planet-centred frame with z along the rotation axis and x through the prime meridian at t = 0, so
the inertial longitude of the vehicle is Lam = lon + w t.

Local basis at (Lam, lat): up U = (cos lat cos Lam, cos lat sin Lam, sin lat),
east E = (-sin Lam, cos Lam, 0), north N = (-sin lat cos Lam, -sin lat sin Lam, cos lat)::

    p = r U
    v = V (cos gam sin psi E + cos gam cos psi N + sin gam U) + w r cos(lat) E   (v_I = v_rel + w x r)

The inverse is singular at V = 0 (gam and psi undefined), at vertical flight (psi undefined) and
at the poles (lon undefined); its partials come from inverting the 6 x 6 jacobian of the forward
map, so they exist exactly where the inverse is regular. Longitude is returned in (-pi, pi].
"""

import numpy as np

_EYE3 = np.eye(3)


def atan2(y, x):
    """arctan2 that carries a complex-step perturbation (first order, exact for complex step)."""
    if np.iscomplexobj(y) or np.iscomplexobj(x):
        yr, xr = np.real(y), np.real(x)
        d = (xr * np.imag(y) - yr * np.imag(x)) / (xr * xr + yr * yr)
        return np.arctan2(yr, xr) + 1j * d
    return np.arctan2(y, x)


def local_basis(inertial_longitude, latitude):
    """Up, east and north unit vectors (each (..., 3)) in the inertial frame."""
    sL, cL = np.sin(inertial_longitude), np.cos(inertial_longitude)
    sl, cl = np.sin(latitude), np.cos(latitude)
    zero = 0.0 * sL
    up = np.stack([cl * cL, cl * sL, sl + zero], axis=-1)
    east = np.stack([-sL, cL, zero + 0.0 * sl], axis=-1)
    north = np.stack([-sl * cL, -sl * sL, cl + zero], axis=-1)
    return up, east, north


def altitude(inputs, derivs, radius_ref):
    """altitude = radius - radius_ref (spherical planet)."""
    r = inputs["radius"]
    out = {"altitude": r - radius_ref}
    if not derivs:
        return out, None
    return out, {("altitude", "radius"): np.ones_like(r)}


def inertial_enu(r, lat, v, gam, psi, rotation_rate):
    """East, north and up components of the inertial velocity v_I = v_rel + w x r of a
    spherical rotating state: (V cos(gam) sin(psi) + w r cos(lat), V cos(gam) cos(psi),
    V sin(gam))."""
    cg = np.cos(gam)
    return (v * cg * np.sin(psi) + rotation_rate * r * np.cos(lat), v * cg * np.cos(psi),
            v * np.sin(gam))


def spherical_to_cartesian(inputs, derivs, rotation_rate):
    """Inertial position and velocity from the spherical rotating state at ``time``."""
    t = inputs["time"]
    r = inputs["radius"]
    lon = inputs["longitude"]
    lat = inputs["latitude"]
    v = inputs["speed"]
    gam = inputs["flight_path_angle"]
    psi = inputs["heading"]
    w = rotation_rate

    lam = lon + w * t
    up, east, north = local_basis(lam, lat)
    sg, cg = np.sin(gam), np.cos(gam)
    sp, cp = np.sin(psi), np.cos(psi)
    sl, cl = np.sin(lat), np.cos(lat)
    v_e, v_n, v_u = inertial_enu(r, lat, v, gam, psi, w)
    col = (lambda a: a[..., None])  # scalar per node against (nn, 3) vectors
    pos = col(r) * up
    vel = col(v_e) * east + col(v_n) * north + col(v_u) * up
    out = {"position": pos, "velocity": vel}
    if not derivs:
        return out, None

    dpos_dlam = col(r * cl) * east
    dvel_dlam = col(v_u * cl - v_n * sl) * east + col(v_e * sl) * north - col(v_e * cl) * up
    jac = {
        ("position", "time"): w * dpos_dlam,
        ("position", "radius"): up,
        ("position", "longitude"): dpos_dlam,
        ("position", "latitude"): col(r) * north,
        ("velocity", "time"): w * dvel_dlam,
        ("velocity", "radius"): col(w * cl) * east,
        ("velocity", "longitude"): dvel_dlam,
        ("velocity", "latitude"): (col(-w * r * sl) * east + col(v_u) * north - col(v_n) * up),
        ("velocity", "speed"): col(cg * sp) * east + col(cg * cp) * north + col(sg) * up,
        ("velocity", "flight_path_angle"): col(v) * (col(-sg * sp) * east - col(sg * cp) * north
                                                     + col(cg) * up),
        ("velocity", "heading"): col(v * cg) * (col(cp) * east - col(sp) * north),
    }
    return out, jac


SPHERICAL_STATES = ("radius", "longitude", "latitude", "speed", "flight_path_angle", "heading")
"""The spherical rotating state, in the order of the conversions."""


def cartesian_to_spherical(inputs, derivs, rotation_rate):
    """Spherical rotating state from the inertial position and velocity at ``time``.

    Inverse of ``spherical_to_cartesian``; regular only for V > 0, non-vertical flight and
    off the poles (see the module docstring).
    """
    t = inputs["time"]
    p = inputs["position"]
    vel = inputs["velocity"]
    w = rotation_rate

    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    cwt, swt = np.cos(w * t), np.sin(w * t)
    # Position in the rotating frame: the longitude comes out in (-pi, pi].
    xr = cwt * x + swt * y
    yr = -swt * x + cwt * y
    rho2 = x * x + y * y
    rho = np.sqrt(rho2)
    r = np.sqrt(rho2 + z * z)
    lon = atan2(yr, xr)
    lat = atan2(z, rho)
    # Earth-relative velocity v - w z x p, projected on the local basis.
    v_rel = vel - w * np.stack([-y, x, 0.0 * z], axis=-1)
    up, east, north = local_basis(atan2(y, x), lat)  # inertial longitude: no time dependence
    v_u = np.sum(v_rel * up, axis=-1)
    v_e = np.sum(v_rel * east, axis=-1)
    v_n = np.sum(v_rel * north, axis=-1)
    v_h = np.sqrt(v_e * v_e + v_n * v_n)
    out = {
        "radius": r,
        "longitude": lon,
        "latitude": lat,
        "speed": np.sqrt(v_h * v_h + v_u * v_u),
        "flight_path_angle": atan2(v_u, v_h),
        "heading": atan2(v_e, v_n),
    }
    if not derivs:
        return out, None

    # Position-only outputs in closed form (exact zeros where they do not depend on v or t).
    zero3 = 0.0 * p
    jac = {
        ("radius", "position"): p / r[..., None],
        ("longitude", "position"): np.stack([-y / rho2, x / rho2, 0.0 * z], axis=-1),
        ("longitude", "time"): -w + 0.0 * r,
        ("latitude", "position"): np.stack([-z * x / (r * r * rho), -z * y / (r * r * rho),
                                            rho / (r * r)], axis=-1),
    }
    # Velocity angles and speed: implicit-function theorem, d(spherical)/d(p, v) = J^-1 with J
    # the forward jacobian; they do not depend on time (the local basis follows p).
    fwd_in = {"time": t, **{k: out[k] for k in SPHERICAL_STATES}}
    _, fj = spherical_to_cartesian(fwd_in, True, rotation_rate)
    jmat = np.concatenate([
        np.concatenate([fj[("position", k)][..., None] if ("position", k) in fj
                        else zero3[..., None] for k in SPHERICAL_STATES], axis=-1),
        np.concatenate([fj[("velocity", k)][..., None] for k in SPHERICAL_STATES], axis=-1),
    ], axis=-2)
    jinv = np.linalg.inv(jmat)
    for i, k in enumerate(SPHERICAL_STATES[3:], start=3):
        jac[(k, "position")] = jinv[..., i, :3]
        jac[(k, "velocity")] = jinv[..., i, 3:]
    return out, jac


_PLANAR = ("time", "radius", "longitude", "speed", "flight_path_angle")


def planar_to_cartesian(inputs, derivs, rotation_rate):
    """Inertial position and velocity of the 2D (equatorial, eastward) state.

    The special case lat = 0, heading = 90 deg of ``spherical_to_cartesian``.
    """
    r = inputs["radius"]
    full = dict(inputs)
    full["latitude"] = 0.0 * r
    full["heading"] = 0.0 * r + 0.5 * np.pi
    out, jac = spherical_to_cartesian(full, derivs, rotation_rate)
    if not derivs:
        return out, None
    return out, {(o, i): d for (o, i), d in jac.items() if i in _PLANAR}


AT_REST_SPEED = 1.0e-3
"""Below this relative speed [m/s] the flight-path angle and heading of a Cartesian state are
undefined (on the pad): reported as vertical and as the heading of the first node above it."""


def spherical_of_nodes(t, position, velocity, rotation_rate) -> dict:
    """The spherical rotating states (``cartesian_to_spherical``) of Cartesian nodes, for
    reports and plots: times (n,), positions and velocities (n, 3); at rest the flight path is
    vertical and the heading the first moving node's (``AT_REST_SPEED``)."""
    out, _ = cartesian_to_spherical(
        {"time": np.asarray(t, dtype=float),
         "position": np.reshape(np.asarray(position, dtype=float), (-1, 3)),
         "velocity": np.reshape(np.asarray(velocity, dtype=float), (-1, 3))}, False,
        rotation_rate)
    rest = out["speed"] < AT_REST_SPEED
    if np.any(rest):
        out["flight_path_angle"] = np.where(rest, 0.5 * np.pi, out["flight_path_angle"])
        moving = np.flatnonzero(~rest)
        heading = out["heading"][moving[0]] if moving.size else 0.5 * np.pi
        out["heading"] = np.where(rest, heading, out["heading"])
    return out



def thrust_angles(position, direction, heading) -> dict:
    """Pitch (elevation above the local horizontal) and yaw offset (azimuth less the
    velocity's ``heading``, wrapped to (-pi, pi]) of inertial thrust directions (n, 3) at
    inertial positions (n, 3): the Cartesian control in the spherical phases' terms."""
    p = np.reshape(np.asarray(position, dtype=float), (-1, 3))
    u = np.reshape(np.asarray(direction, dtype=float), (-1, 3))
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    lat = np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1]))
    up, east, north = local_basis(np.arctan2(p[:, 1], p[:, 0]), lat)
    pitch = np.arcsin(np.clip(np.sum(u * up, axis=-1), -1.0, 1.0))
    azimuth = np.arctan2(np.sum(u * east, axis=-1), np.sum(u * north, axis=-1))
    offset = (azimuth - np.asarray(heading, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
    return {"pitch": pitch, "yaw_offset": offset}