"""Inertial Cartesian state from the spherical rotating state."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import frames

SPHERICAL_VARS = (
    Var("radius", "m", "distance from the planet centre", val=6.5e6),
    Var("longitude", "rad", "east longitude, rotating frame", val=0.4),
    Var("latitude", "rad", "geocentric latitude", val=0.5),
    Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),
    Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
        val=0.3),
    Var("heading", "rad", "relative velocity azimuth, clockwise from north", val=1.2),
)
CARTESIAN_VARS = (
    Var("position", "m", "inertial position vector", val=4.0e6, shape=(3,)),
    Var("velocity", "m/s", "inertial velocity vector", val=1000.0, shape=(3,)),
)
TIME_VAR = Var("time", "s", "time (the rotating and inertial frames coincide at 0)", val=100.0)


class SphericalToCartesianComp(KernelComponent):
    """(radius, longitude, latitude, speed, flight_path_angle, heading) at ``time`` ->
    inertial position and velocity (v_I = v_rel + w x r). For linking phases of different forms.
    """

    inputs = (TIME_VAR, *SPHERICAL_VARS)
    outputs = CARTESIAN_VARS

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return frames.spherical_to_cartesian(inputs, derivs, self.options["planet"].rotation_rate)
