"""Propulsion: partials, the seed's table-4 vehicle by hand, mass conservation, engine count."""

import numpy as np
import openmdao.api as om
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.propulsion.mass_flow import MassFlowComp
from launchtraj.components.propulsion.thrust import ThrustComp
from launchtraj.constants import G0
from launchtraj.physics import propulsion

RNG = np.random.default_rng(20261215)
NN = 6
THROTTLE = RNG.uniform(0.5, 1.0, NN)
PRESSURE = np.array([101325.0, 54048.0, 12111.0, 1197.0, 22.0, 0.0])  # 0 to ~50 km and vacuum

# Seed table 4 (SSTO of section 7.1): mu = 1990 kg/s, Isp = 400 s, A_e = 10 m^2.
SEED = {"isp": 400.0, "mass_flow_max": 1990.0, "nozzle_exit_area": 10.0}

PARTIALS_CASES = [
    PartialsCase(ThrustComp, {"throttle": THROTTLE, "pressure": PRESSURE, "isp": 311.0,
                              "mass_flow_max": 273.6, "nozzle_exit_area": 0.91,
                              "engine_count": 9.0}, {"num_nodes": NN}, "nine_engines"),
    PartialsCase(ThrustComp, {"throttle": THROTTLE, "pressure": PRESSURE[::-1],
                              "engine_count": 1.0, **SEED}, {"num_nodes": NN}, "seed_vehicle"),
    PartialsCase(MassFlowComp, {"throttle": THROTTLE, "mass_flow_max": 273.6,
                                "engine_count": 3.0}, {"num_nodes": NN}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _run(comp_cls, nn, **values):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", comp_cls(num_nodes=nn), promotes=["*"])
    prob.setup()
    for name, val in values.items():
        prob.set_val(name, val)
    prob.run_model()
    return prob


def test_seed_vehicle_hand_computed():
    """T_vac = 9.80665 * 400 * 1990 = 7 806 093.4 N; at sea level minus 10 * 101325 Pa."""
    prob = _run(ThrustComp, 2, throttle=[1.0, 1.0], pressure=[101325.0, 0.0], **SEED)
    np.testing.assert_allclose(prob.get_val("thrust_vacuum"), [7806093.4, 7806093.4], rtol=1e-12)
    np.testing.assert_allclose(prob.get_val("thrust"), [6792843.4, 7806093.4], rtol=1e-12)
    # The seed rounds g0 to 9.8 m/s^2: 7 800 800 N, 0.068 % below.
    assert 7806093.4 / (9.8 * 400 * 1990) - 1.0 == pytest.approx(6.786e-4, abs=1e-6)
    # Effective sea-level Isp: 400 - A_e p / (g0 mdot) = 348.079 s.
    isp_sl = prob.get_val("thrust")[0] / (G0 * 1990.0)
    assert isp_sl == pytest.approx(348.0790, abs=1e-4)


def test_half_throttle_seed_vehicle():
    prob = _run(ThrustComp, 1, throttle=0.5, pressure=101325.0, **SEED)
    assert prob.get_val("thrust")[0] == pytest.approx(0.5 * 7806093.4 - 1013250.0, rel=1e-12)
    assert prob.get_val("thrust_vacuum")[0] == pytest.approx(0.5 * 7806093.4, rel=1e-12)


def test_mass_conservation_over_a_burn():
    """Trapezoidal integral of mass_rate (exact for a linear throttle ramp) = -int tau mdot dt."""
    t = np.linspace(0.0, 150.0, 31)
    tau = 1.0 - 0.5 * t / 150.0  # ramp from full to half throttle
    prob = _run(MassFlowComp, t.size, throttle=tau, mass_flow_max=1990.0, engine_count=2.0)
    dm = np.trapezoid(prob.get_val("mass_rate"), t)
    assert dm == pytest.approx(-2.0 * 1990.0 * 0.75 * 150.0, rel=1e-13)
    np.testing.assert_array_equal(prob.get_val("mass_rate"), -prob.get_val("mass_flow"))
    # constant throttle
    prob = _run(MassFlowComp, t.size, throttle=np.full(t.size, 0.7), mass_flow_max=1990.0)
    assert np.trapezoid(prob.get_val("mass_rate"), t) == pytest.approx(-0.7 * 1990 * 150.0,
                                                                      rel=1e-13)


def test_mass_rate_tagged_as_mass_state_rate():
    prob = _run(MassFlowComp, 2, throttle=[0.6, 0.9])
    meta = prob.model.c.get_io_metadata(iotypes="output", metadata_keys=["tags"])
    assert "dymos.state_rate_source:mass" in meta["mass_rate"]["tags"]
    assert not any(t.startswith("dymos.state_rate") for t in meta["mass_flow"]["tags"])


def test_n_engines_is_n_times_one_engine():
    common = {"throttle": THROTTLE, "pressure": PRESSURE, "isp": 282.0, "mass_flow_max": 298.0,
              "nozzle_exit_area": 0.66}
    one = _run(ThrustComp, NN, engine_count=1.0, **common)
    nine = _run(ThrustComp, NN, engine_count=9.0, **common)
    for name in ("thrust", "thrust_vacuum"):
        np.testing.assert_allclose(nine.get_val(name), 9.0 * one.get_val(name), rtol=1e-14)
    flow1 = _run(MassFlowComp, NN, throttle=THROTTLE, mass_flow_max=298.0, engine_count=1.0)
    flow9 = _run(MassFlowComp, NN, throttle=THROTTLE, mass_flow_max=298.0, engine_count=9.0)
    np.testing.assert_allclose(flow9.get_val("mass_flow"), 9.0 * flow1.get_val("mass_flow"),
                               rtol=1e-14)


def test_sea_level_thrust_check():
    assert propulsion.sea_level_thrust_positive(**SEED)
    assert propulsion.sea_level_thrust_positive(**SEED, engine_count=3.0, throttle=0.5)
    # RL10B-2-like vacuum engine: 110 kN, Isp 465.5 s, 2.15 m exit diameter. At sea level the
    # back-pressure term A_e p = 368 kN exceeds the vacuum thrust: negative, not clipped.
    rl10 = {"isp": 465.5, "mass_flow_max": 110e3 / (G0 * 465.5),
            "nozzle_exit_area": np.pi * 2.15**2 / 4.0}
    assert not propulsion.sea_level_thrust_positive(**rl10)
    assert propulsion.sea_level_thrust_positive(**rl10, pressure=20.0)
    out, _ = propulsion.thrust({"throttle": np.array([1.0]), "engine_count": np.array([1.0]),
                                "pressure": np.array([101325.0]),
                                **{k: np.array([v]) for k, v in rl10.items()}}, False)
    assert out["thrust"][0] == pytest.approx(110e3 - 3.6305e5 * 1.01325, rel=1e-4)
    assert out["thrust"][0] < 0.0
