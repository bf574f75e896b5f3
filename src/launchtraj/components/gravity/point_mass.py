"""Point-mass gravity magnitude, seed eq 6.10."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import gravity


class PointMassGravityComp(KernelComponent):
    """Magnitude of point-mass gravity g = mu / r^2 at each node.

    Inputs: radius (nn,) [m]. Outputs: gravity (nn,) [m/s**2], downward positive.
    """

    inputs = (Var("radius", "m", "distance from the planet centre", val=6.5e6),)
    outputs = (Var("gravity", "m/s**2", "downward radial gravitational acceleration", val=9.8),)

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return gravity.point_mass(inputs, derivs, self.options["planet"].mu)
