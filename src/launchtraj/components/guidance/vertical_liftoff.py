"""Vertical lift-off guidance, seed eq 6.5."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import guidance


class VerticalLiftoffGuidanceComp(KernelComponent):
    """Pitch held at 90 deg during the lift-off phase (seed eq 6.5).

    The law does not depend on time, so the component has no ``t_phase`` / ``t_duration``
    inputs. Inputs: flight_path_angle (nn,) [rad]. Outputs: pitch (nn,) [rad] = pi/2;
    angle_of_attack (nn,) [rad] = pi/2 - flight_path_angle (zero while the rise is vertical).
    """

    inputs = (Var("flight_path_angle", "rad", "flight-path angle of the relative velocity",
                  val=1.5),)
    outputs = (
        Var("pitch", "rad", "thrust-axis angle above the local horizontal", val=1.5),
        Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.0),
    )

    def kernel(self, inputs, derivs):
        return guidance.vertical_liftoff(inputs, derivs)
