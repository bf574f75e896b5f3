"""Thrust with nozzle back-pressure loss, seed eq 6.22-6.23."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import propulsion


class ThrustComp(KernelComponent):
    """Stage thrust T = G0 Isp mdot - n A_e p_a with mdot = throttle n mdot_max.

    Inputs: throttle (nn,) [-], pressure (nn,) [Pa] ambient; isp [s] (vacuum), mass_flow_max
    [kg/s] and nozzle_exit_area [m**2] per engine, engine_count [-] (all static).
    Outputs: thrust (nn,) [N] (not clipped: can be negative at sea level for a vacuum engine),
    thrust_vacuum (nn,) [N] at the current throttle.
    """

    inputs = (
        Var("throttle", None, "throttle setting, fraction of mass_flow_max", val=1.0),
        Var("pressure", "Pa", "ambient atmospheric pressure", val=101325.0),
        Var("isp", "s", "vacuum specific impulse", val=300.0, static=True),
        Var("mass_flow_max", "kg/s", "full-throttle mass flow per engine", val=100.0,
            static=True),
        Var("nozzle_exit_area", "m**2", "nozzle exit area per engine", val=0.5, static=True),
        Var("engine_count", None, "number of engines (real-valued, may be relaxed)", val=1.0,
            static=True),
    )
    outputs = (
        Var("thrust", "N", "thrust at ambient pressure", val=2.4e5),
        Var("thrust_vacuum", "N", "vacuum thrust at the current throttle", val=2.9e5),
    )

    def kernel(self, inputs, derivs):
        return propulsion.thrust(inputs, derivs)
