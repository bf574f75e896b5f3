"""Model demonstration: the seed's SSTO vehicle evaluated along a notional ascent.

Builds the assembled 2D ascent ODE (``odes.ascent_2d``) as an OpenMDAO problem, evaluates it at
a set of altitude/speed points and prints the atmosphere, aerodynamic, propulsion and EOM
values, plus the largest analytic-vs-complex-step partials error of the whole ODE.
"""

from __future__ import annotations

import warnings

import numpy as np
import openmdao.api as om

from launchtraj.components.guidance.gravity_turn import GravityTurnGuidanceComp
from launchtraj.constants import EARTH
from launchtraj.odes.ascent_2d import Ascent2DODE

# Seed table 4: empty mass 35 t, mass flow 1990 kg/s, Isp 400 s, S 37.5 m^2, A_e 10 m^2.
SEED_VEHICLE = {"isp": 400.0, "mass_flow_max": 1990.0, "nozzle_exit_area": 10.0,
                "engine_count": 1.0, "reference_area": 37.5}

ALTITUDES_KM = np.array([0.2, 5.0, 11.0, 20.0, 32.0, 50.0, 86.0, 120.0, 200.0, 400.0, 700.0])
SPEEDS = np.array([20.0, 250.0, 450.0, 800.0, 1200.0, 1800.0, 2600.0, 3500.0, 6000.0,
                   7300.0, 7500.0])
FLIGHT_PATH_DEG = np.array([89.9, 80.0, 65.0, 50.0, 40.0, 30.0, 20.0, 12.0, 3.0, 0.5, 0.0])


def build(num_nodes: int) -> om.Problem:
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", Ascent2DODE(num_nodes=num_nodes,
                                                guidance=GravityTurnGuidanceComp),
                             promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name, value in SEED_VEHICLE.items():
        prob.set_val(name, value)
    return prob


def run(check: bool = True) -> list[dict]:
    """Evaluate the ODE along the notional ascent; return one row per point."""
    nn = ALTITUDES_KM.size
    prob = build(nn)
    prob.set_val("radius", EARTH.radius + ALTITUDES_KM * 1e3)
    prob.set_val("speed", SPEEDS)
    prob.set_val("flight_path_angle", np.deg2rad(FLIGHT_PATH_DEG))
    prob.set_val("mass", np.linspace(473e3, 40e3, nn))
    prob.run_model()
    cols = ["altitude", "temperature", "pressure", "density", "mach", "drag_coefficient",
            "dynamic_pressure", "thrust", "drag", "gravity", "speed_rate",
            "flight_path_angle_rate"]
    values = {c: prob.get_val(c) for c in cols}
    rows = [{c: float(values[c][k]) for c in cols} for k in range(nn)]
    if check:
        with warnings.catch_warnings():
            # Partials that vanish at zero angle of attack (gravity turn) are still structural.
            warnings.simplefilter("ignore", om.DerivativesWarning)
            data = prob.check_partials(method="cs", out_stream=None, compact_print=True)
        worst = 0.0
        for comp in data.values():
            for d in comp.values():
                # Relative to the block's scale; a block that is zero both ways scores 0.
                ref = np.asarray(d["J_fd"])
                fwd = np.asarray(d["J_fwd"]) if "J_fwd" in d else np.zeros_like(ref)
                scale = max(np.abs(ref).max(), np.abs(fwd).max(), 1e-300)
                worst = max(worst, float(np.abs(fwd - ref).max() / scale))
        rows.append({"max_partials_rel_error": worst})
    return rows


def main() -> int:
    rows = run()
    check = rows.pop()
    print("launchtraj model demo: seed table-4 SSTO vehicle (Isp 400 s, 1990 kg/s, "
          "S 37.5 m^2, A_e 10 m^2)")
    print("standard atmosphere (seed table 2), Cd(Mach) table, point-mass gravity, "
          "gravity-turn pitch, 2D EOM (seed eq 6.1-6.4)\n")
    head = (f"{'h [km]':>7} {'T [K]':>7} {'p [Pa]':>10} {'rho [kg/m3]':>11} {'Mach':>6} "
            f"{'Cd':>5} {'q [kPa]':>8} {'thrust [kN]':>11} {'drag [kN]':>9} {'g':>6} "
            f"{'dv/dt':>7} {'dgam/dt [deg/s]':>15}")
    print(head)
    print("-" * len(head))
    for r in rows:
        print(f"{r['altitude'] / 1e3:7.1f} {r['temperature']:7.1f} {r['pressure']:10.4g} "
              f"{r['density']:11.4e} {r['mach']:6.2f} {r['drag_coefficient']:5.3f} "
              f"{r['dynamic_pressure'] / 1e3:8.2f} {r['thrust'] / 1e3:11.1f} "
              f"{r['drag'] / 1e3:9.1f} {r['gravity']:6.3f} {r['speed_rate']:7.2f} "
              f"{np.rad2deg(r['flight_path_angle_rate']):15.4f}")
    print(f"\nanalytic partials vs complex step, whole ODE: max relative error "
          f"{check['max_partials_rel_error']:.1e}")
    return 0
