"""Spherical 3-DOF equations of motion over a rotating planet, with wind-frame forces."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import eom3d_spherical


class SphericalEomComp(KernelComponent):
    """Rates of radius, longitude, latitude, speed, flight-path angle and heading.

    Full Coriolis and centripetal terms of the rotating planet (Vinh); forces enter as
    components in the wind frame (from ``PitchYawSteeringComp`` or ``AlphaBankSteeringComp``);
    gravity as radial and northward components. The mass rate comes from propulsion.
    Singular at speed = 0, vertical flight (heading) and the poles.
    """

    inputs = (
        Var("radius", "m", "distance from the planet centre", val=6.5e6),
        Var("latitude", "rad", "geocentric latitude", val=0.5),
        Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),
        Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
            val=0.3),
        Var("heading", "rad", "relative velocity azimuth, clockwise from north", val=1.2),
        Var("mass", "kg", "vehicle mass", val=1.0e5),
        Var("force_along", "N", "applied force along the relative velocity", val=1.0e6),
        Var("force_normal", "N", "applied force normal to the relative velocity in the vertical "
            "plane, towards increasing flight-path angle", val=1.0e4),
        Var("force_lateral", "N", "applied horizontal force normal to the relative velocity, "
            "towards increasing heading", val=1.0e3),
        Var("gravity", "m/s**2", "downward radial gravitational acceleration", val=9.8),
        Var("gravity_north", "m/s**2", "northward gravitational acceleration", val=0.0),
    )
    outputs = (
        Var("radius_rate", "m/s", "rate of radius", val=0.0, rate_of="radius"),
        Var("longitude_rate", "rad/s", "rate of longitude", val=0.0, rate_of="longitude"),
        Var("latitude_rate", "rad/s", "rate of latitude", val=0.0, rate_of="latitude"),
        Var("speed_rate", "m/s**2", "rate of relative speed", val=0.0, rate_of="speed"),
        Var("flight_path_angle_rate", "rad/s", "rate of flight-path angle", val=0.0,
            rate_of="flight_path_angle"),
        Var("heading_rate", "rad/s", "rate of heading", val=0.0, rate_of="heading"),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")
        self.options.declare("heading_state", types=bool, default=True,
                             desc="False: the heading is held (an input), its rate is not "
                                  "declared as a state rate to Dymos")

    def rate_tag(self, var):
        if var.rate_of == "heading" and not self.options["heading_state"]:
            return None
        return var.rate_of

    def kernel(self, inputs, derivs):
        return eom3d_spherical.rates(inputs, derivs, self.options["planet"].rotation_rate)
