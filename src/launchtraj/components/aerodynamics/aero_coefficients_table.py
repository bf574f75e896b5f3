"""Drag and lift coefficients from a (Mach, angle of attack) table (Akima, flat beyond)."""

import os

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import aerodynamics
from launchtraj.physics.aero_tables import AeroCoefficientTable2D, resolve_aero_table_2d

_UNSET = object()


class AeroCoefficientsTableComp(KernelComponent):
    """Cd, Cl = scales * table(Mach, alpha) from an ``AeroCoefficientTable2D``.

    Inputs: mach (nn,) [-], angle_of_attack (nn,) [rad]; drag_coefficient_scale and
    lift_coefficient_scale (static) [-]. Outputs: drag_coefficient, lift_coefficient (nn,) [-].
    Option ``table`` (required): the table or a CSV path (columns mach, alpha_deg, cd, cl).
    The interpolation is OpenMDAO's ``InterpND`` called from the kernel, not a
    MetaModelStructuredComp, so the single-shooting propagator can call the same kernel.
    """

    inputs = (
        Var("mach", None, "Mach number", val=0.8),
        Var("angle_of_attack", "rad", "angle of attack, pitch - flight_path_angle", val=0.02),
        Var("drag_coefficient_scale", None, "multiplier on the tabulated Cd", val=1.0,
            static=True),
        Var("lift_coefficient_scale", None, "multiplier on the tabulated Cl", val=1.0,
            static=True),
    )
    outputs = (
        Var("drag_coefficient", None, "drag coefficient on reference_area", val=0.3),
        Var("lift_coefficient", None, "lift coefficient on reference_area", val=0.04),
    )

    def declare_options(self):
        self.options.declare("table", types=(AeroCoefficientTable2D, str, os.PathLike),
                             desc="Cd, Cl(Mach, alpha) table or CSV path")

    def kernel(self, inputs, derivs):
        # Resolved once: the Akima coefficients are built when the table is constructed.
        if getattr(self, "_table_source", _UNSET) is not self.options["table"]:
            self._table = resolve_aero_table_2d(self.options["table"])
            self._table_source = self.options["table"]
        return aerodynamics.aero_coefficients(inputs, derivs, self._table)
