"""Path-constraint quantities: angle of attack, q alpha, axial acceleration, heat flux.

Complex-step partials of each component at seeded physical inputs, values against numbers
computed by hand (stated in each test), and the ODE wiring: the guided and free 2D ascent ODEs
and the vertical-rise ODE all expose the same outputs, with the right values, and a Dymos phase
of each kind carries them in its timeseries.
"""

import csv
import warnings
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from partials import PartialsCase, assert_partials, seeded, worst_relative_error

from launchtraj.components.atmosphere.standard import StandardAtmosphereComp
from launchtraj.components.guidance.linear_pitch_over import LinearPitchOverGuidanceComp
from launchtraj.components.path.angle_of_attack import AngleOfAttackComp
from launchtraj.components.path.axial_acceleration import AxialAccelerationComp
from launchtraj.components.path.dynamic_pressure_angle_of_attack import (
    DynamicPressureAngleOfAttackComp,
)
from launchtraj.components.path.free_molecular_heat_flux import FreeMolecularHeatFluxComp
from launchtraj.constants import EARTH, G0
from launchtraj.odes.ascent_2d import Ascent2DODE
from launchtraj.odes.forces import PATH_OUTPUTS
from launchtraj.odes.vertical_rise import VerticalRiseODE
from launchtraj.physics import aerodynamics
from launchtraj.mission.presets import seed_ssto
from launchtraj.phases import (
    STATES_2D,
    STATES_VERTICAL,
    free_control_phase,
    set_phase_guess,
)
from launchtraj.phases.builders import PHASE_BUILDERS
from launchtraj.shooting.flight import guess_flight
from launchtraj.trajectory.builder import estimates

US76 = Path(__file__).parent / "data" / "us76_geometric_0_86km.csv"
RNG = np.random.default_rng(20260611)
NN = 6

PARTIALS_CASES = [
    # Pitch from -20 to 90 deg, flight-path angle 0 to 90 deg: alpha of either sign.
    PartialsCase(AngleOfAttackComp, {"pitch": seeded(RNG, -0.35, 1.57, NN),
                                     "flight_path_angle": seeded(RNG, 0.0, 1.57, NN)},
                 {"num_nodes": NN}),
    # q up to the usual max-q of a launcher, alpha +-6 deg (signed).
    PartialsCase(DynamicPressureAngleOfAttackComp,
                 {"dynamic_pressure": seeded(RNG, 1.0e3, 5.0e4, NN),
                  "angle_of_attack": seeded(RNG, -0.1, 0.1, NN)}, {"num_nodes": NN}),
    # Seed-vehicle-like thrust, drag up to max-q drag, mass from burn-out to lift-off.
    PartialsCase(AxialAccelerationComp, {"thrust": seeded(RNG, 1.0e6, 8.0e6, NN),
                                         "drag": seeded(RNG, 0.0, 4.0e5, NN),
                                         "mass": seeded(RNG, 5.0e4, 4.8e5, NN)},
                 {"num_nodes": NN}),
    # Engine-out coast: drag above thrust gives a negative axial acceleration.
    PartialsCase(AxialAccelerationComp, {"thrust": seeded(RNG, 0.0, 1.0e4, 3),
                                         "drag": seeded(RNG, 2.0e4, 1.0e5, 3),
                                         "mass": seeded(RNG, 5.0e4, 1.0e5, 3)},
                 {"num_nodes": 3}, "decelerating"),
    # Density from ~40 km to ~200 km, speed from 500 m/s to orbital.
    PartialsCase(FreeMolecularHeatFluxComp, {"density": 10.0 ** seeded(RNG, -10.0, -2.5, NN),
                                             "speed": seeded(RNG, 500.0, 7800.0, NN)},
                 {"num_nodes": NN}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _run(comp, **values):
    """Run one component at the given (name: (value, units)) inputs and return the problem."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("comp", comp, promotes=["*"])
    prob.setup()
    for name, (val, units) in values.items():
        prob.set_val(name, val, units=units)
    prob.run_model()
    return prob


# ------------------------------------------------------------------------------ hand values
def test_angle_of_attack_hand_computed():
    """pitch 40 deg, flight-path angle 43 deg: alpha = -3 deg (thrust below the velocity)."""
    prob = _run(AngleOfAttackComp(num_nodes=2), pitch=([40.0, 90.0], "deg"),
                flight_path_angle=([43.0, 90.0], "deg"))
    np.testing.assert_allclose(prob.get_val("angle_of_attack", units="deg"), [-3.0, 0.0],
                               rtol=0, atol=1e-12)


def test_q_alpha_hand_computed_and_signed():
    """q = 30 kPa at alpha = -3 and +2 deg: q alpha = -90 000 and +60 000 Pa deg."""
    prob = _run(DynamicPressureAngleOfAttackComp(num_nodes=3),
                dynamic_pressure=([3.0e4, 3.0e4, 0.0], "Pa"),
                angle_of_attack=([-3.0, 2.0, 5.0], "deg"))
    name = "dynamic_pressure_angle_of_attack"
    np.testing.assert_allclose(prob.get_val(name, units="Pa*deg"), [-9.0e4, 6.0e4, 0.0],
                               rtol=1e-14, atol=1e-10)
    # 3 deg = pi/60 rad, 2 deg = pi/90 rad.
    np.testing.assert_allclose(prob.get_val(name), [-3.0e4 * np.pi / 60.0,
                                                    3.0e4 * np.pi / 90.0, 0.0], rtol=1e-14)


def test_axial_acceleration_hand_computed():
    """T = 2 MN, D = 50 kN, m = 100 t: 19.5 m/s^2. Seed table-4 vehicle on the pad: T =
    9.80665 * 400 * 1990 - 10 * 101325 = 6 792 843.4 N (docs/models.md), D = 0, m = 473.4 t:
    14.349 m/s^2, 1.463 g. Coasting, T = 0, D = 20 kN, m = 50 t: -0.4 m/s^2."""
    prob = _run(AxialAccelerationComp(num_nodes=3),
                thrust=([2.0e6, 6_792_843.4, 0.0], "N"), drag=([5.0e4, 0.0, 2.0e4], "N"),
                mass=([1.0e5, 473.4e3, 5.0e4], "kg"))
    a = prob.get_val("axial_acceleration")
    np.testing.assert_allclose(a, [19.5, 6_792_843.4 / 473.4e3, -0.4], rtol=1e-14)
    assert a[1] == pytest.approx(14.349057, rel=1e-7) and a[1] / G0 == pytest.approx(1.463197,
                                                                                      rel=1e-6)


def test_heat_flux_hand_computed():
    """rho = 5.604e-7 kg/m^3 (US76 at 100 km, typed in: the CSV stops at 86 km) and v =
    2000 m/s: 0.5 * 5.604e-7 * 2000^3 = 2241.6 W/m^2, above the 1135 W/m^2 fairing limit; the
    same density at 1500 m/s gives 945.675 W/m^2, below it."""
    prob = _run(FreeMolecularHeatFluxComp(num_nodes=2), density=([5.604e-7, 5.604e-7],
                                                                 "kg/m**3"),
                speed=([2000.0, 1500.0], "m/s"))
    q = prob.get_val("free_molecular_heat_flux")
    np.testing.assert_allclose(q, [2241.6, 945.675], rtol=1e-14)
    assert q[0] > 1135.0 > q[1]


def test_heat_flux_at_86_km_against_us76_and_equals_q_times_v():
    """Atmosphere -> heat flux at 86 km, v = 2000 m/s, against the US76 density of the CSV
    (6.9578e-6 kg/m^3: 27 831.2 W/m^2) within the atmosphere's density error (0.106 %,
    docs/models.md); and 0.5 rho v^3 = q v with the dynamic-pressure kernel."""
    with US76.open() as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    row = next(r for r in rows if float(r["altitude_km"]) == 86.0)
    rho_us76 = float(row["density_kg_m3"])
    assert rho_us76 == 6.9578e-6
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("atmosphere", StandardAtmosphereComp(), promotes=["*"])
    prob.model.add_subsystem("flux", FreeMolecularHeatFluxComp(), promotes=["*"])
    prob.setup()
    prob.set_val("altitude", 86.0, units="km")
    prob.set_val("speed", 2000.0)
    prob.run_model()
    flux = prob.get_val("free_molecular_heat_flux")[0]
    assert 0.5 * rho_us76 * 2000.0**3 == pytest.approx(27831.2, rel=1e-12)
    assert flux == pytest.approx(27831.2, rel=2e-3)
    q, _ = aerodynamics.dynamic_pressure({"density": prob.get_val("density"),
                                          "speed": np.array([2000.0])}, False)
    assert flux == pytest.approx(q["dynamic_pressure"][0] * 2000.0, rel=1e-14)


# ------------------------------------------------------------------------------ ODE wiring
VEHICLE = {"isp": 400.0, "mass_flow_max": 1990.0, "nozzle_exit_area": 10.0,
           "engine_count": 1.0, "reference_area": 37.5}
"""The seed's table-4 vehicle."""


def _ode_problem(ode):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", ode, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name, val in VEHICLE.items():
        prob.set_val(name, val)
    return prob


def _assert_path_outputs(prob, alpha):
    """The three path outputs against the formulas, from the ODE's own T, D, m, rho, v."""
    outputs = {meta["prom_name"]: meta["units"]
               for _, meta in prob.model.list_outputs(units=True, prom_name=True,
                                                      out_stream=None)}
    for name, units in PATH_OUTPUTS.items():
        assert outputs.get(name) == units, name
    rho, v = prob.get_val("density"), prob.get_val("speed")
    np.testing.assert_allclose(prob.get_val("axial_acceleration"),
                               (prob.get_val("thrust") - prob.get_val("drag"))
                               / prob.get_val("mass"), rtol=1e-14)
    np.testing.assert_allclose(prob.get_val("dynamic_pressure_angle_of_attack"),
                               0.5 * rho * v**2 * alpha, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(prob.get_val("free_molecular_heat_flux"), 0.5 * rho * v**3,
                               rtol=1e-13, atol=1e-300)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", om.DerivativesWarning)
        data = prob.check_partials(method="cs", out_stream=None, compact_print=True)
    assert worst_relative_error(data) < 1e-9


STATE_2D = {"radius": EARTH.radius + np.array([2.0e3, 8.0e3, 15.0e3, 40.0e3]),
            "speed": np.array([120.0, 450.0, 900.0, 1800.0]),
            "flight_path_angle": np.deg2rad([88.0, 70.0, 55.0, 35.0]),
            "mass": np.array([450e3, 400e3, 350e3, 280e3])}


def _set_2d(prob):
    for name, val in STATE_2D.items():
        prob.set_val(name, val)


def test_guided_ascent_ode_path_outputs():
    """Linear pitch-over (seed eq 6.6): alpha = -dtheta t / dt, here -2 deg * [0, 1/3, 2/3, 1]."""
    ode = Ascent2DODE(num_nodes=4, guidance=LinearPitchOverGuidanceComp)
    prob = _ode_problem(ode)
    _set_2d(prob)
    prob.set_val("t_duration", 30.0)
    prob.set_val("t_phase", [0.0, 10.0, 20.0, 30.0])
    prob.set_val("delta_theta_lpo", 2.0, units="deg")
    prob.run_model()
    alpha = -np.deg2rad(2.0) * np.array([0.0, 1.0, 2.0, 3.0]) / 3.0
    np.testing.assert_allclose(prob.get_val("angle_of_attack"), alpha, rtol=1e-14)
    assert prob.get_val("dynamic_pressure_angle_of_attack")[-1] < 0.0
    _assert_path_outputs(prob, alpha)


def test_free_control_ascent_ode_has_angle_of_attack_and_path_outputs():
    """guidance=None: AngleOfAttackComp gives alpha = pitch - flight_path_angle (a control)."""
    prob = _ode_problem(Ascent2DODE(num_nodes=4, guidance=None))
    _set_2d(prob)
    pitch = np.deg2rad([88.0, 73.0, 51.0, 36.5])
    prob.set_val("pitch", pitch)
    prob.run_model()
    alpha = pitch - STATE_2D["flight_path_angle"]
    np.testing.assert_allclose(prob.get_val("angle_of_attack", units="deg"),
                               [0.0, 3.0, -4.0, 1.5], atol=1e-12)
    assert isinstance(prob.model.ode._get_subsystem("angle_of_attack"), AngleOfAttackComp)
    _assert_path_outputs(prob, alpha)


def test_vertical_rise_ode_path_outputs():
    """q alpha is 0 (alpha keeps its default 0); on the pad at rest the axial acceleration is
    T/m = 6 792 843.4 N / 473.4 t (seed vehicle, see above) and the heat flux is 0."""
    prob = _ode_problem(VerticalRiseODE(num_nodes=4))
    prob.set_val("latitude", 0.0)
    prob.set_val("radius", EARTH.radius + np.array([0.0, 80.0, 150.0, 260.0]))
    prob.set_val("speed", np.array([0.0, 25.0, 37.0, 51.0]))
    prob.set_val("mass", np.array([473.4e3, 465e3, 460e3, 452e3]))
    prob.run_model()
    np.testing.assert_array_equal(prob.get_val("dynamic_pressure_angle_of_attack"), 0.0)
    assert prob.get_val("axial_acceleration")[0] == pytest.approx(6_792_843.4 / 473.4e3,
                                                                  rel=1e-12)
    assert prob.get_val("free_molecular_heat_flux")[0] == 0.0
    _assert_path_outputs(prob, 0.0)


# ------------------------------------------------------------------------------ Dymos phases
MISSION = seed_ssto()
FLIGHT = guess_flight(MISSION)
ESTIMATES = estimates(MISSION, FLIGHT)
VEHICLE = MISSION.vehicle.stages[0].ode_values()
_NAMES = {"liftoff": "vertical_liftoff", "gravity_turn": "gravity_turn"}


def _phase(kind):
    if kind == "free_control":
        est = ESTIMATES["gravity_turn"]
        return free_control_phase(est, VEHICLE, num_segments=3, order=3), est, STATES_2D
    est = ESTIMATES[kind]
    phase = PHASE_BUILDERS[_NAMES[kind]](est, VEHICLE, num_segments=3, order=3)
    return phase, est, STATES_VERTICAL if kind == "liftoff" else STATES_2D


@pytest.mark.parametrize("kind", ["liftoff", "gravity_turn", "free_control"])
def test_every_phase_timeseries_carries_the_path_outputs(kind):
    phase, est, states = _phase(kind)
    for name, units in PATH_OUTPUTS.items():
        phase.add_timeseries_output(name, units=units)
    if kind != "liftoff":
        phase.add_timeseries_output("angle_of_attack", units="rad",
                                    output_name="alpha_check")
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("phase", phase)
    prob.setup()
    set_phase_guess(phase, est, states)
    for pname, val in est.parameters.items():
        phase.set_parameter_val(pname, val)
    if kind == "free_control":
        phase.set_control_val("pitch", [est.initial["flight_path_angle"] + 0.02,
                                        est.final["flight_path_angle"] - 0.03], units="rad")
    prob.run_model()
    ts = "phase.timeseries."
    values = {name: prob.get_val(ts + name, units=units)[:, 0]
              for name, units in PATH_OUTPUTS.items()}
    assert all(np.all(np.isfinite(v)) for v in values.values())
    assert np.all(values["axial_acceleration"] > 0.0)  # full throttle, drag << thrust
    q = prob.get_val(ts + "dynamic_pressure", units="Pa")[:, 0]
    if kind == "liftoff":
        np.testing.assert_array_equal(values["dynamic_pressure_angle_of_attack"], 0.0)
    else:
        alpha = prob.get_val(ts + "alpha_check", units="rad")[:, 0]
        np.testing.assert_allclose(values["dynamic_pressure_angle_of_attack"], q * alpha,
                                   rtol=1e-13, atol=1e-12)
        if kind == "free_control":
            assert np.ptp(alpha) > 0.04  # the pitch guess is not a gravity turn
