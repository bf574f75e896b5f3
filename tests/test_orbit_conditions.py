"""The node and the perigee of a 3D target (``trajectory.orbit_conditions``).

- ``AngleErrorComp``: complex-step partials at angles in every quadrant and across the wrap;
  the condition sin = 0, cos >= 0 holds exactly at the target modulo 2 pi;
- an argument of perigee 3.8 deg past the one the ascent reaches by itself, constrained at
  insertion: reached within 0.01 deg, computed here from the final state by an eccentricity
  vector and a node vector written in this file;
- a RAAN target with the launch time free: the Greenwich sidereal angle at lift-off that puts
  the node there, checked by rotating the final inertial state written here;
- a free insertion (energy and angular momentum held, the true anomaly free): the apsides
  reached by vis-viva here, off the perigee, and a GLOW no larger than the perigee insertion's;
- the located errors of targets that have no node or no perigee, and of a RAAN with a fixed
  launch time on an ascent in the plane.
"""

import math

import numpy as np
import pytest
from missions import quiet, solve_cache
from partials import PartialsCase, assert_partials

from launchtraj.components.orbit.angle_error import AngleErrorComp
from launchtraj.mission.presets import guidance_phases, seed_tsto_3d
from launchtraj.physics import angles

ANGLES = np.array([0.3, 2.0, 3.5, 5.9, 6.28])
PARTIALS_CASES = [
    PartialsCase(AngleErrorComp, {"angle": ANGLES}, {"num_nodes": 5, "target": 6.1},
                 "quadrants"),
    PartialsCase(AngleErrorComp, {"angle": ANGLES}, {"num_nodes": 5, "target": 0.05},
                 "near_zero"),
]
NATURAL_AOP_DEG = 46.2326
"""Argument of perigee the free-control upper stage reaches with no condition (measured
2026-12-16, 205 958.45 kg, 49 iterations)."""


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=[c.id for c in PARTIALS_CASES])
def test_partials(case):
    assert_partials(case)


def test_condition_holds_at_the_target_modulo_two_pi():
    for target in (0.05, 3.0, 6.2):
        for a in (target, target + 2 * math.pi, target - 2 * math.pi):
            out, _ = angles.error({"angle": np.array([a])}, False, target)
            assert abs(out["sin_error"][0]) < 1e-12 and out["cos_error"][0] > 0.0
        out, _ = angles.error({"angle": np.array([target + math.pi])}, False, target)
        assert abs(out["sin_error"][0]) < 1e-12 and out["cos_error"][0] < 0.0  # the other root


def _mission(**target):
    phases = guidance_phases("first", "burnout", upper_stage="second")[:4]
    phases.append({"name": "upper", "kind": "free_control", "stage": "second", "end": "orbit",
                   "segments": 20})
    return seed_tsto_3d(target={"kind": "perigee_apogee", "perigee_altitude_m": 2.0e5,
                                "apogee_altitude_m": 1.0e6, "inclination_deg": 51.6, **target},
                        plan={"dimensions": 3, "phases": phases})


MISSIONS = {"perigee": lambda: _mission(argument_of_perigee_deg=50.0),
            "node": lambda: _mission(raan_deg=120.0),
            "at_perigee": _mission,
            "anywhere": lambda: _mission(insertion_point="free")}


@pytest.fixture(scope="module")
def solved():
    return solve_cache(MISSIONS)


def _inertial(final, t, planet, sidereal_deg=0.0):
    """Inertial position and velocity of a spherical rotating state at time t, the x axis at
    the equinox: rotating east/north/up axes, v_I = v_rel + w x r, then a rotation by the
    sidereal angle at lift-off plus w t (written here)."""
    lam = final["longitude"] + planet.rotation_rate * t + math.radians(sidereal_deg)
    lat, r, v = final["latitude"], final["radius"], final["speed"]
    gam, psi = final["flight_path_angle"], final["heading"]
    up = np.array([math.cos(lat) * math.cos(lam), math.cos(lat) * math.sin(lam), math.sin(lat)])
    east = np.array([-math.sin(lam), math.cos(lam), 0.0])
    north = np.cross(up, east)
    pos = r * up
    vel = v * (math.cos(gam) * (math.sin(psi) * east + math.cos(psi) * north)
               + math.sin(gam) * up) + np.cross([0.0, 0.0, planet.rotation_rate], pos)
    return pos, vel


def test_argument_of_perigee_reached(solved):
    mission, res = solved("perigee")
    assert res["converged"], res["ipopt_message"]
    pl = mission.planet
    pos, vel = _inertial(res["final"], res["phases"]["upper"]["t_end"], pl)
    h = np.cross(pos, vel)
    node = np.cross([0.0, 0.0, 1.0], h)
    e_vec = np.cross(vel, h) / pl.mu - pos / np.linalg.norm(pos)
    cos_w = node @ e_vec / (np.linalg.norm(node) * np.linalg.norm(e_vec))
    w = math.degrees(math.acos(cos_w))
    if e_vec[2] < 0.0:
        w = 360.0 - w
    assert abs(w - 50.0) < 0.01
    assert abs(w - NATURAL_AOP_DEG) > 3.0  # the condition moved the perigee
    assert res["verification"]["worst"] < 1e-3


def test_raan_sets_the_launch_time(solved):
    """With the sidereal angle free the node is reached by the launch time: rotating the
    final state by the reported angle puts the node at 120 deg from the equinox."""
    mission, res = solved("node")
    assert res["converged"]
    theta = res["orbit"]["launch_sidereal_angle_deg"]
    assert res["orbit"]["raan_reference"] == "equinox"
    pos, vel = _inertial(res["final"], res["phases"]["upper"]["t_end"], mission.planet, theta)
    h = np.cross(pos, vel)
    raan = math.degrees(math.atan2(h[0], -h[1])) % 360.0
    assert abs(raan - 120.0) < 1e-6
    assert res["orbit"]["raan_deg"] == pytest.approx(120.0, abs=1e-9)


def test_free_insertion_reaches_the_orbit_off_its_perigee(solved):
    """Measured 2026-12-16: 205 930.58 kg against 205 958.45 kg at the perigee, inserted at
    200.37 km, 2.6 deg of true anomaly past the perigee."""
    mission, res = solved("anywhere")
    _, at_perigee = solved("at_perigee")
    assert res["converged"] and at_perigee["converged"]
    pl = mission.planet
    pos, vel = _inertial(res["final"], res["phases"]["upper"]["t_end"], pl)
    r, v2 = np.linalg.norm(pos), vel @ vel
    a = 1.0 / (2.0 / r - v2 / pl.mu)
    h = np.cross(pos, vel)
    e_vec = np.cross(vel, h) / pl.mu - pos / r
    e = np.linalg.norm(e_vec)
    assert abs(a * (1 - e) - (pl.radius + 2.0e5)) < 100.0
    assert abs(a * (1 + e) - (pl.radius + 1.0e6)) < 100.0
    nu = math.degrees(math.acos(e_vec @ pos / (e * r)))
    assert nu > 0.5  # not at the perigee
    assert res["objective"][1] <= at_perigee["objective"][1] * (1.0 + 1e-6)
    assert res["verification"]["worst"] < 1e-3


@pytest.mark.parametrize("target, where", [
    ({"kind": "circular", "altitude_m": 4e5, "inclination_deg": 51.6,
      "insertion_point": "free"}, "eccentric target"),
    ({"kind": "circular", "altitude_m": 4e5, "inclination_deg": 51.6,
      "argument_of_perigee_deg": 10.0}, "eccentric target"),
    ({"kind": "perigee_apogee", "perigee_altitude_m": 2e5, "apogee_altitude_m": 1e6,
      "raan_deg": 10.0}, "needs target.inclination_deg"),
])
def test_node_and_perigee_targets_are_checked(target, where):
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto_3d, target=target)
    assert where in str(info.value)


def test_raan_with_a_fixed_launch_time_needs_a_dogleg():
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto_3d, launch_site={"latitude_deg": 28.5, "launch_sidereal_angle_deg": 30.0},
              target={"kind": "circular", "altitude_m": 2e5, "inclination_deg": 51.6,
                      "raan_deg": 120.0})
    assert "target.raan_deg" in str(info.value) and "yaw = 'free'" in str(info.value)
