"""Radial and northward gravity with J2 oblateness, in spherical coordinates."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import gravity


class J2SphericalGravityComp(KernelComponent):
    """Point mass + J2 gravity at (radius, geocentric latitude), for the spherical 3D EOM.

    Inputs: radius (nn,) [m], latitude (nn,) [rad].
    Outputs: gravity (nn,) [m/s**2] downward radial; gravity_north (nn,) [m/s**2] signed.
    """

    inputs = (
        Var("radius", "m", "distance from the planet centre", val=6.5e6),
        Var("latitude", "rad", "geocentric latitude", val=0.5),
    )
    outputs = (
        Var("gravity", "m/s**2", "downward radial gravitational acceleration", val=9.8),
        Var("gravity_north", "m/s**2", "northward gravitational acceleration", val=0.0),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        p = self.options["planet"]
        return gravity.j2_spherical(inputs, derivs, p.mu, p.radius, p.j2)
