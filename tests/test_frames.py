"""Frame conversions: partials, round trips both ways (also near vertical flight and near zero
speed), planar special case, and the inertial velocity v_I = v_rel + w x r.
"""

import numpy as np
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.frames.cartesian_to_spherical import CartesianToSphericalComp
from launchtraj.components.frames.planar_to_cartesian import PlanarToCartesianComp
from launchtraj.components.frames.spherical_to_cartesian import SphericalToCartesianComp
from launchtraj.constants import EARTH
from launchtraj.physics import frames

RNG = np.random.default_rng(20261215)
NN = 7
W = EARTH.rotation_rate
ANGLES = ("longitude", "latitude", "flight_path_angle", "heading")


def _state(n=NN, rng=RNG):
    return {"time": rng.uniform(0.0, 4000.0, n),
            "radius": EARTH.radius + rng.uniform(0.0, 800e3, n),
            "longitude": rng.uniform(-3.1, 3.1, n),
            "latitude": rng.uniform(-1.4, 1.4, n),
            "speed": rng.uniform(10.0, 8000.0, n),
            "flight_path_angle": rng.uniform(-1.5, 1.5, n),
            "heading": rng.uniform(-3.1, 3.1, n)}


STATE = _state()
CART, _ = frames.spherical_to_cartesian(STATE, False, W)

PARTIALS_CASES = [
    PartialsCase(SphericalToCartesianComp, STATE, {"num_nodes": NN}),
    PartialsCase(CartesianToSphericalComp, {"time": STATE["time"], **CART}, {"num_nodes": NN}),
    PartialsCase(PlanarToCartesianComp, {k: STATE[k] for k in ("time", "radius", "longitude",
                                                               "speed", "flight_path_angle")},
                 {"num_nodes": NN}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _assert_spherical_close(got, ref, atol_angle):
    np.testing.assert_allclose(got["radius"], ref["radius"], rtol=1e-14)
    np.testing.assert_allclose(got["speed"], ref["speed"], rtol=1e-12)
    for k in ANGLES:
        d = np.angle(np.exp(1j * (got[k] - ref[k])))  # compare modulo 2 pi
        np.testing.assert_allclose(d, 0.0, atol=atol_angle, err_msg=k)


def test_round_trip_spherical_cartesian_spherical():
    back, _ = frames.cartesian_to_spherical({"time": STATE["time"], **CART}, False, W)
    _assert_spherical_close(back, STATE, 1e-12)


def test_round_trip_cartesian_spherical_cartesian_including_singular_states():
    """Any inertial state comes back, also at zero relative speed and in vertical flight."""
    rng = np.random.default_rng(5)
    n = 8
    dirs = rng.normal(size=(n, 3))
    pos = (EARTH.radius + rng.uniform(0, 5e5, n))[:, None] * dirs / np.linalg.norm(
        dirs, axis=1, keepdims=True)
    vel = rng.uniform(-7000.0, 7000.0, (n, 3))
    t = rng.uniform(0.0, 4000.0, n)
    # Node 0: at rest on the rotating planet; node 1: exactly radial relative velocity.
    vel[0] = W * np.array([-pos[0, 1], pos[0, 0], 0.0])
    vel[1] = W * np.array([-pos[1, 1], pos[1, 0], 0.0]) + 50.0 * pos[1] / np.linalg.norm(pos[1])
    sph, _ = frames.cartesian_to_spherical({"time": t, "position": pos, "velocity": vel}, False, W)
    again, _ = frames.spherical_to_cartesian({"time": t, **sph}, False, W)
    np.testing.assert_allclose(again["position"], pos, rtol=0, atol=1e-12 * EARTH.radius)
    np.testing.assert_allclose(again["velocity"], vel, rtol=0, atol=1e-12 * 7000.0)
    assert sph["speed"][0] < 1e-9
    assert sph["flight_path_angle"][1] == pytest.approx(0.5 * np.pi, abs=1e-12)


@pytest.mark.parametrize("gam_offset,speed,atol", [(1e-6, 300.0, 1e-9), (0.3, 1e-3, 1e-9)],
                         ids=["near_vertical", "near_zero_speed"])
def test_round_trip_near_singular_states(gam_offset, speed, atol):
    """Heading is recovered to ~1e-16 / cos(gam) near vertical and the angles to ~1e-16 v_ref / V
    at small speed: the inverse degrades, it does not break, until the singular point itself.
    """
    st = dict(STATE, flight_path_angle=np.full(NN, 0.5 * np.pi - gam_offset),
              speed=np.full(NN, speed))
    cart, _ = frames.spherical_to_cartesian(st, False, W)
    back, _ = frames.cartesian_to_spherical({"time": st["time"], **cart}, False, W)
    np.testing.assert_allclose(back["radius"], st["radius"], rtol=1e-14)
    np.testing.assert_allclose(back["speed"], st["speed"], rtol=1e-8)
    for k in ANGLES:
        d = np.angle(np.exp(1j * (back[k] - st[k])))
        np.testing.assert_allclose(d, 0.0, atol=atol, err_msg=k)


def test_inertial_velocity_and_planar_special_case():
    """|v_I|^2 = V^2 + 2 V w r cos(lat) cos(gam) sin(psi) + (w r cos(lat))^2, and the 2D state
    maps like the spherical one at lat = 0, heading = 90 deg.
    """
    s = STATE
    speed_i2 = np.sum(CART["velocity"] ** 2, axis=1)
    wr = W * s["radius"] * np.cos(s["latitude"])
    expected = (s["speed"] ** 2 + 2 * s["speed"] * wr * np.cos(s["flight_path_angle"])
                * np.sin(s["heading"]) + wr**2)
    np.testing.assert_allclose(speed_i2, expected, rtol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(CART["position"], axis=1), s["radius"], rtol=1e-15)
    planar_in = {k: s[k] for k in ("time", "radius", "longitude", "speed", "flight_path_angle")}
    pl, _ = frames.planar_to_cartesian(planar_in, False, W)
    full, _ = frames.spherical_to_cartesian(dict(s, latitude=np.zeros(NN),
                                                 heading=np.full(NN, 0.5 * np.pi)), False, W)
    for k in ("position", "velocity"):
        np.testing.assert_allclose(pl[k], full[k], rtol=1e-15)
    np.testing.assert_allclose(pl["position"][:, 2], 0.0, atol=0.0)
    np.testing.assert_allclose(pl["velocity"][:, 2], 0.0, atol=1e-9)
    # The x axis points through the prime meridian at t = 0.
    z0 = dict(s, time=np.zeros(NN), longitude=np.zeros(NN), latitude=np.zeros(NN))
    c0, _ = frames.spherical_to_cartesian(z0, False, W)
    np.testing.assert_allclose(c0["position"][:, 1:], 0.0, atol=1e-9)
