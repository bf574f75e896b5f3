"""Angle of attack from a pitch control (eq PQ-1 of ``physics/path_quantities.py``)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import path_quantities


class AngleOfAttackComp(KernelComponent):
    """angle_of_attack = pitch - flight_path_angle at each node (eq PQ-1).

    For the free-control 2D phase, whose ``pitch`` is a Dymos control: the guidance
    components already output ``angle_of_attack``, so an ODE uses one or the other.
    Inputs: pitch (nn,) [rad], flight_path_angle (nn,) [rad]. Outputs: angle_of_attack (nn,)
    [rad].
    """

    inputs = (
        Var("pitch", "rad", "thrust-axis angle above the local horizontal", val=0.5),
        Var("flight_path_angle", "rad", "relative-velocity angle above the local horizontal",
            val=0.45),
    )
    outputs = (Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.05),)

    def kernel(self, inputs, derivs):
        return path_quantities.angle_of_attack(inputs, derivs)
