"""Gravity-turn guidance, seed eq 6.8."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import guidance


class GravityTurnGuidanceComp(KernelComponent):
    """pitch = flight_path_angle, zero angle of attack (seed eq 6.8).

    Time-independent: no ``t_phase`` / ``t_duration`` inputs.
    Inputs: flight_path_angle (nn,) [rad]. Outputs: pitch, angle_of_attack (nn,) [rad].
    """

    inputs = (Var("flight_path_angle", "rad", "flight-path angle of the relative velocity",
                  val=1.0),)
    outputs = (
        Var("pitch", "rad", "thrust-axis angle above the local horizontal", val=1.0),
        Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.0),
    )

    def kernel(self, inputs, derivs):
        return guidance.gravity_turn(inputs, derivs)
