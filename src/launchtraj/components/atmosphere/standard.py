"""Layered standard atmosphere of seed table 2 (eq 6.13-6.18), C1-smoothed."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import atmosphere


class StandardAtmosphereComp(KernelComponent):
    """Temperature, pressure, density and speed of sound at each node's altitude.

    Inputs: altitude (nn,) [m], geometric. Outputs: temperature (nn,) [K], pressure (nn,) [Pa],
    density (nn,) [kg/m**3], speed_of_sound (nn,) [m/s]. Defined for any altitude (beyond the
    -5..710 km fit: log-linear pressure and density, held temperature and speed of sound).
    Option ``gamma``: adiabatic index of the speed of sound, 1.405 (seed) or 1.4 (US76).
    """

    inputs = (Var("altitude", "m", "geometric altitude above the reference sphere", val=1.0e4),)
    outputs = (
        Var("temperature", "K", "air temperature", val=223.0),
        Var("pressure", "Pa", "ambient pressure", val=2.65e4),
        Var("density", "kg/m**3", "air density", val=0.41),
        Var("speed_of_sound", "m/s", "speed of sound", val=300.0),
    )

    def declare_options(self):
        self.options.declare("gamma", default=atmosphere.GAMMA_SEED, types=(int, float), lower=1.0,
                             desc="adiabatic index for the speed of sound (seed 1.405, US76 1.4)")

    def kernel(self, inputs, derivs):
        return atmosphere.standard_atmosphere(inputs, derivs, gamma=self.options["gamma"])
