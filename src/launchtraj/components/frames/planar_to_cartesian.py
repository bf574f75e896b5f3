"""Inertial Cartesian state from the 2D (equatorial, eastward) state."""

from launchtraj.components.frames.spherical_to_cartesian import CARTESIAN_VARS, TIME_VAR
from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import frames


class PlanarToCartesianComp(KernelComponent):
    """(radius, longitude, speed, flight_path_angle) of the 2D EOM at ``time`` -> inertial
    position and velocity (latitude 0, heading 90 deg).
    """

    inputs = (
        TIME_VAR,
        Var("radius", "m", "distance from the planet centre", val=6.5e6),
        Var("longitude", "rad", "east longitude, rotating frame", val=0.4),
        Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),
        Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
            val=0.3),
    )
    outputs = CARTESIAN_VARS

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return frames.planar_to_cartesian(inputs, derivs, self.options["planet"].rotation_rate)
