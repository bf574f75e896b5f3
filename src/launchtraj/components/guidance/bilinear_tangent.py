"""Bilinear tangent guidance, seed eq 6.9."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import guidance


class BilinearTangentGuidanceComp(KernelComponent):
    """tan(pitch) = (A tan th0 + (tan thf - A tan th0) tau) / (A + (1 - A) tau) (seed eq 6.9).

    A = amplitude_base**xi, tau = t_phase / t_duration. Pitch goes monotonically from
    pitch_initial (tau = 0) to pitch_final (tau = 1); valid for pitch in (-90, 90) deg.
    pitch_initial is the seed's theta_btl0 = pitch at the end of the gravity turn +
    delta_theta_btl, linked in the trajectory (see BilinearTangentInitialPitchComp).

    Inputs: t_phase (nn,) [s]; t_duration [s], xi [-] in [-1, 1], pitch_initial [rad],
    pitch_final [rad] static; flight_path_angle (nn,) [rad].
    Outputs: pitch, angle_of_attack (nn,) [rad].
    """

    inputs = (
        Var("t_phase", "s", "time since the start of the phase", val=100.0),
        Var("t_duration", "s", "duration of the phase", val=300.0, static=True),
        Var("xi", None, "bilinear tangent shape parameter in [-1, 1]", val=0.3, static=True),
        Var("pitch_initial", "rad", "pitch at the start of the phase", val=0.6, static=True),
        Var("pitch_final", "rad", "pitch at the end of the phase", val=0.05, static=True),
        Var("flight_path_angle", "rad", "flight-path angle of the relative velocity", val=0.3),
    )
    outputs = (
        Var("pitch", "rad", "thrust-axis angle above the local horizontal", val=0.3),
        Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.0),
    )

    def declare_options(self):
        self.options.declare("amplitude_base", types=(int, float), default=100.0, lower=0.0,
                             desc="base a of A = a**xi; 'usually fixed at 100' in the seed")

    def kernel(self, inputs, derivs):
        return guidance.bilinear_tangent(inputs, derivs, self.options["amplitude_base"])
