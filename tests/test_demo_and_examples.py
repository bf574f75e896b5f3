"""The main job (launchtraj demo) and every example run, and agree with independent numbers."""

import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from launchtraj import demo
from launchtraj.constants import EARTH, G0

EXAMPLES_DIR = Path(__file__).parents[1] / "examples"
EXAMPLES = sorted(EXAMPLES_DIR.rglob("*.py"))


def test_demo_rows_match_hand_computed_physics():
    rows = demo.run(check=True)
    check = rows.pop()
    # The whole assembled ODE: analytic partials equal complex step.
    assert check["max_partials_rel_error"] < 1e-10
    first = rows[0]
    # Seed eq 6.22-6.23 at the demo's first point: T = G0 Isp mdot - A_e p.
    assert first["thrust"] == pytest.approx(G0 * 400.0 * 1990.0 - 10.0 * first["pressure"],
                                            rel=1e-12)
    # Drag D = 0.5 rho v^2 Cd S (seed eq 6.20-6.21).
    v = demo.SPEEDS[0]
    assert first["drag"] == pytest.approx(
        0.5 * first["density"] * v**2 * first["drag_coefficient"] * 37.5, rel=1e-12)
    # Point-mass gravity at 700 km.
    assert rows[-1]["gravity"] == pytest.approx(EARTH.mu / (EARTH.radius + 700e3) ** 2,
                                                rel=1e-12)


def test_demo_command_exit_code_and_table():
    out = subprocess.run([sys.executable, "-m", "launchtraj", "demo"], capture_output=True,
                         text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert "max relative error" in out.stdout
    assert len([ln for ln in out.stdout.splitlines() if ln[:7].strip().replace(".", "")
                .isdigit()]) == demo.ALTITUDES_KM.size


def test_every_example_is_run_by_a_test():
    tests_text = "".join(p.read_text() for p in Path(__file__).parent.glob("test_*.py"))
    untested = [p.name for p in EXAMPLES if p.name not in tests_text.replace(
        "test_every_example_is_run_by_a_test", "")]
    assert not untested, f"examples no test runs: {untested}"


def test_example_ascent_ode_point():
    """Zero angle of attack (gravity turn): v' = (T - D)/m + (w^2 r - g) sin(gamma)."""
    prob = runpy.run_path(str(EXAMPLES_DIR / "ascent_ode_point.py"))["main"]()
    g = prob.get_val
    expected = ((g("thrust") - g("drag")) / g("mass")
                + (EARTH.rotation_rate**2 * g("radius") - g("gravity"))
                * np.sin(g("flight_path_angle")))
    np.testing.assert_allclose(g("speed_rate"), expected, rtol=1e-12)


def test_example_ssto_seed_quick():
    """examples/ssto_seed/ssto_seed.py --quick: coarse grids (presets.seed_ssto(plan,
    'coarse')), shorter COBYLA budget; every collocation optimum re-integrated."""
    rows = runpy.run_path(str(EXAMPLES_DIR / "ssto_seed" / "ssto_seed.py"))["main"](quick=True)
    by_key = {r["label"][1]: r for r in rows}
    for key in "bcd":
        r = by_key[key]
        assert r["converged"], r["label"]
        assert r["mismatch"] < 1e-3  # verify_flight: kernel re-integration, every phase end
        assert abs(r["final_altitude"] - 200e3) < 1.0
        # the re-integrated history spans the collocated flight
        assert r["reintegrated"]["time"][-1] == pytest.approx(r["history"]["time"][-1])
    # free pitch contains the guidance laws' pitch histories; free throttle contains free pitch
    assert by_key["c"]["propellant_mass"] <= by_key["b"]["propellant_mass"] * 1.001
    assert by_key["d"]["propellant_mass"] < by_key["c"]["propellant_mass"]


def test_example_tsto_2d_matches_cli(tmp_path):
    """examples/tsto_2d/tsto_2d.py and `launchtraj solve` of its toml: the same converged GLOW."""
    import json

    from launchtraj import cli

    s = runpy.run_path(str(EXAMPLES_DIR / "tsto_2d" / "tsto_2d.py"))["main"](out=tmp_path / "py")
    assert s["converged"]
    for name in ("summary.json", "report.txt", "histories.png"):
        assert (tmp_path / "py" / name).is_file(), name
    assert abs(s["orbit"]["perigee_altitude"] - 200e3) < 1.0
    assert abs(s["orbit"]["apogee_altitude"] - 200e3) < 1.0
    # separation at the end of the gravity turn drops the first stage's 25 t dry mass
    assert s["drops"][0]["after"] == "gravity_turn"
    assert s["drops"][0]["dropped_mass"] == pytest.approx(25000.0, rel=1e-9)

    toml = EXAMPLES_DIR / "tsto_2d" / "tsto_2d.toml"
    assert cli.main(["solve", str(toml), "--out", str(tmp_path / "cli"), "--quiet"]) == 0
    for name in ("summary.json", "report.txt", "histories.png"):
        assert (tmp_path / "cli" / name).is_file(), name
    c = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert c["converged"]
    assert c["gross_liftoff_mass_kg"] == pytest.approx(s["gross_liftoff_mass_kg"], rel=1e-9)
