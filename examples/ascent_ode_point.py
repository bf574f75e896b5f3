"""Evaluate the assembled 2D ascent ODE of the seed SSTO vehicle at a few states.

Run: python examples/ascent_ode_point.py
Shows the components promoted into one group, vehicle quantities set as inputs, and the state
rates Dymos would integrate.
"""

import numpy as np
import openmdao.api as om

from launchtraj.components.guidance.gravity_turn import GravityTurnGuidanceComp
from launchtraj.constants import EARTH
from launchtraj.odes.ascent_2d import Ascent2DODE


def main(num_nodes: int = 4):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ode", Ascent2DODE(num_nodes=num_nodes,
                                                guidance=GravityTurnGuidanceComp),
                             promotes=["*"])
    prob.setup()
    prob.set_val("isp", 400.0, units="s")  # seed table 4
    prob.set_val("mass_flow_max", 1990.0, units="kg/s")
    prob.set_val("nozzle_exit_area", 10.0, units="m**2")
    prob.set_val("reference_area", 37.5, units="m**2")
    prob.set_val("radius", EARTH.radius + np.linspace(1e3, 60e3, num_nodes))
    prob.set_val("speed", np.linspace(100.0, 2000.0, num_nodes))
    prob.set_val("flight_path_angle", np.deg2rad(np.linspace(85.0, 30.0, num_nodes)))
    prob.set_val("mass", np.linspace(473e3, 300e3, num_nodes))
    prob.run_model()
    for name in ("altitude", "mach", "drag", "thrust", "speed_rate", "flight_path_angle_rate"):
        print(f"{name:>24}: {np.array2string(prob.get_val(name), precision=4)}")
    return prob


if __name__ == "__main__":
    main()
