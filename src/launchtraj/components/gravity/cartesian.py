"""Inertial gravitational acceleration vector (point mass, optional J2), Cartesian form."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import gravity


class CartesianGravityComp(KernelComponent):
    """Gravitational acceleration vector in the planet-centred inertial frame.

    Inputs: position (nn, 3) [m]. Outputs: gravity_acceleration (nn, 3) [m/s**2].
    Option ``j2`` switches the oblateness term on (uses ``planet.j2``).
    """

    inputs = (Var("position", "m", "inertial position vector", val=4.0e6, shape=(3,)),)
    outputs = (Var("gravity_acceleration", "m/s**2", "gravitational acceleration vector",
                   val=0.0, shape=(3,)),)

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")
        self.options.declare("j2", types=bool, default=False, desc="include the J2 term")

    def kernel(self, inputs, derivs):
        p = self.options["planet"]
        j2 = p.j2 if self.options["j2"] else 0.0
        return gravity.cartesian(inputs, derivs, p.mu, p.radius, j2)
