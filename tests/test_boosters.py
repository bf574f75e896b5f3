"""Strap-on booster groups: engines given by their thrusts, the equivalent engine of a core and
its boosters (against summed thrusts), burnout, the mass budget with boosters by hand, the
plan's rules, and the published Delta III-like vehicle's masses at every drop."""

from pathlib import Path

import numpy as np
import pytest
from partials import PartialsCase, assert_partials, seeded

from launchtraj.components.propulsion.cluster import BoosterBurnoutComp, PropulsionClusterComp
from launchtraj.constants import G0, SEA_LEVEL_PRESSURE
from launchtraj.mission import Mission
from launchtraj.mission.files import load
from launchtraj.mission.vehicle import Engine
from launchtraj.physics import propulsion
from launchtraj.trajectory.mass_budget import MassBudgetComp

RNG = np.random.default_rng(20261216)
DELTA3 = Path(__file__).parents[1] / "examples" / "delta3_gto" / "delta3_gto.toml"

# a core of 1 RS-68-like engine and two groups, per-booster values (seeded, physical)
CLUSTER_INPUTS = {
    "isp": seeded(RNG, 400.0, 420.0, 1), "mass_flow_max": seeded(RNG, 800.0, 900.0, 1),
    "nozzle_exit_area": seeded(RNG, 3.0, 4.0, 1), "engine_count": seeded(RNG, 1.0, 2.0, 1),
    "reference_area": seeded(RNG, 15.0, 20.0, 1),
    "srb:isp": seeded(RNG, 270.0, 290.0, 1), "srb:mass_flow_max": seeded(RNG, 200.0, 250.0, 1),
    "srb:nozzle_exit_area": seeded(RNG, 1.0, 2.0, 1), "srb:engine_count": seeded(RNG, 1, 1.5, 1),
    "srb:reference_area": seeded(RNG, 1.0, 2.0, 1),
    "lrb:isp": seeded(RNG, 300.0, 320.0, 1), "lrb:mass_flow_max": seeded(RNG, 100.0, 150.0, 1),
    "lrb:nozzle_exit_area": seeded(RNG, 0.5, 0.8, 1), "lrb:engine_count": seeded(RNG, 2, 4, 1),
    "lrb:reference_area": seeded(RNG, 2.0, 3.0, 1),
}
COUNTS = {"srb": 6, "lrb": 2}

PARTIALS_CASES = [
    PartialsCase(PropulsionClusterComp, CLUSTER_INPUTS, {"boosters": COUNTS}, "two_groups"),
    PartialsCase(BoosterBurnoutComp, {"ignition_time": seeded(RNG, 5.0, 10.0, 1),
                                      "burnout_time": seeded(RNG, 70.0, 80.0, 1),
                                      "propellant_mass": seeded(RNG, 1.6e4, 1.8e4, 1),
                                      "mass_flow_max": seeded(RNG, 200.0, 250.0, 1),
                                      "engine_count": seeded(RNG, 1.0, 2.0, 1)}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _thrust(isp, mdot, area, count, pressure):
    """Seed eq 6.22-6.23 written out here: n (G0 Isp mdot - A_e p)."""
    return count * (G0 * isp * mdot - area * pressure)


@pytest.mark.parametrize("pressure", [SEA_LEVEL_PRESSURE, 26500.0, 0.0])
def test_equivalent_engine_gives_the_summed_thrust_and_flow(pressure):
    """The equivalent engine's thrust and mass flow at any pressure are the sums over the core
    and every booster (the cluster is exact, not an average)."""
    inp = {k: v.copy() for k, v in CLUSTER_INPUTS.items()}
    out, _ = propulsion.cluster(inp, False, COUNTS)
    total = _thrust(*(inp[q][0] for q in ("isp", "mass_flow_max", "nozzle_exit_area",
                                          "engine_count")), pressure)
    flow = inp["engine_count"][0] * inp["mass_flow_max"][0]
    for g, n in COUNTS.items():
        total += n * _thrust(*(inp[f"{g}:{q}"][0] for q in (
            "isp", "mass_flow_max", "nozzle_exit_area", "engine_count")), pressure)
        flow += n * inp[f"{g}:engine_count"][0] * inp[f"{g}:mass_flow_max"][0]
    eq = _thrust(out["isp"][0], out["mass_flow_max"][0], out["nozzle_exit_area"][0], 1.0,
                 pressure)
    assert eq == pytest.approx(total, rel=1e-14)
    assert out["mass_flow_max"][0] == pytest.approx(flow, rel=1e-14)
    area = inp["reference_area"][0] + sum(n * inp[f"{g}:reference_area"][0]
                                          for g, n in COUNTS.items())
    assert out["reference_area"][0] == pytest.approx(area, rel=1e-14)


def test_engine_from_thrusts():
    e = Engine(thrust_vacuum_n=628500.0, mass_flow_max_kg_s=17010.0 / 75.2)
    assert e.isp_vacuum_s == pytest.approx(628500.0 / (G0 * 17010.0 / 75.2), rel=1e-15)
    e = Engine(thrust_vacuum_n=914.0e3, thrust_sea_level_n=845.0e3, isp_vacuum_s=311.0)
    assert e.mass_flow_max_kg_s == pytest.approx(914.0e3 / (G0 * 311.0), rel=1e-15)
    assert e.nozzle_exit_area_m2 == pytest.approx(69.0e3 / SEA_LEVEL_PRESSURE, rel=1e-15)
    assert e.thrust_n(SEA_LEVEL_PRESSURE) == pytest.approx(845.0e3, rel=1e-12)
    assert Engine.model_validate(e.model_dump()) == e  # all given and consistent


@pytest.mark.parametrize("engine, message", [
    ({"thrust_vacuum_n": 1.0e6}, "needs isp_vacuum_s or mass_flow_max_kg_s"),
    ({"thrust_sea_level_n": 1.0e6, "isp_vacuum_s": 300.0, "mass_flow_max_kg_s": 100.0},
     "thrust_sea_level_n needs thrust_vacuum_n"),
    ({"thrust_vacuum_n": 1.0e6, "isp_vacuum_s": 300.0, "mass_flow_max_kg_s": 100.0},
     "differs from G0 isp_vacuum_s mass_flow_max_kg_s"),
    ({"thrust_vacuum_n": 1.0e6, "thrust_sea_level_n": 1.1e6, "isp_vacuum_s": 300.0},
     "exceeds thrust_vacuum_n"),
    ({"thrust_vacuum_n": 1.0e6, "thrust_sea_level_n": 0.9e6, "isp_vacuum_s": 300.0,
      "nozzle_exit_area_m2": 0.5}, "differs from the"),
])
def test_engine_thrust_errors(engine, message):
    with pytest.raises(ValueError, match=message):
        Engine.model_validate(engine)


def _delta3(**plan_changes) -> dict:
    data = load(DELTA3).mission.model_dump(exclude_unset=True)
    for i, fields in plan_changes.items():
        data["plan"]["phases"][int(i)].update(fields)
    return data


def test_delta3_masses_at_every_drop():
    """Betts' masses (lift-off 301 454 kg; 6 and 3 boosters of 2280 kg dry dropped after
    75.2 s each, the core's 8830 kg at 261 s) from the mission's own bookkeeping: the
    propagated guess flies the published burn times and the drops equal the inputs."""
    from launchtraj.shooting.flight import guess_flight

    m = load(DELTA3).mission
    assert m.vehicle.gross_mass_kg == pytest.approx(301454.0, abs=1e-6)
    assert [(d.after, d.stages, d.boosters) for d in m.drops()] == [
        (1, (), ("ground_lit",)), (2, (), ("air_lit",)), (3, ("core",), ())]
    for name in ("ground_lit", "air_lit"):
        assert m.vehicle.booster(name).burn_time_s == pytest.approx(75.2, rel=1e-14)
    f = guess_flight(m)
    ph = f.phases
    assert ph["ground_boost"].t_end == pytest.approx(75.2, abs=1e-6)
    assert ph["air_boost"].t_end == pytest.approx(150.4, abs=1e-6)
    assert ph["core_alone"].t_end == pytest.approx(261.0, abs=1e-6)
    k = -1  # the mass state
    core_flow, srb_flow = 95550.0 / 261.0, 17010.0 / 75.2
    m1 = 301454.0 - 75.2 * (core_flow + 6 * srb_flow)
    assert ph["ground_boost"].end_state[k] == pytest.approx(m1, rel=1e-9)
    m2 = m1 - 6 * 2280.0 - 75.2 * (core_flow + 3 * srb_flow)
    assert ph["air_boost"].end_state[k] == pytest.approx(m2, rel=1e-9)
    m3 = m2 - 3 * 2280.0 - 110.6 * core_flow
    assert ph["core_alone"].end_state[k] == pytest.approx(m3, rel=1e-9)
    assert m3 - 8830.0 == pytest.approx(4164.0 + 19300.0, rel=1e-9)


@pytest.mark.parametrize("changes, message", [
    ({"2": {"end": "burnout"}}, "phases.2.end: booster group 'air_lit' burns out"),
    ({"2": {"boosters": ["air_lit", "ground_lit"]}},
     "phases.1.end: 'boosters' but every group burning here burns on"),
    ({"3": {"boosters": ["ground_lit"]}}, "consecutive phases"),
    ({"2": {"end": "free"}, "3": {"boosters": ["air_lit"]}, "4": {"boosters": ["air_lit"]}},
     "before the last phase's end on the target"),
    ({"2": {"boosters": ["side"]}}, "plan.phases.2.boosters.0: 'side' is not a booster group"),
    ({"2": {"boosters": []}}, "name them in boosters"),
    ({"1": {"throttle": "free"}}, "boosters burn at full thrust"),
])
def test_plan_errors(changes, message):
    with pytest.raises(ValueError, match=message):
        Mission.model_validate(_delta3(**changes))


def test_group_that_never_burns():
    data = _delta3()
    data["plan"]["phases"][2]["boosters"] = ["ground_lit"]
    data["plan"]["phases"][1]["end"] = "free"
    with pytest.raises(ValueError, match="group 'air_lit' never burns"):
        Mission.model_validate(data)


BOOSTED = {"phases": ["liftoff", "boost", "core", "upper"],
           "burns": {"core": ["liftoff", "boost", "core"], "upper": ["upper"]},
           "boosters": {"srb": (6, "core")}, "drops": [(1, (), False, ("srb",)),
                                                       (2, ("core",), False, ())]}


def _boosted_inputs(rng):
    return {"initial_mass:liftoff": seeded(rng, 3.0e5, 3.1e5, 1),
            "final_mass:liftoff": seeded(rng, 2.8e5, 2.9e5, 1),
            "initial_mass:boost": seeded(rng, 2.8e5, 2.9e5, 1),
            "final_mass:boost": seeded(rng, 1.7e5, 1.8e5, 1),
            "initial_mass:core": seeded(rng, 1.5e5, 1.6e5, 1),
            "final_mass:core": seeded(rng, 3.0e4, 3.5e4, 1),
            "initial_mass:upper": seeded(rng, 2.3e4, 2.4e4, 1),
            "final_mass:upper": seeded(rng, 7.0e3, 8.0e3, 1),
            "core:dry_mass": seeded(rng, 8.0e3, 9.0e3, 1),
            "core:propellant_mass": seeded(rng, 9.0e4, 1.0e5, 1),
            "upper:dry_mass": seeded(rng, 2.0e3, 3.0e3, 1),
            "upper:propellant_mass": seeded(rng, 1.6e4, 1.7e4, 1),
            "srb:dry_mass": seeded(rng, 2.0e3, 2.5e3, 1),
            "srb:propellant_mass": seeded(rng, 1.6e4, 1.8e4, 1),
            "payload_mass": seeded(rng, 4.0e3, 4.5e3, 1)}


PARTIALS_CASES.append(PartialsCase(MassBudgetComp, _boosted_inputs(RNG), BOOSTED, "boosters"))


def test_mass_budget_with_boosters_by_hand():
    import openmdao.api as om

    x = {k: float(v[0]) for k, v in _boosted_inputs(np.random.default_rng(7)).items()}
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("b", MassBudgetComp(**BOOSTED), promotes=["*"])
    prob.setup()
    for k, v in x.items():
        prob.set_val(k, v)
    prob.run_model()
    glow = (x["payload_mass"] + x["core:dry_mass"] + x["core:propellant_mass"]
            + x["upper:dry_mass"] + x["upper:propellant_mass"]
            + 6 * (x["srb:dry_mass"] + x["srb:propellant_mass"]))
    assert prob.get_val("gross_liftoff_mass")[0] == pytest.approx(glow, rel=1e-14)
    core_used = sum(x[f"initial_mass:{p}"] - x[f"final_mass:{p}"]
                    for p in ("liftoff", "boost", "core")) - 6 * x["srb:propellant_mass"]
    assert prob.get_val("core:propellant_used")[0] == pytest.approx(core_used, rel=1e-12)
    drop = x["initial_mass:core"] - x["final_mass:boost"] + 6 * x["srb:dry_mass"]
    assert prob.get_val("drop_error:1")[0] == pytest.approx(drop, rel=1e-12)
    sep = (x["initial_mass:upper"] - x["final_mass:core"] + x["core:dry_mass"]
           + x["core:propellant_mass"] - core_used)
    assert prob.get_val("drop_error:2")[0] == pytest.approx(sep, rel=1e-12)
    assert prob.get_val("total_propellant_mass")[0] == pytest.approx(
        x["core:propellant_mass"] + x["upper:propellant_mass"] + 6 * x["srb:propellant_mass"],
        rel=1e-14)
    assert prob.get_val("final_mass")[0] == x["final_mass:upper"]


def test_totals_wrt_booster_and_core_inputs():
    """The exact total derivatives of every constraint and of the objective of the Delta
    III-like mission (3 segments a phase, at its propagated guess) with respect to the booster
    groups' and the core's inputs, against complex step through the whole model: the
    equivalent engines, the burnout constraints and the booster terms of the mass budget."""
    import openmdao.api as om
    from missions import quiet, with_segments
    from partials import worst_relative_error

    from launchtraj.trajectory.group import MissionTrajectoryGroup
    from launchtraj.trajectory.guess import set_flight_guess

    mission = with_segments(load(DELTA3).mission, 3)
    group = MissionTrajectoryGroup(mission=mission)
    prob = om.Problem(model=group, reports=False)
    quiet(prob.setup, force_alloc_complex=True)
    set_flight_guess(group.traj, mission, group.flight)
    quiet(prob.run_model)
    wrt = [f"{g}:{q}" for g in ("ground_lit", "air_lit") for q in (
        "isp", "mass_flow_max", "engine_count", "reference_area", "dry_mass",
        "propellant_mass")] + ["core:isp", "core:mass_flow_max", "core:reference_area"]
    data = quiet(prob.check_totals, wrt=wrt, method="cs", out_stream=None)
    assert worst_relative_error(data) < 1e-9
    # each group's quantities reach its own phases' defects and burnout only
    nonzero = {(of, w) for (of, w), d in data.items() if np.abs(d["J_fd"]).max() > 0.0}
    for g, phases in (("ground_lit", {"liftoff", "ground_boost"}), ("air_lit", {"air_boost"})):
        hit = {of.split(".")[1] for of, w in nonzero if w == f"{g}:isp"
               and ".collocation_constraint.defects:" in of}
        assert hit == phases, (g, hit)
    assert ("air_lit:burnout_error", "air_lit:propellant_mass") in nonzero


def test_groups_dropped_together_must_burn_out_together():
    data = _delta3()
    data["plan"]["phases"][2]["boosters"] = ["air_lit", "extra"]
    data["vehicle"]["boosters"].append(dict(data["vehicle"]["boosters"][1], name="extra",
                                            propellant_mass_kg=8505.0))  # 37.6 s
    with pytest.raises(ValueError, match="'air_lit' .75.20 s. and 'extra' .37.60 s. ignite and"):
        Mission.model_validate(data)


def test_boosters_cannot_outlast_their_core():
    data = _delta3()
    data["vehicle"]["boosters"][0]["propellant_mass_kg"] = 17010.0 * 265.0 / 75.2  # 265 s
    with pytest.raises(ValueError, match="burns 265.0 s, longer than stage 'core' beside it"):
        Mission.model_validate(data)
