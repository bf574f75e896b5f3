"""AscentTrajectoryGroup, the MDAO face: embedded in a user Problem, total derivatives right.

The seed SSTO (guidance plan, default coarse grid) is solved inside a user model where an
IndepVarComp feeds the group's promoted vehicle inputs; then ``check_totals`` compares the
analytic total derivatives of every driver response (objective, final-state and final-mass
constraints, linkages, collocation defects) with respect to isp, mass_flow_max, dry_mass and
reference_area against central finite differences and complex step through the whole
trajectory. In collocation the objective (initial mass) and the final-state constraints are
design variables themselves, so their totals with respect to the vehicle are exactly 0 (and
the final-mass margin's is -1 w.r.t. dry_mass); the vehicle enters through the defects, which
is what an MDAO optimizer differentiates. The group's output component is checked too.
"""

import warnings

import numpy as np
import openmdao.api as om
import pytest
from partials import worst_relative_error

from launchtraj import ascent
from launchtraj.group import AscentOutputsComp, AscentTrajectoryGroup
from launchtraj.solvers import IpoptDriver

WRT = {"isp": ("s", 400.0), "mass_flow_max": ("kg/s", 1990.0), "dry_mass": ("kg", 35.0e3),
       "reference_area": ("m**2", 37.5)}

# Central differences with a relative step 1e-6: truncation ~ (1e-6)^2 f''' and round-off
# ~ 1e-16 |f| / 1e-6 ~ 1e-10 relative; measured worst 1.8e-7 (a speed defect w.r.t. the
# reference area, whose entries are 1e-3 of the largest ones). 1e-5 leaves margin for that.
FD_RTOL = 1.0e-5
# Complex step has no subtractive error: measured 3e-16.
CS_RTOL = 1.0e-12


@pytest.fixture(scope="module")
def solved():
    prob = om.Problem(reports=False)
    ivc = prob.model.add_subsystem("vehicle", om.IndepVarComp())
    for name, (units, val) in WRT.items():
        ivc.add_output(name, val, units=units)
        prob.model.connect(f"vehicle.{name}", f"ascent.{name}")
    prob.model.add_subsystem("ascent", AscentTrajectoryGroup(case=ascent.AscentCase()))
    prob.driver = IpoptDriver(print_level=0, tol=1e-8, max_iter=300,
                              ipopt_options={"mu_strategy": "adaptive"})
    prob.driver.declare_coloring()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob.setup(force_alloc_complex=True)
        ascent.set_group_guess(prob, prob.model.ascent)
        prob.run_driver()
    return prob


def test_embedded_group_solves_the_seed_case(solved):
    prob = solved
    assert prob.driver.ipopt_status == 0, prob.driver.ipopt_message
    m0 = float(prob.get_val("ascent.liftoff_mass")[0])
    assert float(prob.get_val("ascent.propellant_mass")[0]) == pytest.approx(m0 - 35.0e3)
    assert float(prob.get_val("ascent.final_altitude")[0]) == pytest.approx(200.0e3, abs=1e-3)
    assert float(prob.get_val("ascent.final_speed")[0]) == pytest.approx(
        ascent.AscentCase().target_speed, abs=1e-5)
    assert abs(float(prob.get_val("ascent.final_mass_margin")[0])) < 1e-6
    # KS upper bound of the nodal maximum, by at most ln(N) / rho * q_ref.
    q = np.concatenate([prob.get_val(f"ascent.traj.{p}.timeseries.dynamic_pressure")[:, 0]
                        for p in ascent.PHASES])
    ks = float(prob.get_val("ascent.max_dynamic_pressure")[0])
    assert q.max() <= ks <= q.max() + np.log(q.size) / 50.0 * 1.0e4
    # Same assembly as build_problem: the same optimum (both IPOPT, tolerances 1e-8 / 1e-6).
    res = ascent.solve(simulate=False)
    assert res["liftoff_mass"] == pytest.approx(m0, rel=1e-6)


def _worst(data):
    out = {}
    for key, d in data.items():
        ref = np.abs(d["J_fd"]).max()
        out[key] = (np.abs(d["J_fwd"] - d["J_fd"]).max() / max(ref, 1e-12), ref)
    return out


@pytest.mark.parametrize("method,rtol", [("fd", FD_RTOL), ("cs", CS_RTOL)])
def test_check_totals_wrt_vehicle_inputs(solved, method, rtol):
    kw = {"form": "central", "step": 1e-6, "step_calc": "rel_avg"} if method == "fd" else {}
    wrt = [f"vehicle.{n}" for n in WRT]
    data = solved.check_totals(wrt=wrt, method=method, out_stream=None, **kw)
    worst = _worst(data)
    nonzero = {k: v for k, v in worst.items() if v[1] > 0.0}
    # Each vehicle input reaches the defects of every phase.
    for name in ("isp", "mass_flow_max", "reference_area"):
        hit = {k[0].split(".")[2] for k in nonzero if k[1] == f"vehicle.{name}"}
        assert set(ascent.PHASES) <= hit, (name, hit)
    bad = {k: v for k, v in worst.items() if v[0] > rtol}
    assert not bad, bad
    margin = data["ascent.final_mass_margin", "vehicle.dry_mass"]
    assert margin["J_fwd"].item() == -1.0
    for of in ("ascent.liftoff_mass", "ascent.traj.bilinear_tangent.radius[final]"):
        for w in wrt:
            assert np.all(data[of, w]["J_fwd"] == 0.0)


def test_outputs_comp_partials():
    rng = np.random.default_rng(11)
    prob = om.Problem(reports=False)
    comp = prob.model.add_subsystem("out", AscentOutputsComp(planet_radius=6378.135e3,
                                                             num_q=2), promotes=["*"])
    ivc = om.IndepVarComp()
    ivc.add_output("q0", 3.0e4 * rng.uniform(0.2, 1.0, 7), units="Pa")
    ivc.add_output("q1", 3.0e4 * rng.uniform(0.2, 1.0, 5), units="Pa")
    prob.model.add_subsystem("ivc", ivc)
    prob.model.connect("ivc.q0", "q_0")
    prob.model.connect("ivc.q1", "q_1")
    prob.setup(force_alloc_complex=True)
    prob.set_val("initial_mass", 4.6e5)
    prob.set_val("final_radius", 6.58e6)
    prob.set_val("final_mass", 3.51e4)
    prob.run_model()
    q = np.concatenate([prob.get_val("ivc.q0"), prob.get_val("ivc.q1")])
    ks = float(prob.get_val("max_dynamic_pressure")[0])
    assert ks == pytest.approx(1e4 * np.log(np.sum(np.exp(50.0 * q / 1e4))) / 50.0, rel=1e-12)
    assert float(prob.get_val("final_mass_margin")[0]) == pytest.approx(100.0)
    data = prob.check_partials(method="cs", out_stream=None)
    for key, d in data[comp.pathname].items():
        np.testing.assert_allclose(d["J_fwd"], d["J_fd"], rtol=1e-12, atol=1e-14, err_msg=key)


@pytest.mark.parametrize("transcription", ["radau", "gauss-lobatto"])
def test_totals_with_an_assembled_direct_solver(transcription):
    """A user's DirectSolver (assembled jacobian) around the group gives the same totals as FD
    (the final-state outputs are taken by positive src_indices: a negative one loses the chain
    rule there in OpenMDAO 3.45)."""
    tiny = {"liftoff": 2, "pitch_over": 2, "decay": 2, "gravity_turn": 2, "bilinear_tangent": 3}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob, _, _ = ascent.build_problem(num_segments=tiny, transcription=transcription)
        prob.model.linear_solver = om.DirectSolver(assemble_jac=True)
        prob.setup(mode="fwd")
        ascent.set_group_guess(prob, prob.model, "shooting")
        prob.run_model()
        n = prob.get_val("traj.bilinear_tangent.timeseries.mass").size
        assert prob.get_val("final_mass_margin")[0] == pytest.approx(
            prob.get_val("traj.bilinear_tangent.timeseries.mass")[n - 1, 0] - 35.0e3)
        data = prob.check_totals(method="fd", form="central", step=1e-6, step_calc="rel_avg",
                                 out_stream=None, compact_print=True, driver_scaling=False)
    assert worst_relative_error(data) < 1e-4  # measured 2.6e-7 (Radau): the central-difference truncation error
