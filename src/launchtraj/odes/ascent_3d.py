"""The 3D ascent ODE: the seed's models over the rotating planet with the spherical EOM."""

import openmdao.api as om

from launchtraj.odes.forces import declare_force_options
from launchtraj.odes.wiring import ode_links


class Ascent3DODE(om.Group):
    """Spherical 3-DOF flight (``physics.eom3d_spherical``) with the models of the 2D ascent,
    vectorized over nodes.

    States: radius, longitude, latitude, speed, flight_path_angle, heading, mass; with
    ``hold=True`` the heading is an input (a phase parameter) that the thrust holds by a
    lateral component (``physics.steering.heading_hold``), for the phases that start
    vertical. Pitch comes from the ``guidance`` component or is an input (a control);
    ``yaw='free'`` adds the thrust azimuth's offset from the velocity's, ``yaw_offset``, as
    an input (a control) instead of the
    thrust in the velocity's vertical plane. Gravity: option ``gravity`` ('point_mass' or
    'j2'). Outputs for the orbit conditions: inertial_speed [m/s],
    inertial_flight_path_angle [rad], inertial_heading [rad], cos_inclination [-]
    (``physics.insertion``); path outputs as the 2D ODE's (``odes.wiring.path_links``).
    At the equator with heading 90 deg it reduces to ``Ascent2DODE`` (tested).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, lower=1)
        declare_force_options(self.options)
        self.options.declare("guidance", default=None, allow_none=True,
                             desc="guidance-law component class giving pitch, or None")
        self.options.declare("guidance_options", types=dict, default={})
        self.options.declare("hold", types=bool, default=False,
                             desc="hold the heading (an input) by steering the thrust")
        self.options.declare("yaw", default="plane", values=("plane", "free"),
                             desc="'free': the thrust azimuth offset is the input "
                                  "'yaw_offset'")

    def setup(self):
        opts = {k: self.options[k] for k in self.options if k not in ("num_nodes", "hold")}
        kind = "ascent_3d_hold" if self.options["hold"] else "ascent_3d"
        for link in ode_links(kind, self.options["num_nodes"], opts):
            link.add_to(self)
