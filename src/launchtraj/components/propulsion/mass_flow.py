"""Propellant mass flow and mass rate, seed eq 6.24."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import propulsion


class MassFlowComp(KernelComponent):
    """mass_flow = throttle n mdot_max and the state rate dm/dt = -mass_flow.

    Inputs: throttle (nn,) [-]; mass_flow_max [kg/s] per engine, engine_count [-] (static).
    Outputs: mass_flow (nn,) [kg/s] (positive), mass_rate (nn,) [kg/s] (rate of state 'mass').
    """

    inputs = (
        Var("throttle", None, "throttle setting, fraction of mass_flow_max", val=1.0),
        Var("mass_flow_max", "kg/s", "full-throttle mass flow per engine", val=100.0,
            static=True),
        Var("engine_count", None, "number of engines (real-valued, may be relaxed)", val=1.0,
            static=True),
    )
    outputs = (
        Var("mass_flow", "kg/s", "propellant mass flow out of the vehicle", val=100.0),
        Var("mass_rate", "kg/s", "time derivative of vehicle mass", val=-100.0, rate_of="mass"),
    )

    def kernel(self, inputs, derivs):
        return propulsion.mass_flow(inputs, derivs)
