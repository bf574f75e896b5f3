"""MassBudgetComp (trajectory.mass_budget): complex-step partials on a 3-phase, 2-stage plan
with a separation and a fairing jettison, and every output against a hand computation."""

import numpy as np
import openmdao.api as om
import pytest
from partials import PartialsCase, assert_partials, seeded

from launchtraj.trajectory.mass_budget import MassBudgetComp

RNG = np.random.default_rng(20261214)

PHASES = ["boost", "sustain", "upper"]
BURNS = {"a": ["boost", "sustain"], "b": ["upper"]}
# One drop after phase 1 ('sustain'): stage 'a' separates and the fairing is jettisoned.
ONE_DROP = {"phases": PHASES, "burns": BURNS, "drops": [(1, ("a",), True, ())], "fairing": True}
# The fairing after phase 0, the stage after phase 1.
TWO_DROPS = {"phases": PHASES, "burns": BURNS,
             "drops": [(0, (), True, ()), (1, ("a",), False, ())], "fairing": True}


def _physical_inputs(rng) -> dict:
    """A two-stage vehicle of a few hundred tonnes at lift-off, masses falling along the flight
    and a few tonnes leaving at the separation (seeded, not round: every partial is seen)."""
    m0 = seeded(rng, 2.8e5, 3.0e5, 1)
    mf0 = seeded(rng, 1.8e5, 2.0e5, 1)
    mf1 = seeded(rng, 0.9e5, 1.0e5, 1)
    return {
        "initial_mass:boost": m0, "final_mass:boost": mf0,
        "initial_mass:sustain": mf0 - seeded(rng, 0.0, 2.0e3, 1),
        "final_mass:sustain": mf1,
        "initial_mass:upper": mf1 - seeded(rng, 2.0e4, 2.5e4, 1),
        "final_mass:upper": seeded(rng, 9.0e3, 1.1e4, 1),
        "a:dry_mass": seeded(rng, 1.8e4, 2.2e4, 1),
        "a:propellant_mass": seeded(rng, 1.9e5, 2.1e5, 1),
        "b:dry_mass": seeded(rng, 3.5e3, 4.5e3, 1),
        "b:propellant_mass": seeded(rng, 5.5e4, 6.5e4, 1),
        "payload_mass": seeded(rng, 4.0e3, 6.0e3, 1),
        "fairing_mass": seeded(rng, 1.0e3, 2.0e3, 1),
    }


PARTIALS_CASES = [
    PartialsCase(MassBudgetComp, _physical_inputs(RNG), ONE_DROP, "stage-and-fairing"),
    PartialsCase(MassBudgetComp, _physical_inputs(RNG), TWO_DROPS, "fairing-then-stage"),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _run(options, inputs) -> om.Problem:
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("budget", MassBudgetComp(**options), promotes=["*"])
    prob.setup()
    for name, val in inputs.items():
        prob.set_val(name, val, units="kg")
    prob.run_model()
    return prob


# Hand-made figures [kg]: payload 5 t, fairing 1.5 t; stage a 20 t dry + 200 t propellant,
# stage b 4 t dry + 60 t.  GLOW = 5 000 + 1 500 + 220 000 + 64 000 = 290 500.
# boost 290 510 -> 190 510 (100 000 burned), sustain 190 510 -> 91 510 (99 000 burned):
# stage a uses 199 000 and separates with 1 000 unburned; upper 69 000 -> 9 100 (59 900).
HAND = {"initial_mass:boost": 290_510.0, "final_mass:boost": 190_510.0,
        "initial_mass:sustain": 190_510.0, "final_mass:sustain": 91_510.0,
        "initial_mass:upper": 69_000.0, "final_mass:upper": 9_100.0,
        "a:dry_mass": 20_000.0, "a:propellant_mass": 200_000.0,
        "b:dry_mass": 4_000.0, "b:propellant_mass": 60_000.0,
        "payload_mass": 5_000.0, "fairing_mass": 1_500.0}


def test_outputs_against_a_hand_computation():
    prob = _run(ONE_DROP, HAND)
    expected = {
        "gross_liftoff_mass": 290_500.0,
        "liftoff_mass_error": 10.0,  # 290 510 - 290 500
        "total_propellant_mass": 260_000.0,
        "delivered_payload_mass": 5_000.0,
        "a:propellant_used": 199_000.0,
        "a:propellant_margin": 1_000.0,
        "b:propellant_used": 59_900.0,
        "b:propellant_margin": 100.0,
        # leaving after 'sustain': 20 000 dry + 1 000 unburned + 1 500 fairing = 22 500, so the
        # upper stage should start at 91 510 - 22 500 = 69 010; it starts 10 kg lighter
        "drop_error:1": -10.0,
    }
    for name, value in expected.items():
        assert prob.get_val(name, units="kg")[0] == pytest.approx(value, abs=1e-9), name


def test_outputs_with_the_fairing_dropped_first():
    inputs = dict(HAND)
    inputs["initial_mass:sustain"] = 190_510.0 - 1_500.0  # the fairing leaves after boost
    prob = _run(TWO_DROPS, inputs)
    assert prob.get_val("drop_error:0")[0] == pytest.approx(0.0, abs=1e-9)
    # stage a: 100 000 + (189 010 - 91 510 = 97 500) burned, 2 500 unburned, dropped with its
    # 20 t: the upper stage should start at 91 510 - 22 500 = 69 010 (it starts at 69 000)
    assert prob.get_val("a:propellant_used")[0] == pytest.approx(197_500.0, abs=1e-9)
    assert prob.get_val("a:propellant_margin")[0] == pytest.approx(2_500.0, abs=1e-9)
    assert prob.get_val("drop_error:1")[0] == pytest.approx(69_000.0 - 69_010.0, abs=1e-9)
    assert prob.get_val("gross_liftoff_mass")[0] == pytest.approx(290_500.0, abs=1e-9)


def test_consistent_masses_close_every_error():
    """Masses flown as the budget says: every error is zero."""
    # boost 290 500 -> 190 500, sustain 190 500 -> 91 500: 199 000 burned, 1 000 unburned;
    # 91 500 - (20 000 + 1 000 + 1 500) = 69 000 at the upper stage's start
    inputs = dict(HAND, **{"initial_mass:boost": 290_500.0, "final_mass:boost": 190_500.0,
                           "initial_mass:sustain": 190_500.0, "final_mass:sustain": 91_500.0})
    prob = _run(ONE_DROP, inputs)
    for name in ("liftoff_mass_error", "drop_error:1"):
        assert prob.get_val(name)[0] == pytest.approx(0.0, abs=1e-9), name


def test_without_fairing_or_drops():
    """A single stage: no fairing input, no drop outputs, GLOW = payload + dry + load."""
    prob = _run({"phases": ["ascent"], "burns": {"s": ["ascent"]}},
                {"initial_mass:ascent": 452_957.0, "final_mass:ascent": 35_000.0,
                 "s:dry_mass": 35_000.0, "s:propellant_mass": 417_957.0, "payload_mass": 0.0})
    assert prob.get_val("gross_liftoff_mass")[0] == pytest.approx(452_957.0, abs=1e-9)
    assert prob.get_val("s:propellant_margin")[0] == pytest.approx(0.0, abs=1e-9)
    outputs = {meta["prom_name"] for _, meta in prob.model.list_outputs(out_stream=None,
                                                                        prom_name=True)}
    assert not any(n.startswith("drop_error") for n in outputs)
    inputs = {meta["prom_name"] for _, meta in prob.model.list_inputs(out_stream=None,
                                                                      prom_name=True)}
    assert "fairing_mass" not in inputs


# An impulsive circularization by stage b after the ascent: the rocket equation at its Isp.
CIRCULARIZE = dict(ONE_DROP, circularization_delta_v=58.6, circularization_stage="b")


def test_partials_with_an_impulsive_circularization():
    inputs = dict(_physical_inputs(RNG), **{"b:isp": seeded(RNG, 330.0, 350.0, 1)})
    assert_partials(PartialsCase(MassBudgetComp, inputs, CIRCULARIZE, "circularize"))


def test_circularization_propellant_is_the_rocket_equation():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("budget", MassBudgetComp(**CIRCULARIZE), promotes=["*"])
    prob.setup()
    for name, val in HAND.items():
        prob.set_val(name, val, units="kg")
    prob.set_val("b:isp", 340.0, units="s")
    prob.run_model()
    # m_f (1 - exp(-dv / (g0 Isp))) with m_f = 9 100 kg, dv = 58.6 m/s, Isp = 340 s:
    # exp(-58.6 / 3334.261) = 0.982576..., so 9 100 x 0.017424 = 158.56 kg
    burn = 9_100.0 * (1.0 - np.exp(-58.6 / (9.80665 * 340.0)))
    assert prob.get_val("circularization_propellant")[0] == pytest.approx(burn, rel=1e-12)
    assert 158.0 < burn < 159.0
    # stage b burned 59 900 kg in the ascent and the circularization on top
    assert prob.get_val("b:propellant_used")[0] == pytest.approx(59_900.0 + burn, rel=1e-12)
    assert prob.get_val("b:propellant_margin")[0] == pytest.approx(100.0 - burn, rel=1e-12)
