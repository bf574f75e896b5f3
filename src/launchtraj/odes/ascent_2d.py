"""The 2D ascent ODE of the seed report: atmosphere, aerodynamics, propulsion, gravity, EOM."""

import openmdao.api as om

from launchtraj.components.aerodynamics.drag_coefficient import DragCoefficientComp
from launchtraj.components.aerodynamics.drag_force import DragForceComp
from launchtraj.components.aerodynamics.dynamic_pressure import DynamicPressureComp
from launchtraj.components.atmosphere.exponential import ExponentialAtmosphereComp
from launchtraj.components.atmosphere.mach import MachNumberComp
from launchtraj.components.atmosphere.standard import StandardAtmosphereComp
from launchtraj.components.eom.altitude import AltitudeComp
from launchtraj.components.eom.eom2d import Eom2DComp
from launchtraj.components.gravity.point_mass import PointMassGravityComp
from launchtraj.components.propulsion.mass_flow import MassFlowComp
from launchtraj.components.propulsion.thrust import ThrustComp
from launchtraj.constants import EARTH, Planet


class Ascent2DODE(om.Group):
    """Seed eq 6.1-6.4 with the models of seed sections 6.2-6.5, vectorized over nodes.

    States: radius, longitude, speed, flight_path_angle, mass. Steering: ``pitch`` comes from
    the guidance component given by option ``guidance`` (a component class taking
    ``flight_path_angle`` and, for time-dependent laws, ``t_phase``/``t_duration``), or is an
    input (a Dymos control) when ``guidance`` is None. Vehicle quantities are promoted inputs:
    isp, mass_flow_max, nozzle_exit_area, engine_count, reference_area,
    drag_coefficient_scale; throttle defaults to 1. No lift (seed section 6.4).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, lower=1)
        self.options.declare("planet", types=Planet, default=EARTH)
        self.options.declare("atmosphere", default="standard",
                             values=("standard", "exponential_a", "exponential_b"),
                             desc="seed 6.3.2 layered standard atmosphere, or exponential a/b")
        self.options.declare("drag_table", default=None, allow_none=True,
                             desc="Cd(Mach) table object or CSV path; None: the shipped table")
        self.options.declare("guidance", default=None, allow_none=True,
                             desc="guidance-law component class giving pitch, or None")
        self.options.declare("guidance_options", types=dict, default={})

    def setup(self):
        nn = self.options["num_nodes"]
        planet = self.options["planet"]
        atmosphere = self.options["atmosphere"]
        self.add_subsystem("altitude", AltitudeComp(num_nodes=nn, planet=planet),
                           promotes=["*"])
        if atmosphere == "standard":
            atmos = StandardAtmosphereComp(num_nodes=nn)
        else:
            # The exponential models give no temperature: Mach uses the standard atmosphere's
            # speed of sound in both cases, so only density and pressure change model.
            self.add_subsystem("sound", StandardAtmosphereComp(num_nodes=nn),
                               promotes_inputs=["altitude"],
                               promotes_outputs=["speed_of_sound"])
            atmos = ExponentialAtmosphereComp(num_nodes=nn, model=atmosphere[-1])
        self.add_subsystem("atmosphere", atmos, promotes=["*"])
        self.add_subsystem("mach", MachNumberComp(num_nodes=nn), promotes=["*"])
        self.add_subsystem("drag_coefficient",
                           DragCoefficientComp(num_nodes=nn, table=self.options["drag_table"]),
                           promotes=["*"])
        self.add_subsystem("dynamic_pressure", DynamicPressureComp(num_nodes=nn),
                           promotes=["*"])
        self.add_subsystem("drag", DragForceComp(num_nodes=nn), promotes=["*"])
        self.add_subsystem("thrust", ThrustComp(num_nodes=nn), promotes=["*"])
        self.add_subsystem("mass_flow", MassFlowComp(num_nodes=nn), promotes=["*"])
        self.add_subsystem("gravity", PointMassGravityComp(num_nodes=nn, planet=planet),
                           promotes=["*"])
        guidance = self.options["guidance"]
        if guidance is not None:
            self.add_subsystem("guidance",
                               guidance(num_nodes=nn, **self.options["guidance_options"]),
                               promotes=["*"])
        # lift (0 N) and throttle (1) keep their shared defaults (launchtraj.variables) unless
        # a phase connects them.
        self.add_subsystem("eom", Eom2DComp(num_nodes=nn, planet=planet), promotes=["*"])
