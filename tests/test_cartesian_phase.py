"""Inertial Cartesian phases (``frame = "cartesian"``): the kinematics components' partials,
the published Delta III-like benchmark flown as published (every phase Cartesian, the thrust
direction a unit vector, from rest on the pad) against its published optimum and the CasADi
peer's, the re-integration of every phase, a spherical-to-Cartesian linkage against the same
ascent flown spherical throughout, and the plan's rules.

Solves: the Cartesian benchmark on 13 segments a phase (about 8 s) and the mixed plan on the
default grid (about 10 s); the all-spherical reference is test_example_delta3's example."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from missions import quiet
from partials import PartialsCase, assert_partials, seeded

from launchtraj.components.eom.cartesian_kinematics import (
    CartesianRadiusComp,
    RelativeSpeedComp,
    ThrustAxisComp,
)
from launchtraj.mission import Mission
from launchtraj.mission.files import load
from launchtraj.trajectory.solve import solve

RNG = np.random.default_rng(20261216)
NN = 5
EXAMPLES = Path(__file__).parents[1] / "examples" / "delta3_gto"
PUBLISHED_FINAL_MASS = 7529.712412
"""GPOPS-II (ACM TOMS 41(1), 2014); benchmarks/delta3_casadi.py reaches 7529.713 kg."""

_POS = 6.4e6 * np.array([0.88, 0.0, 0.48]) + seeded(RNG, -2e5, 2e5, (NN, 3))
PARTIALS_CASES = [
    PartialsCase(CartesianRadiusComp, {"position": _POS}, {"num_nodes": NN}),
    PartialsCase(RelativeSpeedComp, {"position": _POS,
                                     "velocity": seeded(RNG, -3e3, 3e3, (NN, 3))},
                 {"num_nodes": NN}),
    PartialsCase(RelativeSpeedComp, {"position": _POS[:1],  # at rest on the rotating pad
                                     "velocity": 7.2921159e-5 * np.array(
                                         [[-_POS[0, 1], _POS[0, 0], 0.0]])},
                 {"num_nodes": 1}, "at_rest"),
    PartialsCase(ThrustAxisComp, {"thrust_vector": seeded(RNG, -1.2, 1.2, (NN, 3))},
                 {"num_nodes": NN}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def test_thrust_axis_is_the_unit_direction():
    from launchtraj.physics import eom3d_cartesian

    c = seeded(RNG, -2.0, 2.0, (NN, 3))
    out, _ = eom3d_cartesian.thrust_axis({"thrust_vector": c}, False)
    np.testing.assert_allclose(np.linalg.norm(out["thrust_direction"], axis=1), 1.0, rtol=1e-15)
    np.testing.assert_allclose(out["thrust_direction"] * np.linalg.norm(c, axis=1)[:, None], c,
                               rtol=1e-14)


@pytest.fixture(scope="module")
def cartesian():
    mission = load(EXAMPLES / "delta3_gto_cartesian.toml").mission
    return mission, quiet(solve, mission)


def test_benchmark_as_published_reaches_the_published_optimum(cartesian):
    mission, res = cartesian
    assert res["converged"], res["ipopt_message"]
    assert res["objective"][1] == pytest.approx(PUBLISHED_FINAL_MASS, rel=1e-6)
    assert res["phases"]["upper"]["t_end"] == pytest.approx(924.14, abs=0.1)
    # the kernels' explicit integration of every phase with the collocated thrust vector
    assert res["verification"]["worst"] < 1e-5
    # starts at rest on the pad: the first node's relative speed is zero
    assert res["phases"]["ground_boost"]["speed_start"] == pytest.approx(0.0, abs=1e-6)
    for d in res["drops"]:
        assert d["mass_step"] == pytest.approx(d["dropped_mass"], rel=1e-6)


def test_thrust_direction_is_a_unit_vector_at_every_node(cartesian):
    _, res = cartesian
    prob = res["prob"]
    for p in ("ground_boost", "air_boost", "core_alone", "upper"):
        u = prob.get_val(f"traj.{p}.timeseries.thrust_direction")
        np.testing.assert_allclose(np.linalg.norm(u, axis=1), 1.0, rtol=1e-12)


def _mixed():
    """The spherical delta3_gto with its last two phases Cartesian: the same ascent, a
    spherical-to-Cartesian linkage after the air-lit boosters' drop."""
    data = load(EXAMPLES / "delta3_gto.toml").mission.model_dump(exclude_unset=True)
    for p in data["plan"]["phases"][3:]:
        p.pop("yaw")
        p["frame"] = "cartesian"
    return Mission.model_validate(data)


def test_spherical_to_cartesian_linkage_gives_the_same_optimum():
    spherical = quiet(solve, load(EXAMPLES / "delta3_gto.toml").mission, verify=False)
    mixed = quiet(solve, _mixed(), verify=False)
    assert spherical["converged"] and mixed["converged"], mixed["ipopt_message"]
    # measured: 8.6e-8 apart
    assert mixed["objective"][1] == pytest.approx(spherical["objective"][1], rel=1e-5)
    # the linkage: the spherical phase's end converted equals the Cartesian phase's start
    prob = mixed["prob"]
    lhs = prob.get_val("cartesian_end_air_boost.position")
    rhs = prob.get_val("traj.core_alone.timeseries.position")[0]
    np.testing.assert_allclose(lhs.ravel(), rhs, atol=1.0)


@pytest.mark.parametrize("changes, message", [
    ({"dimensions": 2}, "frame: 'cartesian' needs plan.dimensions = 3"),
    ({"yaw": "free"}, "yaw and the pitch bounds do not apply"),
    ({"end": "apoapsis"}, "not available in a Cartesian phase"),
])
def test_plan_errors(changes, message):
    data = load(EXAMPLES / "delta3_gto_cartesian.toml").mission.model_dump(exclude_unset=True)
    if "dimensions" in changes:
        data["plan"]["dimensions"] = 2
        for key in ("latitude_deg", "longitude_deg", "launch_sidereal_angle_deg"):
            data["launch_site"].pop(key, None)
        for key in ("inclination_deg", "raan_deg", "argument_of_perigee_deg"):
            data["target"].pop(key, None)
        data["target"]["insertion_point"] = "perigee"
    else:
        data["plan"]["phases"][2].update(changes)
    with pytest.raises(ValueError, match=message):
        Mission.model_validate(data)


def test_cartesian_phase_cannot_follow_an_azimuth_holding_phase():
    data = load(EXAMPLES / "delta3_gto.toml").mission.model_dump(exclude_unset=True)
    data["plan"]["phases"][2].pop("yaw")
    data["plan"]["phases"][2]["frame"] = "cartesian"
    with pytest.raises(ValueError, match="cannot follow a phase that holds the launch azimuth"):
        Mission.model_validate(data)
