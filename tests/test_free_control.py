"""Free-control plans of the seed SSTO ascent (seed section 9): pitch, then pitch and throttle.

After the vertical rise one 2D phase flies to orbit insertion with pitch (and throttle) as
Dymos controls (``seed_ssto("free_pitch")``, ``seed_ssto("free_pitch_throttle")``). Checked:
IPOPT converges with both transcriptions, the final state meets the target, the kernel
re-integration (``trajectory.verify``, solve_ivp) agrees with the collocation at every phase
end, the mass bookkeeping is exact (full throttle) or matches the quadrature of the mass flow
(free throttle), and the optimal-control orderings: a plan whose admissible pitch histories
contain the guidance laws' cannot need more propellant, and adding throttle cannot need more
either.
"""

import numpy as np
import pytest
from missions import quiet

from launchtraj.constants import EARTH
from launchtraj.mission.presets import seed_ssto
from launchtraj.trajectory.solve import solve

MISSIONS = {plan: seed_ssto(plan) for plan in ("guidance", "free_pitch", "free_pitch_throttle")}
STAGE = MISSIONS["free_pitch"].vehicle.stage("ssto")
MDOT = STAGE.mass_flow_max_kg_s
DRY = STAGE.dry_mass_kg
TARGET = MISSIONS["free_pitch"].target.insertion(EARTH)
THROTTLE_MIN = MISSIONS["free_pitch_throttle"].vehicle.stage("ssto").engine.throttle_min

# The orderings hold for the continuous problems; on finite grids each optimum carries its own
# discretization error. Measured spread of one problem between Radau and Gauss-Lobatto on the
# default grids: guidance 417.96 vs 417.95 t, free pitch 417.73 vs 417.40 t (0.08 %), and the
# guidance plan's flat early-phase valley gives optima 0.06 % apart from different guesses
# (docs/phases.md). A superset result is therefore asserted only to 0.1 %.
ORDERING_RTOL = 1.0e-3


def _load(res):
    return res["propellant"]["ssto"]["load"]


def _ts(res, phase, name):
    return res["prob"].get_val(f"traj.{phase}.timeseries.{name}")[:, 0]


@pytest.fixture(scope="module")
def free_pitch():
    return {tx: quiet(solve, MISSIONS["free_pitch"], transcription=tx)
            for tx in ("radau", "gauss-lobatto")}


@pytest.fixture(scope="module")
def throttle():
    return quiet(solve, MISSIONS["free_pitch_throttle"], transcription="radau")


@pytest.fixture(scope="module")
def guidance_radau():
    return quiet(solve, MISSIONS["guidance"], transcription="radau", verify=False)


@pytest.mark.parametrize("tx", ["radau", "gauss-lobatto"])
def test_free_pitch_converges_to_the_target(free_pitch, tx):
    res = free_pitch[tx]
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert res["mission"] == "ssto_seed_free_pitch"
    assert res["guess"]["kind"] == "propagation"
    fin = res["final"]
    t_f = res["phases"]["ascent"]["t_end"]
    assert fin["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-3)
    assert fin["speed"] == pytest.approx(TARGET["speed"], abs=1e-5)
    assert fin["flight_path_angle"] == pytest.approx(0.0, abs=1e-8)
    assert fin["mass"] == pytest.approx(DRY, abs=1e-3)
    # Full throttle: the burn time is fixed by the propellant mass, all of it burned.
    prop = res["propellant"]["ssto"]
    assert prop["used"] == pytest.approx(MDOT * t_f, rel=1e-9)
    assert prop["load"] == pytest.approx(prop["used"], rel=1e-9)
    pitch = _ts(res, "ascent", "pitch")
    assert pitch[0] == pytest.approx(0.5 * np.pi, abs=1e-12)  # out of the vertical rise
    assert np.all(np.abs(pitch) <= 0.5 * np.pi + 1e-8)
    h_lo = res["phases"]["liftoff"]["design"]["liftoff_altitude"]
    alt = _ts(res, "liftoff", "altitude")[-1]
    assert alt == pytest.approx(h_lo, abs=1e-5) and 150.0 - 1e-6 <= h_lo <= 300.0 + 1e-6


@pytest.mark.parametrize("tx", ["radau", "gauss-lobatto"])
def test_free_pitch_reintegration_matches_collocation(free_pitch, tx):
    ver = free_pitch[tx]["verification"]
    assert set(ver["per_phase"]) == {"liftoff", "ascent"}
    assert ver["final"] == ver["per_phase"]["ascent"]
    assert ver["worst"] == max(max(v.values()) for v in ver["per_phase"].values())
    assert ver["worst"] < 1e-3, ver["per_phase"]


def test_state_continuity_between_liftoff_and_ascent(free_pitch):
    res = free_pitch["radau"]
    for s in ("time", "radius", "speed", "mass"):
        assert _ts(res, "liftoff", s)[-1] == pytest.approx(_ts(res, "ascent", s)[0], rel=1e-9,
                                                           abs=1e-9)
    assert _ts(res, "ascent", "flight_path_angle")[0] == pytest.approx(0.5 * np.pi, abs=1e-12)


def test_free_pitch_needs_no_more_propellant_than_the_guidance_laws(free_pitch, guidance_radau):
    assert guidance_radau["success"]
    m_free = _load(free_pitch["radau"])
    m_guid = _load(guidance_radau)
    assert m_free <= m_guid * (1.0 + ORDERING_RTOL), (m_free, m_guid)
    # Not a different problem: the bilinear tangent law is close to optimal in near vacuum,
    # so the gain is small (measured 0.05 %, 0.2 t).
    assert m_free > 0.99 * m_guid


def test_same_result_keys_for_every_plan(free_pitch, throttle, guidance_radau):
    """The result has the same keys for every plan; each phase's design values are those of
    its kind (the free controls have none: they are the controls' node values)."""
    keys = set(guidance_radau)
    assert set(free_pitch["radau"]) == keys and set(throttle) == keys
    design = {n: set(p["design"]) for n, p in guidance_radau["phases"].items()}
    assert design == {"liftoff": {"liftoff_altitude"},
                      "pitch_over": {"delta_theta_lpo", "duration"},
                      "decay": {"delta_theta_lpo", "duration"}, "gravity_turn": set(),
                      "bilinear_tangent": {"xi", "pitch_initial", "pitch_final",
                                           "delta_theta_btl"}}
    for res in (free_pitch["radau"], throttle):
        assert {n: set(p["design"]) for n, p in res["phases"].items()} == {
            "liftoff": {"liftoff_altitude"}, "ascent": set()}


def test_free_throttle_converges_and_saves_propellant(free_pitch, throttle):
    res = throttle
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert res["verification"]["worst"] < 1e-3, res["verification"]["per_phase"]
    fin = res["final"]
    t_f = res["phases"]["ascent"]["t_end"]
    assert fin["mass"] == pytest.approx(DRY, abs=1e-3)
    assert fin["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-3)
    assert _load(res) <= _load(free_pitch["radau"]) * (1.0 + ORDERING_RTOL)
    thr = _ts(res, "ascent", "throttle")
    lo, hi = float(thr.min()), float(thr.max())
    assert THROTTLE_MIN - 1e-6 <= lo and hi <= 1.0 + 1e-6
    # The optimum throttles down to its floor (a quasi-coast to apogee) and so burns longer
    # than the full-throttle burn time of its own propellant.
    assert lo == pytest.approx(THROTTLE_MIN, abs=1e-4)
    assert t_f > 1.2 * _load(res) / MDOT
    # Mass bookkeeping: m0 - m_f equals the integrated mass flow (trapezoid on the nodes of
    # both phases; the quadrature error of the trapezoid rule on this grid is ~1e-4), and the
    # mass budget's propellant used is m0 - m_f.
    burned = 0.0
    for p in ("liftoff", "ascent"):
        t = _ts(res, p, "time")
        mdot = _ts(res, p, "mass_flow") if p == "ascent" else np.full_like(t, MDOT)
        burned += np.trapezoid(mdot, t)
    m0, m_f = _ts(res, "liftoff", "mass")[0], _ts(res, "ascent", "mass")[-1]
    assert res["propellant"]["ssto"]["used"] == pytest.approx(m0 - m_f, rel=1e-12)
    assert burned == pytest.approx(res["propellant"]["ssto"]["used"], rel=1e-3)
    assert _load(res) == pytest.approx(res["propellant"]["ssto"]["used"], rel=1e-9)
