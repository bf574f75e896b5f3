"""Mission features solved end to end (trajectory.solve), checked against references written here.

- axial-acceleration limit: the path quantity recomputed from the thrust, an independent drag
  (q S Cd(Mach) from the shipped table, scipy PCHIP) and the mass; the 5 g limit on seed_tsto;
- q-alpha limit at 70 % of the unlimited maximum, |q alpha| recomputed at every node;
- impulsive circularization of a 200 x 400 km orbit: the insertion state by vis-viva, the burn
  by the rocket equation, the second stage's propellant budget;
- fairing jettison at an altitude and at a dynamic pressure: the condition at the end of the
  fairing phase, the 1500 kg drop, the lift-off mass accounting;
- every solved mission: the kernel re-integration of each phase and the orbit by vis-viva.

All converge from the automatic guess on the coarse default grids (Radau order 3). The direct
400 km target and both fairing missions stopped at 500 iterations until the phases the guess
flies for no time (here the gravity turn: the first stage burns out in the decay) were scaled
from their stage's whole burn (``trajectory.builder.estimates``); measured after that:
220 489.7 kg in 46 iterations, 193 967.8 kg in 62, 193 314.6 kg in 88.

Each mission is solved once per test process (module-scoped cache).
"""

import math

import numpy as np
import pytest
from missions import quiet, series, solve_cache
from scipy.interpolate import PchipInterpolator

from launchtraj.constants import G0
from launchtraj.mission.presets import SEED_TSTO_STAGES, guidance_phases, seed_tsto
from launchtraj.physics import path_quantities
from launchtraj.physics.aero_tables import DEFAULT_DRAG_TABLE_PATH

PARTIALS_CASES = []  # no components here

AXIAL_LIMIT_G = 5.0
UNLIMITED_Q_ALPHA_PA_RAD = 32976.0
"""Nodal maximum of |q alpha| of the unlimited seed_tsto (result['max_q_alpha'], measured
32 975.99 Pa rad at the coarse grid)."""
Q_ALPHA_LIMIT_PA_DEG = 0.7 * math.degrees(UNLIMITED_Q_ALPHA_PA_RAD)
"""70 % of the unlimited maximum, in Pa deg (1.3226e6 Pa deg = 23 083 Pa rad)."""
FAIRING_MASS = 1500.0
IMPULSIVE_TARGET = {"kind": "perigee_apogee", "perigee_altitude_m": 200.0e3,
                    "apogee_altitude_m": 400.0e3, "circularization": "impulsive"}


def _fairing_mission(condition):
    """seed_tsto's vehicle with a 1500 kg fairing; the first stage flies the seed's laws to
    burnout, the upper stage two free-control (pitch) phases: the first ends at the jettison
    condition, the second on the orbit."""
    phases = guidance_phases("first", "burnout", upper_stage="second")[:4]
    phases += [{"name": "upper_fairing", "kind": "free_control", "stage": "second",
                "end": "fairing"},
               {"name": "upper_orbit", "kind": "free_control", "stage": "second",
                "end": "orbit"}]
    vehicle = {"stages": SEED_TSTO_STAGES, "payload_mass_kg": 10.0e3,
               "fairing": {"mass_kg": FAIRING_MASS, **condition}}
    return seed_tsto(vehicle=vehicle, plan={"phases": phases})


MISSIONS = {
    "seed_tsto": seed_tsto,
    "axial_limit": lambda: seed_tsto(
        path_constraints={"max_axial_acceleration_g": AXIAL_LIMIT_G}),
    "q_alpha_limit": lambda: seed_tsto(
        path_constraints={"max_q_alpha_pa_deg": Q_ALPHA_LIMIT_PA_DEG}),
    "impulsive": lambda: seed_tsto(target=IMPULSIVE_TARGET),
    "direct_400": lambda: seed_tsto(target={"kind": "circular", "altitude_m": 400.0e3}),
    "fairing_altitude": lambda: _fairing_mission({"jettison": "altitude",
                                                  "altitude_m": 110.0e3}),
    "fairing_dynamic_pressure": lambda: _fairing_mission({"jettison": "dynamic_pressure",
                                                          "dynamic_pressure_pa": 100.0}),
}
CONVERGING = ("seed_tsto", "q_alpha_limit", "impulsive")



_quiet = quiet
_series = series


@pytest.fixture(scope="module")
def solved():
    """name[, segments_factor] -> (mission, result of solve), each solved on first use."""
    return solve_cache(MISSIONS)


def _ode(prob, phase, path):
    """An ODE output at the Radau nodes (the timeseries nodes)."""
    return np.ravel(prob.get_val(f"traj.phases.{phase}.rhs_all.{path}"))


# --- references written here ----------------------------------------------------------------


def _orbit_radii(r, v, gamma, mu, w):
    """Perigee and apogee radii of the planar state (speed v relative to the rotating planet):
    inertial velocity (v sin gamma, v cos gamma + w r), vis-viva energy, angular momentum."""
    v_r = v * math.sin(gamma)
    v_h = v * math.cos(gamma) + w * r
    energy = 0.5 * (v_r**2 + v_h**2) - mu / r
    a = -mu / (2.0 * energy)
    ecc = math.sqrt(max(0.0, 1.0 + 2.0 * energy * (r * v_h) ** 2 / mu**2))
    return a * (1.0 - ecc), a * (1.0 + ecc)


def _vis_viva(mu, r, a):
    return math.sqrt(mu * (2.0 / r - 1.0 / a))


def _table_drag_coefficient(mach):
    """Cd(Mach) of the shipped table with scipy's PCHIP, flat beyond the table's ends."""
    table = np.loadtxt(DEFAULT_DRAG_TABLE_PATH, delimiter=",", comments="#", skiprows=4)
    curve = PchipInterpolator(table[:, 0], table[:, 1])
    return curve(np.clip(mach, table[0, 0], table[-1, 0]))


def _check_solved_mission(mission, res):
    """Item 5: every phase re-integrates within 1e-3; the orbit reached is the target's within
    100 m at the perigee and the apogee (vis-viva)."""
    per_phase = res["verification"]["per_phase"]
    assert set(per_phase) == set(mission.plan.names)
    for phase, mismatch in per_phase.items():
        assert mismatch and max(mismatch.values()) < 1e-3, (phase, mismatch)
    last = mission.plan.names[-1]
    r, v, gamma = (_series(res["prob"], last, s)[-1]
                   for s in ("radius", "speed", "flight_path_angle"))
    pl = mission.environment.planet
    rp, ra = _orbit_radii(r, v, gamma, pl.mu_m3_s2, pl.rotation_rate_rad_s)
    assert abs(rp - (pl.radius_m + mission.target.perigee_altitude)) < 100.0
    assert abs(ra - (pl.radius_m + mission.target.apogee_altitude)) < 100.0


def _nodal_max(mission, res, name):
    return max(float(np.max(_series(res["prob"], p, name))) for p in mission.plan.names)


# --- every converging mission ---------------------------------------------------------------


@pytest.mark.parametrize("name", CONVERGING)
def test_converges_reintegrates_and_reaches_the_orbit(solved, name):
    mission, res = solved(name)
    assert res["converged"], (res["ipopt_message"], res["constraint_violation"])
    _check_solved_mission(mission, res)


# --- 1. axial-acceleration limit -------------------------------------------------------------


def test_axial_acceleration_is_thrust_less_drag_over_mass(solved):
    """The path quantity of the unlimited seed_tsto: (T - D) / m at every node with the drag
    recomputed as q S Cd(Mach) (scipy PCHIP of the table); the path_quantities kernel at two
    nodes of every phase; the maximum is the upper stage's burnout in vacuum, T_vac / 14 t."""
    mission, res = solved("seed_tsto")
    prob = res["prob"]
    for spec in mission.plan.phases:
        p = spec.name
        thrust, mass = _series(prob, p, "thrust"), _series(prob, p, "mass")
        q, accel = _series(prob, p, "dynamic_pressure"), _series(prob, p, "axial_acceleration")
        area = mission.vehicle.stage(spec.stage).reference_area_m2
        drag = q * area * _table_drag_coefficient(_ode(prob, p, "mach.mach"))
        np.testing.assert_allclose(_ode(prob, p, "drag.drag"), drag, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(accel, (thrust - drag) / mass, rtol=1e-9, atol=1e-9)
        for k in (0, thrust.size - 1):
            out, _ = path_quantities.axial_acceleration(
                {"thrust": thrust[k], "drag": drag[k], "mass": mass[k]}, False)
            assert accel[k] == pytest.approx(out["axial_acceleration"], rel=1e-12), (p, k)
    upper = mission.vehicle.stage("second")
    burnout_mass = mission.vehicle.payload_mass_kg + upper.dry_mass_kg
    bound = upper.engine.isp_vacuum_s * G0 * upper.mass_flow_max_kg_s / burnout_mass
    final = _series(prob, mission.plan.names[-1], "axial_acceleration")[-1]
    assert final == pytest.approx(bound, rel=1e-4)  # ~1e-6 Pa ambient at 200 km
    assert res["max_axial_acceleration"] == pytest.approx(final, rel=1e-12)
    assert res["max_axial_acceleration"] / G0 > AXIAL_LIMIT_G  # ~7.14 g: the limit is active


def test_axial_acceleration_limit(solved):
    """With full-throttle laws the upper stage ends at T_vac / m_f: 980.7 kN on 14 t is
    7.14 g, so a 5 g limit is met only by arriving heavier, i.e. with propellant left:
    m_f >= T_vac / (5 g0) = 20.0 t, 6 t above payload + dry (the margin is then >= 0)."""
    mission, limited = solved("axial_limit")
    free_mission, free = solved("seed_tsto")
    assert limited["converged"], (limited["ipopt_message"], limited["constraint_violation"])
    assert _nodal_max(free_mission, free, "axial_acceleration") > AXIAL_LIMIT_G * G0
    for p in mission.plan.names:
        a = _series(limited["prob"], p, "axial_acceleration")
        assert np.max(a) <= AXIAL_LIMIT_G * G0 * (1.0 + 1e-6), p
    assert limited["gross_liftoff_mass"] > free["gross_liftoff_mass"]
    stage = mission.vehicle.stage("second").engine
    m_f = _series(limited["prob"], mission.plan.names[-1], "mass")[-1]
    # at the limit at the last node: thrust in vacuum over the final mass (drag ~ 0 at 200 km)
    assert m_f == pytest.approx(stage.total_thrust_vacuum_n / (AXIAL_LIMIT_G * G0), rel=1e-3)
    left = limited["propellant"]["second"]["margin"]
    assert left == pytest.approx(m_f - 10.0e3 - 4.0e3, rel=1e-6)
    _check_solved_mission(mission, limited)


# --- 2. q-alpha limit ------------------------------------------------------------------------


def _q_alpha_nodes(mission, res):
    """|q alpha| [Pa rad] at every node, from the timeseries dynamic_pressure and
    angle_of_attack (the vertical lift-off has alpha = 0 and no angle_of_attack output)."""
    prob = res["prob"]
    out = []
    for spec in mission.plan.phases:
        if spec.kind == "vertical_liftoff":
            continue
        q, alpha = (_series(prob, spec.name, s) for s in ("dynamic_pressure", "angle_of_attack"))
        out.append(np.abs(q * alpha))
    return np.concatenate(out)


def test_q_alpha_limit_holds_at_every_node(solved):
    mission, limited = solved("q_alpha_limit")
    free_mission, free = solved("seed_tsto")
    limit = math.radians(Q_ALPHA_LIMIT_PA_DEG)
    assert limited["converged"]
    free_max = float(np.max(_q_alpha_nodes(free_mission, free)))
    assert free_max == pytest.approx(free["max_q_alpha"], rel=1e-9)
    assert free_max == pytest.approx(UNLIMITED_Q_ALPHA_PA_RAD, rel=1e-3)
    assert free_max > limit  # the limit is active
    assert np.all(_q_alpha_nodes(mission, limited) <= limit * (1.0 + 1e-6))
    assert limited["gross_liftoff_mass"] > free["gross_liftoff_mass"]
    print(f"q-alpha: unlimited {free_max:.1f} Pa rad, limit {limit:.1f} Pa rad, limited max "
          f"{np.max(_q_alpha_nodes(mission, limited)):.1f}; GLOW "
          f"{free['gross_liftoff_mass']:.2f} -> {limited['gross_liftoff_mass']:.2f} kg")


# --- 3. impulsive circularization ------------------------------------------------------------


def test_impulsive_circularization(solved):
    mission, res = solved("impulsive")
    assert res["converged"]
    prob = res["prob"]
    pl = mission.environment.planet
    mu, w = pl.mu_m3_s2, pl.rotation_rate_rad_s
    r_p, r_a = pl.radius_m + 200.0e3, pl.radius_m + 400.0e3
    a = 0.5 * (r_p + r_a)
    last = mission.plan.names[-1]
    r, v, gamma, m_f = (_series(prob, last, s)[-1]
                        for s in ("radius", "speed", "flight_path_angle", "mass"))
    # the final state is the perigee of the 200 x 400 km orbit
    assert r == pytest.approx(r_p, abs=1.0)
    assert gamma == pytest.approx(0.0, abs=1e-5)
    assert v + w * r == pytest.approx(_vis_viva(mu, r_p, a), abs=1e-2)
    # the apogee burn by the rocket equation at the upper stage's 400 s
    dv = math.sqrt(mu / r_a) - _vis_viva(mu, r_a, a)
    isp = mission.vehicle.stage("second").engine.isp_vacuum_s
    assert isp == 400.0
    burn = m_f * (1.0 - math.exp(-dv / (G0 * isp)))
    circ = float(prob.get_val("circularization_propellant", units="kg")[0])
    assert circ == pytest.approx(burn, rel=1e-10)
    # the upper stage's budget: its ascent burn (timeseries) + the circularization
    ascent = sum(_series(prob, p.name, "mass")[0] - _series(prob, p.name, "mass")[-1]
                 for p in mission.plan.phases_of("second"))
    second = res["propellant"]["second"]
    assert second["used"] == pytest.approx(ascent + burn, rel=1e-9)
    assert second["load"] == pytest.approx(second["used"], abs=1e-3)  # free load: margin 0
    # the ascent leaves payload + dry + the circularization propellant
    assert m_f == pytest.approx(mission.vehicle.payload_mass_kg +
                                mission.vehicle.stage("second").dry_mass_kg + burn, rel=1e-8)
    stages = mission.vehicle.stages
    glow = mission.vehicle.payload_mass_kg + sum(
        s.dry_mass_kg + res["propellant"][s.name]["load"] for s in stages)
    assert res["gross_liftoff_mass"] == pytest.approx(glow, rel=1e-10)
    assert _series(prob, mission.plan.names[0], "mass")[0] == pytest.approx(glow, rel=1e-8)
    print(f"impulsive: dv {dv:.4f} m/s, m_f {m_f:.3f} kg, circularization {circ:.3f} kg, "
          f"second-stage ascent {ascent:.3f} kg, GLOW {res['gross_liftoff_mass']:.3f} kg")


def test_direct_400_km_circular(solved):
    """The reference of the impulsive insertion: the same vehicle directly into 400 km."""
    mission, direct = solved("direct_400")
    _, impulsive = solved("impulsive")
    assert direct["converged"], (direct["ipopt_message"], direct["constraint_violation"])
    _check_solved_mission(mission, direct)
    print(f"GLOW: impulsive 200 x 400 {impulsive['gross_liftoff_mass']:.2f} kg, direct 400 km "
          f"{direct['gross_liftoff_mass']:.2f} kg")


# --- 4. fairing jettison ---------------------------------------------------------------------


def _check_fairing(mission, res, quantity, value):
    assert res["converged"], (res["ipopt_message"], res["constraint_violation"])
    prob = res["prob"]
    assert _series(prob, "upper_fairing", quantity)[-1] == pytest.approx(value, rel=1e-6)
    (drop,) = [d for d in res["drops"] if d["fairing"]]
    assert drop["after"] == "upper_fairing" and drop["stages"] == []
    step = _series(prob, "upper_fairing", "mass")[-1] - _series(prob, "upper_orbit", "mass")[0]
    assert step == pytest.approx(FAIRING_MASS, rel=1e-6)
    assert drop["mass_step"] == pytest.approx(FAIRING_MASS, rel=1e-6)
    v = mission.vehicle
    glow = v.payload_mass_kg + FAIRING_MASS + sum(
        s.dry_mass_kg + float(prob.get_val(f"{s.name}:propellant_mass", units="kg")[0])
        for s in v.stages)
    assert res["gross_liftoff_mass"] == pytest.approx(glow, rel=1e-10)
    assert _series(prob, mission.plan.names[0], "mass")[0] == pytest.approx(glow, rel=1e-8)
    _check_solved_mission(mission, res)


def test_fairing_jettison_at_an_altitude(solved):
    mission, res = solved("fairing_altitude")
    _check_fairing(mission, res, "altitude", 110.0e3)


def test_fairing_jettison_at_a_dynamic_pressure(solved):
    mission, res = solved("fairing_dynamic_pressure")
    _check_fairing(mission, res, "dynamic_pressure", 100.0)
