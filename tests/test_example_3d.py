"""examples/tsto_3d (Cape Canaveral to 400 km at 51.6 deg, through the CLI and through its
script, the same payload) and examples/tsto_sso (Kourou to a 700 km sun-synchronous orbit with a
coast and a second burn, through its script, which is tsto_3d.py's on its own file); the
scripts call the same ``trajectory.solve.solve_file`` the CLI runs (about 8 s per tsto_3d
solve and 13 s for tsto_sso on 2 shared cores).

Checked against references computed here: the orbit reached (inclination, perigee, apogee) by
an inertial velocity and angular momentum written in tests/test_mission_3d.py; the launch
azimuth against the spherical-trigonometry estimate; every drop against its inputs; the
kernel re-integration of every phase.
"""

from __future__ import annotations

import json
import math
import runpy
from pathlib import Path

import pytest
from test_mission_3d import _inertial_orbit

from launchtraj.cli import main as cli_main
from launchtraj.mission.files import load

EXAMPLES = Path(__file__).parents[1] / "examples"
TSTO_3D = EXAMPLES / "tsto_3d" / "tsto_3d.toml"
TSTO_SSO = EXAMPLES / "tsto_sso" / "tsto_sso.py"


@pytest.fixture(scope="module")
def three_d(tmp_path_factory):
    out = tmp_path_factory.mktemp("tsto_3d")
    code = cli_main(["solve", str(TSTO_3D), "--out", str(out), "--quiet"])
    return code, json.loads((out / "summary.json").read_text()), load(TSTO_3D).mission, out


@pytest.fixture(scope="module")
def sso(tmp_path_factory):
    out = tmp_path_factory.mktemp("tsto_sso")
    s = runpy.run_path(str(TSTO_SSO))["main"](out=out)
    return s, load(TSTO_SSO.with_suffix(".toml")).mission


def _orbit_of(summary, mission):
    last = summary["phases"][mission.plan.names[-1]]
    pl = mission.environment.planet
    return _inertial_orbit(*(last[f"{k}_end"] for k in ("radius", "longitude", "latitude",
                                                         "speed", "flight_path_angle",
                                                         "heading")),
                           last["t_end"], pl.mu_m3_s2, pl.rotation_rate_rad_s)


def test_tsto_3d_cli_converges_and_reaches_the_orbit(three_d):
    code, s, mission, out = three_d
    assert code == 0 and s["converged"], s["message"]
    inc, rp, ra = _orbit_of(s, mission)
    r = mission.planet.radius + 400.0e3
    assert abs(inc - 51.6) < 0.01
    assert abs(rp - r) < 100.0 and abs(ra - r) < 100.0
    assert s["orbit"]["inclination_deg"] == pytest.approx(inc, abs=1e-6)
    assert {"summary.json", "report.txt", "histories.png"} <= {p.name for p in out.iterdir()}
    assert "inclination 51.600 deg" in (out / "report.txt").read_text()


def test_tsto_sso_python_converges_into_the_sun_synchronous_orbit(sso):
    s, mission = sso
    assert s["converged"], s["message"]
    inc, rp, ra = _orbit_of(s, mission)
    r = mission.planet.radius + 700.0e3
    assert abs(inc - 98.2) < 0.01
    assert abs(rp - r) < 100.0 and abs(ra - r) < 100.0
    # launched northward, west of north (retrograde): the optimized azimuth near the estimate
    assert 340.0 < s["launch_azimuth_deg"] % 360.0 < 352.0
    # the coast reaches the apogee of the 200 x 700 km transfer orbit
    coast = s["phase_ends"]["coast"]
    assert coast["altitude_km"] == pytest.approx(700.0, abs=0.1)
    assert abs(coast["flight_path_angle_deg"]) < 1e-6


@pytest.mark.parametrize("which", ["three_d", "sso"])
def test_drops_equal_their_inputs_and_reintegration_agrees(which, request):
    fixture = request.getfixturevalue(which)
    s, mission = (fixture[1], fixture[2]) if which == "three_d" else fixture
    stages = {st.name: st for st in mission.vehicle.stages}
    for d in s["drops"]:
        expected = sum(stages[n].dry_mass_kg for n in d["stages"]) + (
            mission.vehicle.fairing.mass_kg if d["fairing"] else 0.0)
        unburned = sum(s["propellant_kg"][n]["load"] - s["propellant_kg"][n]["used"]
                       for n in d["stages"])
        assert d["dropped_mass"] == pytest.approx(expected + unburned, abs=1e-6)
        assert d["mass_step"] == pytest.approx(d["dropped_mass"], abs=1e-3)
    assert s["verification_max_rel_error"] < 1e-3, s["verification_per_phase"]


def test_tsto_3d_azimuth_is_near_the_estimate(three_d):
    """The optimized azimuth (a design variable within 20 deg of its estimate) stays within
    1.5 deg of sin(beta_I) = cos(i) / cos(lat) turned by the pad's rotation speed against the
    orbital speed (``orbits.launch_azimuth``, 42.5 deg at 400 km): the vehicle's own path
    bends the plane a little."""
    from launchtraj.mission.orbits import launch_azimuth

    _, s, mission, _ = three_d
    estimate = math.degrees(launch_azimuth(mission))
    assert 41.0 < estimate < 44.0
    assert abs(s["launch_azimuth_deg"] - estimate) < 1.5
    assert "heading_end" not in s["phases"]["pitch_over"]  # held: a parameter, not a state


def test_tsto_3d_python_script_matches_the_cli(three_d, tmp_path):
    """examples/tsto_3d/tsto_3d.py solves what `launchtraj solve` solves: the same payload."""
    _, s_cli, _, _ = three_d
    script = EXAMPLES / "tsto_3d" / "tsto_3d.py"
    s = runpy.run_path(str(script))["main"](out=tmp_path)
    assert s["converged"]
    assert s["payload_mass_kg"] == pytest.approx(s_cli["payload_mass_kg"], rel=1e-9)
    assert set(s["phase_ends"]) == set(s_cli["phases"])
