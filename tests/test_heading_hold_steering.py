"""Heading-hold steering: partials up to exactly vertical flight, the defining property
psi' = 0 through the spherical EOM, thrust magnitude kept, and the equatorial-eastward case.
"""

import numpy as np
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.eom.heading_hold_steering import HeadingHoldSteeringComp
from launchtraj.constants import EARTH
from launchtraj.physics import eom3d_spherical, gravity, steering

RNG = np.random.default_rng(20260312)
NN = 4
W = EARTH.rotation_rate


def _u(low, high, n=NN):
    return RNG.uniform(low, high, n)


def _lift_off(speed, gam):
    """Just after a vertical rise from 28.5 deg N, heading 40 deg (J2 north gravity)."""
    radius = EARTH.radius + _u(0.5e3, 3e3)
    lat = np.full(NN, np.deg2rad(28.5))
    g, _ = gravity.j2_spherical({"radius": radius, "latitude": lat}, False,
                                EARTH.mu, EARTH.radius, EARTH.j2)
    return {"thrust": np.full(NN, 2.0e6), "drag": _u(0.0, 3e4), "lift": _u(-2e3, 2e3),
            "angle_of_attack": np.deg2rad(_u(-3.0, 3.0)), "mass": np.full(NN, 1.5e5),
            "radius": radius, "latitude": lat, "speed": np.full(NN, speed),
            "flight_path_angle": np.full(NN, gam), "heading": np.full(NN, np.deg2rad(40.0)),
            "gravity_north": g["gravity_north"]}


NEAR_VERTICAL = np.deg2rad(89.9)
PARTIALS_CASES = [
    PartialsCase(HeadingHoldSteeringComp, _lift_off(60.0, NEAR_VERTICAL), {"num_nodes": NN},
                 "gam_89.9deg_60mps"),
    PartialsCase(HeadingHoldSteeringComp, _lift_off(60.0, 0.5 * np.pi), {"num_nodes": NN},
                 "gam_vertical_60mps"),
    PartialsCase(HeadingHoldSteeringComp, _lift_off(800.0, NEAR_VERTICAL), {"num_nodes": NN},
                 "gam_89.9deg_800mps"),
    PartialsCase(HeadingHoldSteeringComp, _lift_off(800.0, 0.5 * np.pi), {"num_nodes": NN},
                 "gam_vertical_800mps"),
    PartialsCase(HeadingHoldSteeringComp,
                 dict(_lift_off(800.0, 0.0), latitude=np.deg2rad(_u(-60.0, 60.0)),
                      speed=_u(200.0, 3000.0), flight_path_angle=np.deg2rad(_u(20.0, 80.0)),
                      heading=np.deg2rad(_u(-180.0, 180.0)), gravity_north=_u(-0.03, 0.03)),
                 {"num_nodes": NN}, "pitched_over"),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case, rtol=1e-9)


def _rates(state, forces):
    g, _ = gravity.j2_spherical({"radius": state["radius"], "latitude": state["latitude"]},
                                False, EARTH.mu, EARTH.radius, EARTH.j2)
    return eom3d_spherical.rates({**state, **forces, "gravity": g["gravity"]}, False, W)[0]


@pytest.mark.parametrize("gam_deg", [80.0, 89.9])
def test_forces_hold_the_heading_in_the_spherical_eom(gam_deg):
    """psi' = 0 when the forces feed ``eom3d_spherical.rates``; thrust magnitude is kept."""
    n = 50
    rng = np.random.default_rng(9)
    s = {"thrust": rng.uniform(5e5, 4e6, n), "drag": rng.uniform(0.0, 5e4, n),
         "lift": rng.uniform(-5e3, 5e3, n), "angle_of_attack": rng.uniform(-0.1, 0.1, n),
         "mass": rng.uniform(5e4, 3e5, n), "radius": EARTH.radius + rng.uniform(0.0, 80e3, n),
         "latitude": rng.uniform(-1.2, 1.2, n), "speed": rng.uniform(20.0, 1500.0, n),
         "flight_path_angle": np.full(n, np.deg2rad(gam_deg)),
         "heading": rng.uniform(-np.pi, np.pi, n)}
    g, _ = gravity.j2_spherical(s, False, EARTH.mu, EARTH.radius, EARTH.j2)
    s["gravity_north"] = g["gravity_north"]
    forces, _ = steering.heading_hold(s, False, W)
    np.testing.assert_allclose(_rates(s, forces)["heading_rate"], 0.0, rtol=0.0, atol=1e-12)
    in_plane = np.hypot(forces["force_along"] + s["drag"], forces["force_normal"] - s["lift"])
    np.testing.assert_allclose(np.hypot(in_plane, forces["force_lateral"]), s["thrust"],
                               rtol=1e-13)
    # Without the hold (pure in-plane thrust) the heading would turn: the test is not vacuous.
    free = _rates(s, dict(forces, force_lateral=np.zeros(n)))["heading_rate"]
    assert np.min(np.abs(free)) > 1e-8


def test_equatorial_eastward_needs_no_lateral_thrust():
    """lat = 0, psi = 90 deg, no north gravity: b = 0, so all the thrust is in plane."""
    s = dict(_lift_off(800.0, np.deg2rad(80.0)), latitude=np.zeros(NN),
             heading=np.full(NN, 0.5 * np.pi), gravity_north=np.zeros(NN))
    forces, _ = steering.heading_hold(s, False, W)
    t, a = s["thrust"], s["angle_of_attack"]
    np.testing.assert_allclose(forces["force_lateral"], 0.0, atol=1e-9)
    np.testing.assert_allclose(forces["force_along"], t * np.cos(a) - s["drag"], rtol=1e-15)
    np.testing.assert_allclose(forces["force_normal"], t * np.sin(a) + s["lift"], rtol=1e-14)
