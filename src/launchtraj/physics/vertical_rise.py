"""Vertical-rise equations of motion for lift-off from rest.

The flight-path angle is held at 90 deg, so the relative velocity is radial and the 1/v terms of
the flight-path-angle and heading equations disappear: integration starts at v = 0 exactly
(instead of the seed's v0 slightly above zero, section 6.1.1). With lat the (fixed) latitude and
w the rotation rate::

    r' = v
    v' = (T - D) / m - g + w^2 r cos(lat)^2

The last term is the radial part of the centripetal acceleration of the rotating frame. Neglected:
the horizontal centripetal component w^2 r sin(lat) cos(lat) and the Coriolis acceleration
2 w v cos(lat) (horizontal, westward for an upward velocity), which would tip the velocity by
about 2 w cos(lat) = 0.008 deg/s at the equator, i.e. 0.1 deg over a 10 s vertical rise.
"""

import numpy as np


def rates(inputs, derivs, rotation_rate):
    """Radius and vertical speed rates of the vertical rise; ``rotation_rate`` is w [rad/s]."""
    r = inputs["radius"]
    v = inputs["speed"]
    m = inputs["mass"]
    thrust = inputs["thrust"]
    drag = inputs["drag"]
    g = inputs["gravity"]
    cl = np.cos(inputs["latitude"])
    w2 = rotation_rate**2
    out = {
        "radius_rate": v,
        "speed_rate": (thrust - drag) / m - g + w2 * r * cl**2,
    }
    if not derivs:
        return out, None
    one = np.ones_like(v)
    jac = {
        ("radius_rate", "speed"): one,
        ("speed_rate", "radius"): w2 * cl**2 * one,
        ("speed_rate", "mass"): -(thrust - drag) / m**2,
        ("speed_rate", "thrust"): 1.0 / m,
        ("speed_rate", "drag"): -1.0 / m,
        ("speed_rate", "gravity"): -one,
        ("speed_rate", "latitude"): -2.0 * w2 * r * cl * np.sin(inputs["latitude"]),
    }
    return out, jac
