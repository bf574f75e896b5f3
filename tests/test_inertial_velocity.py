"""Inertial velocity of the spherical rotating state: partials, values against the Cartesian
conversion (a different code path), the equatorial-eastward and on-the-pad cases.
"""

import numpy as np
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.orbit.inertial_velocity import InertialVelocityComp
from launchtraj.constants import EARTH
from launchtraj.physics import frames, insertion

RNG = np.random.default_rng(20260311)
NN = 4
W = EARTH.rotation_rate


def _state(alt, lat_deg, speed, gam_deg, psi_deg, n=NN):
    """A nominal state and n - 1 seeded neighbours (small spreads, same regime)."""
    jitter = lambda x, s: x + RNG.uniform(-s, s, n) * np.r_[0.0, np.ones(n - 1)]
    return {"radius": jitter(EARTH.radius + alt, 1e3),
            "latitude": np.deg2rad(jitter(lat_deg, 0.5)),
            "speed": jitter(speed, 0.01 * speed),
            "flight_path_angle": np.deg2rad(jitter(gam_deg, 0.05)),
            "heading": np.deg2rad(jitter(psi_deg, 1.0))}


MID_ASCENT = _state(40e3, 28.5, 1500.0, 30.0, 45.0)
NEAR_ORBIT = _state(400e3, -20.0, 7200.0, 0.1, 300.0)
STEEP_EARLY = _state(3e3, 5.2, 120.0, 80.0, 170.0)  # southward, still steep

PARTIALS_CASES = [
    PartialsCase(InertialVelocityComp, MID_ASCENT, {"num_nodes": NN}, "mid_ascent"),
    PartialsCase(InertialVelocityComp, NEAR_ORBIT, {"num_nodes": NN}, "near_orbit"),
    PartialsCase(InertialVelocityComp, STEEP_EARLY, {"num_nodes": NN}, "steep_early"),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case, rtol=1e-9)


def test_values_match_inertial_cartesian_state():
    """|v|, asin(r.v / (|r| |v|)), h_z / |h| (h = r x v) and the azimuth of v on the local
    east / north axes, from ``frames.spherical_to_cartesian`` at random states and times."""
    n = 200
    rng = np.random.default_rng(5)
    st = {"radius": EARTH.radius + rng.uniform(0.0, 800e3, n),
          "latitude": rng.uniform(-1.3, 1.3, n),
          "speed": rng.uniform(10.0, 8000.0, n),
          "flight_path_angle": rng.uniform(-1.0, 1.4, n),
          "heading": rng.uniform(-np.pi, np.pi, n)}
    t, lon = rng.uniform(0.0, 5000.0, n), rng.uniform(-3.0, 3.0, n)
    out, _ = insertion.inertial_velocity(st, False, W)
    cart, _ = frames.spherical_to_cartesian({"time": t, "longitude": lon, **st}, False, W)
    p, v = cart["position"], cart["velocity"]
    speed = np.linalg.norm(v, axis=1)
    h = np.cross(p, v)
    _, east, north = frames.local_basis(lon + W * t, st["latitude"])
    np.testing.assert_allclose(out["inertial_speed"], speed, rtol=1e-12)
    np.testing.assert_allclose(
        out["inertial_flight_path_angle"],
        np.arcsin(np.sum(p * v, axis=1) / (np.linalg.norm(p, axis=1) * speed)),
        rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(out["cos_inclination"], h[:, 2] / np.linalg.norm(h, axis=1),
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(out["inertial_heading"],
                               np.arctan2(np.sum(v * east, axis=1), np.sum(v * north, axis=1)),
                               rtol=1e-12, atol=1e-15)


def test_equatorial_eastward():
    """lat = 0, psi = 90 deg: v_I^2 = (V cos gam + w r)^2 + (V sin gam)^2, equatorial orbit."""
    s = MID_ASCENT
    r, v, gam = s["radius"], s["speed"], s["flight_path_angle"]
    out, _ = insertion.inertial_velocity(dict(s, latitude=np.zeros(NN),
                                              heading=np.full(NN, 0.5 * np.pi)), False, W)
    vi = np.sqrt((v * np.cos(gam) + W * r) ** 2 + (v * np.sin(gam)) ** 2)
    np.testing.assert_allclose(out["inertial_speed"], vi, rtol=1e-14)
    np.testing.assert_allclose(out["inertial_flight_path_angle"],
                               np.arctan2(v * np.sin(gam), v * np.cos(gam) + W * r), rtol=1e-13)
    np.testing.assert_allclose(out["cos_inclination"], 1.0, rtol=1e-15)
    np.testing.assert_allclose(out["inertial_heading"], 0.5 * np.pi, rtol=1e-15)


def test_at_rest_on_the_pad_the_inclination_is_the_latitude():
    """V = 0: v_I = w r cos(lat) due east, horizontal; cos i = cos(lat)."""
    s = MID_ASCENT
    out, _ = insertion.inertial_velocity(dict(s, speed=np.zeros(NN)), False, W)
    np.testing.assert_allclose(out["inertial_speed"], W * s["radius"] * np.cos(s["latitude"]),
                               rtol=1e-15)
    np.testing.assert_allclose(out["inertial_flight_path_angle"], 0.0, atol=1e-16)
    np.testing.assert_allclose(out["cos_inclination"], np.cos(s["latitude"]), rtol=1e-15)
    np.testing.assert_allclose(out["inertial_heading"], 0.5 * np.pi, rtol=1e-15)
