"""Guidance-law phase builders, the vertical-rise ODE and the seed's linked SSTO trajectory.

Phases alone: each builder gives a phase that sets up with either transcription, and its ODE
evaluates the guidance law as a function of local phase time and duration (checked against the
closed-form law, so the ``t_phase`` / ``t_duration`` wiring is tested). The linked trajectory:
IPOPT converges, the final state meets the target, the mass bookkeeping is exact, pitch is
continuous where it must be, and ``simulate()`` agrees with the collocation.
"""

import itertools
import warnings

import dymos as dm
import numpy as np
import openmdao.api as om
import pytest
from partials import worst_relative_error

from launchtraj import ascent
from launchtraj.constants import EARTH, G0
from launchtraj.odes.vertical_rise import VerticalRiseODE
from launchtraj.phases import (
    GUIDANCE_PHASE_BUILDERS,
    STATES_2D,
    STATES_VERTICAL,
    make_transcription,
    set_phase_guess,
)

CASE = ascent.AscentCase()
ESTIMATES = ascent.rough_estimate(CASE)
VEHICLE = CASE.vehicle
MDOT = VEHICLE["mass_flow_max"] * VEHICLE["engine_count"]

BUILDERS = GUIDANCE_PHASE_BUILDERS


def test_make_transcription_names_and_instances():
    assert isinstance(make_transcription("radau", 4, 3), dm.Radau)
    assert isinstance(make_transcription("Gauss-Lobatto", 4, 3), dm.GaussLobatto)
    tx = dm.GaussLobatto(num_segments=2, order=5)
    assert make_transcription(tx, 4, 3) is tx
    with pytest.raises(ValueError, match="odd order"):
        make_transcription("gauss-lobatto", 4, 4)
    with pytest.raises(ValueError, match="unknown transcription"):
        make_transcription("birkhoff-ish", 4, 3)


def test_vertical_rise_ode_partials_and_pad_acceleration():
    """Whole group vs complex step; at rest on the pad v' = (T - 0)/m - g + w^2 R."""
    nn = 4
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", VerticalRiseODE(num_nodes=nn), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name in ("isp", "mass_flow_max", "nozzle_exit_area", "engine_count",
                 "reference_area"):
        prob.set_val(name, VEHICLE[name])
    prob.set_val("latitude", 0.0)
    prob.set_val("radius", EARTH.radius + np.array([0.0, 80.0, 150.0, 260.0]))
    prob.set_val("speed", np.array([0.0, 25.0, 37.0, 51.0]))
    prob.set_val("mass", np.array([473.4e3, 465e3, 460e3, 452e3]))
    prob.run_model()
    thrust0 = G0 * 400.0 * 1990.0 - 10.0 * 101325.0
    expected = thrust0 / 473.4e3 - EARTH.mu / EARTH.radius**2 \
        + EARTH.rotation_rate**2 * EARTH.radius
    assert prob.get_val("speed_rate")[0] == pytest.approx(expected, rel=1e-6)
    assert prob.get_val("drag")[0] == 0.0
    assert np.all(prob.get_val("mass_rate") == -1990.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", om.DerivativesWarning)
        data = prob.check_partials(method="cs", out_stream=None, compact_print=True)
    assert worst_relative_error(data) < 1e-9


def _single_phase(name, transcription):
    est = ESTIMATES[name]
    phase = BUILDERS[name](est, VEHICLE, transcription=transcription, num_segments=3, order=3)
    phase.add_timeseries_output("speed_rate", units="m/s**2")
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("phase", phase)
    prob.setup()
    set_phase_guess(phase, est, STATES_VERTICAL if name == "liftoff" else STATES_2D)
    for pname, val in est.parameters.items():
        phase.set_parameter_val(pname, val)
    prob.run_model()
    return prob, phase, est


@pytest.mark.parametrize("transcription", ["radau", "gauss-lobatto"])
@pytest.mark.parametrize("name", list(BUILDERS))
def test_single_phase_builds_and_evaluates_its_guidance_law(name, transcription):
    prob, phase, est = _single_phase(name, transcription)
    ts = "phase.timeseries."
    t = prob.get_val(ts + "time")[:, 0]
    tau = (t - est.t_initial) / est.duration
    assert tau[0] == pytest.approx(0.0, abs=1e-12) and tau[-1] == pytest.approx(1.0)
    assert np.all(np.isfinite(prob.get_val(ts + "speed_rate")))
    # Scaling comes from the estimate: the scaled states span about [0, 1] over the phase.
    for state in ("radius", "mass"):
        opts = phase.state_options[state]
        lo, hi = sorted((est.initial[state], est.final[state]))
        assert opts["ref0"] <= lo + 1e-6 and opts["ref"] >= hi - 1e-6
    if name == "liftoff":
        speed = prob.get_val(ts + "speed")[:, 0]
        assert speed[0] == 0.0  # starts from rest: no 1/v anywhere
        return
    gamma = prob.get_val(ts + "flight_path_angle")[:, 0]
    pitch = prob.get_val(ts + "pitch")[:, 0]
    par = est.parameters
    if name == "pitch_over":  # seed eq 6.6
        expected = gamma - par["delta_theta_lpo"] * tau
    elif name == "decay":  # seed eq 6.7, normalized to reach zero
        k = 3.0
        expected = gamma - par["delta_theta_lpo"] * (np.exp(-k * tau) - np.exp(-k)) \
            / (1.0 - np.exp(-k))
    elif name == "gravity_turn":  # seed eq 6.8
        expected = gamma
    else:  # seed eq 6.9 with A = 100**xi
        a = 100.0 ** par["xi"]
        t0, tf = np.tan(par["pitch_initial"]), np.tan(par["pitch_final"])
        expected = np.arctan((a * t0 + (tf - a * t0) * tau) / (a + (1.0 - a) * tau))
    np.testing.assert_allclose(pitch, expected, rtol=0, atol=1e-12)
    if name in ("pitch_over", "decay", "bilinear_tangent"):
        assert list(phase.time_options["time_phase_targets"]) == ["t_phase"]
        assert list(phase.time_options["t_duration_targets"]) == ["t_duration"]


def test_rough_estimate_is_consistent():
    est = ESTIMATES
    m0 = VEHICLE["dry_mass"] + ascent.SEED_DESIGN["propellant_mass"]
    assert est["liftoff"].initial["mass"] == pytest.approx(m0)
    burn = sum(e.duration for e in est.values())
    assert burn == pytest.approx(ascent.SEED_DESIGN["propellant_mass"] / MDOT, rel=1e-12)
    fin = est["bilinear_tangent"].final
    assert fin["radius"] - EARTH.radius == pytest.approx(200e3, rel=1e-3)
    assert fin["speed"] == pytest.approx(CASE.target_speed, rel=1e-12)
    assert fin["mass"] == pytest.approx(VEHICLE["dry_mass"], rel=1e-9)
    assert est["gravity_turn"].final["radius"] - EARTH.radius == pytest.approx(50e3, rel=1e-3)
    names = list(est)
    for a, b in itertools.pairwise(names):
        for s in STATES_2D:
            assert est[a].final[s] == est[b].initial[s]


def test_circular_target_speed():
    # Circular orbit at 200 km: 7784.26 m/s inertial (sqrt(mu/r)), minus w r = 479.68 m/s.
    v = ascent.circular_relative_speed(200e3)
    r = EARTH.radius + 200e3
    assert v + EARTH.rotation_rate * r == pytest.approx(7784.26, abs=0.01)
    assert v == pytest.approx(7304.58, abs=0.01)
    # The seed's 7319.16 m/s (table 3) is sqrt(mu/r) - w R: the surface's rotation speed.
    assert np.sqrt(EARTH.mu / r) - EARTH.rotation_rate * EARTH.radius == pytest.approx(
        7319.16, abs=0.01)


@pytest.fixture(scope="module")
def solutions():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return {tx: ascent.solve(transcription=tx, simulate=True)
                for tx in ("radau", "gauss-lobatto")}


@pytest.fixture(params=["radau", "gauss-lobatto"])
def solved(request, solutions):
    return solutions[request.param]


def _ts(prob, phase, name):
    return prob.get_val(f"traj.{phase}.timeseries.{name}")[:, 0]


def test_linked_trajectory_converges_to_target(solved):
    assert solved["success"] and solved["ipopt_status"] == 0, solved["ipopt_message"]
    fin = solved["final"]
    assert fin["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-4)
    assert fin["speed"] == pytest.approx(CASE.target_speed, abs=1e-6)
    assert fin["flight_path_angle"] == pytest.approx(0.0, abs=1e-9)
    assert fin["mass"] == pytest.approx(VEHICLE["dry_mass"], abs=1e-4)
    prob = solved["prob"]
    # Full throttle all along: propellant = mass flow * burn time, exactly.
    assert solved["propellant_mass"] == pytest.approx(MDOT * fin["time"], rel=1e-9)
    # Gravity turn ends at 50 km, lift-off at the h_lo design variable, within its bounds.
    assert _ts(prob, "gravity_turn", "altitude")[-1] == pytest.approx(50e3, abs=1e-4)
    h_lo = solved["design"]["liftoff_altitude"]
    assert _ts(prob, "liftoff", "altitude")[-1] == pytest.approx(h_lo, abs=1e-5)
    assert 150.0 - 1e-6 <= h_lo <= 300.0 + 1e-6
    # Seed table 7 found 438.4 t with the seed's drag table, atmosphere and a 14.6 m/s higher
    # target speed; the same vehicle here needs a few percent less (see docs/phases.md).
    assert 0.90 < solved["propellant_mass"] / 438.4e3 < 1.0
    # Seed table 8: final longitude 2.85 deg.
    assert np.rad2deg(fin["longitude"]) == pytest.approx(2.85, abs=0.15)


def test_state_and_pitch_continuity_across_phases(solved):
    prob = solved["prob"]
    phases = ascent.PHASES
    for a, b in itertools.pairwise(phases):
        states = ("radius", "speed", "mass") if a == "liftoff" else STATES_2D
        for s in ("time", *states):
            assert _ts(prob, a, s)[-1] == pytest.approx(_ts(prob, b, s)[0], rel=1e-9, abs=1e-9)
    po_pitch = _ts(prob, "pitch_over", "pitch")
    assert po_pitch[0] == pytest.approx(0.5 * np.pi, abs=1e-12)  # out of the vertical rise
    assert po_pitch[-1] == pytest.approx(_ts(prob, "decay", "pitch")[0], abs=1e-9)
    assert _ts(prob, "decay", "pitch")[-1] == pytest.approx(
        _ts(prob, "gravity_turn", "pitch")[0], abs=1e-9)
    jump = _ts(prob, "bilinear_tangent", "pitch")[0] - _ts(prob, "gravity_turn", "pitch")[-1]
    assert jump == pytest.approx(solved["design"]["delta_theta_btl"], abs=1e-12)
    assert abs(jump) <= np.deg2rad(60.0) + 1e-8


def test_simulate_matches_collocation(solved):
    assert solved["simulate"]["worst"] < 1e-3, solved["simulate"]["per_phase"]


def test_transcriptions_agree_on_propellant_mass(solutions):
    # Two discretizations of the same problem (24 vs 32 nodes per 10 segments, different
    # defect placement) land on the same optimum to a fraction of a per mille.
    a, b = (solutions[tx]["propellant_mass"] for tx in ("radau", "gauss-lobatto"))
    assert a == pytest.approx(b, rel=2e-3)


def test_fine_grid_optimum_flies_to_the_target_in_the_shooting_propagation():
    """Second method, end to end: the shooting module (solve_ivp with events, RHS built from
    the kernels, no Dymos) flies the collocation optimum's design vector through all five
    phases. ``simulate()`` restarts each phase from its collocated initial state, so this is
    the stricter check; the mismatch shrinks with the grid (coarse 0.6 km, fine 17 m)."""
    from launchtraj.shooting import DesignParameters, propagate

    fine = {"liftoff": 3, "pitch_over": 8, "decay": 12, "gravity_turn": 12,
            "bilinear_tangent": 20}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = ascent.solve(transcription="radau", num_segments=fine, simulate=False)
    assert res["success"]
    d = res["design"]
    design = DesignParameters(d["liftoff_altitude"], d["delta_theta_lpo"],
                              d["pitch_over_duration"], d["decay_duration"], d["xi"],
                              d["delta_theta_btl"], d["pitch_final"], res["propellant_mass"])
    hist = propagate(design, rtol=1e-10)
    fin = hist.final_state
    assert fin["radius"] - EARTH.radius == pytest.approx(200e3, abs=100.0)
    assert fin["speed"] == pytest.approx(CASE.target_speed, abs=1.0)
    assert np.rad2deg(fin["flight_path_angle"]) == pytest.approx(0.0, abs=0.01)
    assert hist.final_time == pytest.approx(res["final"]["time"], rel=1e-9)


def test_fixed_delta_theta_btl_is_the_pitch_step_into_the_bilinear_tangent_phase():
    step = np.deg2rad(0.9)  # seed table 7
    case = ascent.AscentCase(design=dict(ascent.SEED_DESIGN, delta_theta_btl_fixed=step))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = ascent.solve(case, simulate=False)
    assert res["success"], res["ipopt_message"]
    prob = res["prob"]
    jump = _ts(prob, "bilinear_tangent", "pitch")[0] - _ts(prob, "gravity_turn", "pitch")[-1]
    assert jump == pytest.approx(step, abs=1e-9)
    # The free optimum is 418.2 t; fixing the step costs only tens of kilograms (measured 24).
    assert res["propellant_mass"] > 417.5e3
    assert res["final"]["speed"] == pytest.approx(CASE.target_speed, abs=1e-6)


def test_total_derivatives_match_finite_differences():
    """Every objective/constraint vs design-variable block of the linked trajectory, including
    the static-target parameters, the time targets and the linkages (DESIGN.md: MDAO)."""
    tiny = {"liftoff": 2, "pitch_over": 2, "decay": 2, "gravity_turn": 2,
            "bilinear_tangent": 3}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob, _, _ = ascent.build_problem(num_segments=tiny)
        prob.run_model()
        data = prob.check_totals(method="fd", form="central", step=1e-6, step_calc="rel_avg",
                                 out_stream=None, compact_print=True, driver_scaling=False)
    assert len(data) > 100
    assert worst_relative_error(data) < 1e-4  # measured 2e-6: the central-difference truncation error
