"""Equations of motion: partials, 2D = 3D at the equator, spherical = Cartesian, conservation
laws in vacuum, the rocket equation for the vertical rise, and lift-off from rest in Cartesian form.
"""

import numpy as np
import pytest
from partials import PartialsCase, assert_partials
from scipy.integrate import solve_ivp

from launchtraj.components.eom.alpha_bank_steering import AlphaBankSteeringComp
from launchtraj.components.eom.altitude import AltitudeComp
from launchtraj.components.eom.cartesian import CartesianEomComp
from launchtraj.components.eom.cartesian_aero_force import CartesianAeroForceComp
from launchtraj.components.eom.eom2d import Eom2DComp
from launchtraj.components.eom.pitch_yaw_steering import PitchYawSteeringComp
from launchtraj.components.eom.spherical import SphericalEomComp
from launchtraj.components.eom.vertical_rise import VerticalRiseEomComp
from launchtraj.constants import EARTH, G0, Planet
from launchtraj.physics import (
    eom2d,
    eom3d_cartesian,
    eom3d_spherical,
    frames,
    gravity,
    steering,
    vertical_rise,
)

RNG = np.random.default_rng(20261214)
NN = 6
W = EARTH.rotation_rate
SPHERICAL = ("radius", "longitude", "latitude", "speed", "flight_path_angle", "heading")


def _u(low, high, n=NN):
    return RNG.uniform(low, high, n)


def _unit(n=NN):
    a = RNG.normal(size=(n, 3))
    return a / np.linalg.norm(a, axis=1, keepdims=True)


STATE_2D = {
    "radius": EARTH.radius + _u(0.0, 300e3),
    "speed": _u(50.0, 7800.0),
    "flight_path_angle": np.deg2rad(_u(-10.0, 85.0)),
    "mass": _u(2e4, 3e5),
    "thrust": _u(1e5, 4e6),
    "drag": _u(0.0, 2e5),
    "lift": _u(-5e4, 5e4),
    "pitch": np.deg2rad(_u(-5.0, 89.0)),
    "gravity": _u(8.5, 9.82),
}
STATE_3D = {
    "radius": EARTH.radius + _u(0.0, 500e3),
    "latitude": np.deg2rad(_u(-70.0, 70.0)),
    "speed": _u(50.0, 7800.0),
    "flight_path_angle": np.deg2rad(_u(-60.0, 80.0)),
    "heading": np.deg2rad(_u(-180.0, 180.0)),
    "mass": _u(2e4, 3e5),
    "force_along": _u(-2e5, 4e6),
    "force_normal": _u(-2e5, 2e5),
    "force_lateral": _u(-1e5, 1e5),
    "gravity": _u(8.5, 9.82),
    "gravity_north": _u(-0.03, 0.03),
}
CART_POS = (EARTH.radius + _u(0.0, 200e3))[:, None] * _unit()
CART_VEL = _u(0.0, 3000.0)[:, None] * _unit()
CART_EOM = {
    "velocity": CART_VEL,
    "mass": _u(2e4, 3e5),
    "thrust": _u(1e5, 4e6),
    "thrust_direction": _unit(),
    "aerodynamic_force": RNG.uniform(-1e5, 1e5, (NN, 3)),
    "gravity_acceleration": -9.8 * CART_POS / np.linalg.norm(CART_POS, axis=1, keepdims=True),
}
CART_AERO = {
    "position": CART_POS,
    "velocity": CART_VEL,
    "density": _u(1e-4, 1.2),
    "drag_coefficient": _u(0.2, 1.2),
    "reference_area": 10.5,
    "lift_slope": _u(1.0, 4.0),
    "thrust_direction": _unit(),
}
# On the pad at rest relative to the planet: v = w x r, so v_rel = 0 exactly.
PAD_POS = CART_POS.copy()
PAD_AERO = dict(CART_AERO, velocity=W * np.stack([-PAD_POS[:, 1], PAD_POS[:, 0],
                                                  0.0 * PAD_POS[:, 0]], axis=-1))
PITCH_YAW = {
    "thrust": _u(1e5, 4e6),
    "drag": _u(0.0, 2e5),
    "lift": _u(-5e4, 5e4),
    "pitch": np.deg2rad(_u(-10.0, 89.0)),
    "yaw_offset": np.deg2rad(_u(-90.0, 90.0)),
    "flight_path_angle": np.deg2rad(_u(-30.0, 85.0)),
}
HEADING = np.deg2rad(_u(-180.0, 180.0))
ALPHA_BANK = {
    "thrust": _u(1e5, 4e6),
    "drag": _u(0.0, 2e5),
    "lift": _u(-5e4, 5e4),
    "angle_of_attack": np.deg2rad(_u(-10.0, 10.0)),
    "bank_angle": np.deg2rad(_u(-60.0, 60.0)),
}
VERTICAL = {
    "radius": EARTH.radius + _u(0.0, 2e3),
    "speed": _u(0.0, 80.0),
    "mass": _u(2e4, 3e5),
    "thrust": _u(4e5, 4e6),
    "drag": _u(0.0, 2e3),
    "gravity": _u(9.7, 9.82),
    "latitude": np.deg2rad(28.5),
}

PARTIALS_CASES = [
    PartialsCase(Eom2DComp, STATE_2D, {"num_nodes": NN}),
    PartialsCase(Eom2DComp, STATE_2D, {"num_nodes": NN, "planet": Planet(EARTH.mu, EARTH.radius,
                                                                          0.0)}, "no_rotation"),
    PartialsCase(SphericalEomComp, STATE_3D, {"num_nodes": NN}),
    PartialsCase(CartesianEomComp, CART_EOM, {"num_nodes": NN}),
    PartialsCase(CartesianAeroForceComp, CART_AERO, {"num_nodes": NN}, "flight"),
    PartialsCase(CartesianAeroForceComp, PAD_AERO, {"num_nodes": NN}, "pad_at_rest"),
    PartialsCase(VerticalRiseEomComp, VERTICAL, {"num_nodes": NN}),
    PartialsCase(AltitudeComp, {"radius": VERTICAL["radius"]}, {"num_nodes": NN}),
    PartialsCase(PitchYawSteeringComp, PITCH_YAW, {"num_nodes": NN}),
    PartialsCase(AlphaBankSteeringComp, ALPHA_BANK, {"num_nodes": NN}),
    PartialsCase(AlphaBankSteeringComp, dict(ALPHA_BANK, angle_of_attack=np.zeros(NN)),
                 {"num_nodes": NN}, "zero_alpha"),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


# --------------------------------------------------------------------------- 2D = 3D at equator
def test_2d_equals_3d_at_equator_with_pitch_yaw_steering():
    """Seed eq 6.1-6.4 are the spherical EOM at lat 0, heading 90 deg, no yaw offset."""
    s = STATE_2D
    east = np.full(NN, 0.5 * np.pi)
    forces, _ = steering.pitch_yaw({"thrust": s["thrust"], "drag": s["drag"], "lift": s["lift"],
                                    "pitch": s["pitch"], "yaw_offset": np.zeros(NN),
                                    "flight_path_angle": s["flight_path_angle"]}, False)
    # The pitch/yaw direction cosines reduce to the seed's cos/sin(theta - gam) thrust terms.
    alpha = s["pitch"] - s["flight_path_angle"]
    np.testing.assert_allclose(forces["force_along"], s["thrust"] * np.cos(alpha) - s["drag"],
                               rtol=1e-12)
    np.testing.assert_allclose(forces["force_normal"], s["thrust"] * np.sin(alpha) + s["lift"],
                               rtol=1e-12)
    np.testing.assert_allclose(forces["force_lateral"], 0.0, atol=1e-9)
    r2, _ = eom2d.rates(s, False, W)
    r3, _ = eom3d_spherical.rates({"radius": s["radius"], "latitude": np.zeros(NN),
                                   "speed": s["speed"], "flight_path_angle": s["flight_path_angle"],
                                   "heading": east, "mass": s["mass"], **forces,
                                   "gravity": s["gravity"], "gravity_north": np.zeros(NN)},
                                  False, W)
    for k in ("radius_rate", "longitude_rate", "speed_rate", "flight_path_angle_rate"):
        np.testing.assert_allclose(r3[k], r2[k], rtol=1e-12, err_msg=k)
    np.testing.assert_allclose(r3["latitude_rate"], 0.0, atol=1e-15)
    np.testing.assert_allclose(r3["heading_rate"], 0.0, atol=1e-15)


def test_alpha_bank_equals_pitch_yaw_without_yaw_offset():
    """Zero bank and alpha = pitch - gam give the same forces as pitch/yaw with no offset."""
    s = PITCH_YAW
    py, _ = steering.pitch_yaw(dict(s, yaw_offset=np.zeros(NN)), False)
    ab, _ = steering.alpha_bank({"thrust": s["thrust"], "drag": s["drag"], "lift": s["lift"],
                                 "angle_of_attack": s["pitch"] - s["flight_path_angle"],
                                 "bank_angle": np.zeros(NN)}, False)
    for k in py:
        np.testing.assert_allclose(ab[k], py[k], rtol=1e-12, atol=1e-9 * s["thrust"].max())


def test_pitch_yaw_direction_cosines_are_a_unit_vector_matching_enu_geometry():
    """Direction cosines from projecting the ENU thrust axis on the ENU wind axes."""
    s = PITCH_YAW
    out, _ = steering.pitch_yaw(dict(s, thrust=np.ones(NN), drag=np.zeros(NN),
                                     lift=np.zeros(NN)), False)
    u = np.stack([out["force_along"], out["force_normal"], out["force_lateral"]], axis=-1)
    np.testing.assert_allclose(np.linalg.norm(u, axis=1), 1.0, rtol=1e-14)
    th, gam, psi = s["pitch"], s["flight_path_angle"], HEADING
    yaw = psi + s["yaw_offset"]
    enu = lambda e, n, up: np.stack([e, n, up], axis=-1)
    thrust_axis = enu(np.cos(th) * np.sin(yaw), np.cos(th) * np.cos(yaw), np.sin(th))
    along = enu(np.cos(gam) * np.sin(psi), np.cos(gam) * np.cos(psi), np.sin(gam))
    normal = enu(-np.sin(gam) * np.sin(psi), -np.sin(gam) * np.cos(psi), np.cos(gam))
    lateral = enu(np.cos(psi), -np.sin(psi), 0.0 * psi)
    for axis, col in ((along, 0), (normal, 1), (lateral, 2)):
        np.testing.assert_allclose(np.sum(thrust_axis * axis, axis=1), u[:, col], atol=1e-14)


# --------------------------------------------------------------------------- spherical vs Cartesian
def _wind_axes(state, time):
    up, east, north = frames.local_basis(state["longitude"] + W * time, state["latitude"])
    g, p = state["flight_path_angle"][:, None], state["heading"][:, None]
    along = np.cos(g) * np.sin(p) * east + np.cos(g) * np.cos(p) * north + np.sin(g) * up
    normal = -np.sin(g) * np.sin(p) * east - np.sin(g) * np.cos(p) * north + np.cos(g) * up
    lateral = np.cos(p) * east - np.sin(p) * north
    return along, normal, lateral


def test_spherical_eom_matches_inertial_cartesian_dynamics():
    """Rates of the spherical EOM (with J2) = d/dt of the spherical state obtained by converting
    the inertial motion (a = g_J2(p) + F/m) through ``cartesian_to_spherical``.

    d/dt is taken two ways: complex step of the conversion along (v, a, 1), and the chain rule
    through the analytic partials of the conversion.
    """
    n = 12
    rng = np.random.default_rng(77)
    st = {"radius": EARTH.radius + rng.uniform(0.0, 800e3, n),
          "longitude": rng.uniform(-3.0, 3.0, n),
          "latitude": rng.uniform(-1.3, 1.3, n),
          "speed": rng.uniform(20.0, 8000.0, n),
          "flight_path_angle": rng.uniform(-1.45, 1.45, n),
          "heading": rng.uniform(-3.1, 3.1, n)}
    t = rng.uniform(0.0, 5000.0, n)
    mass = rng.uniform(1e4, 3e5, n)
    f = {"force_along": rng.uniform(-1e6, 4e6, n), "force_normal": rng.uniform(-2e5, 2e5, n),
         "force_lateral": rng.uniform(-2e5, 2e5, n)}
    cart, _ = frames.spherical_to_cartesian({"time": t, **st}, False, W)
    pos, vel = cart["position"], cart["velocity"]
    along, normal, lateral = _wind_axes(st, t)
    force = (f["force_along"][:, None] * along + f["force_normal"][:, None] * normal
             + f["force_lateral"][:, None] * lateral)
    g_cart, _ = gravity.cartesian({"position": pos}, False, EARTH.mu, EARTH.radius, EARTH.j2)
    acc = g_cart["gravity_acceleration"] + force / mass[:, None]

    g_sph, _ = gravity.j2_spherical({"radius": st["radius"], "latitude": st["latitude"]}, False,
                                    EARTH.mu, EARTH.radius, EARTH.j2)
    rates, _ = eom3d_spherical.rates({**st, "mass": mass, **f, **g_sph}, False, W)

    h = 1e-30
    cs, _ = frames.cartesian_to_spherical({"time": t + 1j * h, "position": pos + 1j * h * vel,
                                           "velocity": vel + 1j * h * acc}, False, W)
    _, jac = frames.cartesian_to_spherical({"time": t, "position": pos, "velocity": vel}, True, W)
    for k in SPHERICAL:
        expected = rates[k + "_rate"]
        np.testing.assert_allclose(cs[k].imag / h, expected, rtol=1e-12, atol=1e-18, err_msg=k)
        zero = np.zeros((n, 3))
        chain = (np.sum(jac.get((k, "position"), zero) * vel, axis=1)
                 + np.sum(jac.get((k, "velocity"), zero) * acc, axis=1)
                 + jac.get((k, "time"), 0.0))
        np.testing.assert_allclose(chain, expected, rtol=1e-11, atol=1e-16, err_msg=k)


# --------------------------------------------------------------------------- vacuum coasts
QUARTER = 0.25 * 2 * np.pi * np.sqrt((EARTH.radius + 300e3) ** 3 / EARTH.mu)


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_vacuum_coast_2d_conserves_energy_and_angular_momentum():
    def rhs(_, y):
        n1 = lambda a: np.atleast_1d(a)
        ins = {"radius": n1(y[0]), "speed": n1(y[2]), "flight_path_angle": n1(y[3]),
               "mass": n1(1e3), "thrust": n1(0.0), "drag": n1(0.0), "lift": n1(0.0),
               "pitch": n1(0.3), "gravity": n1(EARTH.mu / y[0] ** 2)}
        out, _ = eom2d.rates(ins, False, W)
        return [out["radius_rate"][0], out["longitude_rate"][0], out["speed_rate"][0],
                out["flight_path_angle_rate"][0]]

    r0 = EARTH.radius + 300e3
    y0 = [r0, 0.1, 7300.0, np.deg2rad(2.0)]  # ~7765 m/s inertial: slightly eccentric
    sol = solve_ivp(rhs, (0.0, QUARTER), y0, method="DOP853", rtol=1e-10, atol=1e-12,
                    dense_output=True)
    assert sol.success
    r, lon, v, gam = sol.y
    v_h = v * np.cos(gam) + W * r  # inertial horizontal velocity: v_rel + w x r
    energy = 0.5 * (v_h**2 + (v * np.sin(gam)) ** 2) - EARTH.mu / r
    mom = r * v_h
    assert np.ptp(r) > 20e3  # the orbit is not circular: the test exercises radial motion
    assert _rel(energy, energy[:1]) < 1e-8
    assert _rel(mom, mom[:1]) < 1e-8
    # Cross-check the planar form against the Cartesian conversion at the end point.
    cart, _ = frames.planar_to_cartesian({"time": sol.t[-1:], "radius": r[-1:],
                                          "longitude": lon[-1:], "speed": v[-1:],
                                          "flight_path_angle": gam[-1:]}, False, W)
    h_vec = np.cross(cart["position"][0], cart["velocity"][0])
    np.testing.assert_allclose(h_vec, [0.0, 0.0, mom[0]], rtol=1e-8, atol=1e-6 * mom[0])


def _coast_3d(j2):
    def rhs(_, y):
        st = {k: np.atleast_1d(val) for k, val in zip(SPHERICAL, y)}
        g, _ = gravity.j2_spherical({"radius": st["radius"], "latitude": st["latitude"]}, False,
                                    EARTH.mu, EARTH.radius, j2)
        zero = np.zeros(1)
        out, _ = eom3d_spherical.rates({**st, "mass": np.ones(1) * 1e3, "force_along": zero,
                                        "force_normal": zero, "force_lateral": zero, **g},
                                       False, W)
        return [out[k + "_rate"][0] for k in SPHERICAL]

    y0 = [EARTH.radius + 300e3, 0.3, np.deg2rad(20.0), 7300.0, np.deg2rad(1.5), np.deg2rad(40.0)]
    sol = solve_ivp(rhs, (0.0, QUARTER), y0, method="DOP853", rtol=1e-10, atol=1e-12)
    assert sol.success
    st = dict(zip(SPHERICAL, sol.y))
    cart, _ = frames.spherical_to_cartesian({"time": sol.t, **st}, False, W)
    pos, vel = cart["position"], cart["velocity"]
    r = np.linalg.norm(pos, axis=1)
    s_lat = pos[:, 2] / r
    potential = EARTH.mu / r * (1.0 - j2 * (EARTH.radius / r) ** 2 * 0.5 * (3 * s_lat**2 - 1))
    energy = 0.5 * np.sum(vel * vel, axis=1) - potential
    return st, energy, np.cross(pos, vel)


def test_vacuum_coast_3d_spherical_inclined_conserves_energy_and_momentum():
    st, energy, h = _coast_3d(0.0)
    assert np.ptp(st["latitude"]) > np.deg2rad(10.0)  # inclined, crosses latitudes
    assert _rel(energy, energy[:1]) < 1e-8
    assert _rel(h, np.broadcast_to(h[:1], h.shape)) < 1e-8
    # With J2 only the polar component of angular momentum (and the energy) is conserved.
    _, energy, h = _coast_3d(EARTH.j2)
    assert _rel(energy, energy[:1]) < 1e-8
    assert _rel(h[:, 2], h[:1, 2]) < 1e-8
    assert _rel(h[:, 0], h[:1, 0]) > 1e-5  # J2 really acts (the node regresses)


def test_vacuum_coast_cartesian_conserves_energy_and_momentum():
    def rhs(_, y):
        p, v = y[None, :3], y[None, 3:]
        g, _ = gravity.cartesian({"position": p}, False, EARTH.mu, EARTH.radius, 0.0)
        out, _ = eom3d_cartesian.rates({"velocity": v, "mass": np.ones(1) * 1e3,
                                        "thrust": np.zeros(1), "thrust_direction": v,
                                        "aerodynamic_force": 0.0 * v,
                                        "gravity_acceleration": g["gravity_acceleration"]}, False)
        return np.concatenate([out["position_rate"][0], out["velocity_rate"][0]])

    cart, _ = frames.spherical_to_cartesian(
        {"time": np.zeros(1), "radius": np.array([EARTH.radius + 300e3]), "longitude": np.zeros(1),
         "latitude": np.array([0.2]), "speed": np.array([7300.0]),
         "flight_path_angle": np.array([0.02]), "heading": np.array([0.7])}, False, W)
    y0 = np.concatenate([cart["position"][0], cart["velocity"][0]])
    sol = solve_ivp(rhs, (0.0, QUARTER), y0, method="DOP853", rtol=1e-10, atol=1e-9)
    assert sol.success
    pos, vel = sol.y[:3].T, sol.y[3:].T
    energy = 0.5 * np.sum(vel * vel, axis=1) - EARTH.mu / np.linalg.norm(pos, axis=1)
    h = np.cross(pos, vel)
    assert _rel(energy, energy[:1]) < 1e-8
    assert _rel(h, np.broadcast_to(h[:1], h.shape)) < 1e-8


# --------------------------------------------------------------------------- vertical rise
def test_vertical_rise_from_rest_matches_rocket_equation():
    """Constant g, no rotation, vacuum: v = -Isp g0 ln(1 - mdot t / m0) - g t."""
    planet = Planet(mu=EARTH.mu, radius=EARTH.radius, rotation_rate=0.0)
    g, isp, m0, mdot = 9.81, 300.0, 1.0e5, 400.0
    thrust = isp * G0 * mdot
    t_b = 0.7 * m0 / mdot

    def rhs(_, y):
        ins = {"radius": y[:1], "speed": y[1:2], "mass": y[2:3], "thrust": np.array([thrust]),
               "drag": np.zeros(1), "gravity": np.array([g]), "latitude": np.zeros(1)}
        out, _ = vertical_rise.rates(ins, False, planet.rotation_rate)
        return [out["radius_rate"][0], out["speed_rate"][0], -mdot]

    sol = solve_ivp(rhs, (0.0, t_b), [planet.radius, 0.0, m0], method="DOP853", rtol=1e-12,
                    atol=1e-10)
    assert sol.success
    k = mdot / m0
    x = 1.0 - k * t_b
    v_exact = -isp * G0 * np.log(x) - g * t_b
    h_exact = isp * G0 / k * (x * np.log(x) + k * t_b) - 0.5 * g * t_b**2
    assert sol.y[1, -1] == pytest.approx(v_exact, rel=1e-8)
    assert sol.y[0, -1] - planet.radius == pytest.approx(h_exact, rel=1e-8)


# --------------------------------------------------------------------------- Cartesian lift-off
LIFTOFF_LAT = np.deg2rad(28.5)
M0, MDOT, THRUST, AREA, CD, CLA = 5.0e5, 2000.0, 7.0e6, 20.0, 0.4, 2.0


def _liftoff(rho_sl, t_end=20.0):
    """Cartesian and vertical-rise lift-off from rest, thrust along the local up direction."""
    dens = lambda h: rho_sl * np.exp(-h / 8500.0)  # test atmosphere

    def rhs_cart(_, y):
        p, v, m = y[None, :3], y[None, 3:6], y[6]
        r = np.linalg.norm(p)
        up = p / r
        aero, _ = eom3d_cartesian.aero_force(
            {"position": p, "velocity": v, "density": np.atleast_1d(dens(r - EARTH.radius)),
             "drag_coefficient": np.atleast_1d(CD), "reference_area": np.atleast_1d(AREA),
             "lift_slope": np.atleast_1d(CLA), "thrust_direction": up}, False, W)
        out, _ = eom3d_cartesian.rates(
            {"velocity": v, "mass": np.atleast_1d(m), "thrust": np.atleast_1d(THRUST),
             "thrust_direction": up, "aerodynamic_force": aero["aerodynamic_force"],
             "gravity_acceleration": -EARTH.mu * p / r**3}, False)
        return np.concatenate([out["position_rate"][0], out["velocity_rate"][0], [-MDOT]])

    def rhs_vert(_, y):
        r, v, m = y
        ins = {"radius": np.atleast_1d(r), "speed": np.atleast_1d(v), "mass": np.atleast_1d(m),
               "thrust": np.atleast_1d(THRUST),
               "drag": np.atleast_1d(0.5 * dens(r - EARTH.radius) * AREA * CD * v * v),
               "gravity": np.atleast_1d(EARTH.mu / r**2), "latitude": np.atleast_1d(LIFTOFF_LAT)}
        out, _ = vertical_rise.rates(ins, False, W)
        return [out["radius_rate"][0], out["speed_rate"][0], -MDOT]

    st0 = {"time": np.zeros(1), "radius": np.array([EARTH.radius]), "longitude": np.array([-1.4]),
           "latitude": np.array([LIFTOFF_LAT]), "speed": np.zeros(1),
           "flight_path_angle": np.array([0.5 * np.pi]), "heading": np.zeros(1)}
    cart, _ = frames.spherical_to_cartesian(st0, False, W)
    y0 = np.concatenate([cart["position"][0], cart["velocity"][0], [M0]])
    sol = solve_ivp(rhs_cart, (0.0, t_end), y0, method="DOP853", rtol=1e-11, atol=1e-8)
    vert = solve_ivp(rhs_vert, (0.0, t_end), [EARTH.radius, 0.0, M0], method="DOP853",
                     rtol=1e-11, atol=1e-8)
    assert sol.success and vert.success
    p_end, v_end = sol.y[:3, -1], sol.y[3:6, -1]
    sph, _ = frames.cartesian_to_spherical({"time": np.array([t_end]), "position": p_end[None],
                                            "velocity": v_end[None]}, False, W)
    up, east, north = frames.local_basis(sph["longitude"] + W * t_end, sph["latitude"])
    v_rel = v_end - W * np.array([-p_end[1], p_end[0], 0.0])
    v_up, v_east, v_north = (float(np.dot(v_rel, e[0])) for e in (up, east, north))
    return {"h_cart": sph["radius"][0] - EARTH.radius, "h_vert": vert.y[0, -1] - EARTH.radius,
            "v_vert": vert.y[1, -1], "v_up": v_up, "v_east": v_east, "v_north": v_north,
            "t_end": t_end}


def test_cartesian_liftoff_from_rest_with_aero_matches_vertical_rise():
    """Lift-off from v_rel = 0 in the Cartesian form with drag and lift: the radial motion equals
    the vertical-rise form up to the radial Coriolis feedback it neglects (order w^2 t^2 ~ 1e-6
    after 20 s), and the aerodynamic jacobian is finite on the pad.
    """
    res = _liftoff(1.225)
    assert res["h_vert"] > 300.0
    assert res["h_cart"] == pytest.approx(res["h_vert"], rel=2e-6)
    assert res["v_up"] == pytest.approx(res["v_vert"], rel=2e-6)
    pos = EARTH.radius * np.array([[np.cos(LIFTOFF_LAT), 0.0, np.sin(LIFTOFF_LAT)]])
    pad = {"position": pos, "velocity": W * np.array([[0.0, pos[0, 0], 0.0]]),
           "density": np.ones(1), "drag_coefficient": np.ones(1) * CD,
           "reference_area": np.ones(1) * AREA, "lift_slope": np.ones(1) * CLA,
           "thrust_direction": pos / EARTH.radius}
    out, jac = eom3d_cartesian.aero_force(pad, True, W)
    np.testing.assert_allclose(out["aerodynamic_force"], 0.0, atol=1e-12)
    assert out["relative_speed"][0] == pytest.approx(eom3d_cartesian.SPEED_EPS, rel=1e-6)
    assert all(np.all(np.isfinite(d)) for d in jac.values())


def test_cartesian_vacuum_liftoff_drift_is_coriolis_and_centripetal():
    """What the vertical-rise form neglects: east velocity -2 w cos(lat) h from Coriolis (plus
    the Coriolis turning of the north drift, -w^3 r sin^2 cos t^2) and north velocity
    -w^2 r sin(lat) cos(lat) t from the horizontal centripetal acceleration. Remaining terms are
    of relative order h / r and w^2 t^2 (~1e-4).
    """
    res = _liftoff(0.0)
    assert res["h_cart"] == pytest.approx(res["h_vert"], rel=2e-6)
    sl, cl, t, r = np.sin(LIFTOFF_LAT), np.cos(LIFTOFF_LAT), res["t_end"], EARTH.radius
    v_east = -2.0 * W * cl * res["h_vert"] - W**3 * r * sl**2 * cl * t**2
    assert res["v_east"] == pytest.approx(v_east, rel=5e-4)
    assert res["v_north"] == pytest.approx(-W**2 * r * sl * cl * t, rel=1e-3)
