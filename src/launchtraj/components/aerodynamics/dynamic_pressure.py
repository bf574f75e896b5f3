"""Dynamic pressure, seed eq 6.21."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import aerodynamics


class DynamicPressureComp(KernelComponent):
    """Dynamic pressure q = 0.5 rho v^2 at each node.

    Inputs: density (nn,) [kg/m**3], speed (nn,) [m/s] (relative to the atmosphere).
    Outputs: dynamic_pressure (nn,) [Pa].
    """

    inputs = (
        Var("density", "kg/m**3", "atmospheric density", val=1.225),
        Var("speed", "m/s", "speed relative to the rotating atmosphere", val=300.0),
    )
    outputs = (Var("dynamic_pressure", "Pa", "dynamic pressure 0.5 rho v^2", val=5.5e4),)

    def kernel(self, inputs, derivs):
        return aerodynamics.dynamic_pressure(inputs, derivs)
