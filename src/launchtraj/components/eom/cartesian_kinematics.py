"""The scalar flight quantities of the inertial Cartesian state: radius, speed relative to the
rotating planet, and the squared norm of the thrust-direction control."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import eom3d_cartesian

_POSITION = Var("position", "m", "inertial position vector", val=4.0e6, shape=(3,))
_VELOCITY = Var("velocity", "m/s", "inertial velocity vector", val=1000.0, shape=(3,))


class CartesianRadiusComp(KernelComponent):
    """radius = |position| (``eom3d_cartesian.radius``)."""

    inputs = (_POSITION,)
    outputs = (Var("radius", "m", "distance from the planet centre", val=6.4e6),)

    def kernel(self, inputs, derivs):
        return eom3d_cartesian.radius(inputs, derivs)


class RelativeSpeedComp(KernelComponent):
    """speed = |v - w x r| regularized at rest (``eom3d_cartesian.relative_speed``): the speed
    the Mach number, the dynamic pressure and the heat flux see."""

    inputs = (_POSITION, _VELOCITY)
    outputs = (Var("speed", "m/s", "speed relative to the rotating planet", val=1000.0),)

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")
        self.options.declare("speed_eps", types=float, default=eom3d_cartesian.SPEED_EPS,
                             lower=0.0, desc="relative speed regularization [m/s]")

    def kernel(self, inputs, derivs):
        return eom3d_cartesian.relative_speed(inputs, derivs,
                                              self.options["planet"].rotation_rate,
                                              self.options["speed_eps"])


class ThrustAxisComp(KernelComponent):
    """thrust_direction = c / |c| of the control vector c, and c . c for its band
    (``eom3d_cartesian.thrust_axis``)."""

    inputs = (Var("thrust_vector", None, "thrust direction control, any nonzero length, "
                  "inertial frame", val=(0.6, 0.0, 0.8), shape=(3,)),)
    outputs = (Var("thrust_direction", None, "unit vector of the thrust axis, inertial frame",
                   val=(0.6, 0.0, 0.8), shape=(3,)),
               Var("thrust_vector_norm", None, "squared norm of the control vector", val=1.0))

    def kernel(self, inputs, derivs):
        return eom3d_cartesian.thrust_axis(inputs, derivs)
