"""Vertical-rise ODE for the lift-off phase: the models of the 2D ascent with a 1D EOM."""

import openmdao.api as om

from launchtraj.components.aerodynamics.drag_coefficient import DragCoefficientComp
from launchtraj.components.aerodynamics.drag_force import DragForceComp
from launchtraj.components.aerodynamics.dynamic_pressure import DynamicPressureComp
from launchtraj.components.atmosphere.exponential import ExponentialAtmosphereComp
from launchtraj.components.atmosphere.mach import MachNumberComp
from launchtraj.components.atmosphere.standard import StandardAtmosphereComp
from launchtraj.components.eom.altitude import AltitudeComp
from launchtraj.components.eom.vertical_rise import VerticalRiseEomComp
from launchtraj.components.gravity.point_mass import PointMassGravityComp
from launchtraj.components.propulsion.mass_flow import MassFlowComp
from launchtraj.components.propulsion.thrust import ThrustComp
from launchtraj.constants import EARTH, Planet


class VerticalRiseODE(om.Group):
    """Vertical lift-off (seed eq 6.5, section 6.1.1) from rest, vectorized over nodes.

    The same atmosphere, aerodynamic, propulsion and gravity models as ``Ascent2DODE``, with
    ``VerticalRiseEomComp`` instead of the 2D EOM: pitch and flight-path angle are held at
    90 deg, so there is no 1/v term and the phase starts at speed = 0 exactly.

    States: radius, speed, mass (no longitude, no flight-path angle: both are constant).
    Vehicle quantities are promoted inputs as in ``Ascent2DODE``; ``latitude`` (static, rad)
    is the launch-site latitude of the centripetal term. Throttle defaults to 1.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, lower=1)
        self.options.declare("planet", types=Planet, default=EARTH)
        self.options.declare("atmosphere", default="standard",
                             values=("standard", "exponential_a", "exponential_b"),
                             desc="seed 6.3.2 layered standard atmosphere, or exponential a/b")
        self.options.declare("drag_table", default=None, allow_none=True,
                             desc="Cd(Mach) table object or CSV path; None: the shipped table")

    def setup(self):
        nn = self.options["num_nodes"]
        planet = self.options["planet"]
        atmosphere = self.options["atmosphere"]
        self.add_subsystem("altitude", AltitudeComp(num_nodes=nn, planet=planet),
                           promotes=["*"])
        if atmosphere == "standard":
            atmos = StandardAtmosphereComp(num_nodes=nn)
        else:
            # As in Ascent2DODE: the exponential models give no temperature, Mach uses the
            # standard atmosphere's speed of sound.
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
        self.add_subsystem("eom", VerticalRiseEomComp(num_nodes=nn, planet=planet),
                           promotes=["*"])
