"""Signed q alpha load indicator (eq PQ-2 of ``physics/path_quantities.py``)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import path_quantities


class DynamicPressureAngleOfAttackComp(KernelComponent):
    """dynamic_pressure_angle_of_attack = q alpha at each node (eq PQ-2), signed.

    A path constraint bounds it on both sides. Inputs: dynamic_pressure (nn,) [Pa],
    angle_of_attack (nn,) [rad]. Outputs: dynamic_pressure_angle_of_attack (nn,) [Pa*rad].
    """

    inputs = (
        Var("dynamic_pressure", "Pa", "dynamic pressure", val=3.0e4),
        Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.02),
    )
    outputs = (Var("dynamic_pressure_angle_of_attack", "Pa*rad",
                   "dynamic pressure times angle of attack (signed)", val=600.0),)

    def kernel(self, inputs, derivs):
        return path_quantities.dynamic_pressure_angle_of_attack(inputs, derivs)
