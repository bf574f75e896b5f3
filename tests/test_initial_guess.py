"""The automatic initial guess (the propagated plan, ``shooting.flight`` and
``trajectory.guess``), and collocation vs shooting.

- The mission's default design is the seed's table 7 optimum, and the mission propagation
  (``shooting.flight``) flies it as the seed's shooting propagation (``shooting.propagate``)
  does, phase end by phase end.
- The guess puts the propagated states (and pitch) on every phase's nodes exactly, and its
  collocation defects are far below those of the linear sketch between the same phase ends
  (seed section 7.2's guess; what its authors hoped the shooting result would improve).
- From the guess the guidance plan converges to the target.
- Second method: the shooting optimizer (COBYLA, launchtraj.shooting) restricted to the same
  guidance laws finds the collocation optimum's propellant mass to 0.5 %, with final-condition
  tolerances tight enough (50 m, 0.5 m/s, 0.01 deg) that the band cannot buy propellant.
- An infeasible problem (a propellant cap below the plan's minimum) ends with success False
  and converged False, without raising; a vehicle that cannot lift off is rejected by the
  mission's validation before any solve.
"""

import numpy as np
import pytest
from missions import quiet, revised
from pydantic import ValidationError

from launchtraj.constants import EARTH
from launchtraj.mission.design import LAW_PARAMETERS, resolved
from launchtraj.mission.presets import seed_ssto
from launchtraj.phases import set_phase_guess
from launchtraj.shooting import SEED_TABLE7_OPTIMUM, FinalConditions, optimize, propagate
from launchtraj.shooting.flight import guess_flight
from launchtraj.trajectory.builder import estimates, phase_states
from launchtraj.trajectory.solve import build_problem, solve

DEG = np.pi / 180.0
MISSION = seed_ssto()
TARGET = MISSION.target.insertion(EARTH)
ROWS = {"radius": 0, "longitude": 1, "speed": 2, "flight_path_angle": 3, "mass": 4}
SHOOTING_PHASES = {"liftoff": "vertical_liftoff", "pitch_over": "linear_pitch_over",
                   "decay": "exponential_decay", "gravity_turn": "gravity_turn",
                   "bilinear_tangent": "bilinear_tangent"}
"""Plan phase of ``seed_ssto()`` -> phase of the seed's shooting propagation."""


def _build(mission):
    prob, group = quiet(build_problem, mission)
    quiet(prob.run_model)
    return prob, group


def test_default_design_is_seed_table7():
    values = {}
    for spec in MISSION.plan.phases:
        for key in LAW_PARAMETERS[spec.kind]:
            values[key] = resolved(key, spec.design.get(key))[0]
    d = SEED_TABLE7_OPTIMUM
    expected = {"liftoff_altitude_m": d.h_lo, "delta_theta_lpo_deg": d.delta_theta_lpo,
                "pitch_over_duration_s": d.delta_t_lpo, "decay_duration_s": d.delta_t_edp,
                "xi": d.xi, "delta_theta_btl_deg": d.delta_theta_btl,
                "pitch_final_deg": d.theta_btl_f}
    assert set(values) == set(expected)
    for key, val in expected.items():
        assert values[key] == pytest.approx(val, rel=1e-12), key
    assert MISSION.vehicle.stage("ssto").propellant_mass_kg == pytest.approx(d.m_p, rel=1e-12)


def test_mission_propagation_flies_as_the_seed_shooting_propagation():
    """Two propagators of the same laws (``shooting.flight`` for any plan,
    ``shooting.propagate`` for the seed's five phases), both RK45 at rtol 1e-8 on the kernel
    right-hand sides: every phase ends at the same time and state. The seed design burns out
    before the orbit's energy is reached, so both end the last phase at burnout."""
    flight = guess_flight(MISSION)
    hist = propagate(SEED_TABLE7_OPTIMUM, dense_output=True)
    assert flight.ok and hist.ok
    # Compared on the scale of the ascent (km, rad, km/s, rad, 100 t) to 1e-6: the integration
    # error at rtol 1e-8 over 220 s, while any difference in a law, an end event or the mass
    # flow would show at 1e-3 or more. (Measured: identical to 1e-10 kg.)
    scale = np.array([1.0e3, 1.0, 1.0e3, 1.0, 1.0e5])
    for name, shooting_name in SHOOTING_PHASES.items():
        mine, seed = flight.phases[name], hist.phase(shooting_name)
        assert mine.t_start == pytest.approx(seed.t_start, abs=1e-9)
        assert mine.t_end == pytest.approx(seed.t_end, abs=1e-9)
        y_mine = mine.state(mine.t_end)[:, 0]
        y_seed = seed.state(seed.t_end)[:, 0]
        np.testing.assert_allclose(y_mine / scale, y_seed / scale, rtol=0.0, atol=1e-6,
                                   err_msg=name)


@pytest.mark.parametrize("plan", ["guidance", "free_pitch_throttle"])
def test_guess_is_the_propagation_at_every_node(plan):
    prob, group = _build(seed_ssto(plan))
    assert prob.guess_info["kind"] == "propagation"
    flight = group.flight
    for i, spec in enumerate(group.mission.plan.phases):
        name = spec.name
        flown = flight.phases[name]
        t = prob.get_val(f"traj.{name}.timeseries.time")[:, 0]
        assert t[0] == pytest.approx(flown.t_start, abs=1e-9)
        assert t[-1] == pytest.approx(flown.t_end, abs=1e-9)
        y = flown.state(t)
        for s in phase_states(group.mission, i):
            got = prob.get_val(f"traj.{name}.timeseries.{s}")[:, 0]
            # Radau: the state input nodes are all the nodes, so the values are exact.
            np.testing.assert_allclose(got, y[ROWS[s]], rtol=1e-12, atol=1e-9, err_msg=s)
    if plan != "guidance":
        # Controls: the values at the control input nodes (Radau: the end node of a segment
        # is an extrapolation of its collocation nodes, not an input).
        gd = group.traj.phases.ascent.options["transcription"].grid_data
        t0 = prob.get_val("traj.ascent.t_initial")[0]
        dur = prob.get_val("traj.ascent.t_duration")[0]
        t_in = t0 + 0.5 * (gd.node_ptau[gd.subset_node_indices["control_input"]] + 1.0) * dur
        pitch = prob.get_val("traj.ascent.controls:pitch")[:, 0]
        assert pitch.size == t_in.size
        np.testing.assert_allclose(pitch, flight.phases["ascent"].pitch(t_in), atol=1e-12)
        np.testing.assert_allclose(prob.get_val("traj.ascent.controls:throttle"), 1.0)
    assert prob.get_val("traj.liftoff.parameter_vals:liftoff_altitude")[0, 0] == \
        pytest.approx(SEED_TABLE7_OPTIMUM.h_lo)


def _worst_defect(prob, group):
    worst = 0.0
    for name in group.mission.plan.names:
        phase = group.traj.phases._get_subsystem(name)
        for s, opts in phase.state_options.items():
            d = prob.get_val(f"traj.phases.{name}.collocation_constraint.defects:{s}")
            worst = max(worst, float(np.abs(d).max() / opts["defect_ref"]))
    return worst


@pytest.mark.parametrize("plan", ["guidance", "free_pitch"])
def test_propagation_guess_has_far_smaller_defects_than_the_linear_sketch(plan):
    """The same problem, guessed twice: the propagation at every node, then states linear in
    time between the same propagated phase ends (``phases.set_phase_guess``)."""
    prob, group = _build(seed_ssto(plan))
    d_prop = _worst_defect(prob, group)
    est = estimates(group.mission, group.flight)
    for i, spec in enumerate(group.mission.plan.phases):
        set_phase_guess(group.traj.phases._get_subsystem(spec.name), est[spec.name],
                        phase_states(group.mission, i))
    quiet(prob.run_model)
    d_linear = _worst_defect(prob, group)
    # Measured: guidance 1.0e-3 vs 0.18, free pitch 2.6e-3 vs 0.17 (scaled by defect_ref).
    assert d_prop < 0.02 * d_linear, (d_prop, d_linear)


@pytest.fixture(scope="module")
def guidance_solution():
    return quiet(solve, MISSION)


def test_guidance_plan_converges_from_the_propagation_guess(guidance_solution):
    res = guidance_solution
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert res["guess"]["kind"] == "propagation"
    assert res["final"]["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-3)
    assert res["final"]["speed"] == pytest.approx(TARGET["speed"], abs=1e-5)
    assert res["verification"]["worst"] < 1e-3


def test_shooting_and_collocation_agree_on_the_guidance_laws(guidance_solution):
    """COBYLA starts from seed table 7 (438.4 t, 253 km in our models), not from the
    collocation optimum, so it must find the minimum on its own. Tolerances 50 m / 0.5 m/s /
    0.01 deg instead of seed table 3's band: with 2 km it ends low and saves ~3.7 t."""
    col = guidance_solution
    target = FinalConditions.circular_orbit(tol_radius=50.0, tol_speed=0.5,
                                            tol_flight_path_angle=0.01 * DEG)
    res = optimize(SEED_TABLE7_OPTIMUM, target=target, rhobeg=0.05, maxiter=400)
    assert res.converged, res.message
    # Measured: shooting 418.02 t vs collocation (default grid) 417.96 t, 0.015 %.
    assert res.design.m_p == pytest.approx(col["propellant"]["ssto"]["load"], rel=5e-3)
    assert res.design.m_p < 0.97 * SEED_TABLE7_OPTIMUM.m_p  # it moved, it did not stay put


def test_infeasible_problem_is_reported_not_raised():
    """A propellant cap of 360 t: the guidance plan needs 418 t (the collocation and the
    COBYLA optima above), and at full throttle a smaller load cannot reach the orbit."""
    capped = revised(MISSION, stages={"ssto": {"propellant_mass_kg": 360.0e3,
                                               "propellant_mass_max_kg": 360.0e3}})
    res = quiet(solve, capped, segments_factor=0.3, driver_options={"max_iter": 200})
    assert res["success"] is False and res["converged"] is False
    assert res["ipopt_status"] not in (0, 1)
    assert res["verification"] is None
    assert res["constraint_violation"] > 1e-3


def test_vehicle_that_cannot_lift_off_is_rejected_before_solving():
    """Dry mass 700 t: the pad thrust (6.8 MN) cannot lift even the empty vehicle. The older
    layer built and ran this problem (IPOPT failed); the mission model rejects it."""
    with pytest.raises(ValidationError, match="does not exceed the weight"):
        revised(MISSION, stages={"ssto": {"dry_mass_kg": 700.0e3}})


def test_guessed_controls_lie_within_their_bounds():
    """Throttle 1 interpolated onto the control nodes must not end one rounding error above 1."""
    prob, _ = quiet(build_problem, seed_ssto("free_pitch_throttle", grid="seed"))
    values = prob.driver.get_design_var_values(driver_scaling=False)
    for name in ("traj.ascent.controls:throttle", "traj.ascent.controls:pitch"):
        meta = prob.driver._designvars[name]
        assert np.all(values[name] >= meta["lower"]), name
        assert np.all(values[name] <= meta["upper"]), name
    np.testing.assert_allclose(prob.get_val("traj.ascent.controls:throttle"), 1.0, rtol=1e-12)
