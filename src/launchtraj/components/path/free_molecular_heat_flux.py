"""Free-molecular-flow heat flux, fairing jettison (eq PQ-4, ``physics/path_quantities.py``)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import path_quantities


class FreeMolecularHeatFluxComp(KernelComponent):
    """free_molecular_heat_flux = 0.5 density speed^3 at each node (eq PQ-4).

    The fairing-jettison condition of launcher user's manuals (e.g. below 1135 W/m**2).
    Inputs: density (nn,) [kg/m**3], speed (nn,) [m/s] (relative to the atmosphere).
    Outputs: free_molecular_heat_flux (nn,) [W/m**2].
    """

    inputs = (
        Var("density", "kg/m**3", "atmospheric density", val=1.0e-6),
        Var("speed", "m/s", "speed relative to the rotating atmosphere", val=2000.0),
    )
    outputs = (Var("free_molecular_heat_flux", "W/m**2",
                   "free-molecular heat flux 0.5 rho v^3", val=4000.0),)

    def kernel(self, inputs, derivs):
        return path_quantities.free_molecular_heat_flux(inputs, derivs)
