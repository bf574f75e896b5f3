"""Free-control plans of the seed SSTO ascent (seed section 9): pitch, then pitch and throttle.

After the vertical rise one 2D phase flies to orbit insertion with pitch (and throttle) as
Dymos controls. Checked: IPOPT converges with both transcriptions, the final state meets the
target, ``simulate()`` (solve_ivp) agrees with the collocation at every phase end, the mass
bookkeeping is exact (full throttle) or matches the quadrature of the mass flow (free
throttle), and the optimal-control orderings: a plan whose admissible pitch histories contain
the guidance laws' cannot need more propellant, and adding throttle cannot need more either.
"""

import warnings

import numpy as np
import pytest

from launchtraj import ascent
from launchtraj.constants import EARTH

CASE = ascent.AscentCase()
MDOT = CASE.vehicle["mass_flow_max"] * CASE.vehicle["engine_count"]

# The orderings hold for the continuous problems; on finite grids each optimum carries its own
# discretization error. Measured spread of one problem between Radau and Gauss-Lobatto on the
# default grids: guidance 418.22 vs 417.89 t, free pitch 417.73 vs 417.40 t (0.08 %), and the
# guidance plan's flat early-phase valley gives optima 0.06 % apart from different guesses
# (docs/phases.md). A superset result is therefore asserted only to 0.1 %.
ORDERING_RTOL = 1.0e-3


def _solve(**kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ascent.solve(**kw)


@pytest.fixture(scope="module")
def free_pitch():
    return {tx: _solve(plan="free_pitch", transcription=tx)
            for tx in ("radau", "gauss-lobatto")}


@pytest.fixture(scope="module")
def throttle():
    return _solve(plan="free_pitch_throttle", transcription="radau")


@pytest.fixture(scope="module")
def guidance_radau():
    return _solve(plan="guidance", transcription="radau", simulate=False)


@pytest.mark.parametrize("tx", ["radau", "gauss-lobatto"])
def test_free_pitch_converges_to_the_target(free_pitch, tx):
    res = free_pitch[tx]
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert res["plan"] == "free_pitch" and res["guess"] == "shooting"
    fin = res["final"]
    assert fin["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-3)
    assert fin["speed"] == pytest.approx(CASE.target_speed, abs=1e-5)
    assert fin["flight_path_angle"] == pytest.approx(0.0, abs=1e-8)
    assert fin["mass"] == pytest.approx(CASE.vehicle["dry_mass"], abs=1e-3)
    # Full throttle: the burn time is fixed by the propellant mass.
    assert res["propellant_mass"] == pytest.approx(MDOT * fin["time"], rel=1e-9)
    prob = res["prob"]
    pitch = prob.get_val("traj.ascent.timeseries.pitch")[:, 0]
    assert pitch[0] == pytest.approx(0.5 * np.pi, abs=1e-12)  # out of the vertical rise
    assert np.all(np.abs(pitch) <= 0.5 * np.pi + 1e-8)
    h_lo = res["design"]["liftoff_altitude"]
    alt = prob.get_val("traj.liftoff.timeseries.altitude")[-1, 0]
    assert alt == pytest.approx(h_lo, abs=1e-5) and 150.0 - 1e-6 <= h_lo <= 300.0 + 1e-6


@pytest.mark.parametrize("tx", ["radau", "gauss-lobatto"])
def test_free_pitch_simulate_matches_collocation(free_pitch, tx):
    sim = free_pitch[tx]["simulate"]
    assert set(sim["phase_ends"]) == {"liftoff", "ascent"}
    assert sim["final"] == sim["phase_ends"]["ascent"]
    assert sim["worst"] == max(sim["final_worst"], max(sim["phase_ends"]["liftoff"].values()))
    assert sim["worst"] < 1e-3, sim["phase_ends"]


def test_state_continuity_between_liftoff_and_ascent(free_pitch):
    prob = free_pitch["radau"]["prob"]
    for s in ("time", "radius", "speed", "mass"):
        a = prob.get_val(f"traj.liftoff.timeseries.{s}")[-1, 0]
        b = prob.get_val(f"traj.ascent.timeseries.{s}")[0, 0]
        assert a == pytest.approx(b, rel=1e-9, abs=1e-9)
    gamma0 = prob.get_val("traj.ascent.timeseries.flight_path_angle")[0, 0]
    assert gamma0 == pytest.approx(0.5 * np.pi, abs=1e-12)


def test_free_pitch_needs_no_more_propellant_than_the_guidance_laws(free_pitch, guidance_radau):
    assert guidance_radau["success"]
    m_free = free_pitch["radau"]["propellant_mass"]
    m_guid = guidance_radau["propellant_mass"]
    assert m_free <= m_guid * (1.0 + ORDERING_RTOL), (m_free, m_guid)
    # Not a different problem: the bilinear tangent law is close to optimal in near vacuum,
    # so the gain is small (measured 0.05 %, 0.2 t).
    assert m_free > 0.99 * m_guid


def test_same_result_keys_for_every_plan(free_pitch, throttle, guidance_radau):
    keys = set(guidance_radau)
    assert set(free_pitch["radau"]) == keys and set(throttle) == keys
    assert set(guidance_radau["design"]) == set(ascent.DESIGN_KEYS)
    assert set(throttle["design"]) == set(ascent.DESIGN_KEYS)
    assert np.isnan(guidance_radau["design"]["ascent_duration"])
    assert np.isnan(throttle["design"]["xi"])


def test_free_throttle_converges_and_saves_propellant(free_pitch, throttle):
    res = throttle
    assert res["success"] and res["converged"], res["ipopt_message"]
    assert res["simulate"]["worst"] < 1e-3, res["simulate"]["phase_ends"]
    fin = res["final"]
    assert fin["mass"] == pytest.approx(CASE.vehicle["dry_mass"], abs=1e-3)
    assert fin["radius"] == pytest.approx(EARTH.radius + 200e3, abs=1e-3)
    assert res["propellant_mass"] <= free_pitch["radau"]["propellant_mass"] * (
        1.0 + ORDERING_RTOL)
    lo, hi = res["throttle_range"]
    assert CASE.throttle_min - 1e-6 <= lo and hi <= 1.0 + 1e-6
    # The optimum throttles down to its floor (a quasi-coast to apogee) and so burns longer
    # than the full-throttle burn time of its own propellant.
    assert lo == pytest.approx(CASE.throttle_min, abs=1e-4)
    assert fin["time"] > 1.2 * res["propellant_mass"] / MDOT
    # Mass bookkeeping: m0 - m_f equals the integrated mass flow (trapezoid on the nodes of
    # both phases; the quadrature error of the trapezoid rule on this grid is ~1e-4).
    prob = res["prob"]
    burned = 0.0
    for p in ("liftoff", "ascent"):
        t = prob.get_val(f"traj.{p}.timeseries.time")[:, 0]
        mdot = (prob.get_val(f"traj.{p}.timeseries.mass_flow")[:, 0] if p == "ascent"
                else np.full_like(t, MDOT))
        burned += np.trapezoid(mdot, t)
    assert burned == pytest.approx(res["propellant_mass"], rel=1e-3)
