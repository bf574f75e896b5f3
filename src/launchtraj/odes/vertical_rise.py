"""Vertical-rise ODE for the lift-off phase: the models of the 2D ascent with a 1D EOM."""

import openmdao.api as om

from launchtraj.odes.forces import declare_force_options
from launchtraj.odes.wiring import ode_links


class VerticalRiseODE(om.Group):
    """Vertical lift-off (seed eq 6.5, section 6.1.1) from rest, vectorized over nodes.

    The same atmosphere, aerodynamic, propulsion and gravity models as ``Ascent2DODE``, with
    ``VerticalRiseEomComp`` instead of the 2D EOM: pitch and flight-path angle are held at
    90 deg, so there is no 1/v term and the phase starts at speed = 0 exactly.

    States: radius, speed, mass (no longitude, no flight-path angle: both are constant).
    Vehicle quantities are promoted inputs as in ``Ascent2DODE``; ``latitude`` (static, rad)
    is the launch-site latitude of the centripetal term. Throttle defaults to 1.

    Path outputs as in ``Ascent2DODE`` (``odes.wiring.path_links``), so every phase has
    the same timeseries names: axial_acceleration [m/s**2] = (T - D)/m, free_molecular_heat_flux
    [W/m**2] = 0.5 rho v^3 and dynamic_pressure_angle_of_attack [Pa*rad], which is 0 here:
    thrust and velocity are both vertical, so no component gives ``angle_of_attack`` and that
    input keeps its shared default of 0 rad (``launchtraj.variables``). It stays an input so the
    q alpha relation is the same component in every phase; do not connect it.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, lower=1)
        declare_force_options(self.options)

    def setup(self):
        opts = {k: self.options[k] for k in self.options if k != "num_nodes"}
        for link in ode_links("vertical_rise", self.options["num_nodes"], opts):
            link.add_to(self)
