"""Mission config files: the broken-config corpus, the seed SSTO and benchmark P1 configs."""

import dataclasses
import math
import re
from pathlib import Path

import pytest

from launchtraj.config import (
    ConfigError,
    check,
    from_dict,
    ideal_delta_v,
    load,
    loads,
    required_delta_v,
)
from launchtraj.config.schema import DESIGN_PARAMETERS, SECTION_KEYS
from launchtraj.constants import EARTH, G0
from launchtraj.physics.aero_tables import DEFAULT_DRAG_TABLE_PATH

CONFIGS = Path(__file__).parent / "data" / "configs"
BAD = CONFIGS / "bad"
DOCS = Path(__file__).parents[1] / "docs" / "config.md"

# file -> (number of messages, substrings that must all appear in one of them: key path, reason)
BAD_CASES = {
    "unknown_key": (2, ["stages[0].engine.isp_vaccum_s", 'did you mean "isp_vacuum_s"']),
    "wrong_type_string": (1, ['stages[0].engine.isp_vacuum_s = "400"', "expected a number",
                              "got a string"]),
    "float_count": (1, ["stages[0].engine.count = 1.5", "expected an integer", "got a float"]),
    "bool_number": (1, ["stages[0].reference_area_m2 = true", "expected a number",
                        "got a boolean"]),
    "missing_required": (1, ["stages[0].engine.mass_flow_max_kg_s", "missing required key"]),
    "negative_dry_mass": (1, ["stages[0].dry_mass_kg = -35000.0", "must be > 0"]),
    "zero_isp": (1, ["stages[0].engine.isp_vacuum_s = 0.0", "must be > 0", "specific impulse"]),
    "zero_mass_flow": (1, ["stages[0].engine.mass_flow_max_kg_s = 0.0", "must be > 0"]),
    "negative_area": (1, ["stages[0].engine.nozzle_exit_area_m2 = -10.0", "must be >= 0"]),
    "throttle_min_above_one": (1, ["stages[0].engine.throttle_min = 1.5", "must be <= 1"]),
    "dry_above_gross": (1, ["stages[0].gross_mass_kg = 30000.0", "inconsistent masses",
                            "dry mass 35000 kg is not below the gross mass"]),
    "inconsistent_masses": (1, ["stages[0].gross_mass_kg = 500000.0", "inconsistent masses",
                                "507600 kg"]),
    "target_below_80km": (1, ["target.altitude_m = 60000.0", "below 80 km", "no orbit"]),
    "target_below_surface": (1, ["target.altitude_m = -1000.0", "below the surface"]),
    "eccentricity_hyperbolic": (1, ["target.eccentricity = 1.2", "must be < 1"]),
    "key_not_for_kind": (1, ["target.eccentricity = 0.01", 'not used with kind = "circular"']),
    "inclination_below_latitude": (1, ["target.inclination_deg = 28.5", "unreachable",
                                       "latitude_deg = 45", "dogleg"]),
    "latitude_out_of_range": (1, ["launch_site.latitude_deg = 95.0", "must be <= 90"]),
    "launch_altitude_nonzero": (1, ["launch_site.altitude_m = 1500.0", "must be 0"]),
    "empty_phase_plan": (1, ["plan.phases = []", "empty phase plan"]),
    "unknown_phase": (1, ["plan.phases = ", 'unknown phase "gravity_trun"',
                          'did you mean "gravity_turn"']),
    "unknown_plan_kind": (1, ['plan.kind = "guidence"', 'did you mean "guidance"']),
    "pad_without_liftoff": (1, ["plan.vertical_liftoff = false", "vertical lift-off phase"]),
    "gravity_turn_above_target": (1, ["plan.gravity_turn_end_altitude_m = 250000.0",
                                      "cannot reach orbit"]),
    "delta_v_too_small": (1, ["stages: cannot reach orbit", "ideal delta-v 5538 m/s",
                              "8519 m/s needed"]),
    "missing_drag_table": (1, ['aerodynamics.drag_table = "tables/no_such_table.csv"',
                               "not found"]),
    "nonmonotone_drag_table": (1, ['aerodynamics.drag_table = "tables/nonmonotone_mach.csv"',
                                   "nonmonotone_mach.csv, line 6", "strictly increasing"]),
    "negative_sea_level_thrust": (1, ["stages[0].engine.nozzle_exit_area_m2 = 80.0",
                                      "cannot lift off", "sea-level thrust -299907 N"]),
    "thrust_to_weight_below_one": (1, ["stages[0]: vehicle cannot lift off",
                                       "thrust-to-weight ratio 0.8303 <= 1"]),
    "unknown_atmosphere": (1, ['atmosphere.model = "exponential_c"', "unknown value",
                               'did you mean "exponential_b"']),
    "unknown_transcription": (1, ['solver.transcription = "gauss_lobatto"',
                                  'did you mean "gauss-lobatto"']),
    "unknown_optimizer": (1, ['solver.optimizer = "snopt"',
                              "choices: ipopt, pyoptsparse-ipopt, slsqp"]),
    "gauss_lobatto_even_order": (1, ["solver.order = 4", "odd order"]),
    "shooting_free_pitch": (1, ['solver.method = "shooting"', 'method = "collocation"']),
    "design_outside_bounds": (1, ["plan.design.liftoff_altitude_m = 350.0",
                                  "outside its bounds [150, 300]"]),
    "engine_and_engines": (1, ["stages[0]: give either [stages.engine] or [[stages.engines]]"]),
    "unknown_section": (1, ["atmospere: unknown key", 'did you mean "atmosphere"']),
    "final_mass_below_dry": (1, ["target.final_mass_kg = 30000.0", "cannot end lighter"]),
    "syntax_error": (1, ["<file>: not valid TOML", "line 5"]),
}


def test_corpus_is_complete():
    """Every broken file has an expectation here and says which defect it carries."""
    files = {p.stem for p in BAD.glob("*.toml")}
    assert files == set(BAD_CASES)
    assert len(files) >= 15
    for p in BAD.glob("*.toml"):
        assert p.read_text().startswith("# DEFECT: "), p


@pytest.mark.parametrize("name", sorted(BAD_CASES))
def test_bad_config(name):
    path = BAD / f"{name}.toml"
    count, parts = BAD_CASES[name]
    with pytest.raises(ConfigError) as info:
        load(path)
    messages = info.value.messages
    assert len(messages) == count, messages
    assert all(m.startswith(f"{path}: ") for m in messages)
    assert any(all(part in m for part in parts) for m in messages), messages
    assert check(path) == messages


def test_every_defect_in_one_file_is_reported():
    text = (CONFIGS / "ssto_seed.toml").read_text()
    subs = [("isp_vacuum_s = 400.0 ", 'isp_vacuum_s = "400" '),
            ("count = 1\n", "count = 2.0\n"),
            ("latitude_deg = 0.0", "latitude_deg = -91.0"),
            ('model = "standard" ', 'model = "isa" '),
            ("altitude_m = 200000.0", "altitude_m = 50000.0"),
            ('optimizer = "ipopt"', 'optimizer = "slsqp"'),
            ("drag_scale = 1.0", "drag_scal = 1.0")]
    for old, new in subs:
        assert text.count(old) == 1
        text = text.replace(old, new)
    with pytest.raises(ConfigError) as info:
        loads(text, source="several.toml")
    msgs = info.value.messages
    expected = ['stages[0].engine.isp_vacuum_s = "400": expected a number',
                "stages[0].engine.count = 2.0: expected an integer",
                "launch_site.latitude_deg = -91.0: must be >= -90",
                'atmosphere.model = "isa": unknown value',
                "target.altitude_m = 50000.0: target below 80 km",
                ('solver.ipopt = {mu_strategy = "adaptive", constr_viol_tol = 1e-08}: IPOPT '
                 'options given but optimizer = "slsqp"'),
                'aerodynamics.drag_scal: unknown key; did you mean "drag_scale"?']
    assert len(msgs) == len(expected), msgs
    for part in expected:
        assert any(m.startswith("several.toml: ") and part in m for m in msgs), (part, msgs)
    assert str(info.value).startswith(f"several.toml: {len(expected)} errors in mission config")


def test_seed_ssto_config():
    """Seed tables 3-5: vehicle, 200 km circular target, guidance plan with the table 5 guess."""
    c = load(CONFIGS / "ssto_seed.toml")
    assert c.mission.name == "ssto_seed"
    assert c.planet == EARTH
    (stage,) = c.stages
    assert (stage.dry_mass_kg, stage.reference_area_m2) == (35.0e3, 37.5)
    assert (stage.propellant_mass_kg, stage.propellant_mass_free) == (472.6e3, True)
    assert (stage.propellant_mass_min_kg, stage.propellant_mass_max_kg) == (370.0e3, 800.0e3)
    (engine,) = stage.engines
    assert (engine.isp_vacuum_s, engine.mass_flow_max_kg_s, engine.nozzle_exit_area_m2,
            engine.count) == (400.0, 1990.0, 10.0, 1)
    assert stage.isp_vacuum_s == pytest.approx(400.0, rel=1e-15)
    assert stage.thrust_vacuum_n == pytest.approx(9.80665 * 400.0 * 1990.0, rel=1e-15)
    assert c.liftoff_mass_kg == 507.6e3  # seed table 6
    assert c.payload.mass_kg == 0.0
    assert c.aerodynamics.drag == "table"
    assert c.aerodynamics.drag_table_path == DEFAULT_DRAG_TABLE_PATH
    assert c.aerodynamics.drag_table.mach[[0, -1]].tolist() == [0.0, 5.0]
    assert (c.atmosphere.model, c.atmosphere.gamma) == ("standard", 1.405)
    assert c.initial_state.kind == "pad"
    assert (c.target.kind, c.target.altitude_m, c.target.eccentricity) == ("circular", 200.0e3,
                                                                            0.0)
    assert c.target.semi_major_axis_m == 6578.135e3
    assert c.target.final_mass_kg == 35.0e3
    assert c.plan.kind == "guidance" and c.plan.vertical_liftoff
    assert c.plan.phases == ("liftoff", "pitch_over", "decay", "gravity_turn",
                             "bilinear_tangent")
    assert c.plan.gravity_turn_end_altitude_m == 50.0e3
    table5 = {"liftoff_altitude_m": (222.45, 150, 300), "delta_theta_lpo_deg": (1.47, 0.1, 8),
              "pitch_over_duration_s": (20.32, 1, 40), "decay_duration_s": (18.4, 1, 25),
              "xi": (-0.01, -1, 1), "delta_theta_btl_deg": (-1.66, -60, 60),
              "pitch_final_deg": (-33.56, -50, 60)}
    assert {k: (d.value, d.lower, d.upper) for k, d in c.plan.design.items()} == table5
    assert not any(d.fixed for d in c.plan.design.values())
    s = c.solver
    assert (s.method, s.transcription, s.grid, s.order, s.optimizer, s.max_iter, s.tol,
            s.simulate) == ("collocation", "radau", "default", 3, "ipopt", 500, 1e-6, True)
    assert dict(s.ipopt_options) == {"mu_strategy": "adaptive", "constr_viol_tol": 1e-8}
    assert c.output.directory == (CONFIGS / "results" / "ssto_seed").resolve()
    assert c.warnings == ()
    assert check(CONFIGS / "ssto_seed.toml") == []


def test_p1_config():
    """BENCHMARKS.md P1: exponential b with pressure, Cd 0.5, start at 10 m/s and 89.9 deg."""
    c = load(CONFIGS / "p1.toml")
    assert (c.planet.mu, c.planet.radius, c.planet.rotation_rate, c.planet.j2) == (
        3.986004e14, 6378.135e3, 7.2921159e-5, 0.0)
    (stage,) = c.stages
    assert stage.dry_mass_kg == 35.0e3
    assert stage.propellant_mass_kg is None and stage.propellant_mass_free
    assert c.liftoff_mass_kg is None  # free initial mass
    assert (stage.engines[0].isp_vacuum_s, stage.mass_flow_max_kg_s,
            stage.nozzle_exit_area_m2, stage.throttle_min) == (400.0, 1990.0, 10.0, 1.0)
    assert (c.aerodynamics.drag, c.aerodynamics.drag_coefficient) == ("constant", 0.5)
    assert c.aerodynamics.drag_table is None
    a = c.atmosphere
    assert (a.model, a.density_ref_kg_m3, a.scale_height_m, a.pressure_ref_pa) == (
        "exponential_b", 1.225, 8400.0, 101325.0)
    i = c.initial_state
    assert (i.kind, i.altitude_m, i.speed_m_s, i.flight_path_angle_deg) == (
        "in_flight", 0.0, 10.0, 89.9)
    assert (c.target.altitude_m, c.target.final_mass_kg) == (200.0e3, 35.0e3)
    p = c.plan
    assert (p.kind, p.vertical_liftoff, p.phases) == ("free_pitch", False, ("ascent",))
    assert (p.pitch_min_deg, p.pitch_max_deg) == (-90.0, 90.0)
    assert p.gravity_turn_end_altitude_m == 50.0e3  # read by every plan (initial guess)
    assert (c.solver.grid, dict(c.solver.segments)) == ("explicit", {"ascent": 20})
    assert ideal_delta_v(c) is None  # no bound on the free propellant of an in-flight start
    assert c.warnings == ()


def test_delta_v_figures():
    """Rocket equation and vis-viva against hand-evaluated numbers of the seed vehicle."""
    c = load(CONFIGS / "ssto_seed.toml")
    need = required_delta_v(c)
    assert need["insertion"] == pytest.approx(math.sqrt(3.986004e14 / 6578135.0), rel=1e-14)
    assert need["insertion"] == pytest.approx(7784.26, abs=0.01)
    assert need["rotation"] == pytest.approx(7.2921151467e-5 * 6378135.0, rel=1e-14)
    assert need["total"] == pytest.approx(7784.26 + 1200.0 - 465.10, abs=0.02)
    dv, how = ideal_delta_v(c)  # the 800 t upper bound of table 5
    assert dv == pytest.approx(9.80665 * 400.0 * math.log(835.0 / 35.0), rel=1e-14)
    assert "most propellant" in how
    # Without an upper bound, the pad start caps the lift-off mass at thrust = weight:
    # T_sl = 9.80665 * 400 * 1990 - 10 * 101325 = 6 792 843.4 N; m0 = T_sl / (GM / R^2).
    text = (CONFIGS / "ssto_seed.toml").read_text().replace(
        "propellant_mass_max_kg = 800000.0\n", "")
    c2 = loads(text)
    m0 = 6792843.4 / (3.986004e14 / 6378135.0**2)
    dv2, how2 = ideal_delta_v(c2)
    assert dv2 == pytest.approx(G0 * 400.0 * math.log(m0 / 35.0e3), rel=1e-9)
    assert f"{m0:.6g} kg" in how2


def _minimal(**sections):
    data = {"mission": {"name": "m"},
            "stages": [{"dry_mass_kg": 35.0e3, "reference_area_m2": 37.5,
                        "engine": {"isp_vacuum_s": 400.0, "mass_flow_max_kg_s": 1990.0,
                                   "nozzle_exit_area_m2": 10.0}}],
            "target": {"kind": "circular", "altitude_m": 200.0e3},
            "plan": {"kind": "guidance"}}
    data.update(sections)
    return data


def test_defaults_of_a_minimal_config():
    c = from_dict(_minimal(), base_dir=CONFIGS)
    assert c.planet is EARTH
    assert (c.launch_site.latitude_deg, c.launch_site.altitude_m) == (0.0, 0.0)
    assert c.initial_state.kind == "pad" and c.initial_state.speed_m_s == 0.0
    assert (c.stages[0].name, c.stages[0].engines[0].count,
            c.stages[0].engines[0].throttle_min) == ("stage1", 1, 0.1)
    assert c.aerodynamics.drag_table_path == DEFAULT_DRAG_TABLE_PATH
    assert c.atmosphere.model == "standard"
    assert {k: d.value for k, d in c.plan.design.items()} == {
        k: v[1] for k, v in DESIGN_PARAMETERS.items()}
    assert (c.solver.method, c.solver.optimizer, c.solver.max_iter) == ("collocation", "ipopt",
                                                                        500)
    assert c.output.directory == CONFIGS / "results"
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.stages[0].dry_mass_kg = 1.0


def test_targets_normalised_to_perigee_apogee():
    r = EARTH.radius
    c = from_dict(_minimal(target={"kind": "perigee_apogee", "perigee_altitude_m": 200.0e3,
                                   "apogee_altitude_m": 1000.0e3, "inclination_deg": 5.0}))
    t = c.target
    assert t.semi_major_axis_m == pytest.approx(r + 600.0e3, rel=1e-15)
    assert t.eccentricity == pytest.approx(400.0e3 / (r + 600.0e3), rel=1e-14)
    vp = math.sqrt(EARTH.mu * (2.0 / (r + 200.0e3) - 1.0 / (r + 600.0e3)))
    assert required_delta_v(c)["insertion"] == pytest.approx(vp, rel=1e-14)
    assert [w.key for w in c.warnings] == ["launch_site.latitude_deg"]  # 2D solver: equatorial
    c = from_dict(_minimal(target={"kind": "elements", "semi_major_axis_m": r + 600.0e3,
                                   "eccentricity": 0.05, "inclination_deg": 0.0,
                                   "raan_deg": 10.0}))
    assert c.target.perigee_altitude_m == pytest.approx((r + 600.0e3) * 0.95 - r, rel=1e-12)
    assert (c.target.raan_deg, c.target.argument_of_perigee_deg) == (10.0, None)
    with pytest.raises(ConfigError, match=re.escape("perigee altitude a (1 - e) - R")):
        from_dict(_minimal(target={"kind": "elements", "semi_major_axis_m": r + 100.0e3,
                                   "eccentricity": 0.02, "inclination_deg": 0.0}))


def test_several_engine_types_aggregate():
    """Total flow, thrust and exit area add; the stage Isp is the flow-weighted mean."""
    stage = {"dry_mass_kg": 35.0e3, "reference_area_m2": 37.5,
             "engines": [{"isp_vacuum_s": 400.0, "mass_flow_max_kg_s": 500.0,
                          "nozzle_exit_area_m2": 2.0, "count": 3},
                         {"isp_vacuum_s": 300.0, "mass_flow_max_kg_s": 500.0,
                          "nozzle_exit_area_m2": 1.0, "count": 1, "throttle_min": 0.4}]}
    c = from_dict(_minimal(stages=[stage]))
    s = c.stages[0]
    assert (s.mass_flow_max_kg_s, s.nozzle_exit_area_m2, s.engine_count) == (2000.0, 7.0, 4)
    assert s.isp_vacuum_s == pytest.approx(375.0, rel=1e-14)
    assert s.thrust_n(101325.0) == pytest.approx(G0 * 375.0 * 2000.0 - 7.0 * 101325.0)
    assert s.throttle_min == 0.4


def test_relative_drag_table_and_lift_table(tmp_path):
    (tmp_path / "cd.csv").write_text("# test\nmach,cd\n0,0.3\n1,0.6\n3,0.4\n")
    rows = ["mach,alpha_deg,cd,cl"] + [f"{m},{a},{0.3 + 0.01 * a * a},{0.05 * a}"
                                       for m in (0, 1, 2, 3, 4) for a in (-4, -2, 0, 2, 4)]
    (tmp_path / "aero2d.csv").write_text("\n".join(rows) + "\n")
    path = tmp_path / "m.toml"
    path.write_text('[mission]\nname = "t"\n[aerodynamics]\ndrag_table = "cd.csv"\n'
                    'lift_table = "aero2d.csv"\n'
                    "[[stages]]\ndry_mass_kg = 35000.0\nreference_area_m2 = 37.5\n"
                    "[stages.engine]\nisp_vacuum_s = 400.0\nmass_flow_max_kg_s = 1990.0\n"
                    'nozzle_exit_area_m2 = 10.0\n[target]\nkind = "circular"\n'
                    'altitude_m = 200e3\n[plan]\nkind = "free_pitch_throttle"\n')
    c = load(path)
    assert c.aerodynamics.drag_table_path == tmp_path / "cd.csv"
    assert c.aerodynamics.drag_table.drag_coefficient.tolist() == [0.3, 0.6, 0.4]
    assert c.aerodynamics.lift_table.lift_coefficient.shape == (5, 5)
    assert c.plan.phases == ("liftoff", "ascent")


def test_docs_list_every_key():
    """docs/config.md documents every key of every section."""
    text = DOCS.read_text()
    for section, keys in SECTION_KEYS.items():
        for key in keys:
            spelled = (f"`[{key}]`", f"`[[{key}]]`") if section == "" else (f"`{key}`",)
            assert any(s in text for s in spelled), (section, key)
