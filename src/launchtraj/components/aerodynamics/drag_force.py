"""Drag force, seed eq 6.20."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import aerodynamics


class DragForceComp(KernelComponent):
    """Drag D = q Cd S at each node, acting against the air-relative velocity.

    Inputs: dynamic_pressure (nn,) [Pa], drag_coefficient (nn,) [-],
    reference_area (static) [m**2]. Outputs: drag (nn,) [N].
    A constant-Cd model is this component with drag_coefficient as a fixed input.
    """

    inputs = (
        Var("dynamic_pressure", "Pa", "dynamic pressure", val=3.0e4),
        Var("drag_coefficient", None, "drag coefficient on reference_area", val=0.3),
        Var("reference_area", "m**2", "aerodynamic reference area", val=10.0, static=True),
    )
    outputs = (Var("drag", "N", "drag force magnitude", val=9.0e4),)

    def kernel(self, inputs, derivs):
        return aerodynamics.drag_force(inputs, derivs)
