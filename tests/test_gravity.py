"""Gravity: partials, agreement of the spherical and Cartesian J2 forms, point-mass limit."""

import numpy as np
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.gravity.cartesian import CartesianGravityComp
from launchtraj.components.gravity.j2_spherical import J2SphericalGravityComp
from launchtraj.components.gravity.point_mass import PointMassGravityComp
from launchtraj.constants import EARTH
from launchtraj.physics import gravity

RNG = np.random.default_rng(20261213)
NN = 5
RADII = EARTH.radius + RNG.uniform(0.0, 800e3, NN)
LATS = np.deg2rad(RNG.uniform(-80.0, 80.0, NN))
LONS = np.deg2rad(RNG.uniform(-180.0, 180.0, NN))
POS = np.stack([RADII * np.cos(LATS) * np.cos(LONS), RADII * np.cos(LATS) * np.sin(LONS),
                RADII * np.sin(LATS)], axis=-1)

PARTIALS_CASES = [
    PartialsCase(PointMassGravityComp, {"radius": RADII}, {"num_nodes": NN}),
    PartialsCase(J2SphericalGravityComp, {"radius": RADII, "latitude": LATS}, {"num_nodes": NN}),
    PartialsCase(CartesianGravityComp, {"position": POS}, {"num_nodes": NN, "j2": True}, "j2"),
    PartialsCase(CartesianGravityComp, {"position": POS}, {"num_nodes": NN}, "point_mass"),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def test_point_mass_surface_value():
    g, _ = gravity.point_mass({"radius": np.array([EARTH.radius])}, False, EARTH.mu)
    # seed 6.2: g0 = 9.8 m/s^2 at 6378.135 km with GM = 3.986004e14
    assert g["gravity"][0] == pytest.approx(3.986004e14 / 6378.135e3**2, rel=1e-15)
    assert g["gravity"][0] == pytest.approx(9.8, abs=2e-3)


def test_j2_spherical_matches_cartesian():
    """Project the Cartesian J2 vector on the local up and north directions."""
    sph, _ = gravity.j2_spherical({"radius": RADII, "latitude": LATS}, False,
                                  EARTH.mu, EARTH.radius, EARTH.j2)
    cart, _ = gravity.cartesian({"position": POS}, False, EARTH.mu, EARTH.radius, EARTH.j2)
    acc = cart["gravity_acceleration"]
    up = POS / RADII[:, None]
    north = np.stack([-np.sin(LATS) * np.cos(LONS), -np.sin(LATS) * np.sin(LONS),
                      np.cos(LATS)], axis=-1)
    np.testing.assert_allclose(-np.sum(acc * up, axis=1), sph["gravity"], rtol=1e-13)
    np.testing.assert_allclose(np.sum(acc * north, axis=1), sph["gravity_north"],
                               rtol=1e-10, atol=1e-15)
    # J2 changes the radial gravity by at most 3 J2 (R/r)^2 (at the poles).
    bound = 3.0 * EARTH.j2 * (EARTH.radius / RADII) ** 2  # max of 1.5 J2 (R/r)^2 (3 s^2 - 1)
    assert np.all(np.abs(sph["gravity"] / (EARTH.mu / RADII**2) - 1.0) <= bound)


def test_j2_equator_and_pole_closed_form():
    r = np.array([EARTH.radius, EARTH.radius])
    lat = np.array([0.0, np.pi / 2])
    out, _ = gravity.j2_spherical({"radius": r, "latitude": lat}, False,
                                  EARTH.mu, EARTH.radius, EARTH.j2)
    g0 = EARTH.mu / EARTH.radius**2
    np.testing.assert_allclose(out["gravity"], [g0 * (1 + 1.5 * EARTH.j2), g0 * (1 - 3 * EARTH.j2)],
                               rtol=1e-14)
    np.testing.assert_allclose(out["gravity_north"], [0.0, 0.0], atol=1e-15)
