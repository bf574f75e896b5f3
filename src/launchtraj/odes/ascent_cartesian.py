"""The inertial Cartesian ascent ODE: the models of the other forms on position and velocity."""

import openmdao.api as om

from launchtraj.odes.forces import declare_force_options
from launchtraj.odes.wiring import ode_links


class AscentCartesianODE(om.Group):
    """3-DOF flight in the planet-centred inertial frame (``physics.eom3d_cartesian``),
    vectorized over nodes: states position (3,) [m], velocity (3,) [m/s], mass [kg]; controls
    ``thrust_vector`` (3,), whose direction (``thrust_direction``, normalized here) the thrust
    takes in the inertial frame, and ``throttle``. Free of
    the v = 0 and vertical-flight singularities of the spherical form: it flies from rest on
    the pad. The frame is the rotating frame at t = 0 (x through the prime meridian at lift-off,
    z to the north pole), as for the orbit conditions (``physics.frames``). Outputs: radius,
    altitude, speed (relative to the rotating air), dynamic_pressure, thrust, mass_flow,
    free_molecular_heat_flux, thrust_direction, thrust_vector_norm (c . c, kept in a band by
    the phase)."""

    def initialize(self):
        self.options.declare("num_nodes", types=int, lower=1)
        declare_force_options(self.options)

    def setup(self):
        opts = {k: self.options[k] for k in self.options if k != "num_nodes"}
        for link in ode_links("ascent_cartesian", self.options["num_nodes"], opts):
            link.add_to(self)
