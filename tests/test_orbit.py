"""Orbital elements: partials, recovery of known orbits, circular limits, 2D vs 3D agreement."""

import numpy as np
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.orbit.orbital_elements import OrbitalElementsComp
from launchtraj.components.orbit.orbital_elements_2d import OrbitalElements2DComp
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import orbit

MU, RE, W = EARTH.mu, EARTH.radius, EARTH.rotation_rate
RNG = np.random.default_rng(8675309)
NN = 6


def _rot(axis, ang):
    c, s = np.cos(ang), np.sin(ang)
    if axis == "z":
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def state_from_elements(a, e, inc, raan, argp, nu):
    """Inertial state from classical elements via the perifocal frame (Vallado alg. 10)."""
    p = a * (1.0 - e * e)
    r = p / (1.0 + e * np.cos(nu))
    r_pf = np.array([r * np.cos(nu), r * np.sin(nu), 0.0])
    v_pf = np.sqrt(MU / p) * np.array([-np.sin(nu), e + np.cos(nu), 0.0])
    q = _rot("z", raan) @ _rot("x", inc) @ _rot("z", argp)
    return q @ r_pf, q @ v_pf


ELEMS = np.stack([
    RNG.uniform(6.7e6, 2.0e7, NN),            # a
    RNG.uniform(0.01, 0.3, NN),               # e
    np.deg2rad(RNG.uniform(5.0, 100.0, NN)),  # i
    np.deg2rad(RNG.uniform(20.0, 340.0, NN)),  # raan
    np.deg2rad(RNG.uniform(20.0, 340.0, NN)),  # argp
    np.deg2rad(RNG.uniform(0.0, 360.0, NN)),  # true anomaly
], axis=1)
ELEMS[:, 0] = np.maximum(ELEMS[:, 0], (RE + 150e3) / (1.0 - ELEMS[:, 1]))  # perigee above 150 km
STATES = [state_from_elements(*row) for row in ELEMS]
POS = np.array([s[0] for s in STATES])
VEL = np.array([s[1] for s in STATES])

R2D = RE + RNG.uniform(80e3, 600e3, NN)
V2D = RNG.uniform(2500.0, 7600.0, NN)
FPA2D = np.deg2rad(RNG.uniform(-5.0, 25.0, NN))
STILL = Planet(mu=MU, radius=RE, rotation_rate=0.0)

PARTIALS_CASES = [
    PartialsCase(OrbitalElementsComp, {"position": POS, "velocity": VEL}, {"num_nodes": NN}),
    PartialsCase(OrbitalElements2DComp, {"radius": R2D, "speed": V2D, "flight_path_angle": FPA2D},
                 {"num_nodes": NN}, "rotating"),
    PartialsCase(OrbitalElements2DComp, {"radius": R2D, "speed": V2D, "flight_path_angle": FPA2D},
                 {"num_nodes": NN, "planet": STILL}, "non_rotating"),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _cart(pos, vel):
    return orbit.cartesian({"position": np.atleast_2d(pos), "velocity": np.atleast_2d(vel)},
                           False, MU, RE)[0]


def test_recovers_known_orbits():
    out = _cart(POS, VEL)
    a, e, inc, raan, argp, _ = ELEMS.T
    np.testing.assert_allclose(out["semi_major_axis"], a, rtol=1e-10)
    np.testing.assert_allclose(out["eccentricity"], e, rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(out["eccentricity_squared"], e * e, rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(out["inclination"], inc, rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(out["cos_inclination"], np.cos(inc), rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(out["raan"], raan, rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(out["argument_of_perigee"], argp, rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(out["perigee_altitude"] + RE, a * (1 - e), rtol=1e-10)
    np.testing.assert_allclose(out["apogee_altitude"] + RE, a * (1 + e), rtol=1e-10)
    np.testing.assert_allclose(out["specific_energy"], -MU / (2 * a), rtol=1e-10)
    np.testing.assert_allclose(out["angular_momentum"], np.sqrt(MU * a * (1 - e * e)),
                               rtol=1e-10)


def test_periapsis_state_and_element_invariance_along_orbit():
    """r = a(1-e), v = sqrt(mu(1+e)/(a(1-e))) at periapsis; the elements stay fixed along a
    Kepler orbit (true anomaly sweeps 0..360 deg)."""
    a, e, inc, raan, argp = 9.1e6, 0.17, np.deg2rad(63.4), np.deg2rad(41.0), np.deg2rad(270.5)
    q = _rot("z", raan) @ _rot("x", inc) @ _rot("z", argp)
    rp = a * (1 - e)
    pos = q @ np.array([rp, 0.0, 0.0])
    vel = q @ np.array([0.0, np.sqrt(MU * (1 + e) / rp), 0.0])
    out = _cart(pos, vel)
    assert out["perigee_altitude"][0] == pytest.approx(rp - RE, rel=1e-12)
    assert out["argument_of_perigee"][0] == pytest.approx(argp, abs=1e-12)
    nus = np.deg2rad(np.linspace(1.0, 359.0, 37))
    st = [state_from_elements(a, e, inc, raan, argp, nu) for nu in nus]
    out = _cart(np.array([s[0] for s in st]), np.array([s[1] for s in st]))
    for name, ref in [("semi_major_axis", a), ("eccentricity", e), ("inclination", inc),
                      ("raan", raan), ("argument_of_perigee", argp)]:
        np.testing.assert_allclose(out[name], ref, rtol=1e-11, err_msg=name)


def test_circular_orbit():
    r = RE + 400e3
    v = np.sqrt(MU / r)
    pos, vel = state_from_elements(r, 0.0, np.deg2rad(51.6), np.deg2rad(100.0), 0.0,
                                   np.deg2rad(33.0))
    np.testing.assert_allclose(np.linalg.norm(vel), v, rtol=1e-15)
    out = _cart(pos, vel)
    assert out["eccentricity"][0] < 1e-12
    assert out["perigee_altitude"][0] == pytest.approx(400e3, rel=1e-12)
    assert out["apogee_altitude"][0] == pytest.approx(out["perigee_altitude"][0], abs=1e-5)
    assert out["semi_major_axis"][0] == pytest.approx(r, rel=1e-12)


def _planar(r, v, fpa, w=W):
    ins = {"radius": np.atleast_1d(r), "speed": np.atleast_1d(v),
           "flight_path_angle": np.atleast_1d(fpa)}
    return orbit.planar(ins, False, MU, RE, w)[0]


def test_2d_circular_state_200km():
    r = RE + 200e3
    out = _planar(r, np.sqrt(MU / r) - W * r, 0.0)
    assert out["eccentricity"][0] < 1e-12
    assert out["semi_major_axis"][0] == pytest.approx(r, rel=1e-12)
    assert out["perigee_altitude"][0] == pytest.approx(200e3, rel=1e-10)
    assert out["apogee_altitude"][0] == pytest.approx(200e3, rel=1e-10)
    # the same relative speed on a non-rotating planet is short by w r = 480 m/s: e = 0.12
    slow = _planar(r, np.sqrt(MU / r) - W * r, 0.0, w=0.0)
    vi = np.sqrt(MU / r) - W * r
    e_ref = 1.0 - r * vi**2 / MU  # apoapsis of an ellipse: r = a(1 + e), v^2 = mu(1-e)/r
    assert slow["eccentricity"][0] == pytest.approx(e_ref, rel=1e-12)
    assert slow["apogee_altitude"][0] == pytest.approx(200e3, rel=1e-12)


def test_2d_matches_3d_equatorial():
    """The 2D state mapped to an equatorial inertial state gives the same elements."""
    pos = np.stack([R2D, 0.0 * R2D, 0.0 * R2D], axis=1)
    vel = np.stack([V2D * np.sin(FPA2D), V2D * np.cos(FPA2D) + W * R2D, 0.0 * R2D], axis=1)
    o3 = _cart(pos, vel)
    o2 = _planar(R2D, V2D, FPA2D)
    for name in o2:
        np.testing.assert_allclose(o2[name], o3[name], rtol=1e-12, atol=1e-9, err_msg=name)
    # vis-viva, independent of the code path
    np.testing.assert_allclose(o2["semi_major_axis"],
                               1.0 / (2.0 / R2D - np.sum(vel * vel, axis=1) / MU), rtol=1e-12)


@pytest.mark.parametrize("inc_deg", [28.5, 98.2])
@pytest.mark.parametrize("raan_deg", [30.0, 120.0, 210.0, 300.0])
@pytest.mark.parametrize("argp_deg", [45.0, 135.0, 225.0, 315.0])
def test_node_and_perigee_in_every_quadrant(inc_deg, raan_deg, argp_deg):
    """RAAN and argument of perigee come back in [0, 2 pi) in every quadrant, prograde and
    retrograde (the atan2 branches of ``orbit.cartesian``)."""
    a, e, nu = 8.0e6, 0.1, np.deg2rad(17.0)
    pos, vel = state_from_elements(a, e, np.deg2rad(inc_deg), np.deg2rad(raan_deg),
                                   np.deg2rad(argp_deg), nu)
    out = _cart(pos, vel)
    assert np.degrees(out["raan"][0]) == pytest.approx(raan_deg, abs=1e-9)
    assert np.degrees(out["argument_of_perigee"][0]) == pytest.approx(argp_deg, abs=1e-9)
    assert np.degrees(out["inclination"][0]) == pytest.approx(inc_deg, abs=1e-9)


def test_near_circular_and_near_equatorial_behaviour():
    """Documented behaviour near the singular cases (docs/models.md, "Orbital elements"): the
    argument of perigee of a nearly circular orbit follows the eccentricity vector (measured
    error 3.8e-10 rad at e = 1e-7) and the RAAN of a nearly equatorial one the node vector
    (measured 0 at i = 1e-6 rad); at e = 0 and i = 0 exactly they are whatever the rounding
    gives (here RAAN 0, argument of perigee pi), in [0, 2 pi), and finite."""
    argp, raan = np.deg2rad(200.0), np.deg2rad(75.0)
    pos, vel = state_from_elements(7.0e6, 1e-7, np.deg2rad(40.0), raan, argp, 0.3)
    assert abs(_cart(pos, vel)["argument_of_perigee"][0] - argp) < 1e-7
    pos, vel = state_from_elements(7.0e6, 0.05, 1e-6, raan, argp, 0.3)
    assert abs(_cart(pos, vel)["raan"][0] - raan) < 1e-7
    pos, vel = state_from_elements(7.0e6, 0.0, 0.0, 0.0, 0.0, 0.3)
    out = _cart(pos, vel)
    for name in ("raan", "argument_of_perigee", "inclination", "eccentricity"):
        assert np.isfinite(out[name][0]) and 0.0 <= out[name][0] < 2 * np.pi
