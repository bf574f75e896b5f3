"""Zero-lift drag coefficient from a Cd(Mach) table (PCHIP, flat beyond the table ends)."""

import os

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import aerodynamics
from launchtraj.physics.aero_tables import DragCoefficientTable, resolve_drag_table

_UNSET = object()


class DragCoefficientComp(KernelComponent):
    """Cd = drag_coefficient_scale * Cd_table(Mach), for D = q Cd S (seed eq 6.20).

    Inputs: mach (nn,) [-]; drag_coefficient_scale (static) [-].
    Outputs: drag_coefficient (nn,) [-].
    Option ``table``: a ``DragCoefficientTable``, a CSV path (columns mach, cd) or None for the
    shipped M-V launcher table. The scale is an input so MDAO can vary the drag level.
    """

    inputs = (
        Var("mach", None, "Mach number", val=0.8),
        Var("drag_coefficient_scale", None, "multiplier on the tabulated Cd", val=1.0,
            static=True),
    )
    outputs = (Var("drag_coefficient", None, "drag coefficient on reference_area", val=0.3),)

    def declare_options(self):
        self.options.declare("table", default=None, allow_none=True,
                             types=(DragCoefficientTable, str, os.PathLike),
                             desc="Cd(Mach) table, CSV path, or None for the shipped table")

    def kernel(self, inputs, derivs):
        # Resolved once: loading a CSV path per call would dominate the evaluation.
        if getattr(self, "_table_source", _UNSET) is not self.options["table"]:
            self._table = resolve_drag_table(self.options["table"])
            self._table_source = self.options["table"]
        return aerodynamics.drag_coefficient(inputs, derivs, self._table)
