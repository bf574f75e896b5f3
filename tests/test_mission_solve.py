"""Missions solved end to end (trajectory.solve) and checked against independent references.

- the seed SSTO through the mission model against the older single-stage layer's figure on the
  same coarse grid (regression);
- benchmarks P1 and P2 against their CasADi peers (benchmarks/p1_casadi.py, p2_casadi.py: the
  same equations written without launchtraj, LGR/Radau IIA with 3 points on K equal intervals
  per phase), at matching grids: the library's Radau order 3 on ``segments`` = K segments per
  phase, K = 16 for both;
- the orbit reached, from the final state by vis-viva and the angular momentum written here;
- mass bookkeeping from the timeseries and the mission's inputs: lift-off mass, every drop,
  the final mass, full-throttle burns m0 - mf = n mdot t;
- the kernel re-integration of every phase, a dynamic-pressure limit held at every node,
  the grid convergence of the two-stage seed, and a coast between the two burns.

Each mission is solved once per test process (module-scoped cache).
"""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from missions import quiet, series, solve_cache

from launchtraj.mission.presets import guidance_phases, p1, p2, seed_ssto, seed_tsto

PARTIALS_CASES = []  # no components here (MassBudgetComp: tests/test_mass_budget.py)

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"
PEER_GRID = 16
"""K: the CasADi peers' intervals per phase = the library's segments per phase (order 3)."""
Q_LIMIT = 100.0e3
"""Dynamic-pressure limit [Pa] of the path-constraint check, active: the unlimited seed_tsto
peaks at 113 kPa. Measured 2026-12-16 from the automatic guess (after the scaling of phases
the guess flies for no time from their stage's burn): 100 kPa converges (62 IPOPT iterations,
198.8 t) and 80 kPa (49, 294.0 t); 90 kPa and 70 kPa stop at 500 iterations, feasible but not
optimal (282.3 t, 324.8 t): with full-throttle guidance laws only the pitch program can lower
q, and IPOPT wanders between basins of that thin feasible set (docs/phases.md, path
limits)."""


def _coast_mission():
    """seed_tsto's vehicle and laws with a 10 s coast between stage-1 burnout and the
    stage-2 ignition."""
    phases = guidance_phases("first", "burnout", upper_stage="second")
    phases.insert(4, {"name": "coast", "kind": "coast", "end": "duration", "duration_s": 10.0})
    return seed_tsto(plan={"phases": phases})


MISSIONS = {
    "seed_ssto": seed_ssto,
    "seed_tsto": seed_tsto,
    "p1": lambda: p1(segments=PEER_GRID),
    "p2": lambda: p2(segments=PEER_GRID),
    "tsto_q_limit": lambda: seed_tsto(path_constraints={"max_dynamic_pressure_pa": Q_LIMIT}),
    "tsto_coast": _coast_mission,
}
WITH_DROPS = ("seed_tsto", "p2", "tsto_q_limit", "tsto_coast")


_quiet = quiet
_series = series


@pytest.fixture(scope="module")
def solved():
    """name[, segments_factor] -> (mission, result of solve), each solved on first use."""
    return solve_cache(MISSIONS)


def _load_peer(name):
    """A benchmarks/ module by path (p2_casadi imports p1_casadi by name)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def peers():
    _load_peer("p1_casadi")
    p2_casadi = _load_peer("p2_casadi")
    p1_casadi = sys.modules["p1_casadi"]
    return {"p1": p1_casadi.solve_p1(3 * PEER_GRID + 1, num_intervals=PEER_GRID),
            "p2": p2_casadi.solve_p2(PEER_GRID)}


# --- convergence, regression, peers -------------------------------------------------------------


@pytest.mark.parametrize("name", list(MISSIONS))
def test_converges(solved, name):
    _, res = solved(name)
    assert res["converged"], (res["ipopt_message"], res["constraint_violation"])
    assert res["verification"] is not None


OLDER_LAYER_SEED_SSTO = {"num_nodes": 116, "propellant_mass": 417_957.4473,
                         "liftoff_mass": 452_957.4473}
"""The seed SSTO (guidance plan, Radau order 3, the coarse default grid) solved by the older
single-stage layer (``ascent.solve(AscentCase(plan="guidance"))``, removed with the mission
model), measured 2026-12-16 at 7f9b1e9: the figure the redesign must keep."""


def test_seed_ssto_keeps_the_older_layer_figures(solved):
    _, new = solved("seed_ssto")
    old = OLDER_LAYER_SEED_SSTO
    assert new["converged"]
    assert new["num_nodes"] == old["num_nodes"]  # the same coarse grid
    assert new["propellant"]["ssto"]["load"] == pytest.approx(old["propellant_mass"], rel=1e-4)
    assert new["gross_liftoff_mass"] == pytest.approx(old["liftoff_mass"], rel=1e-4)


@pytest.mark.parametrize("name", ["p1", "p2"])
def test_benchmark_matches_its_casadi_peer(solved, peers, name):
    """Objective (the initial mass; for P1 the library minimizes the propellant, the initial
    mass less the fixed 35 t) within 1e-3 of the peer's at K = 16 intervals per phase."""
    mission, res = solved(name)
    peer = peers[name]
    assert peer["success"] and peer["num_intervals"] == PEER_GRID
    assert all(p.num_segments == PEER_GRID for p in mission.plan.phases)
    m0 = _series(res["prob"], mission.plan.names[0], "mass")[0]
    assert abs(m0 - peer["objective_kg"]) / peer["objective_kg"] < 1e-3
    assert res["gross_liftoff_mass"] == pytest.approx(m0, rel=1e-9)


# --- the orbit reached --------------------------------------------------------------------------


def _orbit_radii(r, v, gamma, mu, w):
    """Perigee and apogee radii of the planar state (r, speed relative to the rotating planet
    v, flight-path angle gamma): inertial velocity (v sin gamma, v cos gamma + w r), energy
    e = V^2 / 2 - mu / r, a = -mu / (2 e), h = r V_h, eccentricity sqrt(1 + 2 e h^2 / mu^2)."""
    v_r = v * math.sin(gamma)
    v_h = v * math.cos(gamma) + w * r
    energy = 0.5 * (v_r**2 + v_h**2) - mu / r
    a = -mu / (2.0 * energy)
    h = r * v_h
    ecc = math.sqrt(max(0.0, 1.0 + 2.0 * energy * h**2 / mu**2))
    return a * (1.0 - ecc), a * (1.0 + ecc)


@pytest.mark.parametrize("name", list(MISSIONS))
def test_orbit_reached_is_the_target(solved, name):
    mission, res = solved(name)
    last = mission.plan.names[-1]
    prob = res["prob"]
    r, v, gamma = (_series(prob, last, s)[-1] for s in ("radius", "speed", "flight_path_angle"))
    pl = mission.environment.planet
    rp, ra = _orbit_radii(r, v, gamma, pl.mu_m3_s2, pl.rotation_rate_rad_s)
    assert abs(rp - (pl.radius_m + mission.target.perigee_altitude)) < 100.0
    assert abs(ra - (pl.radius_m + mission.target.apogee_altitude)) < 100.0


# --- mass bookkeeping ---------------------------------------------------------------------------


def _burned(mission, prob, stage):
    """Propellant a stage burns at full throttle: n mdot_max times its phases' durations."""
    s = mission.vehicle.stage(stage)
    flow = s.engine.count * s.engine.mass_flow_max_kg_s
    total = 0.0
    for p in mission.plan.phases_of(stage):
        t = _series(prob, p.name, "time")
        total += flow * (t[-1] - t[0])
    return total


@pytest.mark.parametrize("name", list(MISSIONS))
def test_full_throttle_burns(solved, name):
    """Every burning phase: m0 - mf = n mdot_max (t1 - t0) (all these plans fly full throttle)."""
    mission, res = solved(name)
    prob = res["prob"]
    for spec in mission.plan.phases:
        m, t = _series(prob, spec.name, "mass"), _series(prob, spec.name, "time")
        if spec.stage is None:
            continue
        s = mission.vehicle.stage(spec.stage)
        flow = s.engine.count * s.engine.mass_flow_max_kg_s
        assert m[0] - m[-1] == pytest.approx(flow * (t[-1] - t[0]), rel=1e-6), spec.name


@pytest.mark.parametrize("name", list(MISSIONS))
def test_mass_conservation(solved, name):
    """Lift-off mass = payload + sum(dry + load); final mass = payload + last stage's dry mass +
    its unburned propellant; loads and payload as the solved model has them."""
    mission, res = solved(name)
    prob = res["prob"]
    names = mission.plan.names
    stages = mission.vehicle.stages
    payload = float(prob.get_val("payload_mass", units="kg")[0])
    assert payload == mission.vehicle.payload_mass_kg  # the objectives here keep it fixed
    load = {s.name: float(prob.get_val(f"{s.name}:propellant_mass", units="kg")[0])
            for s in stages}
    m0 = _series(prob, names[0], "mass")[0]
    glow = payload + sum(s.dry_mass_kg + load[s.name] for s in stages)
    assert m0 == pytest.approx(glow, rel=1e-8)
    assert res["gross_liftoff_mass"] == pytest.approx(glow, rel=1e-8)
    last = stages[-1]
    unburned = load[last.name] - _burned(mission, prob, last.name)
    mf = _series(prob, names[-1], "mass")[-1]
    assert mf == pytest.approx(payload + last.dry_mass_kg + unburned, rel=1e-6)
    assert res["final"]["mass"] == pytest.approx(mf, rel=1e-12)


@pytest.mark.parametrize("name", WITH_DROPS)
def test_every_drop_is_the_separated_stage(solved, name):
    """At each separation the mass falls by the stage's dry mass + its unburned propellant."""
    mission, res = solved(name)
    prob = res["prob"]
    names = mission.plan.names
    drops = mission.drops()
    assert len(drops) == len(res["drops"]) >= 1
    for d, reported in zip(drops, res["drops"]):
        assert not d.fairing
        expected = 0.0
        for stage in d.stages:
            s = mission.vehicle.stage(stage)
            load = float(prob.get_val(f"{stage}:propellant_mass", units="kg")[0])
            expected += s.dry_mass_kg + load - _burned(mission, prob, stage)
        step = _series(prob, names[d.after], "mass")[-1] - _series(prob, names[d.after + 1],
                                                                      "mass")[0]
        assert step == pytest.approx(expected, rel=1e-6)
        assert reported["mass_step"] == pytest.approx(expected, rel=1e-6)
        assert reported["after"] == names[d.after] and reported["stages"] == list(d.stages)


# --- verification, path limit, grid -------------------------------------------------------------


@pytest.mark.parametrize("name", list(MISSIONS))
def test_reintegration_matches_every_phase_end(solved, name):
    mission, res = solved(name)
    per_phase = res["verification"]["per_phase"]
    assert set(per_phase) == set(mission.plan.names)
    for phase, mismatch in per_phase.items():
        assert mismatch and max(mismatch.values()) < 1e-3, (phase, mismatch)


def test_dynamic_pressure_limit_holds_at_every_node(solved):
    mission, limited = solved("tsto_q_limit")
    assert mission.path_constraints.max_dynamic_pressure_pa == Q_LIMIT
    free_mission, free = solved("seed_tsto")
    assert limited["converged"]

    def nodal_max(m, res):
        return max(float(np.max(_series(res["prob"], p, "dynamic_pressure")))
                   for p in m.plan.names)

    assert nodal_max(free_mission, free) > Q_LIMIT  # the limit is active
    assert nodal_max(mission, limited) <= Q_LIMIT * (1.0 + 1e-6)
    assert limited["gross_liftoff_mass"] > free["gross_liftoff_mass"]


def test_seed_tsto_grid_convergence(solved):
    _, coarse = solved("seed_tsto")
    _, fine = solved("seed_tsto", segments_factor=2)
    assert coarse["converged"] and fine["converged"]
    change = abs(fine["gross_liftoff_mass"] - coarse["gross_liftoff_mass"]) / \
        fine["gross_liftoff_mass"]
    print(f"seed_tsto GLOW: {coarse['gross_liftoff_mass']:.2f} kg (x1), "
          f"{fine['gross_liftoff_mass']:.2f} kg (x2), relative change {change:.3e}")
    assert change < 5e-4


# --- a coast between the burns ------------------------------------------------------------------


def test_coast_between_the_stages(solved):
    mission, res = solved("tsto_coast")
    assert res["converged"]
    assert mission.plan.phase("coast").stage is None
    assert mission.drops()[0].after == mission.plan.names.index("gravity_turn")
    prob = res["prob"]
    t = _series(prob, "coast", "time")
    assert t[-1] - t[0] == pytest.approx(10.0, abs=1e-9)
    mass = _series(prob, "coast", "mass")
    np.testing.assert_allclose(mass, mass[0], rtol=1e-10, atol=0.0)
    thrust = _series(prob, "coast", "thrust")
    assert np.all(thrust == 0.0)
    # the coast is continuous with its neighbours: it starts after the separation and the
    # upper stage ignites with the coast's mass
    assert _series(prob, "bilinear_tangent", "mass")[0] == pytest.approx(mass[-1], rel=1e-9)
    assert _series(prob, "gravity_turn", "time")[-1] == pytest.approx(t[0], abs=1e-9)
    assert np.all(_series(prob, "bilinear_tangent", "thrust") > 0.0)
