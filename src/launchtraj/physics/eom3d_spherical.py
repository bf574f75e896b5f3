"""Spherical 3-DOF equations of motion over a rotating planet, with wind-frame force components.

States: radius r, longitude lon (east, rotating frame), geocentric latitude lat, Earth-relative
speed V, flight-path angle gam and heading psi (clockwise from north). The mass rate comes from
the propulsion model. The applied non-gravitational force (thrust + aerodynamics) enters through
its components in the wind frame of the relative velocity:

- ``force_along``: along the relative velocity;
- ``force_normal``: perpendicular to it in the local vertical plane, towards increasing gam;
- ``force_lateral``: horizontal, perpendicular to it, towards increasing psi (to the right),

so the EOM does not depend on how the vehicle is steered (see ``steering``). Gravity has a
downward radial magnitude g and a signed northward component g_n (J2; 0 for a point mass).

Equations (the 3-DOF point-mass equations of Vinh, Busemann and Culp, "Hypersonic and Planetary
Entry Flight Mechanics", 1980, and Vinh, "Optimal Trajectories in Atmospheric Flight", 1981,
rewritten for the heading measured clockwise from north and with the J2 northward gravity added;
w the rotation rate, a_* = force_* / m; checked against the inertial Cartesian form in the
tests)::

    r'   = V sin(gam)
    lon' = V cos(gam) sin(psi) / (r cos(lat))
    lat' = V cos(gam) cos(psi) / r
    V'   = a_along - g sin(gam) + g_n cos(gam) cos(psi)
           + w^2 r cos(lat) (sin(gam) cos(lat) - cos(gam) sin(lat) cos(psi))
    V gam' = a_normal - g cos(gam) - g_n sin(gam) cos(psi) + V^2 cos(gam) / r
             + 2 w V cos(lat) sin(psi)
             + w^2 r cos(lat) (cos(gam) cos(lat) + sin(gam) sin(lat) cos(psi))
    V cos(gam) psi' = a_lateral - g_n sin(psi) + V^2 cos(gam)^2 sin(psi) tan(lat) / r
                      - 2 w V (sin(gam) cos(psi) cos(lat) - cos(gam) sin(lat))
                      + w^2 r sin(psi) sin(lat) cos(lat)

At lat = 0, psi = 90 deg they reduce to the seed's eq 6.1-6.4. Singular at V = 0 (gam', psi'),
at vertical flight cos(gam) = 0 (psi') and at the poles (lon', psi').

The non-thrust part of the heading equation is ``lateral_balance``: V cos(gam) psi' = a_lateral
+ b, used by ``rates`` and by the heading-hold steering (``steering.heading_hold``), which sets
a_lateral = -b.
"""

import numpy as np


def lateral_balance(inputs, derivs, rotation_rate):
    """b of the heading equation V cos(gam) psi' = a_lateral + b (module docstring)::

        b = - g_n sin(psi) + V^2 cos(gam)^2 sin(psi) tan(lat) / r
            - 2 w V (sin(gam) cos(psi) cos(lat) - cos(gam) sin(lat))
            + w^2 r sin(psi) sin(lat) cos(lat)

    Regular at vertical flight (only psi' itself divides by cos(gam)); singular at the poles.
    Output ``lateral_balance`` [m/s^2].
    """
    r = inputs["radius"]
    lat = inputs["latitude"]
    v = inputs["speed"]
    gam = inputs["flight_path_angle"]
    psi = inputs["heading"]
    gn = inputs["gravity_north"]
    w = rotation_rate
    w2 = w * w

    sg, cg = np.sin(gam), np.cos(gam)
    sp, cp = np.sin(psi), np.cos(psi)
    sl, cl = np.sin(lat), np.cos(lat)
    tl = sl / cl
    # transport (V^2/r), Coriolis (2 w V) and centripetal (w^2 r) terms
    tra = v * v * cg * cg * sp * tl / r
    cor = -2.0 * w * v * (sg * cp * cl - cg * sl)
    cen = w2 * r * sp * sl * cl
    out = {"lateral_balance": -gn * sp + tra + cor + cen}
    if not derivs:
        return out, None
    jac = {
        ("lateral_balance", "radius"): -tra / r + w2 * sp * sl * cl,
        ("lateral_balance", "latitude"): (v * v * cg * cg * sp / (r * cl * cl)
                                          + 2.0 * w * v * (sg * cp * sl + cg * cl)
                                          + w2 * r * sp * (cl * cl - sl * sl)),
        ("lateral_balance", "speed"): (2.0 * v * cg * cg * sp * tl / r
                                       - 2.0 * w * (sg * cp * cl - cg * sl)),
        ("lateral_balance", "flight_path_angle"): (-2.0 * v * v * cg * sg * sp * tl / r
                                                   - 2.0 * w * v * (cg * cp * cl + sg * sl)),
        ("lateral_balance", "heading"): (-gn * cp + v * v * cg * cg * cp * tl / r
                                         + 2.0 * w * v * sg * sp * cl + w2 * r * cp * sl * cl),
        ("lateral_balance", "gravity_north"): -sp,
    }
    return out, jac


def rates(inputs, derivs, rotation_rate):
    """State rates of the spherical 3-DOF EOM; ``rotation_rate`` is w [rad/s]."""
    r = inputs["radius"]
    lat = inputs["latitude"]
    v = inputs["speed"]
    gam = inputs["flight_path_angle"]
    psi = inputs["heading"]
    m = inputs["mass"]
    f_a = inputs["force_along"]
    f_n = inputs["force_normal"]
    f_l = inputs["force_lateral"]
    g = inputs["gravity"]
    gn = inputs["gravity_north"]
    w = rotation_rate
    w2 = w * w

    sg, cg = np.sin(gam), np.cos(gam)
    sp, cp = np.sin(psi), np.cos(psi)
    sl, cl = np.sin(lat), np.cos(lat)
    tl = sl / cl

    # Centripetal acceleration of the rotating frame projected on along / normal.
    cen_a = w2 * r * cl * (sg * cl - cg * sl * cp)
    cen_n = w2 * r * cl * (cg * cl + sg * sl * cp)
    # Terms of gam' that scale with 1/V (specific forces, gravity, centripetal).
    p_n = f_n / m - g * cg - gn * sg * cp + cen_n
    vcg = v * cg
    # Heading: V cos(gam) psi' = a_lateral + b (lateral_balance, the one form of b).
    bal, bal_jac = lateral_balance(inputs, derivs, w)
    heading_rate = (f_l / m + bal["lateral_balance"]) / vcg

    lon_rate = vcg * sp / (r * cl)
    lat_rate = vcg * cp / r
    out = {
        "radius_rate": v * sg,
        "longitude_rate": lon_rate,
        "latitude_rate": lat_rate,
        "speed_rate": f_a / m - g * sg + gn * cg * cp + cen_a,
        "flight_path_angle_rate": p_n / v + vcg / r + 2.0 * w * cl * sp,
        "heading_rate": heading_rate,
    }
    if not derivs:
        return out, None

    c2l = cl * cl - sl * sl
    jac = {
        ("radius_rate", "speed"): sg,
        ("radius_rate", "flight_path_angle"): v * cg,
        ("longitude_rate", "radius"): -lon_rate / r,
        ("longitude_rate", "latitude"): lon_rate * tl,
        ("longitude_rate", "speed"): cg * sp / (r * cl),
        ("longitude_rate", "flight_path_angle"): -v * sg * sp / (r * cl),
        ("longitude_rate", "heading"): vcg * cp / (r * cl),
        ("latitude_rate", "radius"): -lat_rate / r,
        ("latitude_rate", "speed"): cg * cp / r,
        ("latitude_rate", "flight_path_angle"): -v * sg * cp / r,
        ("latitude_rate", "heading"): -vcg * sp / r,
        # speed
        ("speed_rate", "radius"): cen_a / r,
        ("speed_rate", "latitude"): w2 * r * (-2.0 * sg * cl * sl - cg * cp * c2l),
        ("speed_rate", "flight_path_angle"): (-g * cg - gn * sg * cp
                                              + w2 * r * cl * (cg * cl + sg * sl * cp)),
        ("speed_rate", "heading"): -gn * cg * sp + w2 * r * cl * cg * sl * sp,
        ("speed_rate", "mass"): -f_a / m**2,
        ("speed_rate", "force_along"): 1.0 / m,
        ("speed_rate", "gravity"): -sg,
        ("speed_rate", "gravity_north"): cg * cp,
        # flight-path angle
        ("flight_path_angle_rate", "radius"): cen_n / (r * v) - vcg / r**2,
        ("flight_path_angle_rate", "latitude"): (
            w2 * r * (-2.0 * cg * cl * sl + sg * cp * c2l) / v - 2.0 * w * sl * sp),
        ("flight_path_angle_rate", "speed"): -p_n / v**2 + cg / r,
        ("flight_path_angle_rate", "flight_path_angle"): (
            (g * sg - gn * cg * cp + w2 * r * cl * (-sg * cl + cg * sl * cp)) / v - v * sg / r),
        ("flight_path_angle_rate", "heading"): (
            (gn * sg * sp - w2 * r * cl * sg * sl * sp) / v + 2.0 * w * cl * cp),
        ("flight_path_angle_rate", "mass"): -f_n / (m * m * v),
        ("flight_path_angle_rate", "force_normal"): 1.0 / (m * v),
        ("flight_path_angle_rate", "gravity"): -cg / v,
        ("flight_path_angle_rate", "gravity_north"): -sg * cp / v,
        # heading: psi' = (a_lateral + b) / (V cos(gam)), the chain rule through b and V cos(gam)
        ("heading_rate", "mass"): -f_l / (m * m * vcg),
        ("heading_rate", "force_lateral"): 1.0 / (m * vcg),
    }
    for (_, wrt), db in bal_jac.items():
        jac["heading_rate", wrt] = db / vcg
    jac["heading_rate", "speed"] = jac["heading_rate", "speed"] - heading_rate / v
    jac["heading_rate", "flight_path_angle"] = (jac["heading_rate", "flight_path_angle"]
                                                + heading_rate * sg / cg)
    return out, jac
