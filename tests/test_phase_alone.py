"""Each guidance-law phase solved alone reproduces the single-shooting propagation.

Second method: the shooting module integrates the seed's phase sequence with RK45 (rtol 1e-8)
from the same kernels. Each collocation phase starts from the propagated state at that phase's
start, with the same guidance parameters; fixed-duration laws keep the propagated duration,
event phases (lift-off to h_lo, gravity turn to 50 km) end on a boundary constraint with the
duration free. IPOPT must converge and the phase's final state must match the propagation.
"""

import numpy as np
import openmdao.api as om
import pytest

from launchtraj.constants import EARTH
from launchtraj.mission.presets import seed_ssto
from launchtraj.phases import STATES_2D, STATES_VERTICAL, PhaseEstimate, set_phase_guess
from launchtraj.phases.builders import PHASE_BUILDERS
from launchtraj.shooting import SEED_TABLE7_OPTIMUM, propagate
from launchtraj.solvers import IpoptDriver

MISSION = seed_ssto()
VEHICLE = MISSION.vehicle.stage("ssto").ode_values()
"""The seed vehicle's ODE quantities (seed table 4), as the trajectory feeds its phases."""
KINDS = {p.name: p.kind for p in MISSION.plan.phases}
SHOOTING_NAMES = {"liftoff": "vertical_liftoff", "pitch_over": "linear_pitch_over",
                  "decay": "exponential_decay", "gravity_turn": "gravity_turn",
                  "bilinear_tangent": "bilinear_tangent"}
EVENTS = {"liftoff": SEED_TABLE7_OPTIMUM.h_lo, "gravity_turn": 50.0e3}
# Relative-error scales per state (changes over the ascent), as in trajectory.verify.
SCALE = {"radius": 200e3, "speed": 7300.0, "flight_path_angle": 0.5 * np.pi, "mass": 438e3,
         "longitude": 0.05}


@pytest.fixture(scope="module")
def history():
    return propagate(SEED_TABLE7_OPTIMUM)


def _states(history, name, t):
    names = ("radius", "longitude", "speed", "flight_path_angle", "mass")
    return dict(zip(names, history.state(t)[:, 0], strict=True))


def _parameters(history, name):
    d = SEED_TABLE7_OPTIMUM
    if name in ("pitch_over", "decay"):
        return {"delta_theta_lpo": d.delta_theta_lpo}
    if name == "bilinear_tangent":
        shoot = history.phase("bilinear_tangent")
        return {"xi": d.xi, "pitch_initial": float(shoot.pitch(shoot.t[:1])[0]),
                "pitch_final": d.theta_btl_f}
    return {}


@pytest.mark.parametrize("name", MISSION.plan.names)
def test_phase_alone_matches_shooting(history, name):
    shoot = history.phase(SHOOTING_NAMES[name])
    t0, t1 = shoot.t_start, shoot.t_end
    start, end = _states(history, name, t0), _states(history, name, t1)
    states = STATES_VERTICAL if name == "liftoff" else STATES_2D
    params = _parameters(history, name)
    est = PhaseEstimate(t0, t1 - t0, start, end, duration_bounds=(0.2 * (t1 - t0), 5 * (t1 - t0)),
                        parameters=params)
    # the long bilinear-tangent phase (100 s, pitch sweeping 90 deg) gets more segments
    phase = PHASE_BUILDERS[KINDS[name]](est, VEHICLE, order=3,
                                        num_segments=10 if name == "bilinear_tangent" else 5,
                                        **MISSION.plan.phase(name).law_options())
    phase.set_time_options(fix_initial=True, fix_duration=name not in EVENTS)
    for state in states:
        phase.set_state_options(state, fix_initial=True)
    for pname in params:
        phase.set_parameter_options(pname, opt=False)
    if name in EVENTS:
        phase.add_boundary_constraint("altitude", loc="final", equals=EVENTS[name], ref=1e3)
        phase.add_objective("time", loc="final")
    else:
        phase.add_objective("mass", loc="final", ref=-1e5)  # fixed by the burn: a square NLP
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("phase", phase)
    prob.driver = IpoptDriver(print_level=0, tol=1e-8, max_iter=200)
    prob.driver.declare_coloring()
    prob.setup()
    set_phase_guess(phase, est, states)
    for pname, val in params.items():
        phase.set_parameter_val(pname, val)
    for pname, val in VEHICLE.items():
        phase.set_parameter_val(pname, val)
    result = prob.run_driver()
    assert result.success, prob.driver.ipopt_message
    for state in states:
        final = float(prob.get_val(f"phase.timeseries.{state}")[-1, 0])
        err = abs(final - end[state]) / SCALE[state]
        assert err < 2e-5, f"{name}: final {state} {final} vs shooting {end[state]}: {err:.1e}"
    t_end = float(prob.get_val("phase.timeseries.time")[-1, 0])
    assert t_end == pytest.approx(t1, abs=0.05)
    assert EARTH.radius < end["radius"]
