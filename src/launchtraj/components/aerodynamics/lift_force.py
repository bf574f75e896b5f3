"""Lift force L = q Cl S (form of seed eq 6.20)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import aerodynamics


class LiftForceComp(KernelComponent):
    """Lift L = q Cl S at each node, normal to the air-relative velocity in its vertical plane.

    Positive towards increasing flight-path angle (positive Cl at positive angle of attack).
    Inputs: dynamic_pressure (nn,) [Pa], lift_coefficient (nn,) [-],
    reference_area (static) [m**2]. Outputs: lift (nn,) [N].
    """

    inputs = (
        Var("dynamic_pressure", "Pa", "dynamic pressure", val=3.0e4),
        Var("lift_coefficient", None, "lift coefficient on reference_area", val=0.1),
        Var("reference_area", "m**2", "aerodynamic reference area", val=10.0, static=True),
    )
    outputs = (Var("lift", "N", "lift force, positive towards increasing flight-path angle",
                   val=3.0e4),)

    def kernel(self, inputs, derivs):
        return aerodynamics.lift_force(inputs, derivs)
