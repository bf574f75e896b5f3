"""Planar (equatorial) 3-DOF equations of motion over a rotating spherical planet, seed eq 6.1-6.4.

States: radius r, longitude lon (rotating frame), Earth-relative speed v, flight-path angle gam
(above the local horizontal). The vehicle flies eastward in the equatorial plane; the mass rate
comes from the propulsion model. With w the planet rotation rate, theta the pitch and g the
downward radial gravity (seed appendix A, eq A.6, A.9, A.19, A.20; Vinh, Busemann and Culp 1980
at latitude 0 and heading 90 deg)::

    r'   = v sin(gam)                                                       (6.1)
    lon' = v cos(gam) / r                                                   (6.2)
    v'   = (T cos(theta - gam) - D) / m + (w^2 r - g) sin(gam)             (6.3)
    gam' = (L + T sin(theta - gam)) / (m v) + (w^2 r - g) cos(gam) / v
           + 2 w + v cos(gam) / r                                           (6.4)

gam' is singular at v = 0: use ``vertical_rise`` for lift-off from rest.
"""

import numpy as np


def rates(inputs, derivs, rotation_rate):
    """State rates of the 2D EOM (seed eq 6.1-6.4); ``rotation_rate`` is w [rad/s]."""
    r = inputs["radius"]
    v = inputs["speed"]
    gam = inputs["flight_path_angle"]
    m = inputs["mass"]
    thrust = inputs["thrust"]
    drag = inputs["drag"]
    lift = inputs["lift"]
    theta = inputs["pitch"]
    g = inputs["gravity"]
    w = rotation_rate

    s, c = np.sin(gam), np.cos(gam)
    sa, ca = np.sin(theta - gam), np.cos(theta - gam)
    # Net radial specific force of gravity and centripetal acceleration of the rotating frame.
    grad = w**2 * r - g
    f_n = lift + thrust * sa
    out = {
        "radius_rate": v * s,
        "longitude_rate": v * c / r,
        "speed_rate": (thrust * ca - drag) / m + grad * s,
        "flight_path_angle_rate": f_n / (m * v) + grad * c / v + 2.0 * w + v * c / r,
    }
    if not derivs:
        return out, None
    mv = m * v
    jac = {
        ("radius_rate", "speed"): s,
        ("radius_rate", "flight_path_angle"): v * c,
        ("longitude_rate", "radius"): -v * c / r**2,
        ("longitude_rate", "speed"): c / r,
        ("longitude_rate", "flight_path_angle"): -v * s / r,
        ("speed_rate", "radius"): w**2 * s,
        ("speed_rate", "flight_path_angle"): thrust * sa / m + grad * c,
        ("speed_rate", "mass"): -(thrust * ca - drag) / m**2,
        ("speed_rate", "thrust"): ca / m,
        ("speed_rate", "drag"): -1.0 / m,
        ("speed_rate", "pitch"): -thrust * sa / m,
        ("speed_rate", "gravity"): -s,
        ("flight_path_angle_rate", "radius"): w**2 * c / v - v * c / r**2,
        ("flight_path_angle_rate", "speed"): -f_n / (mv * v) - grad * c / v**2 + c / r,
        ("flight_path_angle_rate", "flight_path_angle"): (-thrust * ca / mv - grad * s / v
                                                          - v * s / r),
        ("flight_path_angle_rate", "mass"): -f_n / (mv * m),
        ("flight_path_angle_rate", "thrust"): sa / mv,
        ("flight_path_angle_rate", "lift"): 1.0 / mv,
        ("flight_path_angle_rate", "pitch"): thrust * ca / mv,
        ("flight_path_angle_rate", "gravity"): -c / v,
    }
    return out, jac
