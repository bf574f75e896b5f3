"""Mach-independent drag coefficient, scaled (benchmark P1: Cd = 0.5)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import aerodynamics


class ConstantDragCoefficientComp(KernelComponent):
    """Cd = drag_coefficient_scale * value at every node, for D = q Cd S (seed eq 6.20).

    Inputs: drag_coefficient_scale (static) [-]. Outputs: drag_coefficient (nn,) [-].
    Option ``value``: the constant Cd. The scale stays an input so MDAO can vary the drag level.
    """

    inputs = (Var("drag_coefficient_scale", None, "multiplier on the constant Cd", val=1.0,
                  static=True),)
    outputs = (Var("drag_coefficient", None, "drag coefficient on reference_area", val=0.5),)

    def declare_options(self):
        self.options.declare("value", types=(int, float), lower=0.0,
                             desc="drag coefficient on reference_area")

    def kernel(self, inputs, derivs):
        return aerodynamics.constant_drag_coefficient(inputs, derivs,
                                                      float(self.options["value"]))
