"""Benchmark P1 in the library (``mission.presets.p1``), and the mission fields it needs.

P1 (benchmarks/README.md): free pitch from an in-flight start, exponential atmosphere b with
pressure, constant Cd 0.5, P1's rotation rate; one ascent phase, Radau order 3 on K equal
segments. Checked against the independent CasADi peer (benchmarks/p1_casadi.py, LGR
collocation of the same equations written without launchtraj): its objective at K = 16 and 33
stored below, and the peer run live. Also: the constant-Cd and custom exponential-atmosphere
ODE options against closed forms, the mission validation messages (located), design bounds
and fixed design values reaching the driver, the optimizer and recorder keywords.
"""

import sys
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from missions import quiet, revised
from pydantic import ValidationError

from launchtraj.constants import G0
from launchtraj.mission.presets import p1, seed_ssto
from launchtraj.odes.ascent_2d import Ascent2DODE
from launchtraj.odes.vertical_rise import VerticalRiseODE
from launchtraj.trajectory.solve import build_problem, solve

# Objective (initial mass, kg) of the CasADi peer, measured on 2026-12-13 with
# `solve_p1(3 * K + 1, num_intervals=K)` from benchmarks/p1_casadi.py (CasADi + IPOPT,
# tol 1e-8, 3-point LGR/Radau IIA on K equal intervals); the same run gave 450828.946 (K = 66)
# and 450828.423 (K = 133).
PEER_OBJECTIVE = {16: 450824.466, 33: 450831.766}
# The two sides use different order-3 Radau schemes (Dymos: LGR nodes with the segment start;
# the peer: the flipped Radau IIA nodes with the interval end) and Dymos also enforces pitch
# and pitch-rate continuity, so only the discretization error separates them: the peer
# itself moves by 7.3 kg (0.0016 %) from K = 16 to 33. 0.05 % (225 kg) is the brief's bound.
RTOL_PEER = 5.0e-4
P1_RADIUS = 6378.135e3
"""P1's planet radius [m] (benchmarks/README.md)."""
P1_DRY = 35.0e3
"""The seed vehicle's dry mass [kg]: P1's final mass (no payload)."""


@pytest.fixture(scope="module")
def p1_solutions():
    return {k: quiet(solve, p1(segments=k), verify=False) for k in (16, 33)}


@pytest.mark.parametrize("k", [16, 33])
def test_p1_objective_matches_the_casadi_peer(p1_solutions, k):
    res = p1_solutions[k]
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert tuple(res["phases"]) == ("ascent",) and res["guess"]["kind"] == "propagation"
    # The peer minimizes the initial mass; the library the propellant load, which differs
    # from it by the fixed dry mass: compare the initial mass itself.
    m0 = float(res["prob"].get_val("traj.ascent.timeseries.mass")[0, 0])
    assert m0 == pytest.approx(PEER_OBJECTIVE[k], rel=RTOL_PEER)
    assert res["gross_liftoff_mass"] == pytest.approx(m0, rel=1e-9)
    assert res["objective"] == ("min_propellant", pytest.approx(m0 - P1_DRY, rel=1e-9))
    assert res["constraint_violation"] < 1e-6


def test_p1_boundary_conditions_and_mass_bookkeeping(p1_solutions):
    res = p1_solutions[33]
    prob = res["prob"]
    ts = {n: prob.get_val(f"traj.ascent.timeseries.{n}")[:, 0]
          for n in ("time", "radius", "longitude", "speed", "flight_path_angle", "mass",
                    "pitch")}
    assert ts["time"][0] == 0.0
    assert ts["radius"][0] == pytest.approx(P1_RADIUS, abs=1e-6)
    assert ts["speed"][0] == pytest.approx(10.0, abs=1e-9)
    assert ts["flight_path_angle"][0] == pytest.approx(np.deg2rad(89.9), abs=1e-12)
    assert ts["longitude"][0] == 0.0
    # Full throttle: m0 - m_f = mdot t_f exactly.
    assert ts["mass"][0] - ts["mass"][-1] == pytest.approx(1990.0 * ts["time"][-1], rel=1e-9)
    assert ts["mass"][-1] == pytest.approx(P1_DRY, abs=1e-6)
    # The first pitch is free in flight: the optimum starts below the 89.9 deg flight path.
    assert np.rad2deg(ts["pitch"][0]) < 89.0
    times = res["phases"]["ascent"]
    assert (times["t_start"], times["t_end"]) == (0.0, pytest.approx(ts["time"][-1]))


def test_p1_against_the_live_casadi_peer(p1_solutions):
    """The peer solved now (casadi is a test dependency), against the stored figures and us."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    try:
        from p1_casadi import solve_p1
    finally:
        sys.path.pop(0)
    peer = solve_p1(49, num_intervals=16)
    assert peer["success"]
    assert peer["objective_kg"] == pytest.approx(PEER_OBJECTIVE[16], abs=0.01)
    assert p1_solutions[16]["gross_liftoff_mass"] == pytest.approx(peer["objective_kg"],
                                                                   rel=RTOL_PEER)


@pytest.mark.parametrize("ode", [Ascent2DODE, VerticalRiseODE])
def test_constant_cd_and_custom_exponential_atmosphere(ode):
    """Drag = 0.5 rho v^2 (scale Cd) S and thrust = g0 Isp mdot - Ae p with p, rho from the
    custom exponential model; no Mach number computed; partials vs complex step."""
    rho_ref, h_scale, p_ref, cd, scale = 1.1, 7.9e3, 9.9e4, 0.43, 1.2
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", ode(num_nodes=3, atmosphere="exponential",
                                        atmosphere_options={"rho_ref": rho_ref,
                                                            "h_scale": h_scale,
                                                            "p_ref": p_ref},
                                        drag_coefficient=cd), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    h = np.array([300.0, 8.0e3, 31.0e3])
    v = np.array([40.0, 420.0, 1300.0])
    prob.set_val("radius", 6378.135e3 + h)
    prob.set_val("speed", v)
    for name, val in (("drag_coefficient_scale", scale), ("reference_area", 37.5),
                      ("isp", 400.0), ("mass_flow_max", 1990.0), ("nozzle_exit_area", 10.0),
                      ("engine_count", 1.0)):
        prob.set_val(name, val)
    prob.run_model()
    rho = rho_ref * np.exp(-h / h_scale)
    p = p_ref * np.exp(-h / h_scale)
    np.testing.assert_allclose(prob.get_val("drag"), 0.5 * rho * v**2 * cd * scale * 37.5,
                               rtol=1e-12)
    np.testing.assert_allclose(prob.get_val("thrust"), G0 * 400.0 * 1990.0 - 10.0 * p,
                               rtol=1e-12)
    assert not any("mach" in n for n in prob.model.ode._subsystems_allprocs)
    data = prob.check_partials(method="cs", out_stream=None)
    for comp, pairs in data.items():
        for key, d in pairs.items():
            fwd = d["J_fwd"]
            ref = d["J_fd"]
            assert np.abs(fwd - ref).max() <= 1e-10 * max(np.abs(ref).max(), 1.0), (comp, key)


def test_mission_validation_names_the_field():
    m = p1(segments=8)
    with pytest.raises(ValidationError, match="initial_state"):
        revised(m, initial_state={"kind": "in_flight", "altitude_m": 0.0, "speed_m_s": 10.0})
    with pytest.raises(ValidationError, match=r"initial_state\.speed_m_s"):
        revised(m, initial_state={"kind": "in_flight", "altitude_m": 0.0, "speed_m_s": 0.0,
                                  "flight_path_angle_deg": 89.9})
    with pytest.raises(ValidationError, match="in-flight start has no vertical lift-off"):
        revised(seed_ssto(), initial_state=m.initial_state.model_dump())
    with pytest.raises(ValidationError, match=r"environment\.atmosphere\.model"):
        revised(m, environment={"atmosphere": {"model": "isa"}})
    with pytest.raises(ValidationError, match=r"environment\.atmosphere\n"):
        revised(m, environment={"atmosphere": {"model": "exponential",
                                               "density_ref_kg_m3": 1.2}})
    with pytest.raises(ValidationError, match=r"plan\.phases\.0\n.*design: \['h_lo'\]"):
        revised(seed_ssto(), phases={"liftoff": {"design": {"h_lo": {"value": 200.0}}}})
    # the in-flight start flies the plan's one phase; its final mass is the stage's dry mass
    assert m.plan.names == ("ascent",) and m.in_flight
    assert m.vehicle.gross_mass_kg - m.vehicle.stages[0].propellant_mass_kg == P1_DRY


def test_design_bounds_and_fixed_reach_the_driver():
    mission = revised(seed_ssto(), phases={
        "pitch_over": {"design": {"pitch_over_duration_s": {"lower": 5.0, "upper": 30.0}}},
        "bilinear_tangent": {"design": {"xi": {"fixed": True}}},
        "liftoff": {"design": {"liftoff_altitude_m": {"fixed": True}}}},
        stages={"ssto": {"propellant_mass_min_kg": 3.0e5, "propellant_mass_max_kg": 5.0e5}})
    prob, group = quiet(build_problem, mission, optimizer="slsqp")
    assert isinstance(prob.driver, om.ScipyOptimizeDriver)
    dvs = prob.model.get_design_vars()
    assert not any(k.endswith("parameters:xi") for k in dvs)
    assert not any(k.endswith("parameters:liftoff_altitude") for k in dvs)
    assert "traj.bilinear_tangent.parameters:pitch_final" in dvs  # the free ones stay
    dur = dvs["traj.pitch_over.t_duration"]
    assert (dur["lower"], dur["upper"]) == (5.0, 30.0)
    load = dvs["ssto:propellant_mass"]
    assert (load["lower"], load["upper"]) == (3.0e5, 5.0e5)
    # a fixed parameter holds the mission's (default: seed table 7) value
    assert prob.get_val("traj.bilinear_tangent.parameter_vals:xi")[0, 0] == -0.01
    assert prob.get_val("traj.liftoff.parameter_vals:liftoff_altitude")[0, 0] == 212.8


def test_recorder_keeps_the_driver_cases(tmp_path):
    res = quiet(solve, p1(segments=8), verify=False, recorder=tmp_path)
    assert res["success"]
    reader = om.CaseReader(str(tmp_path / "cases.sql"))
    cases = reader.list_cases("driver", out_stream=None)
    assert len(cases) >= res["ipopt_iterations"]
    last = reader.get_case(cases[-1])
    objectives = last.get_objectives()
    assert list(objectives) == ["total_propellant_mass"]
    assert float(objectives["total_propellant_mass"][0]) == pytest.approx(
        res["objective"][1], rel=1e-12)
    assert len(last.get_design_vars()) > 0 and len(last.get_constraints()) > 0
