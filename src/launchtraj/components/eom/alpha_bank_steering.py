"""Wind-frame force components for thrust at an angle of attack and bank angle."""

from launchtraj.components.eom.pitch_yaw_steering import _FORCES
from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import steering


class AlphaBankSteeringComp(KernelComponent):
    """Thrust and lift in the plane at ``bank_angle`` from the vertical plane of the velocity,
    thrust at ``angle_of_attack`` from the velocity. See ``physics/steering.py``.
    """

    inputs = (
        Var("thrust", "N", "thrust magnitude", val=1.5e6),
        Var("drag", "N", "drag, opposite to the relative velocity", val=1.0e4),
        Var("lift", "N", "lift magnitude, in the banked plane of thrust and velocity", val=1.0e3),
        Var("angle_of_attack", "rad", "angle between thrust axis and relative velocity",
            val=0.05),
        Var("bank_angle", "rad", "rotation of the lift plane from the vertical, positive right",
            val=0.1),
    )
    outputs = _FORCES

    def kernel(self, inputs, derivs):
        return steering.alpha_bank(inputs, derivs)
