"""In-plane orbital elements from the 2D equatorial state of seed eq 6.1-6.4."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import orbit


class OrbitalElements2DComp(KernelComponent):
    """Semi-major axis, eccentricity, perigee/apogee altitude from (r, v, phi) in 2D.

    Speed and flight-path angle are relative to the rotating planet; the motion is eastward in
    the equatorial plane, so the inertial horizontal speed is v cos(phi) + omega r
    (omega = planet.rotation_rate; use a Planet with rotation_rate=0 for a non-rotating model).
    Inputs: radius, speed, flight_path_angle (nn,) [m, m/s, rad].
    Outputs (nn,): semi_major_axis [m], eccentricity [-], eccentricity_squared [-],
    perigee_altitude [m], apogee_altitude [m], specific_energy [m**2/s**2],
    angular_momentum [m**2/s] (signed, positive eastward).
    """

    inputs = (
        Var("radius", "m", "distance from the planet centre", val=6.6e6),
        Var("speed", "m/s", "speed relative to the rotating planet", val=7.0e3),
        Var("flight_path_angle", "rad", "flight-path angle of the relative velocity", val=0.1),
    )
    outputs = (
        Var("semi_major_axis", "m", "semi-major axis (negative for a hyperbola)", val=6.6e6),
        Var("eccentricity", None, "eccentricity", val=0.05),
        Var("eccentricity_squared", None, "squared eccentricity (smooth at e = 0)", val=2.5e-3),
        Var("perigee_altitude", "m", "perigee radius minus the planet radius", val=2.0e5),
        Var("apogee_altitude", "m", "apogee radius minus the planet radius", val=2.0e5),
        Var("specific_energy", "m**2/s**2", "specific orbital energy v^2/2 - mu/r", val=-3.0e7),
        Var("angular_momentum", "m**2/s", "specific angular momentum (signed, about the pole)",
            val=5.0e10),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        p = self.options["planet"]
        return orbit.planar(inputs, derivs, p.mu, p.radius, p.rotation_rate)
