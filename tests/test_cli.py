"""The command line: check and solve on the broken-config corpus, a solved mission's outputs
(summary.json against the Python API, cases.sql, plots), a run that does not converge, options
the solver cannot honour, and the seed example config."""

import itertools
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from test_config import BAD, BAD_CASES

from launchtraj import __version__
from launchtraj.ascent import COARSE_SEGMENTS, SEED_SSTO_VEHICLE, AscentCase, solve
from launchtraj.cli import main
from launchtraj.config import load
from launchtraj.config.to_case import prepare, to_ascent_case
from launchtraj.constants import EARTH
from launchtraj.results import SUMMARY_KEYS

ROOT = Path(__file__).parents[1]
EXAMPLE = ROOT / "examples" / "ssto_seed" / "ssto_seed.toml"
LIFT_TABLE = Path(__file__).parent / "data" / "aero_2d_slender_body_example.csv"
STALE = {"converged": True, "message": "a previous run"}


def _variant(tmp_path, name, *subs, append=""):
    """The example config with text substitutions (each must match exactly once)."""
    text = EXAMPLE.read_text()
    for old, new in subs:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / f"{name}.toml"
    path.write_text(text + append)
    return path


def _stale_dir(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text(json.dumps(STALE))
    (out / "histories.png").write_bytes(b"old")
    return out


def test_corpus_is_the_whole_bad_folder():
    assert len(list(BAD.glob("*.toml"))) >= 15
    assert {p.stem for p in BAD.glob("*.toml")} == set(BAD_CASES)


@pytest.mark.parametrize("name", sorted(BAD_CASES))
def test_bad_config_check_and_solve(name, tmp_path, capsys):
    """Exit 2 from both commands, the located message naming the key and the reason, and no
    summary.json in DIR (a previous run's is removed, not left claiming success)."""
    path = BAD / f"{name}.toml"
    _, parts = BAD_CASES[name]
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert any(all(p in line for p in parts) for line in err.splitlines()), err
    assert f"{path}: " in err

    out = _stale_dir(tmp_path)
    assert main(["solve", str(path), "--out", str(out)]) == 2
    cap = capsys.readouterr()
    assert any(all(p in line for p in parts) for line in cap.err.splitlines()), cap.err
    assert "nothing written" in cap.err
    assert not (out / "summary.json").exists()
    assert not (out / "histories.png").exists()
    assert "converged" not in cap.out


def test_bad_config_exit_code_of_the_installed_entry_point(tmp_path):
    """The real process exit code (python -m launchtraj), not only main()'s return value."""
    path = BAD / "zero_isp.toml"
    for cmd in (["check", str(path)], ["solve", str(path), "--out", str(tmp_path / "o")]):
        p = subprocess.run([sys.executable, "-m", "launchtraj", *cmd], capture_output=True,
                           text=True, check=False)
        assert p.returncode == 2, p.stderr
        assert "stages[0].engine.isp_vacuum_s = 0.0: must be > 0 (specific impulse)" in p.stderr
    assert not (tmp_path / "o").exists()


def test_seed_example_config_passes_check(capsys):
    assert main(["check", str(EXAMPLE)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"OK: {EXAMPLE}: mission 'ssto_seed', plan guidance")


def test_seed_example_maps_to_the_seed_case():
    """Seed tables 4, 5 and 3: vehicle, design in radians, bounds, circular target speed."""
    case = to_ascent_case(load(EXAMPLE))
    assert case.vehicle == SEED_SSTO_VEHICLE
    assert case.plan == "guidance" and case.throttle_min == 1.0
    assert case.target_altitude == 200.0e3
    r = EARTH.radius + 200.0e3
    assert case.target_speed == pytest.approx(math.sqrt(EARTH.mu / r) - EARTH.rotation_rate * r,
                                              rel=1e-14)
    assert case.design["delta_theta_lpo"] == pytest.approx(math.radians(1.47), rel=1e-15)
    assert case.design["propellant_mass"] == 472.6e3
    assert case.design_bounds["decay_duration"] == (1.0, 25.0)
    assert case.design_bounds["propellant_mass"] == (370.0e3, 800.0e3)
    assert case.design_fixed == frozenset()


def test_perigee_apogee_target_speed_is_vis_viva_at_perigee():
    text = EXAMPLE.read_text().replace(
        'kind = "circular"\naltitude_m = 200000.0',
        'kind = "perigee_apogee"\nperigee_altitude_m = 200000.0\napogee_altitude_m = 400000.0')
    from launchtraj.config import loads

    case = to_ascent_case(loads(text, source="pa.toml"))
    rp, ra = EARTH.radius + 200e3, EARTH.radius + 400e3
    v_inertial = math.sqrt(2.0 * EARTH.mu * ra / (rp * (rp + ra)))  # h = rp vp = ra va
    assert case.target_speed == pytest.approx(v_inertial - EARTH.rotation_rate * rp, rel=1e-13)


UNSUPPORTED = {
    "latitude": ((("latitude_deg = 0.0 ", "latitude_deg = 5.0 "),), "",
                 "launch_site.latitude_deg = 5.0: not supported by the solver yet"),
    "two_stages": ((), ('\n[[stages]]\nname = "upper"\ndry_mass_kg = 3000.0\n'
                       "propellant_mass_kg = 20000.0\nreference_area_m2 = 10.0\n"
                       "[stages.engine]\nisp_vacuum_s = 450.0\nmass_flow_max_kg_s = 100.0\n"
                       "nozzle_exit_area_m2 = 1.0\n"),
                   "stages: not supported by the solver yet: 2 stages"),
    "lift_table": ((('drag = "table" ', f'lift_table = "{LIFT_TABLE}"\ndrag = "table" '),), "",
                   "aerodynamics.lift_table = "),
    "elliptic_elements": (((
        'kind = "circular"\naltitude_m = 200000.0',
        ('kind = "elements"\nsemi_major_axis_m = 6700000.0\neccentricity = 0.01\n'
        "inclination_deg = 0.0")),), "", "target.eccentricity = 0.01: not supported"),
    "pitch_bounds": ((('kind = "guidance" ', 'kind = "free_pitch" '),
                      ("gravity_turn_end_altitude_m = 50000.0\n", "pitch_min_deg = -80.0\n")),
                     "", "plan.pitch_min_deg = -80.0: not supported"),
    "inflight_guidance": ((('kind = "pad"', ('kind = "in_flight"\nspeed_m_s = 10.0\n'
                            "flight_path_angle_deg = 89.9")),
                           ("gravity_turn_end_altitude_m = 50000.0\n",
                            "vertical_liftoff = false\ngravity_turn_end_altitude_m = 50000.0\n")),
                          "",
                          'initial_state.kind = "in_flight": not supported'),
}


@pytest.mark.parametrize("name", sorted(UNSUPPORTED))
def test_option_the_solver_cannot_honour_is_rejected_by_name(name, tmp_path, capsys):
    subs, append, expected = UNSUPPORTED[name]
    path = _variant(tmp_path, name, *subs, append=append)
    assert main(["check", str(path)]) == 2
    assert expected in capsys.readouterr().err
    out = _stale_dir(tmp_path)
    assert main(["solve", str(path), "--out", str(out)]) == 2
    assert expected in capsys.readouterr().err
    assert not (out / "summary.json").exists()


def test_circular_elements_target_is_accepted(tmp_path, capsys):
    path = _variant(tmp_path, "elements", (
        'kind = "circular"\naltitude_m = 200000.0',
        (f'kind = "elements"\nsemi_major_axis_m = {EARTH.radius + 200e3}\neccentricity = 0.0\n'
        "inclination_deg = 0.0")))
    assert main(["check", str(path)]) == 0
    case = prepare(load(path)).case
    assert case.target_speed == to_ascent_case(load(EXAMPLE)).target_speed


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """The seed example (guidance plan, the library's coarse default grid) through the real
    entry point, and the same case built by hand through the Python API."""
    out = tmp_path_factory.mktemp("solve") / "ssto_seed"
    out.mkdir()
    (out / "summary.json").write_text(json.dumps({"converged": False}))  # must be replaced
    p = subprocess.run([sys.executable, "-m", "launchtraj", "solve", str(EXAMPLE), "--out",
                        str(out)], capture_output=True, text=True, check=False)
    deg = math.pi / 180.0
    case = AscentCase(
        vehicle=dict(SEED_SSTO_VEHICLE), target_altitude=200.0e3, plan="guidance",
        throttle_min=1.0,
        design={"liftoff_altitude": 222.45, "delta_theta_lpo": 1.47 * deg,
                "pitch_over_duration": 20.32, "decay_duration": 18.4, "xi": -0.01,
                "delta_theta_btl": -1.66 * deg, "pitch_final": -33.56 * deg,
                "propellant_mass": 472.6e3},
        design_bounds={"decay_duration": (1.0, 25.0), "propellant_mass": (370.0e3, 800.0e3)})
    api = solve(case, num_segments=COARSE_SEGMENTS, simulate=False)
    return p, out, json.loads((out / "summary.json").read_text()), api


def test_solve_exit_code_and_progress(solved):
    p, out, _summary, _ = solved
    assert p.returncode == 0, p.stderr[-3000:]
    assert "iter    objective    inf_pr" in p.stdout  # IPOPT's iteration log
    assert "EXIT: Optimal Solution Found." in p.stdout
    assert f"wrote {out / 'summary.json'}" in p.stdout


def test_summary_has_every_key_and_agrees_with_the_python_api(solved):
    _, _, s, api = solved
    assert not set(SUMMARY_KEYS) - set(s)
    assert s["converged"] is True and s["status"] == "converged"
    assert s["config"] == str(EXAMPLE.resolve()) and s["launchtraj_version"] == __version__
    assert (s["method"], s["plan"], s["optimizer"]) == ("collocation", "guidance", "ipopt")
    assert s["ipopt_status"] in (0, 1) and s["iterations"] > 0 and s["wall_time_s"] > 0
    assert s["derivatives"] == api["derivatives"]
    assert s["derivatives"]["method"] == "feedforward" and s["derivatives"]["reason"] == ""
    assert api["converged"]
    assert s["propellant_mass_kg"] == pytest.approx(api["propellant_mass"], rel=5e-3)
    assert s["objective"] == s["propellant_mass_kg"]
    assert s["gross_liftoff_mass_kg"] == pytest.approx(s["propellant_mass_kg"] + 35.0e3,
                                                       rel=1e-12)
    assert (s["payload_mass_kg"], s["final_mass_kg"]) == (0.0, pytest.approx(35.0e3, abs=1.0))
    assert s["final_altitude_m"] == pytest.approx(200.0e3, abs=1.0)
    r = EARTH.radius + 200.0e3
    v_rel = math.sqrt(EARTH.mu / r) - EARTH.rotation_rate * r
    assert s["final_speed_m_s"] == pytest.approx(v_rel, abs=0.01)
    assert s["final_flight_path_angle_deg"] == pytest.approx(0.0, abs=1e-3)
    o = s["orbit"]
    assert o["perigee_altitude_m"] == pytest.approx(200.0e3, abs=50.0)
    assert o["apogee_altitude_m"] == pytest.approx(200.0e3, abs=50.0)
    assert o["eccentricity"] < 1e-5 and o["inclination_deg"] == 0.0
    assert s["max_dynamic_pressure_Pa"] == pytest.approx(api["max_dynamic_pressure"], rel=0.02)
    assert 0.0 < s["simulate_max_rel_error"] < 1e-3
    phases = s["phases"]
    assert list(phases) == ["liftoff", "pitch_over", "decay", "gravity_turn",
                            "bilinear_tangent"]
    times = [(t["start_time_s"], t["end_time_s"]) for t in phases.values()]
    assert times[0][0] == 0.0
    assert all(a[1] == pytest.approx(b[0], abs=1e-9) for a, b in itertools.pairwise(times))
    assert times[-1][1] == pytest.approx(s["burn_time_s"], rel=1e-12)
    # full throttle: the burn time is the propellant over the mass flow
    assert s["burn_time_s"] == pytest.approx(s["propellant_mass_kg"] / 1990.0, rel=1e-6)


def test_cases_sql_holds_the_driver_iterations(solved):
    _, out, s, _ = solved
    assert s["files"]["cases"] == "cases.sql"
    reader = om.CaseReader(str(out / "cases.sql"))
    cases = reader.list_cases("driver", recurse=False, out_stream=None)
    assert len(cases) >= s["iterations"]
    last = reader.get_case(cases[-1])
    (objective,) = last.get_objectives().values()
    # the objective is the lift-off mass (initial mass of the lift-off phase) [kg]
    assert float(np.ravel(objective)[0]) == pytest.approx(s["gross_liftoff_mass_kg"],
                                                          rel=1e-6)
    assert "traj.parameters:delta_theta_lpo" in last.get_design_vars()


def test_plots_and_report_are_written(solved):
    _, out, s, _ = solved
    assert s["files"]["plots"] == ["histories.png"]
    png = (out / "histories.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    assert "converged           yes" in (out / "report.txt").read_text()


def test_run_that_does_not_converge_exits_1(tmp_path, capsys):
    path = _variant(tmp_path, "max_iter_3", ("max_iter = 500", "max_iter = 3"))
    out = tmp_path / "out"
    assert main(["solve", str(path), "--out", str(out), "--quiet", "--no-plots"]) == 1
    err = capsys.readouterr().err
    assert '"converged": false' in err
    s = json.loads((out / "summary.json").read_text())
    assert s["converged"] is False and s["status"] == "not converged"
    assert s["iterations"] == 3 and s["ipopt_status"] not in (0, 1)
    assert s["simulate_max_rel_error"] is None and s["files"]["plots"] == []
    assert not (out / "histories.png").exists()


def test_shooting_writes_no_cases_sql_and_says_so(tmp_path, capsys):
    """method = "shooting" (variant (a)) with a small COBYLA budget: not converged, exit 1,
    the summary explains the missing cases.sql; the propagated histories are plotted."""
    path = _variant(tmp_path, "shooting",
                    ('\nmethod = "collocation" ', '\nmethod = "shooting" '),
                    ('transcription = "radau"\ngrid = "default"\norder = 3\noptimizer = "ipopt"\n',
                     ""),
                    ("max_iter = 500", "max_iter = 12"),
                    ('[solver.ipopt]\nmu_strategy = "adaptive"\nconstr_viol_tol = 1e-8\n', ""))
    out = tmp_path / "out"
    rc = main(["solve", str(path), "--out", str(out)])
    cap = capsys.readouterr()
    assert rc == 1
    assert "COBYLA evaluation    10: final altitude" in cap.out
    s = json.loads((out / "summary.json").read_text())
    assert (s["method"], s["optimizer"], s["converged"]) == ("shooting", "cobyla", False)
    # COBYLA's budget, plus one propagation when its best point was not the last evaluated
    assert s["iterations"] in (12, 13)
    assert s["files"]["cases"] is None and "no cases.sql" in s["recording"]
    assert not (out / "cases.sql").exists() and (out / "histories.png").exists()
    assert list(s["phases"]) == ["liftoff", "pitch_over", "decay", "gravity_turn",
                                 "bilinear_tangent"]
    assert s["burn_time_s"] == pytest.approx(s["propellant_mass_kg"] / 1990.0, rel=1e-9)


@pytest.mark.parametrize("option, expected", [
    ("bogus_option = 3", "solver.ipopt.bogus_option = 3: IPOPT rejects this option"),
    ('tol_kind = "x"\nmu_init = "large"', "solver.ipopt.mu_init"),
    ("max_iter = 10", "solver.ipopt.max_iter = 10: give it as solver.max_iter"),
])
def test_ipopt_options_are_checked_on_load(option, expected, tmp_path, capsys):
    path = _variant(tmp_path, "ipopt", ('mu_strategy = "adaptive"',
                                        f'mu_strategy = "adaptive"\n{option}'))
    assert main(["check", str(path)]) == 2
    assert expected in capsys.readouterr().err


def test_output_directory_that_is_a_file_is_bad_input(tmp_path, capsys):
    target = tmp_path / "a_file"
    target.write_text("not a directory")
    assert main(["solve", str(EXAMPLE), "--out", str(target)]) == 2
    assert "exists and is not a directory" in capsys.readouterr().err
    assert target.read_text() == "not a directory"


def test_ipopt_options_of_a_config_merge_over_the_library_settings():
    from launchtraj import ascent

    prob, _, _ = ascent.build_problem(num_segments=2, driver_options={
        "ipopt_options": {"acceptable_tol": 1e-4}})
    opts = prob.driver.options["ipopt_options"]
    assert opts == {"mu_strategy": "adaptive", "constr_viol_tol": 1e-8, "acceptable_tol": 1e-4}
