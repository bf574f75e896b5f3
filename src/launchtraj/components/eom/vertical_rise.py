"""Vertical-rise equations of motion for lift-off from rest."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import vertical_rise


class VerticalRiseEomComp(KernelComponent):
    """r' = v, v' = (T - D)/m - g + w^2 r cos(lat)^2, flight-path angle held at 90 deg.

    No 1/v term: starts at speed = 0 exactly. Longitude and latitude stay constant; the mass
    rate comes from propulsion. Neglects the Coriolis tipping (~0.008 deg/s).
    """

    inputs = (
        Var("radius", "m", "distance from the planet centre", val=6.4e6),
        Var("speed", "m/s", "vertical speed relative to the rotating planet", val=10.0),
        Var("mass", "kg", "vehicle mass", val=1.0e5),
        Var("thrust", "N", "thrust magnitude (along the local vertical)", val=1.5e6),
        Var("drag", "N", "drag (downward for upward motion)", val=1.0e2),
        Var("gravity", "m/s**2", "downward radial gravitational acceleration", val=9.8),
        Var("latitude", "rad", "geocentric latitude of the launch site", val=0.0, static=True),
    )
    outputs = (
        Var("radius_rate", "m/s", "rate of radius", val=0.0, rate_of="radius"),
        Var("speed_rate", "m/s**2", "rate of vertical relative speed", val=0.0, rate_of="speed"),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return vertical_rise.rates(inputs, derivs, self.options["planet"].rotation_rate)
