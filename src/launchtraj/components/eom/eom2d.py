"""Planar (equatorial) equations of motion over a rotating planet, seed eq 6.1-6.4."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import eom2d


class Eom2DComp(KernelComponent):
    """Rates of radius, longitude, speed and flight-path angle (seed eq 6.1-6.4).

    Eastward flight in the equatorial plane; the mass rate comes from the propulsion component.
    Singular at speed = 0 (use ``VerticalRiseEomComp`` for lift-off).
    """

    inputs = (
        Var("radius", "m", "distance from the planet centre", val=6.5e6),
        Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),
        Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
            val=0.3),
        Var("mass", "kg", "vehicle mass", val=1.0e5),
        Var("thrust", "N", "thrust magnitude", val=1.5e6),
        Var("drag", "N", "drag, opposite to the relative velocity", val=1.0e4),
        Var("lift", "N", "lift, perpendicular to the relative velocity, towards increasing "
            "flight-path angle", val=1.0e3),
        Var("pitch", "rad", "thrust axis angle above the local horizontal", val=0.35),
        Var("gravity", "m/s**2", "downward radial gravitational acceleration", val=9.8),
    )
    outputs = (
        Var("radius_rate", "m/s", "rate of radius", val=0.0, rate_of="radius"),
        Var("longitude_rate", "rad/s", "rate of longitude", val=0.0, rate_of="longitude"),
        Var("speed_rate", "m/s**2", "rate of relative speed", val=0.0, rate_of="speed"),
        Var("flight_path_angle_rate", "rad/s", "rate of flight-path angle", val=0.0,
            rate_of="flight_path_angle"),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return eom2d.rates(inputs, derivs, self.options["planet"].rotation_rate)
