"""Inertial velocity of a spherical rotating state: speed, flight-path angle, inclination, azimuth.

State as in ``eom3d_spherical``: radius r, geocentric latitude lat, Earth-relative speed V,
flight-path angle gam and heading psi (clockwise from north); w the rotation rate. The inertial
velocity v_I = v_rel + w x r in the local east / north / up basis (as in
``frames.spherical_to_cartesian``)::

    v_E = V cos(gam) sin(psi) + w r cos(lat)
    v_N = V cos(gam) cos(psi)
    v_U = V sin(gam)

    inertial_speed             v_I   = sqrt(v_E^2 + v_N^2 + v_U^2)
    inertial_flight_path_angle gam_I = arcsin(v_U / v_I)
    cos_inclination            cos i = cos(lat) v_E / v_h,   v_h = sqrt(v_E^2 + v_N^2)
    inertial_heading           psi_I = atan2(v_E, v_N)

cos i = h_z / |h| with h = r x v_I = r (v_E N - v_N E): exact for any gam. The partials divide by
v_h: singular when the inertial velocity is vertical (v_h = 0), which needs w r cos(lat) = 0.
"""

import numpy as np

from launchtraj.physics.frames import atan2, inertial_enu

_INPUTS = ("radius", "latitude", "speed", "flight_path_angle", "heading")


def inertial_velocity(inputs, derivs, rotation_rate):
    """Inertial speed, flight-path angle, cos(inclination) and azimuth (module docstring)."""
    r = inputs["radius"]
    lat = inputs["latitude"]
    v = inputs["speed"]
    gam = inputs["flight_path_angle"]
    psi = inputs["heading"]
    w = rotation_rate

    sg, cg = np.sin(gam), np.cos(gam)
    sp, cp = np.sin(psi), np.cos(psi)
    sl, cl = np.sin(lat), np.cos(lat)
    v_e, v_n, v_u = inertial_enu(r, lat, v, gam, psi, w)
    vh2 = v_e * v_e + v_n * v_n
    vh = np.sqrt(vh2)
    vi2 = vh2 + v_u * v_u
    vi = np.sqrt(vi2)
    cos_i = cl * v_e / vh
    out = {
        "inertial_speed": vi,
        "inertial_flight_path_angle": np.arcsin(v_u / vi),
        "cos_inclination": cos_i,
        "inertial_heading": atan2(v_e, v_n),
    }
    if not derivs:
        return out, None

    # d(v_E, v_N, v_U)/d(input); 0.0 where structurally zero.
    zero = 0.0 * v
    dvel = {
        "radius": (w * cl + zero, zero, zero),
        "latitude": (-w * r * sl, zero, zero),
        "speed": (cg * sp, cg * cp, sg),
        "flight_path_angle": (-v * sg * sp, -v * sg * cp, v * cg),
        "heading": (v * cg * cp, -v * cg * sp, zero),
    }
    jac = {}
    for wrt in _INPUTS:
        de, dn, du = dvel[wrt]
        dh = v_e * de + v_n * dn  # v_h dv_h
        rot = v_n * de - v_e * dn  # v_h^2 dpsi_I
        jac["inertial_speed", wrt] = (dh + v_u * du) / vi
        # d arcsin(v_U / v_I) = (v_h^2 dv_U - v_U v_h dv_h) / (v_I^2 v_h)
        jac["inertial_flight_path_angle", wrt] = (vh2 * du - v_u * dh) / (vi2 * vh)
        # d(v_E / v_h) = v_N (v_N dv_E - v_E dv_N) / v_h^3
        jac["cos_inclination", wrt] = cl * v_n * rot / (vh2 * vh)
        jac["inertial_heading", wrt] = rot / vh2
    jac["cos_inclination", "latitude"] = jac["cos_inclination", "latitude"] - sl * v_e / vh
    return out, jac
