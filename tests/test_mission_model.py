"""The mission model (launchtraj.mission): located validation errors, cross-section checks,
the drops of a plan, and the ideal / required delta-v of the reachability check against hand
computations (rocket equation, vis-viva with the climb to the orbit)."""

import copy
import math
from pathlib import Path

import pytest
from pydantic import ValidationError

from launchtraj.mission import Drop, Mission
from launchtraj.mission.presets import (
    SEED_STAGE,
    SEED_TSTO_STAGES,
    guidance_phases,
    p1,
    p2,
    seed_ssto,
    seed_tsto,
)

PARTIALS_CASES = []  # no components: the mission model is data

G0 = 9.80665  # standard gravity [m/s^2], written out: the reference must not be the library's
MU, RE, OMEGA = 3.986004e14, 6378.135e3, 7.2921151467e-5  # the seed's Earth (section 6.2),
# sidereal rotation


def _ssto(**changes) -> dict:
    """The seed SSTO as plain data (a fresh copy: tests edit it)."""
    data = {"name": "ssto", "vehicle": {"stages": [copy.deepcopy(SEED_STAGE)]},
            "target": {"kind": "circular", "altitude_m": 200.0e3},
            "plan": {"phases": guidance_phases("ssto")}, "objective": "min_propellant"}
    data.update(changes)
    return data


def _tsto(**changes) -> dict:
    """The two-stage seed vehicle, separation at the end of the gravity turn."""
    data = {"name": "tsto", "vehicle": {"stages": copy.deepcopy(SEED_TSTO_STAGES),
                                        "payload_mass_kg": 10.0e3},
            "target": {"kind": "circular", "altitude_m": 200.0e3},
            "plan": {"phases": guidance_phases("first", "burnout", upper_stage="second")},
            "objective": "min_gross_mass"}
    data.update(changes)
    return data


def _errors(data) -> list[dict]:
    with pytest.raises(ValidationError) as info:
        Mission.model_validate(data)
    return info.value.errors()


def _assert_field_error(data, loc: tuple, kind: str | None = None) -> dict:
    """One error is located at ``loc`` (the field path pydantic reports), of type ``kind``."""
    errors = _errors(data)
    hits = [e for e in errors if tuple(e["loc"]) == loc and (kind is None or e["type"] == kind)]
    assert hits, f"no {kind or ''} error at {loc}: {[(e['loc'], e['type']) for e in errors]}"
    return hits[0]


def _assert_message_error(data, where: str, *words: str, loc: tuple = ()) -> str:
    """A cross-section error (raised by a model validator at ``loc``) whose message names the
    location ``where`` and says ``words``."""
    errors = _errors(data)
    msgs = [e["msg"] for e in errors if tuple(e["loc"]) == loc]
    hits = [m for m in msgs if where in m and all(w in m for w in words)]
    assert hits, f"no error at {loc} naming {where!r} with {words}: {errors}"
    return hits[0]


def test_presets_validate():
    for mission in (seed_ssto(), seed_ssto("free_pitch"), seed_ssto("free_pitch_throttle"),
                    seed_ssto(grid="seed"), seed_tsto(), p1(), p2()):
        assert isinstance(mission, Mission)
    assert Mission.model_validate(_ssto()) == seed_ssto().model_copy(update={"name": "ssto",
                                                                               "description": ""})


# --- errors of one section, located by pydantic ------------------------------------------------


def test_negative_dry_mass_is_located():
    data = _tsto()
    data["vehicle"]["stages"][1]["dry_mass_kg"] = -4.0e3
    e = _assert_field_error(data, ("vehicle", "stages", 1, "dry_mass_kg"), "greater_than")
    assert e["input"] == -4.0e3


def test_unknown_key_is_an_error():
    data = _tsto()
    data["vehicle"]["stages"][0]["engine"]["isp_sea_level_s"] = 360.0
    _assert_field_error(data, ("vehicle", "stages", 0, "engine", "isp_sea_level_s"),
                        "extra_forbidden")
    _assert_field_error(_tsto(colour="red"), ("colour",), "extra_forbidden")


def test_boolean_is_not_a_number():
    data = _ssto()
    data["vehicle"]["stages"][0]["dry_mass_kg"] = True
    _assert_field_error(data, ("vehicle", "stages", 0, "dry_mass_kg"), "float_type")
    data = _ssto(target={"kind": "circular", "altitude_m": True})
    _assert_field_error(data, ("target", "altitude_m"), "float_type")


def test_target_below_80_km():
    data = _ssto(target={"kind": "circular", "altitude_m": 79.0e3})
    _assert_message_error(data, "79000", "below 80000 m", loc=("target",))
    data = _ssto(target={"kind": "perigee_apogee", "perigee_altitude_m": 70.0e3,
                         "apogee_altitude_m": 400.0e3})
    _assert_message_error(data, "70000", "below 80000 m", loc=("target",))
    # 80 km itself is a legal target
    Mission.model_validate(_ssto(target={"kind": "circular", "altitude_m": 80.0e3}))


# --- the plan alone ---------------------------------------------------------------------------


def test_pitch_over_must_follow_the_vertical_liftoff():
    phases = guidance_phases("ssto")
    # liftoff, gravity turn, pitch-over, decay, bilinear tangent
    phases = [phases[0], phases[3], phases[1], phases[2], phases[4]]
    _assert_message_error(_ssto(plan={"phases": phases}), "phases.2",
                          "pitch-over follows the vertical lift-off", loc=("plan",))


def test_last_phase_must_end_on_the_orbit():
    phases = guidance_phases("ssto")
    phases[-1]["end"] = "burnout"
    _assert_message_error(_ssto(plan={"phases": phases}), "'bilinear_tangent'",
                          "end = 'orbit'", loc=("plan",))


# --- the plan against the vehicle, the target and the objective -------------------------------


def test_plan_stage_must_be_a_vehicle_stage():
    phases = guidance_phases("first", "burnout", upper_stage="third")
    _assert_message_error(_tsto(plan={"phases": phases}), "plan.phases.4.stage",
                          "'third' is not a stage of the vehicle")


def test_stages_burn_in_firing_order():
    phases = guidance_phases("second", "burnout", upper_stage="first")
    # the first phases burn 'second'; 'first' (which fires first) burns in phase 4
    _assert_message_error(_tsto(plan={"phases": phases}), "plan.phases.4.stage",
                          "'first' burns after 'second'")


def test_every_stage_burns():
    phases = guidance_phases("first")  # the upper stage never fires
    _assert_message_error(_tsto(plan={"phases": phases}), "vehicle.stages",
                          "['second'] never burn")


def test_fairing_needs_its_jettison_phase_and_vice_versa():
    data = _tsto()
    data["vehicle"]["fairing"] = {"mass_kg": 2.0e3}
    _assert_message_error(data, "vehicle.fairing", "exactly one phase must end with end = "
                                                   "'fairing' (found 0)")
    phases = guidance_phases("ssto")
    phases[3] = {"name": "gravity_turn", "kind": "gravity_turn", "stage": "ssto",
                 "end": "fairing"}
    _assert_message_error(_ssto(plan={"phases": phases}), "plan.phases.3.end",
                          "'fairing' but the vehicle has no fairing")


def test_branch_stage_must_separate_where_the_branch_starts():
    recovery = {"name": "recovery", "stage": "first",
                "phases": [{"name": "first_coast", "kind": "coast", "end": "apoapsis"}]}
    wrong = _tsto(plan={"phases": guidance_phases("first", "burnout", upper_stage="second"),
                        "branches": [dict(recovery, after="decay")]})
    _assert_message_error(wrong, "plan.branches.recovery",
                          "stage 'first' does not separate at the end of 'decay'",
                          "anywhere: ['first']")
    # from the separation itself the branch is legal
    right = _tsto(plan={"phases": guidance_phases("first", "burnout", upper_stage="second"),
                        "branches": [dict(recovery, after="gravity_turn")]})
    assert Mission.model_validate(right).plan.branches[0].after == "gravity_turn"


def test_liftoff_thrust_must_exceed_the_weight():
    # sea-level thrust g0 Isp mdot - Ae p0 = 9.80665 * 400 * 1990 - 10 * 101325 = 6 792 843 N;
    # 700 t of propellant + 35 t dry weigh 735e3 * mu / Re^2 = 7.20 MN.
    thrust = G0 * 400.0 * 1990.0 - 10.0 * 101325.0
    weight = 735.0e3 * MU / RE**2
    assert thrust < weight
    data = _ssto()
    data["vehicle"]["stages"][0]["propellant_mass_kg"] = 700.0e3
    msg = _assert_message_error(data, "vehicle.stages.0", "does not exceed the weight")
    assert f"{thrust / 1e3:.0f} kN" in msg and f"{weight / 1e3:.0f} kN" in msg
    assert f"thrust-to-weight {thrust / weight:.2f}" in msg


def test_min_propellant_needs_a_free_load():
    data = _ssto()
    data["vehicle"]["stages"][0]["propellant_mass_free"] = False
    _assert_message_error(data, "objective = 'min_propellant'", "propellant_mass_free = true")
    data["objective"] = "max_payload"  # a fixed load is fine when the payload is free
    Mission.model_validate(data)


# --- reachability against the rocket equation and vis-viva -------------------------------------


def _insertion_need(altitude: float) -> float:
    """Ideal delta-v from the equatorial pad to a circular orbit at ``altitude``, no losses:
    inertial circular speed, raised by the climb (energy), less the pad's rotation speed."""
    r = RE + altitude
    v = math.sqrt(MU / r)
    return math.sqrt(v**2 + 2.0 * MU * (1.0 / RE - 1.0 / r)) - OMEGA * RE


def test_delta_v_figures_against_hand_computations():
    # Fixed load: one stage, Isp 400 s, 438.4 t burned down to 35 t.
    data = _ssto(objective="max_payload")
    data["vehicle"]["stages"][0]["propellant_mass_free"] = False
    m = Mission.model_validate(data)
    assert m.ideal_delta_v() == pytest.approx(G0 * 400.0 * math.log(473.4 / 35.0), rel=1e-12)
    assert m.required_delta_v() == pytest.approx(_insertion_need(200.0e3), rel=1e-9)
    # Free load without an upper bound, on the pad: at most the load whose weight equals the
    # sea-level thrust, (g0 Isp mdot - Ae p0) / (mu / Re^2) - 35 t.
    liftoff = (G0 * 400.0 * 1990.0 - 10.0 * 101325.0) / (MU / RE**2)
    assert seed_ssto().ideal_delta_v() == pytest.approx(
        G0 * 400.0 * math.log(liftoff / 35.0e3), rel=1e-12)
    # Two stages with bounded loads: stage by stage from the top.
    stages = copy.deepcopy(SEED_TSTO_STAGES)
    stages[0]["propellant_mass_max_kg"] = 300.0e3
    stages[1]["propellant_mass_max_kg"] = 90.0e3
    m = Mission.model_validate(_tsto(vehicle={"stages": stages, "payload_mass_kg": 10.0e3}))
    upper = G0 * 400.0 * math.log((14.0e3 + 90.0e3) / 14.0e3)
    lower = G0 * 400.0 * math.log((104.0e3 + 325.0e3) / (104.0e3 + 25.0e3))
    assert m.ideal_delta_v() == pytest.approx(upper + lower, rel=1e-12)


def test_unreachable_target_is_rejected():
    # 1e12 m: escape from the pad, sqrt(2 mu / Re) - w Re = 10.71 km/s, + 1.2 km/s of losses,
    # above the 11.71 km/s the seed SSTO has at its heaviest liftable load.
    need = _insertion_need(1.0e12) + 1200.0
    liftoff = (G0 * 400.0 * 1990.0 - 10.0 * 101325.0) / (MU / RE**2)
    have = G0 * 400.0 * math.log(liftoff / 35.0e3)
    assert need > have
    msg = _assert_message_error(_ssto(target={"kind": "circular", "altitude_m": 1.0e12}),
                                "target: unreachable")
    assert f"{need / 1e3:.2f} km/s" in msg and f"{have / 1e3:.2f} km/s" in msg
    # the same vehicle at its fixed table-7 load has 10.22 km/s: 36 000 km (11.49 km/s) is out
    data = _ssto(target={"kind": "circular", "altitude_m": 36.0e6}, objective="max_payload")
    data["vehicle"]["stages"][0]["propellant_mass_free"] = False
    need = _insertion_need(36.0e6) + 1200.0
    assert G0 * 400.0 * math.log(473.4 / 35.0) < need
    _assert_message_error(data, "target: unreachable", f"{need / 1e3:.2f} km/s")


def test_seed_ssto_direct_to_36000_km_is_rejected():
    _assert_message_error(_ssto(target={"kind": "circular", "altitude_m": 36.0e6}),
                          "target: unreachable")


# --- drops --------------------------------------------------------------------------------------


def test_drops_of_the_two_stage_seed():
    m = seed_tsto()
    assert m.drops() == (Drop(after=3, stages=("first",), fairing=False),)
    assert m.plan.names[3] == "gravity_turn"
    assert seed_ssto().drops() == () and p1().drops() == ()
    assert p2().drops() == (Drop(after=0, stages=("first",), fairing=False),)


def test_drops_with_a_fairing_and_a_coast():
    phases = guidance_phases("first", "burnout", upper_stage="second")
    phases[2]["end"] = "law"
    phases.insert(3, {"name": "to_fairing", "kind": "gravity_turn", "stage": "first",
                      "end": "fairing"})
    phases.insert(5, {"name": "coast", "kind": "coast", "end": "duration", "duration_s": 10.0})
    data = _tsto(plan={"phases": phases})
    data["vehicle"]["fairing"] = {"mass_kg": 2.0e3}
    m = Mission.model_validate(data)
    assert m.plan.names == ("liftoff", "pitch_over", "decay", "to_fairing", "gravity_turn",
                            "coast", "bilinear_tangent")
    assert m.drops() == (Drop(after=3, stages=(), fairing=True),
                         Drop(after=4, stages=("first",), fairing=False))
    # the coast flies with the next stage to burn
    assert m.flying_stage(5).name == "second"


def test_mission_is_frozen():
    m = seed_tsto()
    with pytest.raises(ValidationError):
        m.objective = "min_propellant"
    q = seed_tsto(path_constraints={"max_dynamic_pressure_pa": 60.0e3})
    assert q.path_constraints.max_dynamic_pressure_pa == 60.0e3
    assert m.path_constraints.max_dynamic_pressure_pa is None


def test_a_branch_is_rejected_when_flown_with_a_clear_message(tmp_path):
    """A valid mission with a recovery branch: `check` warns, `solve` refuses it as input
    (exit 2, nothing written), the builder raises NotImplementedError naming plan.branches."""
    from launchtraj.cli import main
    from launchtraj.mission.checks import warnings as mission_warnings
    from launchtraj.trajectory.builder import build_trajectory

    text = (Path(__file__).resolve().parents[1] / "examples" / "tsto_2d" /
            "tsto_2d.toml").read_text()
    text += ('\n[[plan.branches]]\nname = "recovery"\nafter = "gravity_turn"\n'
             'stage = "first"\n\n[[plan.branches.phases]]\nname = "return_coast"\n'
             'kind = "coast"\nend = "duration"\nduration_s = 60.0\n')
    path = tmp_path / "with_branch.toml"
    path.write_text(text)
    from launchtraj.mission.files import load

    mission = load(path).mission
    assert mission.plan.branches[0].after == "gravity_turn"
    assert any("plan.branches" in w for w in mission_warnings(mission))
    with pytest.raises(NotImplementedError, match="plan.branches"):
        build_trajectory(mission, None)
    out = tmp_path / "out"
    assert main(["solve", str(path), "--out", str(out), "--quiet"]) == 2
    assert not (out / "summary.json").exists()
