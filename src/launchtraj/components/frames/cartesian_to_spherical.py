"""Spherical rotating state from the inertial Cartesian state."""

from launchtraj.components.frames.spherical_to_cartesian import (
    CARTESIAN_VARS,
    SPHERICAL_VARS,
    TIME_VAR,
)
from launchtraj.components.kernel_component import KernelComponent
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import frames


class CartesianToSphericalComp(KernelComponent):
    """Inertial position and velocity at ``time`` -> spherical rotating state.

    Singular at zero relative speed, vertical flight (heading) and the poles (longitude);
    longitude is returned in (-pi, pi].
    """

    inputs = (TIME_VAR, *CARTESIAN_VARS)
    outputs = SPHERICAL_VARS

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return frames.cartesian_to_spherical(inputs, derivs, self.options["planet"].rotation_rate)
