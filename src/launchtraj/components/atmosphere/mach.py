"""Mach number from speed and local speed of sound, seed eq 6.19."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import atmosphere


class MachNumberComp(KernelComponent):
    """M = v / a at each node.

    Inputs: speed (nn,) [m/s] relative to the air (the planet-relative speed, no wind),
    speed_of_sound (nn,) [m/s]. Outputs: mach (nn,) [-].
    """

    inputs = (
        Var("speed", "m/s", "speed relative to the rotating planet", val=300.0),
        Var("speed_of_sound", "m/s", "local speed of sound", val=300.0),
    )
    outputs = (Var("mach", None, "Mach number", val=1.0),)

    def kernel(self, inputs, derivs):
        return atmosphere.mach_number(inputs, derivs)
