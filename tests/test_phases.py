"""Guidance-law phase builders, the vertical-rise ODE and the seed's linked SSTO trajectory.

Phases alone: each builder gives a phase that sets up with either transcription, and its ODE
evaluates the guidance law as a function of local phase time and duration (checked against the
closed-form law, so the ``t_phase`` / ``t_duration`` wiring is tested). The phase estimates
come from the propagated plan (``shooting.flight`` via ``trajectory.builder.estimates``) and
are checked against the rocket equation and the end events. The linked trajectory of the
mission ``seed_ssto()``: IPOPT converges, the final state meets the target, the mass
bookkeeping is exact, pitch is continuous where it must be, and the kernel re-integration
(``trajectory.verify``) and the seed's shooting propagation agree with the collocation.
"""

import itertools
import math
from dataclasses import replace

import dymos as dm
import numpy as np
import openmdao.api as om
import pytest
from missions import quiet, revised, with_segments
from partials import worst_relative_error

from launchtraj.constants import EARTH, G0
from launchtraj.mission.presets import seed_ssto
from launchtraj.odes.vertical_rise import VerticalRiseODE
from launchtraj.phases import STATES_2D, STATES_VERTICAL, make_transcription, set_phase_guess
from launchtraj.phases.builders import PHASE_BUILDERS
from launchtraj.shooting.flight import guess_flight
from launchtraj.trajectory.builder import estimates
from launchtraj.trajectory.solve import build_problem, solve

MISSION = seed_ssto()
STAGE = MISSION.vehicle.stage("ssto")
VALUES = STAGE.ode_values()
MDOT = STAGE.mass_flow_max_kg_s
DRY = STAGE.dry_mass_kg
TARGET = MISSION.target.insertion(MISSION.planet)
NAMES = MISSION.plan.names
KINDS = {p.name: p.kind for p in MISSION.plan.phases}
LAW_PARAMETERS = ("delta_theta_lpo", "xi", "pitch_initial", "pitch_final")
"""Guidance-law parameters of the bare phases (the lift-off altitude is the trajectory's)."""


@pytest.fixture(scope="module")
def flight():
    return guess_flight(MISSION)


@pytest.fixture(scope="module")
def phase_estimates(flight):
    """Per phase the propagated estimate, with the law parameters the propagation flew."""
    est = estimates(MISSION, flight)
    return {n: replace(e, parameters={k: v for k, v in flight.phases[n].params.items()
                                      if k in LAW_PARAMETERS}) for n, e in est.items()}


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
        prob.set_val(name, VALUES[name])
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
    data = quiet(prob.check_partials, method="cs", out_stream=None, compact_print=True)
    assert worst_relative_error(data) < 1e-9


def _single_phase(name, transcription, est):
    phase = PHASE_BUILDERS[KINDS[name]](est, VALUES, transcription=transcription,
                                        num_segments=3, order=3,
                                        **MISSION.plan.phase(name).law_options())
    phase.add_timeseries_output("speed_rate", units="m/s**2")
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("phase", phase)
    prob.setup()
    set_phase_guess(phase, est, STATES_VERTICAL if name == "liftoff" else STATES_2D)
    for pname, val in est.parameters.items():
        phase.set_parameter_val(pname, val)
    prob.run_model()
    return prob, phase


@pytest.mark.parametrize("transcription", ["radau", "gauss-lobatto"])
@pytest.mark.parametrize("name", NAMES)
def test_single_phase_builds_and_evaluates_its_guidance_law(name, transcription,
                                                            phase_estimates):
    est = phase_estimates[name]
    prob, phase = _single_phase(name, transcription, est)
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


def test_propagated_estimates_are_consistent(flight, phase_estimates):
    """The phase estimates of the propagated plan (seed table 7 design, full throttle): the
    rocket's mass m0 - mdot t, the laws' durations and end events, the chain of phases."""
    est = phase_estimates
    assert flight.ok, flight.failure
    m0 = DRY + STAGE.propellant_mass_kg
    assert est["liftoff"].initial["mass"] == pytest.approx(m0, rel=1e-15)
    for e in est.values():  # full throttle all along
        assert e.final["mass"] == pytest.approx(m0 - MDOT * (e.t_initial + e.duration),
                                                rel=1e-10)
    # The plan burns to burnout (seed table 7's 438.4 t overshoot the target here: the orbit
    # energy is not reached first), so the phases last m_p / mdot together.
    burn = sum(e.duration for e in est.values())
    assert burn == pytest.approx(STAGE.propellant_mass_kg / MDOT, rel=1e-12)
    assert est["bilinear_tangent"].final["mass"] == pytest.approx(DRY, rel=1e-12)
    # End events and law durations at the seed's table 7 design.
    assert est["liftoff"].final["radius"] - EARTH.radius == pytest.approx(212.8, abs=1e-6)
    assert est["pitch_over"].duration == pytest.approx(25.33, rel=1e-12)
    assert est["decay"].duration == pytest.approx(20.0, rel=1e-12)
    assert est["gravity_turn"].final["radius"] - EARTH.radius == pytest.approx(50e3, abs=1e-3)
    assert est["pitch_over"].parameters["delta_theta_lpo"] == pytest.approx(
        math.radians(1.77), rel=1e-12)
    for a, b in itertools.pairwise(NAMES):
        assert est[a].t_initial + est[a].duration == pytest.approx(est[b].t_initial, rel=1e-12)
        for s in STATES_2D:
            assert est[a].final[s] == pytest.approx(est[b].initial[s], rel=1e-12, abs=1e-12)


def test_circular_target_speed():
    # Circular orbit at 200 km: 7784.26 m/s inertial (sqrt(mu/r)), minus w r = 479.68 m/s.
    v = TARGET["speed"]
    r = EARTH.radius + 200e3
    assert TARGET["radius"] == pytest.approx(r, rel=1e-15)
    assert v + EARTH.rotation_rate * r == pytest.approx(7784.26, abs=0.01)
    assert v == pytest.approx(7304.58, abs=0.01)
    # The seed's 7319.16 m/s (table 3) is sqrt(mu/r) - w R: the surface's rotation speed.
    assert np.sqrt(EARTH.mu / r) - EARTH.rotation_rate * EARTH.radius == pytest.approx(
        7319.16, abs=0.01)


@pytest.fixture(scope="module")
def solutions():
    return {tx: quiet(solve, MISSION, transcription=tx) for tx in ("radau", "gauss-lobatto")}


@pytest.fixture(params=["radau", "gauss-lobatto"])
def solved(request, solutions):
    return solutions[request.param]


def _ts(prob, phase, name):
    return prob.get_val(f"traj.{phase}.timeseries.{name}")[:, 0]


def _load(res):
    return res["propellant"]["ssto"]["load"]


def test_linked_trajectory_converges_to_target(solved):
    assert solved["success"] and solved["ipopt_status"] == 0, solved["ipopt_message"]
    assert solved["converged"]
    fin = solved["final"]
    t_f = solved["phases"]["bilinear_tangent"]["t_end"]
    assert fin["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-4)
    assert fin["speed"] == pytest.approx(TARGET["speed"], abs=1e-6)
    assert fin["flight_path_angle"] == pytest.approx(0.0, abs=1e-9)
    assert fin["mass"] == pytest.approx(DRY, abs=1e-4)
    prob = solved["prob"]
    # Full throttle all along: propellant = mass flow * burn time, exactly; all of the free
    # load is burned (minimum propellant).
    prop = solved["propellant"]["ssto"]
    assert prop["used"] == pytest.approx(MDOT * t_f, rel=1e-9)
    assert prop["load"] == pytest.approx(prop["used"], rel=1e-9)
    assert solved["gross_liftoff_mass"] == pytest.approx(_ts(prob, "liftoff", "mass")[0],
                                                         rel=1e-12)
    assert solved["gross_liftoff_mass"] == pytest.approx(DRY + prop["load"], rel=1e-12)
    # Gravity turn ends at 50 km, lift-off at the h_lo design variable, within its bounds.
    assert _ts(prob, "gravity_turn", "altitude")[-1] == pytest.approx(50e3, abs=1e-4)
    h_lo = solved["phases"]["liftoff"]["design"]["liftoff_altitude"]
    assert _ts(prob, "liftoff", "altitude")[-1] == pytest.approx(h_lo, abs=1e-5)
    assert 150.0 - 1e-6 <= h_lo <= 300.0 + 1e-6
    # Seed table 7 found 438.4 t with the seed's drag table, atmosphere and a 14.6 m/s higher
    # target speed; the same vehicle here needs a few percent less (see docs/phases.md).
    assert 0.90 < _load(solved) / 438.4e3 < 1.0
    # Seed table 8: final longitude 2.85 deg.
    assert np.rad2deg(fin["longitude"]) == pytest.approx(2.85, abs=0.15)


def test_state_and_pitch_continuity_across_phases(solved):
    prob = solved["prob"]
    for a, b in itertools.pairwise(NAMES):
        states = ("radius", "speed", "mass") if a == "liftoff" else STATES_2D
        for s in ("time", *states):
            assert _ts(prob, a, s)[-1] == pytest.approx(_ts(prob, b, s)[0], rel=1e-9, abs=1e-9)
    po_pitch = _ts(prob, "pitch_over", "pitch")
    assert po_pitch[0] == pytest.approx(0.5 * np.pi, abs=1e-12)  # out of the vertical rise
    assert po_pitch[-1] == pytest.approx(_ts(prob, "decay", "pitch")[0], abs=1e-9)
    assert _ts(prob, "decay", "pitch")[-1] == pytest.approx(
        _ts(prob, "gravity_turn", "pitch")[0], abs=1e-9)
    jump = _ts(prob, "bilinear_tangent", "pitch")[0] - _ts(prob, "gravity_turn", "pitch")[-1]
    design = solved["phases"]["bilinear_tangent"]["design"]
    assert jump == pytest.approx(design["delta_theta_btl"], abs=1e-12)
    assert abs(jump) <= np.deg2rad(60.0) + 1e-8


def test_reintegration_matches_collocation(solved):
    """``trajectory.verify``: every phase re-integrated (DOP853, kernel right-hand sides) from
    its collocated start with its collocated steering (the old test used Dymos simulate())."""
    ver = solved["verification"]
    assert set(ver["per_phase"]) == set(NAMES)
    assert ver["worst"] < 1e-3, ver["per_phase"]


def test_transcriptions_agree_on_propellant_mass(solutions):
    # Two discretizations of the same problem (24 vs 32 nodes per 10 segments, different
    # defect placement) land on the same optimum to a fraction of a per mille.
    a, b = (_load(solutions[tx]) for tx in ("radau", "gauss-lobatto"))
    assert a == pytest.approx(b, rel=2e-3)


FINE = {"liftoff": 3, "pitch_over": 8, "decay": 12, "gravity_turn": 12, "bilinear_tangent": 20}


def test_fine_grid_optimum_flies_to_the_target_in_the_shooting_propagation():
    """Second method, end to end: the shooting module (solve_ivp with events, RHS built from
    the kernels, no Dymos) flies the collocation optimum's design vector through all five
    phases. The verification restarts each phase from its collocated initial state, so this is
    the stricter check; the mismatch shrinks with the grid (measured: coarse 0.33 km, fine
    17 m)."""
    from launchtraj.shooting import DesignParameters, propagate

    res = quiet(solve, with_segments(MISSION, FINE), transcription="radau", verify=False)
    assert res["success"]
    d = {k: v for p in res["phases"].values() for k, v in p["design"].items()
         if k != "duration"}
    ph = res["phases"]
    design = DesignParameters(d["liftoff_altitude"], d["delta_theta_lpo"],
                              ph["pitch_over"]["design"]["duration"],
                              ph["decay"]["design"]["duration"], d["xi"],
                              d["delta_theta_btl"], d["pitch_final"], _load(res))
    hist = propagate(design, rtol=1e-10)
    fin = hist.final_state
    assert fin["radius"] - EARTH.radius == pytest.approx(200e3, abs=100.0)
    assert fin["speed"] == pytest.approx(TARGET["speed"], abs=1.0)
    assert np.rad2deg(fin["flight_path_angle"]) == pytest.approx(0.0, abs=0.01)
    assert hist.final_time == pytest.approx(ph["bilinear_tangent"]["t_end"], rel=1e-9)


def test_fixed_delta_theta_btl_is_the_pitch_step_into_the_bilinear_tangent_phase(solutions):
    step = 0.9  # deg, seed table 7
    mission = revised(MISSION, phases={"bilinear_tangent": {
        "design": {"delta_theta_btl_deg": {"value": step, "fixed": True}}}})
    res = quiet(solve, mission, verify=False)
    assert res["success"], res["ipopt_message"]
    prob = res["prob"]
    jump = _ts(prob, "bilinear_tangent", "pitch")[0] - _ts(prob, "gravity_turn", "pitch")[-1]
    assert jump == pytest.approx(np.deg2rad(step), abs=1e-9)
    # A restriction of the free problem on the same grid cannot need less propellant (up to
    # IPOPT's tolerance, far below 1 kg); measured: 87 kg more.
    assert _load(res) >= _load(solutions["radau"]) - 1.0
    assert res["final"]["speed"] == pytest.approx(TARGET["speed"], abs=1e-6)


TINY = {"liftoff": 2, "pitch_over": 2, "decay": 2, "gravity_turn": 2, "bilinear_tangent": 3}


def test_total_derivatives_match_finite_differences():
    """Every objective/constraint vs design-variable block of the linked trajectory, including
    the static-target parameters, the time targets, the linkages and the mass budget."""
    prob, _ = quiet(build_problem, with_segments(MISSION, TINY))
    quiet(prob.run_model)
    data = quiet(prob.check_totals, method="fd", form="central", step=1e-6,
                 step_calc="rel_avg", out_stream=None, compact_print=True,
                 driver_scaling=False)
    assert len(data) > 100
    assert worst_relative_error(data) < 1e-4  # measured 2.5e-7: the central-difference truncation
