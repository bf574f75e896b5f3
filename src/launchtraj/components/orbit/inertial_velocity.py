"""Inertial speed, flight-path angle, inclination and azimuth of a spherical rotating state."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import insertion


class InertialVelocityComp(KernelComponent):
    """Inertial velocity v_rel + w x r of the spherical state, as speed, flight-path angle,
    cosine of the orbit inclination and azimuth (``physics/insertion.py``).

    No longitude or time needed (all four are invariant under the planet's rotation). Partials
    singular where the inertial velocity is vertical.
    """

    inputs = (
        Var("radius", "m", "distance from the planet centre", val=6.5e6),
        Var("latitude", "rad", "geocentric latitude", val=0.5),
        Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),
        Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
            val=0.3),
        Var("heading", "rad", "relative velocity azimuth, clockwise from north", val=1.2),
    )
    outputs = (
        Var("inertial_speed", "m/s", "magnitude of the inertial velocity", val=7.5e3),
        Var("inertial_flight_path_angle", "rad",
            "inertial velocity angle above the local horizontal", val=0.0),
        Var("cos_inclination", None, "cosine of the inclination of the orbit plane", val=0.9),
        Var("inertial_heading", "rad", "inertial velocity azimuth, clockwise from north",
            val=1.2),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return insertion.inertial_velocity(inputs, derivs, self.options["planet"].rotation_rate)
