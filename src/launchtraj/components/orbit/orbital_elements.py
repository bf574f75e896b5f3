"""Orbital elements from the inertial Cartesian state."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import orbit


class OrbitalElementsComp(KernelComponent):
    """Osculating Keplerian elements from inertial position and velocity (point mass, mu).

    Inputs: position (nn, 3) [m], velocity (nn, 3) [m/s], planet-centred inertial frame.
    Outputs (nn,): semi_major_axis [m], eccentricity [-], eccentricity_squared [-],
    inclination [rad], cos_inclination [-], raan [rad], argument_of_perigee [rad] (both in
    [0, 2 pi)), perigee_altitude [m], apogee_altitude [m] (radii minus planet.radius),
    specific_energy [m**2/s**2], angular_momentum [m**2/s] (magnitude).
    Gradients of eccentricity, perigee/apogee altitude and argument_of_perigee are singular at
    e = 0; of inclination, raan and argument_of_perigee at i = 0 (see docs/models.md).
    The scalar defaults make position and velocity parallel: always set both.
    """

    inputs = (
        Var("position", "m", "inertial position vector", val=6.8e6, shape=(3,)),
        Var("velocity", "m/s", "inertial velocity vector", val=4.4e3, shape=(3,)),
    )
    outputs = (
        Var("semi_major_axis", "m", "semi-major axis (negative for a hyperbola)", val=6.8e6),
        Var("eccentricity", None, "eccentricity", val=0.01),
        Var("eccentricity_squared", None, "squared eccentricity (smooth at e = 0)", val=1e-4),
        Var("inclination", "rad", "inclination of the orbit plane to the equator", val=0.5),
        Var("cos_inclination", None, "cosine of the inclination (smooth at i = 0)", val=0.9),
        Var("raan", "rad", "right ascension of the ascending node, [0, 2 pi)", val=1.0),
        Var("argument_of_perigee", "rad", "argument of perigee, [0, 2 pi)", val=1.0),
        Var("perigee_altitude", "m", "perigee radius minus the planet radius", val=2.0e5),
        Var("apogee_altitude", "m", "apogee radius minus the planet radius", val=2.0e5),
        Var("specific_energy", "m**2/s**2", "specific orbital energy v^2/2 - mu/r", val=-2.9e7),
        Var("angular_momentum", "m**2/s", "magnitude of the specific angular momentum",
            val=5.2e10),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        p = self.options["planet"]
        return orbit.cartesian(inputs, derivs, p.mu, p.radius)
