"""Altitude above the spherical planet."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import frames


class AltitudeComp(KernelComponent):
    """altitude = radius - planet.radius."""

    inputs = (Var("radius", "m", "distance from the planet centre", val=6.4e6),)
    outputs = (Var("altitude", "m", "altitude above the reference sphere", val=1.0e4),)

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return frames.altitude(inputs, derivs, self.options["planet"].radius)
