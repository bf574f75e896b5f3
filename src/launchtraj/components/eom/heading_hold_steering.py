"""Wind-frame force components for thrust steered to hold the heading (3D vertical starts)."""

from launchtraj.components.eom.pitch_yaw_steering import _FORCES
from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import steering


class HeadingHoldSteeringComp(KernelComponent):
    """Lateral thrust that makes the heading rate zero, the rest of the thrust at
    ``angle_of_attack`` in the vertical plane of the velocity, lift along the normal axis.

    Regular at vertical flight, where the heading equation of ``SphericalEomComp`` is singular;
    needs thrust > |force_lateral| (burning phases). See ``physics/steering.py``.
    """

    inputs = (
        Var("thrust", "N", "thrust magnitude", val=1.5e6),
        Var("drag", "N", "drag, opposite to the relative velocity", val=1.0e4),
        Var("lift", "N", "signed lift along the normal axis", val=1.0e3),
        Var("angle_of_attack", "rad", "angle between the in-plane thrust and the relative "
            "velocity, in the vertical plane", val=0.05),
        Var("mass", "kg", "vehicle mass", val=1.0e5),
        Var("radius", "m", "distance from the planet centre", val=6.5e6),
        Var("latitude", "rad", "geocentric latitude", val=0.5),
        Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),
        Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
            val=0.3),
        Var("heading", "rad", "relative velocity azimuth, clockwise from north", val=1.2),
        Var("gravity_north", "m/s**2", "northward gravitational acceleration", val=0.0),
    )
    outputs = _FORCES

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")

    def kernel(self, inputs, derivs):
        return steering.heading_hold(inputs, derivs, self.options["planet"].rotation_rate)
