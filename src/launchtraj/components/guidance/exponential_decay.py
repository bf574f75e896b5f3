"""Exponential decay of the pitch-over angle of attack, seed eq 6.7 (normalized by default)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import guidance


class ExponentialDecayGuidanceComp(KernelComponent):
    """Angle of attack decaying from -delta_theta_lpo to zero (seed eq 6.7).

    ``normalized=True`` (default): alpha = -delta_theta_lpo (exp(-k tau) - exp(-k)) /
    (1 - exp(-k)), exactly 0 at the end of the phase. ``normalized=False``: the seed's
    alpha = -delta_theta_lpo exp(-k tau), which leaves delta_theta_lpo exp(-k) (4.98 % for
    k = 3) as a pitch jump into the gravity turn. tau = t_phase / t_duration, k = decay_rate.

    Inputs: t_phase (nn,) [s]; t_duration, delta_theta_lpo static [s], [rad] (the same
    parameter as the pitch-over phase); flight_path_angle (nn,) [rad].
    Outputs: pitch, angle_of_attack (nn,) [rad].
    """

    inputs = (
        Var("t_phase", "s", "time since the start of the phase", val=5.0),
        Var("t_duration", "s", "duration of the phase", val=10.0, static=True),
        Var("delta_theta_lpo", "rad", "angle of attack magnitude at the start of the decay",
            val=0.05, static=True),
        Var("flight_path_angle", "rad", "flight-path angle of the relative velocity", val=1.3),
    )
    outputs = (
        Var("pitch", "rad", "thrust-axis angle above the local horizontal", val=1.3),
        Var("angle_of_attack", "rad", "pitch minus flight-path angle", val=0.0),
    )

    def declare_options(self):
        self.options.declare("decay_rate", types=(int, float), default=3.0, lower=0.0,
                             desc="exponent k of exp(-k t/dt); 3 in the seed")
        self.options.declare("normalized", types=bool, default=True,
                             desc="shift and scale the decay so alpha reaches 0 at the end")

    def kernel(self, inputs, derivs):
        return guidance.exponential_decay(inputs, derivs, self.options["decay_rate"],
                                          self.options["normalized"])
