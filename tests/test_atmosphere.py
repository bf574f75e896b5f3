"""Atmosphere: partials, US76 comparison, smoothness at layer bases, monotonicity, exponential
models against their closed form and the standard atmosphere."""

from pathlib import Path

import numpy as np
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.atmosphere.exponential import ExponentialAtmosphereComp
from launchtraj.components.atmosphere.mach import MachNumberComp
from launchtraj.components.atmosphere.standard import StandardAtmosphereComp
from launchtraj.constants import EARTH
from launchtraj.physics import atmosphere
from launchtraj.physics.atmosphere_table import SEED_TABLE_2

RNG = np.random.default_rng(19761962)
US76 = Path(__file__).parent / "data" / "us76_geometric_0_86km.csv"
QUANTITIES = ("temperature", "pressure", "density", "speed_of_sound")
LAYER_BASES = SEED_TABLE_2[:, 0] * 1e3


def _alt_km(values):
    return (np.asarray(values) + RNG.uniform(-0.4, 0.4, len(values))) * 1e3


LOW = _alt_km([-6.0, -1.0, 5.0, 15.0, 30.0])
MIDDLE = _alt_km([45.0, 60.0, 72.0, 85.0])
HIGH = _alt_km([120.0, 300.0, 650.0, 750.0, 1000.0])
SPEED = RNG.uniform(80.0, 1200.0, 6)
SOUND = RNG.uniform(280.0, 345.0, 6)

PARTIALS_CASES = [
    PartialsCase(StandardAtmosphereComp, {"altitude": LOW}, {"num_nodes": LOW.size}, "low"),
    PartialsCase(StandardAtmosphereComp, {"altitude": MIDDLE},
                 {"num_nodes": MIDDLE.size, "gamma": 1.4}, "middle_gamma1.4"),
    PartialsCase(StandardAtmosphereComp, {"altitude": HIGH}, {"num_nodes": HIGH.size}, "high"),
    PartialsCase(ExponentialAtmosphereComp, {"altitude": LOW}, {"num_nodes": LOW.size,
                                                                  "model": "a"}, "a"),
    PartialsCase(ExponentialAtmosphereComp, {"altitude": MIDDLE}, {"num_nodes": MIDDLE.size},
                 "b"),
    PartialsCase(ExponentialAtmosphereComp, {"altitude": LOW},
                 {"num_nodes": LOW.size, "model": None, "rho_ref": 1.3, "h_scale": 7.5e3,
                  "p_ref": 1.0e5}, "custom"),
    PartialsCase(MachNumberComp, {"speed": SPEED, "speed_of_sound": SOUND},
                 {"num_nodes": SPEED.size}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _us76():
    d = np.loadtxt(US76, delimiter=",", skiprows=3)
    return d[:, 0] * 1e3, dict(zip(QUANTITIES, d[:, 1:5].T))


def _smooth(h, gamma=atmosphere.GAMMA_SEED):
    out, jac = atmosphere.standard_atmosphere({"altitude": np.asarray(h, float)}, True,
                                              gamma=gamma)
    return out, {q: jac[q, "altitude"] for q in QUANTITIES}


# Max relative error against US76 at every row of the table (-2..86 km), measured:
# T 0.018 %, p 0.115 %, rho 0.106 %, speed of sound (gamma 1.4) 0.0155 %.
US76_BOUNDS = {"temperature": 2.0e-4, "pressure": 1.2e-3, "density": 1.1e-3,
               "speed_of_sound": 1.6e-4}


@pytest.mark.parametrize("quantity", QUANTITIES)
def test_against_us76(quantity):
    h, ref = _us76()
    out, _ = _smooth(h, gamma=1.4)
    err = np.max(np.abs(out[quantity] / ref[quantity] - 1.0))
    assert err < US76_BOUNDS[quantity]


def test_speed_of_sound_default_gamma_offset():
    """The seed's gamma = 1.405 puts the speed of sound sqrt(1.405/1.4) - 1 = +0.178 % high."""
    h, ref = _us76()
    out, _ = _smooth(h)
    rel = out["speed_of_sound"] / ref["speed_of_sound"] - 1.0
    offset = np.sqrt(1.405 / 1.4) - 1.0
    assert np.max(np.abs(rel - offset)) < 1.6e-4
    assert np.min(rel) > 0.0016


def test_g0_choice_closer_to_us76():
    """g0 = 9.80665 (US76) beats the seed planet's GM/r_e^2 = 9.798 by a factor of ten."""
    h, ref = _us76()
    err = {}
    for name, g0 in (("us76", 9.80665), ("planet", EARTH.surface_gravity)):
        ex = atmosphere.layered_standard_atmosphere(h, g0=g0)
        err[name] = np.max(np.abs(ex["density"] / ref["density"] - 1.0))
    assert err["us76"] < 1.1e-3
    assert err["planet"] > 1.0e-2


def test_layered_model_hits_table_nodes():
    """At each layer base the exact model returns T_i (eq 6.13) and rho = p/(R_i T_i)."""
    ex = atmosphere.layered_standard_atmosphere(LAYER_BASES)
    np.testing.assert_allclose(ex["temperature"], SEED_TABLE_2[:, 1], rtol=1e-14)
    np.testing.assert_allclose(ex["gas_constant"], SEED_TABLE_2[:, 2], rtol=1e-14)
    np.testing.assert_allclose(ex["density"] * SEED_TABLE_2[:, 2] * SEED_TABLE_2[:, 1],
                               ex["pressure"], rtol=1e-14)
    assert ex["pressure"][0] == pytest.approx(101325.0, rel=1e-15)
    # Node-to-node lapse rates stay within 2.5 % of the printed ones below 86 km.
    h, t, _, a = SEED_TABLE_2[:8].T
    slope = np.diff(t) / np.diff(h)
    np.testing.assert_allclose(slope, a[:-1], rtol=0.025, atol=1e-12)


def test_layered_pressure_is_hydrostatic():
    """dp/dh = -rho g with g = g0 (1 - 2h/r_e) and the layer's R (finite difference)."""
    h = np.array([3e3, 15e3, 25e3, 40e3, 49e3, 60e3, 80e3, 95e3, 140e3, 350e3, 550e3, 650e3])
    dh = 1.0
    lo = atmosphere.layered_standard_atmosphere(h - dh)
    hi = atmosphere.layered_standard_atmosphere(h + dh)
    mid = atmosphere.layered_standard_atmosphere(h)
    idx = np.searchsorted(LAYER_BASES, h, side="right") - 1
    r_layer = SEED_TABLE_2[idx, 2]
    g = 9.80665 * (1.0 - 2.0 * h / EARTH.radius)
    dpdh = (hi["pressure"] - lo["pressure"]) / (2 * dh)
    expected = -mid["pressure"] / (r_layer * mid["temperature"]) * g
    np.testing.assert_allclose(dpdh, expected, rtol=1e-7)


# Fit vs exact layered model, max relative error on -5..710 km, measured:
# T 1.24e-4, p 2.0e-5, rho 8.4e-5, speed of sound 5.7e-5 (largest next to the kinks at bases).
FIT_BOUNDS = {"temperature": 1.4e-4, "pressure": 2.5e-5, "density": 1.0e-4,
              "speed_of_sound": 7.0e-5}


def test_fit_matches_layered_model():
    h = np.linspace(-5e3, 710e3, 143_001) + 7.3  # off the fit grid
    ex = atmosphere.layered_standard_atmosphere(h)
    out, _ = _smooth(h)
    for q in QUANTITIES:
        assert np.max(np.abs(out[q] / ex[q] - 1.0)) < FIT_BOUNDS[q], q


@pytest.mark.parametrize("h_b", list(LAYER_BASES[1:]) + [0.0, 710e3],
                         ids=lambda v: f"{v / 1e3:g}km")
def test_continuous_and_c1_at_layer_bases(h_b):
    """Values and slopes 1 mm either side agree; the raw layered model is only C0 here."""
    eps = 1e-3
    lo, dlo = _smooth([h_b - eps])
    hi, dhi = _smooth([h_b + eps])
    for q in QUANTITIES:
        assert hi[q][0] == pytest.approx(lo[q][0], rel=1e-6), q
        # one-sided difference quotients agree with each other and with the analytic slope
        mid, dmid = _smooth([h_b])
        left = (mid[q][0] - lo[q][0]) / eps
        right = (hi[q][0] - mid[q][0]) / eps
        # slope scale of the neighbourhood (a kink would change the slope by about this much)
        _, dnear = _smooth(np.linspace(h_b - 200.0, h_b + 200.0, 41))
        scale = np.max(np.abs(dnear[q]))
        assert abs(dhi[q][0] - dlo[q][0]) <= 1e-3 * scale, q
        assert abs(left - right) <= 1e-3 * scale, q
        assert abs(left - dmid[q][0]) <= 1e-3 * scale, q


def test_positive_and_strictly_decreasing():
    h = np.linspace(-5e3, 1000e3, 500_001)
    out, d = _smooth(h)
    for q in ("pressure", "density"):
        assert np.all(out[q] > 0.0)
        assert np.all(d[q] < 0.0)
        assert np.all(np.diff(out[q]) < 0.0)
    assert np.all(out["temperature"] > 180.0)
    assert np.all(out["speed_of_sound"] > 0.0)


def test_behaviour_outside_the_fit():
    """Above 710 km and below -5 km: exponential continuation, temperature held."""
    lo, hi = atmosphere.FIT_RANGE
    for edge, far in ((hi, 1500e3), (lo, -8e3)):
        e_out, e_d = _smooth([edge])
        f_out, f_d = _smooth([far])
        for q in ("pressure", "density"):
            slope = e_d[q][0] / e_out[q][0]
            assert f_out[q][0] == pytest.approx(e_out[q][0] * np.exp(slope * (far - edge)),
                                                rel=1e-10)
        for q in ("temperature", "speed_of_sound"):
            assert f_out[q][0] == e_out[q][0]
            assert f_d[q][0] == 0.0
    top, _ = _smooth([hi])
    assert top["temperature"][0] == pytest.approx(SEED_TABLE_2[-1, 1], rel=1e-12)


@pytest.mark.parametrize("model", ["a", "b"])
def test_exponential_closed_form(model):
    rho_ref, h_scale = (atmosphere.EXPONENTIAL_MODELS[model][k] for k in ("rho_ref", "h_scale"))
    h = RNG.uniform(-2e3, 120e3, 20)
    out, jac = atmosphere.exponential_atmosphere({"altitude": h}, True, rho_ref, h_scale)
    np.testing.assert_allclose(out["density"], rho_ref * np.exp(-h / h_scale), rtol=1e-14)
    np.testing.assert_allclose(out["pressure"], 101325.0 * np.exp(-h / h_scale), rtol=1e-14)
    np.testing.assert_allclose(jac["density", "altitude"], -out["density"] / h_scale, rtol=1e-14)
    # one scale height divides density by e
    one, _ = atmosphere.exponential_atmosphere({"altitude": np.array([h_scale])}, False,
                                               rho_ref, h_scale)
    assert one["density"][0] == pytest.approx(rho_ref / np.e, rel=1e-14)


def test_exponential_component_options():
    import openmdao.api as om
    h = np.array([0.0, 8.4e3, 20e3])
    res = {}
    for label, opts in (("b", {}), ("a", {"model": "a"}),
                        ("custom", {"model": None, "rho_ref": 1.1, "h_scale": 9e3}),
                        ("override", {"model": "a", "h_scale": 9e3})):
        prob = om.Problem(reports=False)
        prob.model.add_subsystem("atm", ExponentialAtmosphereComp(num_nodes=3, **opts),
                                 promotes=["*"])
        prob.setup()
        prob.set_val("altitude", h)
        prob.run_model()
        res[label] = prob.get_val("density")
    np.testing.assert_allclose(res["b"], 1.225 * np.exp(-h / 8.4e3), rtol=1e-14)
    np.testing.assert_allclose(res["a"], 1.725 * np.exp(-h / 6.7e3), rtol=1e-14)
    np.testing.assert_allclose(res["custom"], 1.1 * np.exp(-h / 9e3), rtol=1e-14)
    np.testing.assert_allclose(res["override"], 1.725 * np.exp(-h / 9e3), rtol=1e-14)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("atm", ExponentialAtmosphereComp(model=None, rho_ref=1.0))
    prob.setup()
    with pytest.raises(ValueError, match="h_scale"):
        prob.run_model()


def test_exponential_models_against_standard():
    """Seed fig. 4/5: model b fits the standard atmosphere better where the density is high."""
    h = np.linspace(0.0, 10e3, 101)
    std, _ = _smooth(h)
    err = {}
    for m, par in atmosphere.EXPONENTIAL_MODELS.items():
        out, _ = atmosphere.exponential_atmosphere({"altitude": h}, False, **par)
        err[m] = np.abs(out["density"] - std["density"])
    # at sea level b is the standard density (1.2252 kg/m^3), a is 41 % high
    assert err["b"][0] / std["density"][0] < 1e-3
    assert err["a"][0] / std["density"][0] > 0.40
    # absolute density error over 0-10 km (measured max 0.061 for b, 0.50 for a)
    assert np.max(err["b"]) < 0.065
    assert np.max(err["a"]) > 0.45
    assert np.mean(err["b"]) < 0.5 * np.mean(err["a"])


def test_mach_number_sea_level():
    h, ref = _us76()
    out, _ = _smooth(h[1:2], gamma=1.4)
    m, _ = atmosphere.mach_number({"speed": ref["speed_of_sound"][1:2],
                                   "speed_of_sound": out["speed_of_sound"]}, False)
    assert m["mach"][0] == pytest.approx(1.0, rel=2e-4)
