"""Shooting-propagation initial guess (launchtraj.initial_guess), and collocation vs shooting.

- The guess puts the propagated states (and pitch) on every phase's nodes exactly, and its
  collocation defects are far below those of the linear sketch (what seed section 7.2 hoped).
- With the guess (the default) the guidance plan converges to the target.
- Second method: the shooting optimizer (COBYLA, launchtraj.shooting) restricted to the same
  guidance laws finds the collocation optimum's propellant mass to 0.5 %, with final-condition
  tolerances tight enough (50 m, 0.5 m/s, 0.01 deg) that the band cannot buy propellant.
- An infeasible problem (a vehicle that cannot lift its own dry mass) ends with success False
  and converged False, without raising.
"""

import warnings

import numpy as np
import pytest

from launchtraj import ascent, initial_guess
from launchtraj.constants import EARTH
from launchtraj.shooting import SEED_TABLE7_OPTIMUM, FinalConditions, optimize

DEG = np.pi / 180.0
CASE = ascent.AscentCase()


def _build(**kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob, traj, case = ascent.build_problem(**kw)
        prob.run_model()
    return prob, traj, case


def test_design_from_case_is_seed_table7():
    np.testing.assert_allclose(initial_guess.design_from_case(CASE).as_array(),
                               SEED_TABLE7_OPTIMUM.as_array(), rtol=1e-12)


@pytest.mark.parametrize("plan", ["guidance", "free_pitch_throttle"])
def test_guess_is_the_propagation_at_every_node(plan):
    prob, traj, _ = _build(plan=plan, guess="shooting")
    assert prob.guess_info["kind"] == "shooting"
    hist = prob.guess_info["history"]
    pairs = (dict(zip(ascent.PHASES, initial_guess.GUIDANCE_PHASE_MAP.values()))
             if plan == "guidance" else {"liftoff": "vertical_liftoff", "ascent": None})
    rows = {"radius": 0, "longitude": 1, "speed": 2, "flight_path_angle": 3, "mass": 4}
    for name, shooting_name in pairs.items():
        t = prob.get_val(f"traj.{name}.timeseries.time")[:, 0]
        fun = hist.state if shooting_name is None else hist.phase(shooting_name).state
        if shooting_name is not None:
            ph = hist.phase(shooting_name)
            assert t[0] == pytest.approx(ph.t_start, abs=1e-9)
            assert t[-1] == pytest.approx(ph.t_end, abs=1e-9)
        y = fun(t)
        states = ("radius", "speed", "mass") if name == "liftoff" else rows
        for s in states:
            got = prob.get_val(f"traj.{name}.timeseries.{s}")[:, 0]
            # Radau: the state input nodes are all the nodes, so the values are exact.
            np.testing.assert_allclose(got, y[rows[s]], rtol=1e-12, atol=1e-9, err_msg=s)
    if plan != "guidance":
        # Controls: the values at the control input nodes (Radau: the end node of a segment
        # is an extrapolation of its collocation nodes, not an input).
        gd = traj.phases.ascent.options["transcription"].grid_data
        t0 = prob.get_val("traj.ascent.t_initial")[0]
        dur = prob.get_val("traj.ascent.t_duration")[0]
        t_in = t0 + 0.5 * (gd.node_ptau[gd.subset_node_indices["control_input"]] + 1.0) * dur
        pitch = prob.get_val("traj.ascent.controls:pitch")[:, 0]
        assert pitch.size == t_in.size
        np.testing.assert_allclose(pitch, hist.pitch(t_in), atol=1e-12)
        np.testing.assert_allclose(prob.get_val("traj.ascent.controls:throttle"), 1.0)
    assert prob.get_val("traj.liftoff.parameter_vals:liftoff_altitude")[0, 0] == \
        pytest.approx(SEED_TABLE7_OPTIMUM.h_lo)


def _worst_defect(prob, traj, phases):
    worst = 0.0
    for name in phases:
        phase = traj.phases._get_subsystem(name)
        for s, opts in phase.state_options.items():
            d = prob.get_val(f"traj.phases.{name}.collocation_constraint.defects:{s}")
            worst = max(worst, float(np.abs(d).max() / opts["defect_ref"]))
    return worst


@pytest.mark.parametrize("plan", ["guidance", "free_pitch"])
def test_shooting_guess_has_far_smaller_defects_than_the_sketch(plan):
    shoot = _build(plan=plan, guess="shooting")
    rough = _build(plan=plan, guess="rough")
    d_shoot = _worst_defect(shoot[0], shoot[1], ascent.PLANS[plan])
    d_rough = _worst_defect(rough[0], rough[1], ascent.PLANS[plan])
    # Measured: guidance 1.0e-3 vs 0.17, free pitch 2.5e-3 vs 0.17 (scaled by defect_ref).
    assert d_shoot < 0.02 * d_rough, (d_shoot, d_rough)


def test_unknown_guess_is_rejected():
    with pytest.raises(ValueError, match="guess must be"):
        ascent.build_problem(guess="linear")


@pytest.fixture(scope="module")
def guidance_shooting_guess():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ascent.solve(plan="guidance", guess="shooting", simulate=True)


def test_guidance_plan_converges_from_the_shooting_guess(guidance_shooting_guess):
    res = guidance_shooting_guess
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert res["guess"] == "shooting"
    assert res["final"]["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-3)
    assert res["final"]["speed"] == pytest.approx(CASE.target_speed, abs=1e-5)
    assert res["simulate"]["worst"] < 1e-3


def test_shooting_and_collocation_agree_on_the_guidance_laws(guidance_shooting_guess):
    """COBYLA starts from seed table 7 (438.4 t, 253 km in our models), not from the
    collocation optimum, so it must find the minimum on its own. Tolerances 50 m / 0.5 m/s /
    0.01 deg instead of seed table 3's band: with 2 km it ends low and saves ~3.7 t."""
    col = guidance_shooting_guess
    target = FinalConditions.circular_orbit(tol_radius=50.0, tol_speed=0.5,
                                            tol_flight_path_angle=0.01 * DEG)
    res = optimize(SEED_TABLE7_OPTIMUM, target=target, rhobeg=0.05, maxiter=400)
    assert res.converged, res.message
    # Measured: shooting 418.02 t vs collocation (default grid) 417.96 t, 0.015 %.
    assert res.design.m_p == pytest.approx(col["propellant_mass"], rel=5e-3)
    assert res.design.m_p < 0.97 * SEED_TABLE7_OPTIMUM.m_p  # it moved, it did not stay put


def test_infeasible_problem_is_reported_not_raised():
    """Dry mass 700 t: the pad thrust (6.8 MN) cannot lift even the empty vehicle."""
    veh = dict(ascent.SEED_SSTO_VEHICLE, dry_mass=700.0e3)
    case = ascent.AscentCase(vehicle=veh)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = ascent.solve(case, num_segments=2, driver_options={"max_iter": 200})
    assert res["guess"].startswith("rough (shooting failed")  # no lift-off to propagate
    assert res["success"] is False and res["converged"] is False
    assert res["ipopt_status"] not in (0, 1)
    assert res["simulate"] is None


def test_guessed_controls_lie_within_their_bounds():
    """Throttle 1 interpolated onto the control nodes must not end one rounding error above 1."""
    prob, _, _ = ascent.build_problem(plan="free_pitch_throttle",
                                      num_segments=ascent.FREE_SEED_SEGMENTS)
    values = prob.driver.get_design_var_values(driver_scaling=False)
    for name in ("traj.ascent.controls:throttle", "traj.ascent.controls:pitch"):
        meta = prob.driver._designvars[name]
        assert np.all(values[name] >= meta["lower"]), name
        assert np.all(values[name] <= meta["upper"]), name
    np.testing.assert_allclose(prob.get_val("traj.ascent.controls:throttle"), 1.0, rtol=1e-12)
