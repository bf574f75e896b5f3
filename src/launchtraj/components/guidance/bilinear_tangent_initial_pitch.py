"""Initial pitch of the bilinear tangent phase, seed section 6.1.5."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import guidance


class BilinearTangentInitialPitchComp(KernelComponent):
    """pitch_initial = pitch_gravity_turn_end + delta_theta_btl (seed section 6.1.5).

    A linkage helper for the trajectory: its output feeds the bilinear tangent phase's
    ``pitch_initial`` parameter, so theta_btl0 follows the gravity-turn end state instead of
    being a copied number. Use num_nodes=1. Inputs: pitch_gravity_turn_end (nn,) [rad],
    delta_theta_btl (nn,) [rad]. Outputs: pitch_initial (nn,) [rad].
    """

    inputs = (
        Var("pitch_gravity_turn_end", "rad", "pitch at the end of the gravity turn", val=0.5),
        Var("delta_theta_btl", "rad", "pitch step at the start of the bilinear tangent phase",
            val=0.1),
    )
    outputs = (Var("pitch_initial", "rad", "pitch at the start of the bilinear tangent phase",
                   val=0.6),)

    def kernel(self, inputs, derivs):
        return guidance.bilinear_tangent_initial_pitch(inputs, derivs)
