"""Planet and unit constants: the one place they are defined.

Defaults follow the seed report (section 6.2) so its SSTO case is reproduced: GM = 3.986004e14
m^3/s^2 and a spherical Earth of radius 6378.135 km. The rotation rate is the sidereal rate and
J2 the EGM/WGS value; G0 is the standard gravity that *defines* specific impulse (the seed rounds
it to 9.8 m/s^2, a 0.07 % difference in thrust for a given Isp).
"""

from dataclasses import dataclass

G0 = 9.80665
"""Standard gravity [m/s^2], used in T_vac = G0 * Isp * mdot (seed eq 6.23)."""

SEA_LEVEL_PRESSURE = 101325.0
"""Standard sea-level pressure [Pa]: base of the layered atmosphere, sea-level thrust checks."""


@dataclass(frozen=True)
class Planet:
    """A rotating spherical planet with optional J2 oblateness.

    Attributes
    ----------
    mu : float
        Gravitational parameter GM [m^3/s^2].
    radius : float
        Reference (equatorial) radius, also the sea-level radius [m].
    rotation_rate : float
        Sidereal rotation rate about the polar axis [rad/s].
    j2 : float
        Second zonal harmonic [-]; used only by the J2 gravity model.
    """

    mu: float
    radius: float
    rotation_rate: float
    j2: float = 0.0

    @property
    def surface_gravity(self) -> float:
        """Point-mass gravity at the reference radius [m/s^2] (seed eq 6.10 at r = radius)."""
        return self.mu / self.radius**2


EARTH = Planet(mu=3.986004e14, radius=6378.135e3, rotation_rate=7.2921151467e-5, j2=1.08263e-3)
"""Earth as in the seed report (GM, radius), sidereal rotation, J2 = 1.08263e-3."""
