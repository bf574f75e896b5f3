"""Single shooting (seed section 6.8): right-hand sides vs the ODE group, propagation of the
seed's table 7 design, energy conservation in vacuum, failure reporting, COBYLA."""

import itertools
import runpy
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest

from launchtraj.components.guidance.bilinear_tangent import BilinearTangentGuidanceComp
from launchtraj.components.guidance.exponential_decay import ExponentialDecayGuidanceComp
from launchtraj.components.guidance.gravity_turn import GravityTurnGuidanceComp
from launchtraj.components.guidance.linear_pitch_over import LinearPitchOverGuidanceComp
from launchtraj.components.guidance.vertical_liftoff import VerticalLiftoffGuidanceComp
from launchtraj.constants import EARTH, G0, Planet
from launchtraj.odes.ascent_2d import Ascent2DODE
from launchtraj.odes.vertical_rise import VerticalRiseODE
from launchtraj.shooting import (
    SEED_SSTO,
    SEED_TABLE5_GUESS,
    SEED_TABLE7_OPTIMUM,
    AscentRHS,
    FinalConditions,
    PitchLaw,
    ShootingFailure,
    optimize,
    propagate,
)
from launchtraj.shooting.propagate import DEG, DesignParameters

PARTIALS_CASES = []  # no components: the shooting method calls the kernels directly

RNG = np.random.default_rng(20261213)
NN = 7
RATES = ("radius_rate", "longitude_rate", "speed_rate", "flight_path_angle_rate", "mass_rate")
VEHICLE_INPUTS = {"isp": SEED_SSTO.isp, "mass_flow_max": SEED_SSTO.mass_flow_max,
                  "nozzle_exit_area": SEED_SSTO.nozzle_exit_area,
                  "engine_count": SEED_SSTO.engine_count,
                  "reference_area": SEED_SSTO.reference_area}

# (component, its options, shooting law, static parameters, phase start and duration)
LAWS = [
    (VerticalLiftoffGuidanceComp, {}, "vertical_liftoff", {}, None),
    (LinearPitchOverGuidanceComp, {}, "linear_pitch_over",
     {"delta_theta_lpo": np.deg2rad(2.3)}, (9.4, 21.7)),
    (ExponentialDecayGuidanceComp, {}, "exponential_decay",
     {"delta_theta_lpo": np.deg2rad(1.9)}, (31.1, 18.3)),
    (ExponentialDecayGuidanceComp, {"normalized": False, "decay_rate": 3.5},
     "exponential_decay", {"delta_theta_lpo": np.deg2rad(4.1)}, (28.0, 12.0)),
    (GravityTurnGuidanceComp, {}, "gravity_turn", {}, None),
    (BilinearTangentGuidanceComp, {}, "bilinear_tangent",
     {"xi": -0.23, "pitch_initial": np.deg2rad(24.0), "pitch_final": np.deg2rad(-33.0)},
     (118.0, 104.0)),
    (BilinearTangentGuidanceComp, {"amplitude_base": 30.0}, "bilinear_tangent",
     {"xi": 0.61, "pitch_initial": np.deg2rad(41.0), "pitch_final": np.deg2rad(5.0)},
     (95.0, 140.0)),
]


def _random_states():
    # altitudes across the atmosphere layers and above, speeds sub- to hypersonic
    return {"radius": EARTH.radius + RNG.uniform(0.3e3, 180e3, NN),
            "longitude": RNG.uniform(0.0, 0.05, NN),
            "speed": RNG.uniform(40.0, 7300.0, NN),
            "flight_path_angle": np.deg2rad(RNG.uniform(-5.0, 89.0, NN)),
            "mass": RNG.uniform(40e3, 470e3, NN)}


CASES = [(*law, "standard") for law in LAWS] + [
    (*LAWS[2], "exponential_a"), (*LAWS[5], "exponential_b")]


@pytest.mark.parametrize("comp, comp_opts, law_name, params, timing, atmosphere", CASES,
                         ids=[f"{c[2]}-{i}-{c[5]}" for i, c in enumerate(CASES)])
def test_rhs_matches_ode_group(comp, comp_opts, law_name, params, timing, atmosphere):
    """Two wirings of the same kernels (OpenMDAO group, shooting closure) give the same rates."""
    states = _random_states()
    t_start, duration = timing if timing else (0.0, None)
    t = t_start + (RNG.uniform(0.0, duration, NN) if duration else RNG.uniform(0, 200, NN))
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", Ascent2DODE(num_nodes=NN, guidance=comp,
                                                guidance_options=comp_opts,
                                                atmosphere=atmosphere), promotes=["*"])
    prob.setup()
    for name, value in {**VEHICLE_INPUTS, **params}.items():
        prob.set_val(name, value)
    for name in ("radius", "speed", "flight_path_angle", "mass"):
        prob.set_val(name, states[name])
    if duration:
        prob.set_val("t_phase", t - t_start)
        prob.set_val("t_duration", duration)
    prob.run_model()

    law = PitchLaw(law_name, t_start, duration, params, comp_opts)
    f = AscentRHS(SEED_SSTO, atmosphere_model=atmosphere).planar(law)
    y = np.vstack([states[n] for n in ("radius", "longitude", "speed", "flight_path_angle",
                                       "mass")])
    got = np.array([f(t[k], y[:, k].copy()) for k in range(NN)]).T
    for i, name in enumerate(RATES):
        expected = prob.get_val(name)
        np.testing.assert_allclose(got[i], expected, rtol=1e-12, atol=1e-300, err_msg=name)


def test_vertical_rhs_matches_vertical_rise_ode_group():
    rng = np.random.default_rng(7)
    r = EARTH.radius + rng.uniform(0.0, 3e3, NN)
    v = rng.uniform(0.0, 150.0, NN)
    m = rng.uniform(400e3, 474e3, NN)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", VerticalRiseODE(num_nodes=NN), promotes=["*"])
    prob.setup()
    for name, value in {**VEHICLE_INPUTS, "radius": r, "speed": v, "mass": m}.items():
        prob.set_val(name, value)
    prob.run_model()
    rhs = AscentRHS(SEED_SSTO)
    got = np.array([rhs.vertical(0.0, np.array([r[k], v[k], m[k]])) for k in range(NN)]).T
    for i, name in enumerate(("radius_rate", "speed_rate", "mass_rate")):
        np.testing.assert_allclose(got[i], prob.get_val(name), rtol=1e-12, atol=1e-300,
                                   err_msg=name)


def test_vertical_rise_rhs_equals_planar_at_90_degrees():
    """At fpa = pitch = 90 deg the 2D EOM reduces to the vertical rise (radius, speed, mass)."""
    rhs = AscentRHS(SEED_SSTO)
    f2d = rhs.planar(PitchLaw("vertical_liftoff"))
    for r, v, m in zip(EARTH.radius + RNG.uniform(0.0, 3e3, 5), RNG.uniform(1.0, 120.0, 5),
                       RNG.uniform(400e3, 474e3, 5)):
        vert = rhs.vertical(0.0, np.array([r, v, m]))
        planar = f2d(0.0, np.array([r, 0.0, v, 0.5 * np.pi, m]))
        np.testing.assert_allclose(vert, planar[[0, 2, 4]], rtol=1e-14)
    # and the pad acceleration by hand: (G0 Isp mdot - A_e p0) / m0 - g0 + w^2 R
    m0 = SEED_SSTO.dry_mass + SEED_SSTO.propellant_mass
    acc = rhs.vertical(0.0, np.array([EARTH.radius, 0.0, m0]))[1]
    hand = ((G0 * 400.0 * 1990.0 - 10.0 * 101325.0) / m0 - EARTH.surface_gravity
            + EARTH.rotation_rate**2 * EARTH.radius)
    assert acc == pytest.approx(hand, rel=1e-9)


@pytest.fixture(scope="module")
def seed_optimum_history():
    return propagate(SEED_TABLE7_OPTIMUM)


def test_seed_table7_propagation_invariants(seed_optimum_history):
    hist = seed_optimum_history
    d = SEED_TABLE7_OPTIMUM
    mdot = SEED_SSTO.mass_flow
    t_b = d.m_p / mdot
    assert [p.name for p in hist.phases] == ["vertical_liftoff", "linear_pitch_over",
                                             "exponential_decay", "gravity_turn",
                                             "bilinear_tangent"]
    fs = hist.final_state
    assert hist.final_time == pytest.approx(t_b, rel=1e-14)
    # constant mass flow: m(t_f) = m0 - mdot t_b = m_e (the propellant is exhausted)
    assert fs["mass"] == pytest.approx(SEED_SSTO.dry_mass + d.m_p - mdot * t_b, rel=1e-9)
    assert fs["mass"] == pytest.approx(SEED_SSTO.dry_mass, rel=1e-9)
    p = {ph.name: ph for ph in hist.phases}
    # events: lift-off phase ends at h_lo, the gravity turn at 50 km
    assert p["vertical_liftoff"].states[0, -1] - EARTH.radius == pytest.approx(d.h_lo, abs=1e-6)
    assert p["gravity_turn"].states[0, -1] - EARTH.radius == pytest.approx(50e3, abs=1e-6)
    assert p["exponential_decay"].t_end - p["linear_pitch_over"].t_start == pytest.approx(
        d.delta_t_lpo + d.delta_t_edp, rel=1e-12)
    # states and pitch continuous across the vertical/lpo/edp/gt boundaries
    names = ["vertical_liftoff", "linear_pitch_over", "exponential_decay", "gravity_turn"]
    for a, b in itertools.pairwise(names):
        np.testing.assert_array_equal(p[a].states[:, -1], p[b].states[:, 0])
        assert p[a].pitch()[-1] == pytest.approx(p[b].pitch()[0], abs=1e-9), (a, b)
    assert p["linear_pitch_over"].pitch()[-1] == pytest.approx(
        p["linear_pitch_over"].states[3, -1] - d.delta_theta_lpo, abs=1e-12)
    # the bilinear tangent starts at pitch_gt_end + delta_theta_btl and ends at theta_btl_f
    btl = p["bilinear_tangent"].pitch()
    assert btl[0] == pytest.approx(p["gravity_turn"].pitch()[-1] + d.delta_theta_btl, abs=1e-9)
    assert btl[-1] == pytest.approx(d.theta_btl_f, abs=1e-9)
    # dense output reproduces the step values
    ph = p["gravity_turn"]
    np.testing.assert_allclose(ph.state(ph.t), ph.states, rtol=1e-12)


def test_seed_table7_final_state_is_a_near_orbit(seed_optimum_history):
    """The seed's optimum flown with our Cd(Mach) and atmosphere: an orbit-like end state.

    Seed table 8 (its own data): 200 km, 7320 m/s, 0 deg, 2.85 deg. With different drag and
    atmosphere the same parameters must still end in the neighbourhood: above 150 km, within the
    seed's 500 m/s speed and 15 deg flight-path tolerances of a 200 km circular orbit, and with
    the longitude of a ~220 s eastward ascent. Measured: 253.1 km, 7048.9 m/s, 6.65 deg, 2.59 deg.
    """
    fs = seed_optimum_history.final_state
    target = FinalConditions.circular_orbit(200e3)
    assert 150e3 < fs["radius"] - EARTH.radius < 350e3
    assert abs(fs["speed"] - target.speed) < 500.0
    assert abs(fs["flight_path_angle"]) < 15.0 * DEG
    assert 2.0 * DEG < fs["longitude"] < 3.5 * DEG


def test_whole_flight_interpolation(seed_optimum_history):
    """ShootingHistory.state/pitch pick the right phase; boundaries come from the later one."""
    hist = seed_optimum_history
    gt, btl = hist.phase("gravity_turn"), hist.phase("bilinear_tangent")
    t = np.array([0.0, 0.5 * (gt.t_start + gt.t_end), btl.t_start, hist.final_time])
    s = hist.state(t)
    np.testing.assert_allclose(s[:, 0], hist.phases[0].states[:, 0], rtol=1e-15)
    np.testing.assert_allclose(s[:, 1], gt.state(t[1])[:, 0], rtol=1e-15)
    np.testing.assert_allclose(s[:, 2], btl.states[:, 0], rtol=1e-12)
    np.testing.assert_allclose(s[:, 3], btl.states[:, -1], rtol=1e-12)
    assert hist.pitch(t)[2] == pytest.approx(btl.pitch()[0], abs=1e-12)
    with pytest.raises(ValueError, match="outside the flight"):
        hist.state([hist.final_time + 1.0])


def test_integration_tolerance_convergence(seed_optimum_history):
    """A 1 s maximum step (the seed's setting) changes the final state by < 1e-6 relative."""
    fine = propagate(SEED_TABLE7_OPTIMUM, max_step=1.0, dense_output=False).final_state
    coarse = seed_optimum_history.final_state
    for name in ("radius", "speed", "flight_path_angle", "longitude"):
        assert fine[name] == pytest.approx(coarse[name], rel=1e-6, abs=1e-9), name


def test_energy_equals_thrust_work_in_vacuum():
    """No drag, no rotation, constant thrust: d(v^2/2 - mu/r)/dt = (T/m) v cos(alpha)."""
    planet = Planet(mu=EARTH.mu, radius=EARTH.radius, rotation_rate=0.0)
    vehicle = SEED_SSTO.__class__(drag_coefficient_scale=0.0, nozzle_exit_area=0.0)
    hist = propagate(SEED_TABLE7_OPTIMUM, vehicle, planet)
    thrust = G0 * vehicle.isp * vehicle.mass_flow
    x, w = np.polynomial.legendre.leggauss(6)
    work = 0.0
    for ph in hist.phases:
        a, b = ph.t[:-1], ph.t[1:]
        tq = (0.5 * (b - a)[:, None] * (x + 1.0) + a[:, None]).ravel()
        wq = (0.5 * (b - a)[:, None] * w).ravel()
        s = ph.state(tq)
        alpha = ph.law.pitch(tq, s[3]) - s[3]
        work += np.sum(wq * thrust / s[4] * s[2] * np.cos(alpha))
    s0, s1 = hist.phases[0].states[:, 0], hist.phases[-1].states[:, -1]
    energy = [0.5 * s[2] ** 2 - planet.mu / s[0] for s in (s0, s1)]
    assert energy[1] - energy[0] == pytest.approx(work, rel=1e-7)


def test_failures_are_reported():
    # thrust-to-weight below 1 at the pad (m0 = 835 t)
    heavy = DesignParameters(**{**SEED_TABLE7_OPTIMUM.__dict__, "m_p": 800e3})
    with pytest.raises(ShootingFailure, match="no lift-off") as err:
        propagate(heavy)
    assert err.value.phase == "vertical_liftoff"
    # burnout (0.5 s, ~22 m) before h_lo
    short = DesignParameters(**{**SEED_TABLE7_OPTIMUM.__dict__, "m_p": 1e3})
    hist = propagate(short, raise_on_failure=False)
    assert not hist.ok and hist.failure.phase == "vertical_liftoff"
    assert "not reached before burnout" in hist.failure.reason
    assert hist.final_time == pytest.approx(1e3 / 1990.0, rel=1e-12)
    # burnout (2.5 s) after h_lo but before the end of the pitch-over
    short = DesignParameters(**{**SEED_TABLE7_OPTIMUM.__dict__, "m_p": 5e3})
    with pytest.raises(ShootingFailure, match="after burnout") as err:
        propagate(short)
    assert err.value.phase == "linear_pitch_over"
    assert err.value.history.phases[0].name == "vertical_liftoff"
    # gravity turn never reaching its altitude before burnout / apogee
    hist = propagate(SEED_TABLE7_OPTIMUM, gravity_turn_altitude=2000e3, raise_on_failure=False)
    assert not hist.ok and hist.failure.phase == "gravity_turn"
    assert [p.name for p in hist.phases][-1] == "gravity_turn"


def test_speed_targets():
    """Seed table 3's 7319.16 m/s is sqrt(mu/r) - w R_e; the orbit's relative speed is w r."""
    orbit = FinalConditions.circular_orbit(200e3)
    seed = FinalConditions.circular_orbit(200e3, speed_convention="seed")
    r = EARTH.radius + 200e3
    assert orbit.speed == pytest.approx(np.sqrt(EARTH.mu / r) - EARTH.rotation_rate * r,
                                        rel=1e-15)
    assert seed.speed == pytest.approx(7319.16, abs=0.01)
    assert orbit.speed == pytest.approx(7304.58, abs=0.01)


def test_example_shooting_quick_run_meets_table3_conditions():
    """examples/ssto_seed/shooting.py, quick mode: COBYLA from seed table 5, table 3 tolerances.

    The loose speed and angle tolerances (500 m/s, 15 deg) let the optimizer cut m_p far below
    the initial 472.6 t; measured 82 evaluations, ~5 s, m_p = 370 t (table 5's lower bound).
    The full example (four cases, ~100 s) is reported in docs/shooting.md.
    """
    example = Path(__file__).parents[1] / "examples" / "ssto_seed" / "shooting.py"
    results = runpy.run_path(str(example))["main"](quick=True)
    assert list(results) == ["table 3, orbit speed"]
    _check_table3_result(results["table 3, orbit speed"], maxiter=3000)


def test_cobyla_default_settings_from_seed_guess():
    """optimize() defaults (rhobeg 0.05, tol 1e-4): measured 66 evaluations, ~4 s."""
    _check_table3_result(optimize(SEED_TABLE5_GUESS, maxiter=300), maxiter=300)


def _check_table3_result(res, maxiter):
    assert res.converged and res.success
    fs = res.final_state
    target = FinalConditions.circular_orbit(200e3)
    tol = 1e-3  # catol, in units of each tolerance
    assert abs(fs["radius"] - target.radius) <= 2e3 * (1 + tol)
    assert abs(fs["speed"] - target.speed) <= 500.0 * (1 + tol)
    assert abs(fs["flight_path_angle"]) <= 15.0 * DEG * (1 + tol)
    assert res.design.m_p < SEED_TABLE5_GUESS.m_p - 50e3
    assert fs["mass"] == pytest.approx(SEED_SSTO.dry_mass, rel=1e-9)
    assert res.nfev <= maxiter and res.wall_time > 0.0
