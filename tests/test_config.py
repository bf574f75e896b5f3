"""Mission files (launchtraj.mission.files): the broken-file corpus, the seed SSTO and benchmark
P1 files against their presets, located messages (file and key, the closest valid key, no
placeholder), what only a file can get wrong (drag table, IPOPT options, single shooting), the
check() and warnings() entry points."""

import math
import re
from pathlib import Path

import pytest
from pydantic import ValidationError

from launchtraj.constants import EARTH
from launchtraj.mission import presets
from launchtraj.mission.checks import (
    FLYABLE_LIFTOFF_THRUST_TO_WEIGHT,
    flyable_delta_v,
    warnings,
)
from launchtraj.mission.errors import ConfigError
from launchtraj.mission.files import MissionFile, SolverSettings, check, load, loads
from launchtraj.physics.aero_tables import DEFAULT_DRAG_TABLE_PATH

ROOT = Path(__file__).parents[1]
CONFIGS = Path(__file__).parent / "data" / "configs"
BAD = CONFIGS / "bad"
SEED = ROOT / "examples" / "ssto_seed"

G0 = 9.80665  # standard gravity [m/s^2], written out: the reference must not be the library's
MU, RE = 3.986004e14, 6378.135e3  # the seed's Earth (section 6.2)
T_SL = G0 * 400.0 * 1990.0 - 10.0 * 101325.0  # seed engine at sea level: 6 792 843 N

# file -> (number of messages, substrings that must all appear in one of them: key path, value,
# reason). Files whose mistake the older format had and this one cannot express were replaced
# by the closest mistake of this format (their DEFECT line says which).
BAD_CASES = {
    "unknown_key": (2, ["vehicle.stages[0].engine.isp_vaccum_s = 400.0", "unknown key",
                        'did you mean "isp_vacuum_s"']),
    "wrong_type_string": (1, ['vehicle.stages[0].engine.isp_vacuum_s = "400"',
                              "should be a valid number", "vacuum specific impulse"]),
    "float_count": (1, ["vehicle.stages[0].engine.count = 1.5", "should be a valid integer"]),
    "bool_number": (1, ["vehicle.stages[0].reference_area_m2 = true",
                        "should be a valid number"]),
    "missing_required": (1, ["vehicle.stages[0].engine.mass_flow_max_kg_s:",
                             "missing required key", "full-throttle mass flow"]),
    "negative_dry_mass": (1, ["vehicle.stages[0].dry_mass_kg = -35000.0",
                              "should be greater than 0"]),
    "zero_isp": (1, ["vehicle.stages[0].engine.isp_vacuum_s = 0.0", "should be greater than 0",
                     "specific impulse"]),
    "zero_mass_flow": (1, ["vehicle.stages[0].engine.mass_flow_max_kg_s = 0.0",
                           "should be greater than 0"]),
    "negative_area": (1, ["vehicle.stages[0].engine.nozzle_exit_area_m2 = -10.0",
                          "greater than or equal to 0"]),
    "throttle_min_above_one": (1, ["vehicle.stages[0].engine.throttle_min = 1.5",
                                   "less than or equal to 1"]),
    "negative_propellant": (1, ["vehicle.stages[0].propellant_mass_kg = -5000.0",
                                "should be greater than 0"]),
    "propellant_outside_bounds": (1, ["vehicle.stages[0]: propellant_mass_kg (438400.0) is "
                                      "outside its bounds [450000.0, None]"]),
    "propellant_bound_cannot_lift_off": (1, [
        "vehicle.stages[0].propellant_mass_max_kg: the upper bound 800000 kg",
        "lift-off mass 835.0 t", "thrust-to-weight 0.83 < 1", "at most 658268 kg lifts off"]),
    "target_below_80km": (1, ["target: target altitude 60000 m is below 80000 m",
                              "drag decays any orbit"]),
    "target_below_surface": (1, ["target: target altitude -1000 m is below 80000 m"]),
    "target_1e12_m": (1, ["target: unreachable", "needs 11.91 km/s", "has 11.34 km/s",
                          "lift-off thrust-to-weight 1.1", "11.71 km/s at thrust-to-weight 1"]),
    "target_36000_km_direct": (1, ["target: unreachable", "needs 11.49 km/s",
                                   "has 11.34 km/s"]),
    "apogee_below_perigee": (1, ["target: apogee_altitude_m (200000.0) is below "
                                 "perigee_altitude_m (300000.0)"]),
    "key_not_for_kind": (1, ["target: kind = 'circular' takes altitude_m only"]),
    "latitude_off_equator": (1, ["launch_site: the planar", "flies from the equator",
                                 "latitude_deg and altitude_m must be 0"]),
    "latitude_out_of_range": (1, ["launch_site.latitude_deg = 95.0",
                                  "less than or equal to 85", "singular at the poles"]),
    "launch_altitude_nonzero": (1, ["launch_site: the planar", "must be 0"]),
    "empty_phase_plan": (1, ["plan.phases = []", "at least 1 item"]),
    "unknown_phase": (1, ['plan.phases[3].kind = "gravity_trun"', 'did you mean "gravity_turn"']),
    "unknown_end_event": (1, ['plan.phases[3].end = "altitud"', 'did you mean "altitude"']),
    "pad_without_liftoff": (1, ["plan.phases[0]: a start at rest on the pad needs the vertical "
                                "lift-off first"]),
    "gravity_turn_above_target": (1, ["plan.phases[3].end_altitude_m: 250000 m is above the "
                                      "target orbit's apogee altitude 200000 m"]),
    "delta_v_too_small": (1, ["target: unreachable", "needs 8.76 km/s", "has 5.54 km/s"]),
    "missing_drag_table": (1, ['environment.aerodynamics.drag_table = '
                               '"tables/no_such_table.csv"', "not found"]),
    "nonmonotone_drag_table": (1, ['environment.aerodynamics.drag_table = '
                                   '"tables/nonmonotone_mach.csv"', "nonmonotone_mach.csv, line 6",
                                   "strictly increasing"]),
    "negative_sea_level_thrust": (1, ["vehicle.stages[0]: lift-off thrust -300 kN does not "
                                      "exceed the weight 4639 kN"]),
    "thrust_to_weight_below_one": (1, ["vehicle.stages[0]: lift-off thrust 6793 kN does not "
                                       "exceed the weight 8182 kN", "thrust-to-weight 0.83"]),
    "unknown_atmosphere": (1, ['environment.atmosphere.model = "exponential_c"',
                               'did you mean "exponential_b"']),
    "unknown_transcription": (1, ['solver.transcription = "gauss_lobatto"',
                                  'did you mean "gauss-lobatto"']),
    "unknown_optimizer": (1, ['solver.optimizer = "snopt"',
                              "'ipopt', 'slsqp' or 'pyoptsparse-ipopt'"]),
    "gauss_lobatto_even_order": (1, ["solver.order: transcription = 'gauss-lobatto' needs an "
                                     "odd order", "not 4"]),
    "ipopt_option_rejected": (1, ["solver.ipopt: IPOPT rejects bogus_option = 3"]),
    "shooting_free_pitch": (1, ["solver.method: 'shooting' flies one stage from the pad along "
                                "the seed's five guidance laws", "free_control (end orbit)",
                                "use method = 'collocation'"]),
    "shooting_propellant_unbounded": (1, ["vehicle.stages[0].propellant_mass_max_kg: missing: "
                                          "single shooting normalizes"]),
    "shooting_with_collocation_keys": (1, ["solver: transcription, order, optimizer, ipopt, "
                                           "verify do not apply to method = 'shooting'"]),
    "design_outside_bounds": (1, ["plan.phases[0].design.liftoff_altitude_m: value 350.0 is "
                                  "outside the bounds (upper 300.0)"]),
    "design_outside_declared_bounds": (1, ["plan.phases[0].design.liftoff_altitude_m: starting "
                                           "value 350 is outside its bounds [150, 300]"]),
    "engine_and_engines": (1, ["vehicle.stages[0].engines: unknown key",
                               'did you mean "engine"']),
    "unknown_section": (1, ["environment.atmospere: unknown key", 'did you mean "atmosphere"']),
    "old_layout_stages": (2, ["stages: unknown key", 'belongs in another table: '
                              '"vehicle.stages"']),
    "negative_payload": (1, ["vehicle.payload_mass_kg = -5000.0", "greater than or equal to 0"]),
    "syntax_error": (1, ["syntax_error.toml: not valid TOML", "line 4"]),
}


def test_corpus_is_complete():
    """Every broken file has an expectation here and says which defect it carries."""
    files = {p.stem for p in BAD.glob("*.toml")}
    assert files == set(BAD_CASES)
    assert len(files) >= 15
    for p in BAD.glob("*.toml"):
        assert p.read_text(encoding="utf-8").startswith("# DEFECT: "), p


@pytest.mark.parametrize("name", sorted(BAD_CASES))
def test_bad_config(name):
    path = BAD / f"{name}.toml"
    count, parts = BAD_CASES[name]
    with pytest.raises(ConfigError) as info:
        load(path)
    messages = info.value.messages
    assert len(messages) == count, messages
    assert all(m.startswith(f"{path}: ") for m in messages)
    assert not any("<file>" in m for m in messages), messages
    assert any(all(part in m for part in parts) for m in messages), messages
    assert check(path) == messages


def test_every_defect_in_one_file_is_reported():
    """Defects of different sections are all reported at once, each located."""
    text = (CONFIGS / "ssto_seed.toml").read_text()
    subs = [("isp_vacuum_s = 400.0 ", 'isp_vacuum_s = "400" '),
            ("count = 1\n", "count = 2.0\n"),
            ("latitude_deg = 0.0", "latitude_deg = -91.0"),
            ('model = "standard" ', 'model = "isa" '),
            ('optimizer = "ipopt"', 'optimizer = "snopt"'),
            ("drag_scale = 1.0", "drag_scal = 1.0")]
    for old, new in subs:
        assert text.count(old) == 1
        text = text.replace(old, new)
    with pytest.raises(ConfigError) as info:
        loads(text, source="several.toml")
    msgs = info.value.messages
    expected = ['vehicle.stages[0].engine.isp_vacuum_s = "400": Input should be a valid number',
                "vehicle.stages[0].engine.count = 2.0: Input should be a valid integer",
                "launch_site.latitude_deg = -91.0: Input should be greater than or equal to -85",
                'environment.atmosphere.model = "isa": Input should be',
                'solver.optimizer = "snopt": Input should be',
                'vehicle.stages[0].drag_scal = 1.0: unknown key; did you mean "drag_scale"?']
    assert len(msgs) == len(expected), msgs
    for part in expected:
        assert any(m.startswith("several.toml: ") and part in m for m in msgs), (part, msgs)
    assert str(info.value).startswith(f"several.toml: {len(expected)} errors in mission file")


def _same(a, b) -> bool:
    """Equal missions, name and description aside."""
    return a.model_copy(update={"name": b.name, "description": b.description}) == b


@pytest.mark.parametrize("path, preset", [
    (SEED / "ssto_seed.toml", lambda: presets.seed_ssto("guidance")),
    (SEED / "ssto_seed_free_pitch.toml", lambda: presets.seed_ssto("free_pitch")),
    (SEED / "ssto_seed_free_pitch_throttle.toml",
     lambda: presets.seed_ssto("free_pitch_throttle")),
    (CONFIGS / "ssto_seed.toml", lambda: presets.seed_ssto("guidance")),
    (ROOT / "benchmarks" / "p1.toml", presets.p1),
    (CONFIGS / "p1.toml", presets.p1),
], ids=["seed_b", "seed_c", "seed_d", "test_seed", "bench_p1", "test_p1"])
def test_files_are_the_presets(path, preset):
    """The seed's plan variants and P1 written out are the presets of launchtraj.mission."""
    assert _same(load(path).mission, preset())
    assert check(path) == []


def test_seed_ssto_config():
    """Seed tables 3-4 and 7: vehicle, 200 km circular target, the five laws."""
    mf = load(CONFIGS / "ssto_seed.toml")
    m = mf.mission
    assert m.planet == EARTH
    (stage,) = m.vehicle.stages
    assert (stage.name, stage.dry_mass_kg, stage.reference_area_m2) == ("ssto", 35.0e3, 37.5)
    assert (stage.propellant_mass_kg, stage.propellant_mass_free) == (438.4e3, True)
    assert (stage.propellant_mass_min_kg, stage.propellant_mass_max_kg) == (None, None)
    e = stage.engine
    assert (e.isp_vacuum_s, e.mass_flow_max_kg_s, e.nozzle_exit_area_m2, e.count,
            e.throttle_min) == (400.0, 1990.0, 10.0, 1, 1.0)
    assert e.total_thrust_vacuum_n == pytest.approx(G0 * 400.0 * 1990.0, rel=1e-15)
    assert m.vehicle.gross_mass_kg == 473.4e3  # seed table 7
    assert m.vehicle.payload_mass_kg == 0.0 and m.vehicle.fairing is None
    aero = m.environment.aerodynamics
    assert (aero.drag, aero.drag_table) == ("table", None)  # the shipped table
    assert DEFAULT_DRAG_TABLE_PATH.is_file()
    assert m.environment.atmosphere.model == "standard"
    assert m.initial_state.kind == "pad"
    assert (m.target.kind, m.target.altitude_m) == ("circular", 200.0e3)
    assert m.plan.names == ("liftoff", "pitch_over", "decay", "gravity_turn",
                            "bilinear_tangent")
    assert m.plan.phase("gravity_turn").end_altitude_m == 50.0e3
    assert all(p.design == {} for p in m.plan.phases)  # the declaration's values and bounds
    s = mf.solver
    assert (s.method, s.transcription, s.order, s.optimizer, s.max_iter, s.tol, s.verify) == (
        "collocation", "radau", 3, "ipopt", 500, 1e-6, True)
    assert s.ipopt == {"mu_strategy": "adaptive", "constr_viol_tol": 1e-8}
    assert s.driver_options() == {"max_iter": 500, "tol": 1e-6, "ipopt_options": s.ipopt}
    assert (mf.output.directory, mf.output.plots, mf.output.record) == (
        "results/ssto_seed", True, False)
    assert warnings(m) == []


def test_shooting_example_is_seed_table_5():
    """Variant (a): the table 5 guess and bounds reach shooting.optimize (the propellant's
    bounds excepted, which the file explains), the table 3 target at 2 km / 1 m/s / 0.1 deg."""
    from launchtraj.shooting import DESIGN_BOUNDS, SEED_TABLE5_GUESS, FinalConditions
    from launchtraj.shooting.solve import setup

    mf = load(SEED / "ssto_seed_shooting.toml")
    assert mf.solver.method == "shooting" and mf.solver.max_iter == 3000
    kw = setup(mf.mission, mf.solver).kwargs
    assert kw["initial"] == SEED_TABLE5_GUESS
    assert (kw["bounds"][:7] == DESIGN_BOUNDS[:7]).all()
    assert tuple(kw["bounds"][7]) == (220.0e3, 650.0e3)
    assert kw["bounds"][7, 1] - kw["bounds"][7, 0] == DESIGN_BOUNDS[7, 1] - DESIGN_BOUNDS[7, 0]
    expected = FinalConditions.circular_orbit(200.0e3, tol_speed=1.0,
                                              tol_flight_path_angle=math.radians(0.1))
    assert kw["target"] == expected
    assert kw["vehicle"].dry_mass == 35.0e3
    assert kw["propagate_options"]["gravity_turn_altitude"] == 50.0e3


def test_p1_config():
    """benchmarks/README.md P1: exponential b, Cd 0.5, start at 10 m/s and 89.9 deg."""
    m = load(CONFIGS / "p1.toml").mission
    pl = m.planet
    assert (pl.mu, pl.radius, pl.rotation_rate, pl.j2) == (3.986004e14, 6378.135e3,
                                                           7.2921159e-5, 0.0)
    (stage,) = m.vehicle.stages
    assert (stage.dry_mass_kg, stage.propellant_mass_kg, stage.propellant_mass_free) == (
        35.0e3, 435.0e3, True)
    env = m.environment
    assert (env.aerodynamics.drag, env.aerodynamics.drag_coefficient) == ("constant", 0.5)
    assert env.atmosphere.model == "exponential_b"
    i = m.initial_state
    assert (i.kind, i.altitude_m, i.speed_m_s, i.flight_path_angle_deg) == (
        "in_flight", 0.0, 10.0, 89.9)
    (phase,) = m.plan.phases
    assert (phase.kind, phase.end, phase.segments, phase.cluster) == ("free_control", "orbit",
                                                                      16, 1.0)
    assert flyable_delta_v(m) == math.inf  # in flight, no bound on the free load
    assert warnings(m) == []


def test_flyable_delta_v_and_the_liftoff_bound_against_hand_computations():
    """The largest flyable free load lifts off at thrust-to-weight 1.1; an upper bound that
    cannot lift off is an error at the bound's key."""
    m = presets.seed_ssto()
    g = MU / RE**2
    most = T_SL / (FLYABLE_LIFTOFF_THRUST_TO_WEIGHT * g)  # lift-off mass
    assert flyable_delta_v(m) == pytest.approx(G0 * 400.0 * math.log(most / 35.0e3), rel=1e-12)
    # an upper bound below that load is the bound
    m = presets.seed_ssto(vehicle={"stages": [dict(presets.SEED_STAGE,
                                                   propellant_mass_max_kg=500.0e3)]})
    assert flyable_delta_v(m) == pytest.approx(G0 * 400.0 * math.log(535.0 / 35.0), rel=1e-12)
    with pytest.raises(ValidationError, match=re.escape(
            "vehicle.stages.0.propellant_mass_max_kg: the upper bound 700000 kg")) as info:
        presets.seed_ssto(vehicle={"stages": [dict(presets.SEED_STAGE,
                                                   propellant_mass_max_kg=700.0e3)]})
    assert f"thrust-to-weight {T_SL / (735.0e3 * g):.2f} < 1" in str(info.value)
    assert f"at most {T_SL / g - 35.0e3:.0f} kg lifts off" in str(info.value)


def _minimal(extra: str = "") -> str:
    return ('[[vehicle.stages]]\nname = "s"\ndry_mass_kg = 35000.0\npropellant_mass_kg = '
            '438400.0\npropellant_mass_free = true\nreference_area_m2 = 37.5\n'
            'engine = { isp_vacuum_s = 400.0, mass_flow_max_kg_s = 1990.0, '
            'nozzle_exit_area_m2 = 10.0 }\n[target]\naltitude_m = 200000.0\n'
            '[[plan.phases]]\nname = "l"\nkind = "vertical_liftoff"\nstage = "s"\nend = "law"\n'
            '[[plan.phases]]\nname = "a"\nkind = "free_control"\nstage = "s"\nend = "orbit"\n'
            + extra)


def test_defaults_of_a_minimal_file(tmp_path):
    mf = loads(_minimal(), source="minimal.toml", base_dir=tmp_path)
    m = mf.mission
    assert m.planet == EARTH and m.environment.gravity == "point_mass"
    assert (m.launch_site.latitude_deg, m.launch_site.altitude_m) == (0.0, 0.0)
    assert m.initial_state.kind == "pad" and m.objective == "min_propellant"
    assert m.environment.aerodynamics.drag_table is None
    assert m.environment.atmosphere.model == "standard"
    assert m.vehicle.stages[0].engine.count == 1
    assert m.vehicle.stages[0].engine.throttle_min == 1.0
    assert mf.solver == SolverSettings()
    assert (mf.solver.method, mf.solver.optimizer, mf.solver.max_iter) == (
        "collocation", "ipopt", 500)
    assert (mf.output.directory, mf.output.plots, mf.output.record) == ("out", True, True)
    assert mf.path == "minimal.toml"
    with pytest.raises(ValidationError):
        m.vehicle.stages[0].dry_mass_kg = 1.0  # frozen


def test_relative_drag_table(tmp_path):
    (tmp_path / "cd.csv").write_text("# test\nmach,cd\n0,0.3\n1,0.6\n3,0.4\n")
    path = tmp_path / "m.toml"
    path.write_text(_minimal('[environment.aerodynamics]\ndrag_table = "cd.csv"\n'))
    table = load(path).mission.environment.aerodynamics.drag_table
    assert Path(table) == tmp_path / "cd.csv"
    from launchtraj.physics.aero_tables import load_drag_table

    assert load_drag_table(table).drag_coefficient.tolist() == [0.3, 0.6, 0.4]


def test_file_level_problems_are_located_without_a_placeholder(tmp_path):
    """Not readable, not UTF-8, not TOML: the file named, the reason, never ``<file>``."""
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes("# Température\n".encode("latin-1") + _minimal().encode())
    missing = tmp_path / "missing.toml"
    broken = tmp_path / "broken.toml"
    broken.write_text(_minimal() + "[solver\n")
    for path, reason in ((latin1, "not UTF-8 text (byte 6: b'\\xe9'); save the file as UTF-8"),
                         (missing, "cannot read: No such file or directory"),
                         (broken, "not valid TOML")):
        (msg,) = check(path)
        assert msg.startswith(f"{path}: {reason}"), msg
        assert "<file>" not in msg
    (msg,) = check(broken)
    assert re.search(r"line 2\d", msg), msg


def test_key_in_the_wrong_table_is_pointed_to():
    msgs = check_text(_minimal("[environment.aerodynamics]\ndrag_scale = 1.0\n"))
    assert msgs == ['t.toml: environment.aerodynamics.drag_scale = 1.0: unknown key; it belongs '
                    'in another table: "vehicle.stages[].drag_scale"']


def check_text(text: str) -> list[str]:
    try:
        loads(text, source="t.toml")
    except ConfigError as exc:
        return exc.messages
    return []


@pytest.mark.parametrize("options, expected", [
    ("bogus_option = 3", "solver.ipopt: IPOPT rejects bogus_option = 3"),
    ('tol_kind = "x"\nmu_init = "large"', "mu_init = 'large'"),
    ("max_iter = 10", "solver.ipopt: give max_iter as solver.max_iter"),
    ("flag = true", "solver.ipopt: IPOPT options are strings or numbers: ['flag']"),
])
def test_ipopt_options_are_checked_on_load(options, expected):
    (msg,) = check_text(_minimal(f"[solver.ipopt]\n{options}\n"))
    assert expected in msg


def test_ipopt_options_need_an_ipopt_optimizer():
    (msg,) = check_text(_minimal('[solver]\noptimizer = "slsqp"\n[solver.ipopt]\n'
                                 "acceptable_tol = 1e-4\n"))
    assert "solver.ipopt: IPOPT options given but optimizer = 'slsqp'" in msg


def test_driver_options_per_optimizer():
    assert SolverSettings(max_iter=7, tol=1e-5).driver_options() == {"max_iter": 7, "tol": 1e-5}
    assert SolverSettings(optimizer="slsqp", max_iter=7, tol=1e-5).driver_options() == {
        "maxiter": 7, "tol": 1e-5}
    assert SolverSettings(ipopt={"acceptable_tol": 1e-4}).driver_options()["ipopt_options"] == {
        "acceptable_tol": 1e-4}


def test_pyoptsparse_optimizer_is_checked_on_load():
    pytest.importorskip("scipy")
    try:
        import pyoptsparse  # noqa: F401
        pytest.skip("pyOptSparse is installed")
    except ImportError:
        pass
    (msg,) = check_text(_minimal('[solver]\noptimizer = "pyoptsparse-ipopt"\n'))
    assert "solver.optimizer: 'pyoptsparse-ipopt' but pyOptSparse is not installed" in msg


def test_shooting_rejects_what_it_cannot_fly():
    """Single shooting: one stage, the seed's five laws from the pad, a bounded free load."""
    base = (SEED / "ssto_seed_shooting.toml").read_text()
    assert check_text(base) == []
    fixed = base.replace("design.decay_duration_s = { value = 18.4, lower = 1.0, upper = 25.0 }",
                         "design.decay_duration_s = { value = 18.4, fixed = true }")
    assert check_text(fixed) == ["t.toml: plan.phases[2].design.decay_duration_s.fixed: single "
                                 "shooting optimizes every parameter of seed eq 6.32 (COBYLA "
                                 "over the normalized vector): remove fixed"]
    payload = base.replace('objective = "min_propellant"', 'objective = "max_payload"')
    assert any("objective: single shooting minimizes the propellant load" in m
               for m in check_text(payload))
    limited = base + "\n[path_constraints]\nmax_dynamic_pressure_pa = 40000.0\n"
    assert any("path_constraints.max_dynamic_pressure_pa: single shooting holds the final "
               "conditions only" in m for m in check_text(limited))


def test_check_is_the_list_of_errors(tmp_path):
    assert check(SEED / "ssto_seed.toml") == []
    assert check(BAD / "zero_isp.toml") == [
        f"{BAD / 'zero_isp.toml'}: vehicle.stages[0].engine.isp_vacuum_s = 0.0: Input should be "
        "greater than 0 (vacuum specific impulse)"]


def test_warning_when_the_guess_propagation_fails():
    """Legal but likely to fail: 50 t of propellant burn out after 25 s, far below the gravity
    turn's 50 km; the warning names the failure and what a user can change."""
    stage = dict(presets.SEED_STAGE, propellant_mass_kg=50.0e3)
    (w,) = warnings(presets.seed_ssto(vehicle={"stages": [stage]}))
    assert "the automatic initial guess" in w
    assert "phase 'gravity_turn': end event 'altitude' not reached" in w
    for advice in ("coast phase", "free throttle", "design parameters' starting values and "
                   "bounds"):
        assert advice in w
    assert warnings(presets.seed_ssto()) == []


def test_mission_file_model_is_the_loaders():
    """MissionFile validates the same data as the loader (solver and output defaults)."""
    mf = MissionFile(mission=presets.seed_ssto())
    assert mf.solver.method == "collocation" and mf.output.directory == "out"


def test_perigee_apogee_target_speed_is_vis_viva_at_perigee():
    """A 200 x 400 km target from a file: insertion at the perigee, horizontal, at the
    vis-viva speed relative to the rotating planet (what single shooting aims for too)."""
    from launchtraj.shooting.solve import setup

    text = (SEED / "ssto_seed_shooting.toml").read_text().replace(
        'kind = "circular"\naltitude_m = 200000.0',
        'kind = "perigee_apogee"\nperigee_altitude_m = 200000.0\napogee_altitude_m = 400000.0')
    mf = loads(text, source="pa.toml")
    rp, ra = EARTH.radius + 200e3, EARTH.radius + 400e3
    v_inertial = math.sqrt(2.0 * EARTH.mu * ra / (rp * (rp + ra)))  # h = rp vp = ra va
    expected = v_inertial - EARTH.rotation_rate * rp
    ins = mf.mission.target.insertion(mf.mission.planet)
    assert (ins["radius"], ins["flight_path_angle"]) == (rp, 0.0)
    assert ins["speed"] == pytest.approx(expected, rel=1e-13)
    target = setup(mf.mission, mf.solver).kwargs["target"]
    assert (target.radius, target.speed) == (rp, ins["speed"])
