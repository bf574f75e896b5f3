"""examples/delta3_gto: the published Delta III-like launch benchmark (core stage, 6 + 3
strap-on boosters dropped at burnout, upper stage; 28.5 deg N to a GTO given by its five
classical elements; maximum final mass), through its script on the default grid and on the
doubled grid (about 9 s and 12 s on 2 shared cores).

Checked against references independent of the library: the published optimum (Patterson and
Rao, GPOPS-II, 2014: 7529.712 kg at t_f = 924.14 s); the five elements of the orbit reached,
computed here from the final state (h = r x v_I, the eccentricity vector); every drop against
its inputs; the booster burn times against load / mass flow by hand; the re-integration of
every phase; the objective's change when the grid doubles.
"""

from __future__ import annotations

import math
import runpy
from pathlib import Path

import numpy as np
import pytest
from test_orbit_conditions import _inertial

from launchtraj.mission.files import load
from launchtraj.trajectory.solve import solve

SCRIPT = Path(__file__).parents[1] / "examples" / "delta3_gto" / "delta3_gto.py"
PUBLISHED = {"final_mass": 7529.712412, "final_time": 924.139}
"""GPOPS-II (ACM TOMS 41(1), 2014), the benchmark's published optimum."""
MODEL_GAP = 2.0e-3
"""Allowed relative gap to the published final mass: the plan lifts off vertically to at
least 5 m and holds the launch azimuth until the first drop, where the benchmark steers
freely from the pad (measured: -0.09 %)."""


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    out = tmp_path_factory.mktemp("delta3_gto")
    s = runpy.run_path(str(SCRIPT))["main"](out=out)
    return s, load(SCRIPT.with_suffix(".toml")).mission


def test_converges_near_the_published_optimum(example):
    s, _ = example
    assert s["converged"], s["message"]
    final = s["objective"]["value"]
    assert s["objective"]["name"] == "max_final_mass"
    assert final == pytest.approx(PUBLISHED["final_mass"], rel=MODEL_GAP)
    assert final < PUBLISHED["final_mass"]  # the vertical rise and the held azimuth cost
    t_f = s["phases"]["upper"]["t_end"]
    assert t_f == pytest.approx(PUBLISHED["final_time"], abs=2.0)
    assert s["verification_max_rel_error"] < 1e-3


def test_five_elements_reached(example):
    s, mission = example
    last = s["phases"]["upper"]
    final = {k: last[f"{k}_end"] for k in ("radius", "longitude", "latitude", "speed",
                                           "flight_path_angle", "heading")}
    pl = mission.planet
    pos, vel = _inertial(final, last["t_end"], pl, sidereal_deg=0.0)
    h = np.cross(pos, vel)
    energy = 0.5 * vel @ vel - pl.mu / np.linalg.norm(pos)
    a = -pl.mu / (2.0 * energy)
    e_vec = np.cross(vel, h) / pl.mu - pos / np.linalg.norm(pos)
    node = np.cross([0.0, 0.0, 1.0], h)
    inc = math.degrees(math.acos(h[2] / np.linalg.norm(h)))
    raan = math.degrees(math.atan2(node[1], node[0])) % 360.0
    aop = math.degrees(math.acos(node @ e_vec / np.linalg.norm(node) / np.linalg.norm(e_vec)))
    if e_vec[2] < 0.0:
        aop = 360.0 - aop
    t = mission.target
    assert a == pytest.approx(t.semi_major_axis_m, rel=1e-7)
    assert np.linalg.norm(e_vec) == pytest.approx(t.eccentricity, abs=1e-7)
    for got, want in ((inc, 28.5), (raan, 269.8), (aop, 130.5)):
        assert abs(got - want) < 1e-4


def test_drops_and_burn_times(example):
    s, mission = example
    drops = {d["after"]: d for d in s["drops"]}
    assert drops["ground_boost"]["boosters"] == ["ground_lit"]
    assert drops["ground_boost"]["dropped_mass"] == pytest.approx(6 * 2280.0, rel=1e-12)
    assert drops["air_boost"]["dropped_mass"] == pytest.approx(3 * 2280.0, rel=1e-12)
    assert drops["core_alone"]["dropped_mass"] == pytest.approx(8830.0, rel=1e-9)
    for d in s["drops"]:  # the mass the trajectory loses at each drop is the input's
        assert d["mass_step"] == pytest.approx(d["dropped_mass"], rel=1e-6)
    burn = 17010.0 / (17010.0 / 75.2)  # load / full-thrust mass flow, the published 75.2 s
    for name, start in (("ground_lit", 0.0), ("air_lit", 75.2)):
        b = s["boosters"][name]
        assert b["ignition_time"] == pytest.approx(start, abs=1e-6)
        assert b["drop_time"] - b["ignition_time"] == pytest.approx(burn, abs=1e-6)
    assert s["phases"]["core_alone"]["t_end"] == pytest.approx(261.0, abs=1e-6)
    assert s["propellant_kg"]["core"]["margin"] == pytest.approx(0.0, abs=1e-3)
    assert s["propellant_kg"]["upper"]["margin"] > 0.0  # the final mass keeps the rest
    report = (Path(s["out_dir"]) / "report.txt").read_text()
    assert "boosters ground_lit: 6 x 17010.0 kg burned from 0.00 s" in report


def test_grid_convergence(example):
    s, mission = example
    fine = solve(mission, segments_factor=2.0, verify=False)
    assert fine["converged"], fine["ipopt_message"]
    change = abs(fine["objective"][1] - s["objective"]["value"]) / s["objective"]["value"]
    assert change < 5.0e-4


def test_guidance_laws_cost_against_free_thrust_direction(example):
    """The same vehicle with its first stage on guidance laws (a restriction of the controls):
    converged, on the orbit, and below the free-control optimum (measured: 7384.07 kg)."""
    s, _ = example
    guided = solve(load(SCRIPT.with_name("delta3_gto_guidance.toml")).mission, verify=False)
    assert guided["converged"], guided["ipopt_message"]
    assert guided["objective"][1] < s["objective"]["value"] < PUBLISHED["final_mass"]
    assert abs(guided["orbit"]["argument_of_perigee_deg"] - 130.5) < 1e-3
