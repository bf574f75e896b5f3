"""Inertial Cartesian 3-DOF equations of motion."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import eom3d_cartesian


class CartesianEomComp(KernelComponent):
    """position_rate = velocity, velocity_rate = g + (T u + F_aero) / m (inertial frame).

    ``thrust_direction`` is used as given: when the NLP controls its components, constrain its
    norm to 1. Free of the v = 0 and vertical-flight singularities. Mass rate from propulsion.
    """

    inputs = (
        Var("velocity", "m/s", "inertial velocity vector", val=1000.0, shape=(3,)),
        Var("mass", "kg", "vehicle mass", val=1.0e5),
        Var("thrust", "N", "thrust magnitude", val=1.5e6),
        Var("thrust_direction", None, "unit vector of the thrust axis, inertial frame",
            val=0.5773502691896258, shape=(3,)),
        Var("aerodynamic_force", "N", "aerodynamic force vector, inertial frame", val=1.0e3,
            shape=(3,)),
        Var("gravity_acceleration", "m/s**2", "gravitational acceleration vector", val=-5.0,
            shape=(3,)),
    )
    outputs = (
        Var("position_rate", "m/s", "rate of inertial position", val=0.0, shape=(3,),
            rate_of="position"),
        Var("velocity_rate", "m/s**2", "rate of inertial velocity", val=0.0, shape=(3,),
            rate_of="velocity"),
    )

    def kernel(self, inputs, derivs):
        return eom3d_cartesian.rates(inputs, derivs)
