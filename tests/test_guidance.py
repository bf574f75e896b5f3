"""Guidance laws: partials, bilinear tangent end points and monotonicity, pitch continuity."""

import numpy as np
import openmdao.api as om
import pytest
from partials import PartialsCase, assert_partials

from launchtraj.components.guidance.bilinear_tangent import BilinearTangentGuidanceComp
from launchtraj.components.guidance.bilinear_tangent_initial_pitch import (
    BilinearTangentInitialPitchComp,
)
from launchtraj.components.guidance.exponential_decay import ExponentialDecayGuidanceComp
from launchtraj.components.guidance.gravity_turn import GravityTurnGuidanceComp
from launchtraj.components.guidance.linear_pitch_over import LinearPitchOverGuidanceComp
from launchtraj.components.guidance.vertical_liftoff import VerticalLiftoffGuidanceComp
from launchtraj.physics import guidance

RNG = np.random.default_rng(20260611)
NN = 6
DT = 17.3
# includes both ends of the phase, t = 0 and t = t_duration
T_PHASE = np.concatenate([[0.0], np.sort(RNG.uniform(0.5, DT - 0.5, NN - 2)), [DT]])
FPA = np.deg2rad(RNG.uniform(40.0, 88.0, NN))
DTH = np.deg2rad(3.7)

BTL_DT = 312.0
BTL_T = np.concatenate([[0.0], np.sort(RNG.uniform(5.0, BTL_DT - 5.0, NN - 2)), [BTL_DT]])
BTL_FPA = np.deg2rad(RNG.uniform(0.0, 25.0, NN))


def _timed(extra):
    return {"t_phase": T_PHASE, "t_duration": DT, "flight_path_angle": FPA, **extra}


def _btl(xi, th0, thf):
    return {"t_phase": BTL_T, "t_duration": BTL_DT, "xi": xi, "pitch_initial": th0,
            "pitch_final": thf, "flight_path_angle": BTL_FPA}


PARTIALS_CASES = [
    PartialsCase(VerticalLiftoffGuidanceComp, {"flight_path_angle": FPA}, {"num_nodes": NN}),
    PartialsCase(LinearPitchOverGuidanceComp, _timed({"delta_theta_lpo": DTH}),
                 {"num_nodes": NN}),
    PartialsCase(ExponentialDecayGuidanceComp, _timed({"delta_theta_lpo": DTH}),
                 {"num_nodes": NN}, "normalized"),
    PartialsCase(ExponentialDecayGuidanceComp, _timed({"delta_theta_lpo": DTH}),
                 {"num_nodes": NN, "normalized": False}, "seed"),
    PartialsCase(ExponentialDecayGuidanceComp, _timed({"delta_theta_lpo": DTH}),
                 {"num_nodes": NN, "decay_rate": 4.5}, "rate4.5"),
    PartialsCase(GravityTurnGuidanceComp, {"flight_path_angle": FPA}, {"num_nodes": NN}),
    PartialsCase(BilinearTangentGuidanceComp, _btl(0.37, 0.71, 0.08), {"num_nodes": NN},
                 "xi0.37"),
    PartialsCase(BilinearTangentGuidanceComp, _btl(-0.83, 0.45, -0.12), {"num_nodes": NN},
                 "xi-0.83"),
    PartialsCase(BilinearTangentGuidanceComp, _btl(1.0, 1.2, 0.3),
                 {"num_nodes": NN, "amplitude_base": 20.0}, "xi1-a20"),
    PartialsCase(BilinearTangentInitialPitchComp,
                 {"pitch_gravity_turn_end": RNG.uniform(0.3, 0.7, 3),
                  "delta_theta_btl": RNG.uniform(-0.2, 0.2, 3)}, {"num_nodes": 3}),
]


@pytest.mark.parametrize("case", PARTIALS_CASES, ids=lambda c: c.id)
def test_partials(case):
    assert_partials(case)


def _a(x):
    return np.atleast_1d(np.asarray(x, dtype=float))


def _btl_pitch(tau, xi, th0, thf, base=100.0):
    out, _ = guidance.bilinear_tangent(
        {"t_phase": tau * 250.0, "t_duration": _a(250.0), "xi": _a(xi), "pitch_initial": _a(th0),
         "pitch_final": _a(thf), "flight_path_angle": 0.0 * tau}, False, base)
    return out["pitch"]


@pytest.mark.parametrize("th0, thf", [(np.deg2rad(40.0), np.deg2rad(2.0)),
                                      (np.deg2rad(-30.0), np.deg2rad(85.0)),
                                      (np.deg2rad(89.0), np.deg2rad(-89.0))])
def test_bilinear_tangent_end_points(th0, thf):
    """Seed 6.1.5: the law starts at theta_btl0 and ends at theta_btl_f for any xi in [-1, 1]."""
    for xi in np.linspace(-1.0, 1.0, 21):
        ends = _btl_pitch(np.array([0.0, 1.0]), xi, th0, thf)
        np.testing.assert_allclose(ends, [th0, thf], rtol=0.0, atol=2e-15)


def test_bilinear_tangent_monotone_and_shape():
    tau = np.linspace(0.0, 1.0, 401)
    th0, thf = np.deg2rad(35.0), np.deg2rad(-5.0)
    mid = []
    for xi in np.linspace(-1.0, 1.0, 9):
        pitch = _btl_pitch(tau, xi, th0, thf)
        assert np.all(np.diff(pitch) < 0.0), xi
        mid.append(pitch[200])
    # larger xi keeps the pitch near th0 longer (A = 100^xi weights tan th0)
    assert np.all(np.diff(mid) > 0.0)
    # xi = 0 is the linear tangent law: tan theta = tan th0 + (tan thf - tan th0) tau
    lin = np.arctan(np.tan(th0) + (np.tan(thf) - np.tan(th0)) * tau)
    np.testing.assert_allclose(_btl_pitch(tau, 0.0, th0, thf), lin, rtol=0.0, atol=1e-15)
    # xi = 1, tau = 1/2: tan theta = (100 tan th0 + tan thf) / 101
    np.testing.assert_allclose(_btl_pitch(np.array([0.5]), 1.0, th0, thf),
                               np.arctan((100.0 * np.tan(th0) + np.tan(thf)) / 101.0), atol=1e-15)


def _law(fun, t, dt, fpa, **kw):
    ins = {"t_phase": _a(t), "t_duration": _a(dt), "delta_theta_lpo": _a(DTH),
           "flight_path_angle": _a(fpa)}
    out, _ = fun(ins, False, **kw)
    return out


def test_linear_pitch_over_and_decay_values():
    fpa = np.deg2rad(80.0)
    out = _law(guidance.linear_pitch_over, 0.25 * DT, DT, fpa)
    assert out["angle_of_attack"][0] == pytest.approx(-0.25 * DTH, rel=1e-15)
    # normalized decay at tau = 1/2: (e^-1.5 - e^-3) / (1 - e^-3) of the initial value
    out = _law(guidance.exponential_decay, 0.5 * DT, DT, fpa)
    frac = (np.exp(-1.5) - np.exp(-3.0)) / (1.0 - np.exp(-3.0))
    assert out["angle_of_attack"][0] == pytest.approx(-DTH * 0.182426, rel=1e-5)
    assert out["angle_of_attack"][0] == pytest.approx(-DTH * frac, rel=1e-14)
    # seed law (eq 6.7 with the pitch-over sign) at tau = 1/2
    out = _law(guidance.exponential_decay, 0.5 * DT, DT, fpa, normalized=False)
    assert out["pitch"][0] == pytest.approx(fpa - DTH * np.exp(-1.5), rel=1e-15)
    # decay monotone towards zero
    tau = np.linspace(0.0, 1.0, 101)
    alpha = _law(guidance.exponential_decay, tau * DT, DT, 0.0 * tau + fpa)["angle_of_attack"]
    assert np.all(np.diff(alpha) > 0.0) and alpha[-1] == 0.0


def test_pitch_continuity_across_laws():
    """Pitch at the end of each law equals pitch at the start of the next, same state."""
    dt_lpo, dt_edp = 12.0, 25.0
    # lift-off end (vertical, fpa = 90 deg) -> pitch-over start
    lo = guidance.vertical_liftoff({"flight_path_angle": _a(np.pi / 2)}, False)[0]
    lpo0 = _law(guidance.linear_pitch_over, 0.0, dt_lpo, np.pi / 2)
    assert lo["angle_of_attack"][0] == 0.0
    assert lpo0["pitch"][0] == lo["pitch"][0] == np.pi / 2
    # pitch-over end -> exponential decay start, same fpa: alpha = -delta_theta_lpo on both
    fpa1 = np.deg2rad(83.2)
    lpo1 = _law(guidance.linear_pitch_over, dt_lpo, dt_lpo, fpa1)
    for normalized in (True, False):
        edp0 = _law(guidance.exponential_decay, 0.0, dt_edp, fpa1, normalized=normalized)
        assert edp0["pitch"][0] == pytest.approx(lpo1["pitch"][0], abs=1e-15)
    assert lpo1["angle_of_attack"][0] == pytest.approx(-DTH, rel=1e-15)
    # exponential decay end -> gravity turn start
    fpa2 = np.deg2rad(71.5)
    gt0 = guidance.gravity_turn({"flight_path_angle": _a(fpa2)}, False)[0]
    edp1 = _law(guidance.exponential_decay, dt_edp, dt_edp, fpa2)
    assert edp1["pitch"][0] == pytest.approx(gt0["pitch"][0], abs=1e-15)
    seed1 = _law(guidance.exponential_decay, dt_edp, dt_edp, fpa2, normalized=False)
    jump = gt0["pitch"][0] - seed1["pitch"][0]
    assert jump == pytest.approx(DTH * np.exp(-3.0), rel=1e-12)
    assert jump / DTH == pytest.approx(0.049787, rel=1e-5)
    # gravity turn end + delta_theta_btl -> bilinear tangent start
    fpa3, dbtl = np.deg2rad(24.0), np.deg2rad(6.5)
    gt1 = guidance.gravity_turn({"flight_path_angle": _a(fpa3)}, False)[0]
    th0 = guidance.bilinear_tangent_initial_pitch(
        {"pitch_gravity_turn_end": gt1["pitch"], "delta_theta_btl": _a(dbtl)}, False)[0]
    btl0 = _btl_pitch(np.array([0.0]), -0.4, th0["pitch_initial"][0], np.deg2rad(1.0))
    assert btl0[0] == pytest.approx(fpa3 + dbtl, abs=1e-15)


@pytest.mark.parametrize("comp", [LinearPitchOverGuidanceComp, ExponentialDecayGuidanceComp,
                                  BilinearTangentGuidanceComp])
def test_duration_is_a_static_dymos_target(comp):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("g", comp(num_nodes=4))
    prob.setup()
    meta = prob.model.g.get_io_metadata(iotypes="input", metadata_keys=["tags", "shape"])
    assert "dymos.static_target" in meta["t_duration"]["tags"]
    assert meta["t_duration"]["shape"] == (1,)
    assert meta["t_phase"]["shape"] == (4,)
    assert "dymos.static_target" not in meta["t_phase"]["tags"]
