"""The 2D ascent ODE of the seed report: atmosphere, aerodynamics, propulsion, gravity, EOM."""

import openmdao.api as om

from launchtraj.odes.forces import declare_force_options
from launchtraj.odes.wiring import ode_links


class Ascent2DODE(om.Group):
    """Seed eq 6.1-6.4 with the models of seed sections 6.2-6.5, vectorized over nodes.

    States: radius, longitude, speed, flight_path_angle, mass. Steering: ``pitch`` comes from
    the guidance component given by option ``guidance`` (a component class taking
    ``flight_path_angle`` and, for time-dependent laws, ``t_phase``/``t_duration``), or is an
    input (a Dymos control) when ``guidance`` is None. ``angle_of_attack`` [rad] = pitch -
    flight_path_angle comes from the guidance component, or from ``AngleOfAttackComp`` when
    ``guidance`` is None. Vehicle quantities are promoted inputs: isp, mass_flow_max,
    nozzle_exit_area, engine_count, reference_area, drag_coefficient_scale; throttle defaults
    to 1. No lift (seed section 6.4).

    Path outputs (``odes.wiring.path_links``): axial_acceleration [m/s**2] = (T - D)/m,
    dynamic_pressure_angle_of_attack [Pa*rad] = q alpha, free_molecular_heat_flux [W/m**2] =
    0.5 rho v^3.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, lower=1)
        declare_force_options(self.options)
        self.options.declare("guidance", default=None, allow_none=True,
                             desc="guidance-law component class giving pitch, or None")
        self.options.declare("guidance_options", types=dict, default={})

    def setup(self):
        opts = {k: self.options[k] for k in self.options if k != "num_nodes"}
        # lift (0 N) and throttle (1) keep their shared defaults (launchtraj.variables) unless
        # a phase connects them.
        for link in ode_links("ascent_2d", self.options["num_nodes"], opts):
            link.add_to(self)
