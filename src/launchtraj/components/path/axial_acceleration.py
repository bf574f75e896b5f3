"""Sensed axial acceleration (eq PQ-3 of ``physics/path_quantities.py``)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import path_quantities


class AxialAccelerationComp(KernelComponent):
    """axial_acceleration = (thrust - drag) / mass at each node (eq PQ-3).

    The acceleration sensed along the body axis (gravity is not sensed). Point mass with no
    lift: thrust along the axis, drag along the velocity taken along the axis (small angle of
    attack, zero-lift Cd), see ``physics/path_quantities.py``.
    Inputs: thrust (nn,) [N], drag (nn,) [N], mass (nn,) [kg].
    Outputs: axial_acceleration (nn,) [m/s**2].
    """

    inputs = (
        Var("thrust", "N", "thrust magnitude, along the body axis", val=1.5e6),
        Var("drag", "N", "drag magnitude, against the relative velocity", val=1.0e4),
        Var("mass", "kg", "vehicle mass", val=1.0e5),
    )
    outputs = (Var("axial_acceleration", "m/s**2",
                   "sensed acceleration along the body axis, (thrust - drag) / mass",
                   val=15.0),)

    def kernel(self, inputs, derivs):
        return path_quantities.axial_acceleration(inputs, derivs)
