"""Linear pitch-over guidance, seed eq 6.6 (pitch-over sign: alpha goes negative)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import guidance


class LinearPitchOverGuidanceComp(KernelComponent):
    """pitch = flight_path_angle - delta_theta_lpo * t_phase / t_duration (seed eq 6.6).

    The angle of attack grows linearly from 0 to -delta_theta_lpo (delta_theta_lpo > 0 tilts
    the thrust downrange). Inputs: t_phase (nn,) [s]; t_duration, delta_theta_lpo static [s],
    [rad]; flight_path_angle (nn,) [rad]. Outputs: pitch, angle_of_attack (nn,) [rad].
    """

    inputs = (
        Var("t_phase", "s", "time since the start of the phase", val=5.0),
        Var("t_duration", "s", "duration of the phase", val=10.0, static=True),
        Var("delta_theta_lpo", "rad", "pitch-over angle reached at the end of the phase",
            val=0.05, static=True),
        Var("flight_path_angle", "rad", "flight-path angle of the relative velocity", val=1.5),
    )
    outputs = (
        Var("pitch", "rad", "thrust-axis angle above the local horizontal", val=1.5),
        Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.0),
    )

    def kernel(self, inputs, derivs):
        return guidance.linear_pitch_over(inputs, derivs)
