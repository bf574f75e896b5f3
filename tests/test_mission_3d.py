"""3D missions solved end to end and checked against independent references.

- the 2D and 3D forms of one equatorial eastward mission give the same optimum (the spherical
  EOM reduce to the planar ones at latitude 0, heading 90 deg);
- the inclination reached, from the final state by an inertial velocity and angular momentum
  written here (not the library's frames or orbit code), within 0.01 deg of the target;
- J2 changes the payload by what a first-order perturbation estimate predicts: the J2
  defects at the point-mass optimum priced by its Lagrange multipliers (envelope theorem);
- the kernel re-integration of every phase and the grid convergence of the inclined TSTO;
- the launch azimuth, the reachable inclinations and the 3D-only keys as located errors.

Each mission is solved once per test process (module-scoped cache).
"""

import math

import numpy as np
import pytest
from missions import quiet, series, solve_cache

from launchtraj.mission import Mission
from launchtraj.mission.orbits import launch_azimuth
from launchtraj.mission.checks import warnings as mission_warnings
from launchtraj.mission.presets import (
    SEED_TSTO_STAGES,
    guidance_phases,
    seed_tsto,
    seed_tsto_3d,
)

PARTIALS_CASES = []  # no components here (tests/test_inertial_velocity.py, test_eom.py)

FIXED_LOADS = {"first": 80351.6, "second": 78140.7}
"""The inclined TSTO's minimum-GLOW loads for its 10 t payload (measured 2026-12-16:
197 492.4 kg), fixed for the maximum-payload J2 comparison."""


def _fixed_loads(gravity_model):
    stages = [dict(s, propellant_mass_free=False, propellant_mass_kg=FIXED_LOADS[s["name"]])
              for s in SEED_TSTO_STAGES]
    return seed_tsto_3d(gravity=gravity_model, objective="max_payload",
                        vehicle={"stages": stages, "payload_mass_kg": 10.0e3})


def _upper_free(inclination_deg, yaw):
    """The inclined TSTO with a free-control upper stage (``yaw`` 'plane' or 'free')."""
    phases = guidance_phases("first", "burnout", upper_stage="second")[:4]
    phases.append({"name": "upper", "kind": "free_control", "stage": "second", "end": "orbit",
                   "segments": 20, "yaw": yaw})
    return seed_tsto_3d(inclination_deg=inclination_deg,
                        plan={"dimensions": 3, "phases": phases})


MISSIONS = {
    "planar": seed_tsto,
    "equatorial_3d": lambda: seed_tsto_3d(latitude_deg=0.0, inclination_deg=None),
    "inclined": seed_tsto_3d,
    "payload_point_mass": lambda: _fixed_loads("point_mass"),
    "payload_j2": lambda: _fixed_loads("j2"),
    "due_east": lambda: _upper_free(None, "plane"),
    "dogleg": lambda: _upper_free(26.0, "free"),
}


@pytest.fixture(scope="module")
def solved():
    return solve_cache(MISSIONS)


@pytest.mark.parametrize("name", list(MISSIONS))
def test_converges(solved, name):
    _, res = solved(name)
    assert res["converged"], (res["ipopt_message"], res["constraint_violation"])


def test_equatorial_3d_is_the_planar_optimum(solved):
    """Same grid, same guess: the 3D form's objective within 1e-6 of the 2D one (measured
    6e-10: 190 697.0918 vs 190 697.0917 kg), and the same final state: the constrained
    ones to 1e-6, the free final longitude to 1e-5 (measured 1.6e-6, 1.3 m of downrange: two
    IPOPT runs stopping at the tolerance 1e-6 on a flat direction)."""
    _, flat = solved("planar")
    _, sph = solved("equatorial_3d")
    assert sph["objective"][1] == pytest.approx(flat["objective"][1], rel=1e-6)
    for state in ("radius", "speed", "flight_path_angle", "mass"):
        a = flat["final"][state]
        b = sph["final"][state]
        assert b == pytest.approx(a, rel=1e-6, abs=1e-7), state
    assert sph["final"]["longitude"] == pytest.approx(flat["final"]["longitude"], rel=1e-5)
    assert abs(sph["final"]["latitude"]) < 1e-9
    assert sph["final"]["heading"] == pytest.approx(0.5 * math.pi, abs=1e-9)


def _inertial_orbit(r, lon, lat, v, gam, psi, t, mu, w):
    """Inclination [deg] and vis-viva perigee/apogee radii [m] of a spherical rotating state:
    position and Earth-relative velocity in the rotating frame from the local east/north/up
    axes, the inertial velocity v + w x r, angular momentum h = r x v_I (written here)."""
    up = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    east = np.array([-math.sin(lon), math.cos(lon), 0.0])
    north = np.cross(up, east)
    pos = r * up
    vel = v * (math.cos(gam) * (math.sin(psi) * east + math.cos(psi) * north)
               + math.sin(gam) * up)
    vel_i = vel + np.cross([0.0, 0.0, w], pos)  # the rotating axes at time t: i is invariant
    h = np.cross(pos, vel_i)
    inc = math.degrees(math.acos(h[2] / np.linalg.norm(h)))
    energy = 0.5 * vel_i @ vel_i - mu / r
    a = -mu / (2.0 * energy)
    e = math.sqrt(max(0.0, 1.0 - (h @ h) / (mu * a)))
    return inc, a * (1.0 - e), a * (1.0 + e)


@pytest.mark.parametrize("name", ["inclined", "payload_j2", "dogleg"])
def test_orbit_reached_is_the_inclined_target(solved, name):
    mission, res = solved(name)
    f = res["final"]
    pl = mission.environment.planet
    inc, rp, ra = _inertial_orbit(f["radius"], f["longitude"], f["latitude"], f["speed"],
                                  f["flight_path_angle"], f["heading"],
                                  res["phases"][mission.plan.names[-1]]["t_end"],
                                  pl.mu_m3_s2, pl.rotation_rate_rad_s)
    assert abs(inc - mission.target.inclination_deg) < 0.01
    radius = pl.radius_m + mission.target.altitude_m
    assert abs(rp - radius) < 100.0 and abs(ra - radius) < 100.0
    assert res["orbit"]["inclination_deg"] == pytest.approx(inc, abs=1e-6)


def _set_design_point(prob, driver, values):
    """Give ``prob`` the unscaled design-variable ``values`` of ``driver`` (same structure)."""
    for name, value in values.items():
        meta = driver._designvars[name]
        path = name if meta["source"].startswith("_auto_ivc") else meta["source"]
        if meta["indices"] is None:
            prob.set_val(path, value)
        else:
            full = np.array(prob.get_val(path), dtype=float)
            flat = full.ravel()
            flat[meta["indices"].flat()] = np.ravel(value)
            prob.set_val(path, flat.reshape(full.shape))


def test_j2_payload_change_is_the_perturbation_estimate(solved):
    """First-order sensitivity of the optimum: J2 changes only the collocation defects g, so
    the optimal objective moves by dJ = lambda . (g_J2(x*) - g(x*)) (the point-mass optimum
    x*, IPOPT's multipliers lambda: the envelope theorem, L = f + lambda . g). The J2 model
    evaluated at x*, priced by the point-mass multipliers, predicts the payload change that
    the J2 optimization finds. Measured 2026-12-16: estimate -17.00 kg, solved -16.96 kg (an
    along-track estimate alone, the integral of the J2 speed rate priced by the rocket
    equation, gives -13.0 kg: the rest is the radial J2 bending the flight path down)."""
    from launchtraj.trajectory.solve import build_problem

    _, pm = solved("payload_point_mass")
    j2_mission, j2 = solved("payload_j2")
    drv = pm["prob"].driver
    order = drv._nl_cons + drv._lin_cons  # IPOPT's g (``solvers.ipopt_driver``)

    def g(driver):
        values = driver.get_constraint_values(driver_scaling=True)
        return np.concatenate([np.ravel(values[c]) for c in order])

    prob, _ = quiet(build_problem, j2_mission)
    _set_design_point(prob, drv, drv.get_design_var_values(driver_scaling=False))
    quiet(prob.run_model)
    d_scaled = float(drv.ipopt_info["mult_g"] @ (g(prob.driver) - g(drv)))
    meta = drv._objs[next(iter(drv._objs))]
    # the scaled objective IPOPT minimizes is total_scaler * payload (total_scaler < 0)
    estimate = d_scaled / meta["total_scaler"]
    solved_change = j2["payload_mass"] - pm["payload_mass"]
    assert -30.0 < solved_change < -5.0  # J2 costs payload here, measurably
    assert solved_change == pytest.approx(estimate, rel=0.03)


def test_dogleg_reaches_below_the_latitude_at_a_cost(solved):
    """26 deg from 28.5 deg N with the upper stage's thrust azimuth free: the plane turns by
    2.5 deg. Measured 2026-12-16: 210 700 kg against 192 750 kg due east (28.53 deg), +9.3 %;
    `check` warns with the plane change's bound, 2 v sin(di / 2) = 342 m/s."""
    mission, dog = solved("dogleg")
    _, east = solved("due_east")
    assert 27.5 < east["orbit"]["inclination_deg"] < 29.5  # due east: about the latitude
    cost = dog["objective"][1] / east["objective"][1] - 1.0
    assert 0.03 < cost < 0.25, cost
    text = " ".join(mission_warnings(mission))
    assert "dogleg" in text and "2.50 deg" in text


@pytest.mark.parametrize("name", ["equatorial_3d", "inclined", "payload_j2", "dogleg"])
def test_reintegration_matches_every_phase_end(solved, name):
    _, res = solved(name)
    ver = res["verification"]
    assert ver is not None and ver["worst"] < 1e-3, ver and ver["per_phase"]


def test_inclined_grid_convergence(solved):
    """Doubling every phase's segments changes the minimum GLOW by less than 0.05 %."""
    _, coarse = solved("inclined")
    _, fine = solved("inclined", segments_factor=2)
    assert fine["converged"]
    change = abs(fine["objective"][1] / coarse["objective"][1] - 1.0)
    assert change < 5e-4, change


# --- the model: azimuth, reachable inclinations, 3D-only keys -----------------------------------


def test_launch_azimuth_is_the_spherical_trigonometry_estimate():
    """Due east without an inclination; 51.6 deg from 28.5 deg N: sin(beta_I) = cos i / cos lat
    (beta_I = 44.9 deg), turned by the pad's 408 m/s eastward speed against the 7.8 km/s orbit
    (beta = 42.2 deg); a northward sun-synchronous launch from 5.2 deg N west of north."""
    assert math.degrees(launch_azimuth(seed_tsto_3d(inclination_deg=None))) == 90.0
    m = seed_tsto_3d()
    beta_i = math.asin(math.cos(math.radians(51.6)) / math.cos(math.radians(28.5)))
    v_o = math.sqrt(m.planet.mu / (m.planet.radius + 200.0e3))
    w_r = m.planet.rotation_rate * m.planet.radius * math.cos(math.radians(28.5))
    beta = math.atan2(v_o * math.sin(beta_i) - w_r, v_o * math.cos(beta_i))
    assert launch_azimuth(m) == pytest.approx(beta, abs=1e-12)
    assert 41.0 < math.degrees(beta) < 43.0
    sso = seed_tsto_3d(latitude_deg=5.2, inclination_deg=98.2)
    assert -13.0 < math.degrees(launch_azimuth(sso)) < -10.0
    south = seed_tsto_3d(launch_site={"latitude_deg": 28.5, "launch_direction": "southerly"})
    beta_s = math.atan2(v_o * math.sin(math.pi - beta_i) - w_r, v_o * math.cos(math.pi - beta_i))
    assert launch_azimuth(south) == pytest.approx(beta_s, abs=1e-12)
    assert 135.0 < math.degrees(beta_s) < 140.0


def _error(**kw):
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto_3d, **kw)
    return str(info.value)


def test_inclination_below_the_latitude_is_a_located_error():
    msg = _error(inclination_deg=20.0)
    assert "target.inclination_deg" in msg and "not reachable from latitude 28.5" in msg
    assert "yaw = 'free'" in msg
    msg = _error(latitude_deg=5.2, inclination_deg=176.0)
    assert "target.inclination_deg" in msg and "5.2 < i < 174.8" in msg


def test_fixed_azimuth_with_an_inclination_is_a_located_error():
    msg = _error(launch_site={"latitude_deg": 28.5, "launch_azimuth_deg": 45.0})
    assert "launch_site.launch_azimuth_deg" in msg and "over-constrain" in msg


def test_three_d_keys_in_a_planar_mission_are_located_errors():
    for changes, where in (({"target": {"kind": "circular", "altitude_m": 2e5,
                                        "inclination_deg": 51.6}}, "target.inclination_deg"),
                           ({"environment": {"gravity": "j2"}}, "environment.gravity"),
                           ({"launch_site": {"launch_azimuth_deg": 45.0}},
                            "launch_site.launch_azimuth_deg")):
        with pytest.raises(ValueError) as info:
            quiet(seed_tsto, **changes)
        assert where in str(info.value) and "plan.dimensions = 3" in str(info.value)


def test_elements_target_is_its_perigee_apogee_orbit():
    """(a, e, i): a 6 778 135 m, e 0.01 is the 332.4 x 467.9 km orbit above this planet."""
    m = seed_tsto_3d(target={"kind": "elements", "semi_major_axis_m": 6778135.0,
                             "eccentricity": 0.01, "inclination_deg": 51.6})
    assert m.target.perigee_altitude == pytest.approx(6778135.0 * 0.99 - m.planet.radius)
    assert m.target.apogee_altitude == pytest.approx(6778135.0 * 1.01 - m.planet.radius)
    data = m.model_dump(exclude_unset=True)
    assert Mission.model_validate(data).target == m.target


def test_three_d_site_and_direction_keys_are_checked():
    msg = _error(launch_site={"latitude_deg": 28.5, "launch_direction": "southerly"},
                 inclination_deg=None)
    assert "launch_site.launch_direction" in msg and "not set" in msg
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto, launch_site={"longitude_deg": -80.6})
    assert "launch_site.longitude_deg" in str(info.value)
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto_3d, launch_site={"latitude_deg": 86.0})
    assert "latitude_deg" in str(info.value) and "85" in str(info.value)
    phases = guidance_phases("first", "burnout", upper_stage="second")
    phases[3]["yaw"] = "free"  # a gravity turn has no yaw control
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto_3d, plan={"dimensions": 3, "phases": phases})
    assert "yaw" in str(info.value)


def test_three_d_lift_off_is_followed_by_a_phase_that_holds_the_azimuth():
    phases = guidance_phases("first", "burnout", upper_stage="second")
    del phases[1:3]  # lift-off straight into the gravity turn: vertical forever, singular psi'
    with pytest.raises(ValueError) as info:
        quiet(seed_tsto_3d, plan={"dimensions": 3, "phases": phases})
    assert "phases.1.kind" in str(info.value) and "gravity_turn" in str(info.value)


def test_single_shooting_refuses_a_3d_mission():
    from launchtraj.mission.presets import seed_ssto
    from launchtraj.shooting.solve import problems

    data = seed_ssto().model_dump(exclude_unset=True)
    data["plan"]["dimensions"] = 3
    m = Mission.model_validate(data)
    where = dict(problems(m))
    assert "plan.dimensions" in where and "collocation" in where["plan.dimensions"]
    assert "plan.dimensions" not in dict(problems(seed_ssto()))
