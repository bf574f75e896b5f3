"""examples/ariane5_gto: an Ariane 5 ECA-like launcher (two solid boosters dropped at burnout
beside the cryogenic core, upper stage) from Kourou into a 250 x 35 943 km transfer orbit at
6 deg, inserting anywhere on it; maximum payload. Through its script on the default grid and
on the doubled grid (about 8 s and 20 s on 2 shared cores).

Checked against references computed here: the orbit reached (inclination, perigee, apogee)
from the final state by h = r x v_I and vis-viva (tests/test_mission_3d.py); the booster burn
time as load over mass flow by hand; every drop against its inputs; the re-integration of
every phase; the payload's change when the grid doubles.
"""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest
from test_example_3d import _orbit_of

from launchtraj.mission.files import load
from launchtraj.trajectory.solve import solve

SCRIPT = Path(__file__).parents[1] / "examples" / "ariane5_gto" / "ariane5_gto.py"


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    out = tmp_path_factory.mktemp("ariane5_gto")
    s = runpy.run_path(str(SCRIPT))["main"](out=out)
    return s, load(SCRIPT.with_suffix(".toml")).mission


def test_converges_into_the_transfer_orbit(example):
    s, mission = example
    assert s["converged"], s["message"]
    inc, rp, ra = _orbit_of(s, mission)
    radius = mission.planet.radius
    assert abs(inc - 6.0) < 1e-3
    assert abs(rp - radius - 250.0e3) < 10.0 and abs(ra - radius - 35943.0e3) < 10.0
    assert s["verification_max_rel_error"] < 1e-4
    # inserted past the perigee, higher up, as a low-thrust upper stage does
    assert s["phases"]["upper"]["radius_end"] - radius > 300.0e3


def test_boosters_burn_out_and_drop_their_dry_masses(example):
    s, mission = example
    b = s["boosters"]["eap"]
    assert b["drop_time"] - b["ignition_time"] == pytest.approx(130.0, abs=1e-6)
    drops = {d["after"]: d for d in s["drops"]}
    assert drops["boost"]["dropped_mass"] == pytest.approx(2 * 37000.0, rel=1e-12)
    assert drops["core_to_fairing"]["dropped_mass"] == pytest.approx(2675.0, rel=1e-12)
    assert drops["core"]["dropped_mass"] == pytest.approx(14700.0, rel=1e-9)
    for d in s["drops"]:
        assert d["mass_step"] == pytest.approx(d["dropped_mass"], rel=1e-6)
    for stage in ("core", "upper"):
        assert s["propellant_kg"][stage]["margin"] == pytest.approx(0.0, abs=1e-3)
    # lift-off mass: the payload found plus every input mass, by hand
    glow = 2 * (37000.0 + 240000.0) + 14700.0 + 175000.0 + 5490.0 + 14900.0 + 2675.0
    assert s["gross_liftoff_mass_kg"] == pytest.approx(glow + s["payload_mass_kg"], rel=1e-12)


def test_grid_convergence(example):
    s, mission = example
    fine = solve(mission, segments_factor=2.0, verify=False)
    assert fine["converged"], fine["ipopt_message"]
    change = abs(fine["payload_mass"] - s["payload_mass_kg"]) / s["payload_mass_kg"]
    assert change < 5.0e-4
