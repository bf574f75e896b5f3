"""Aerodynamic force vector in the inertial frame, for the Cartesian EOM."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import EARTH, Planet
from launchtraj.physics import eom3d_cartesian


class CartesianAeroForceComp(KernelComponent):
    """Drag along the Earth-relative velocity and lift towards the thrust axis, as a vector.

    v_rel = v - w x r; drag -q S C_D v_rel/|v_rel|, lift q S C_La (|v_rel|^2 u - (u.v_rel) v_rel)
    / |v_rel|^2, written without any division by |v_rel| so it is regular on the pad.
    ``relative_speed`` is sqrt(|v_rel|^2 + eps^2) (option ``speed_eps``), for Mach.
    """

    inputs = (
        Var("position", "m", "inertial position vector", val=4.0e6, shape=(3,)),
        Var("velocity", "m/s", "inertial velocity vector", val=1000.0, shape=(3,)),
        Var("density", "kg/m**3", "air density", val=0.5),
        Var("drag_coefficient", None, "drag coefficient", val=0.3),
        Var("reference_area", "m**2", "aerodynamic reference area", val=10.0, static=True),
        Var("lift_slope", "1/rad", "lift coefficient slope C_La (0: no lift)", val=0.0),
        Var("thrust_direction", None, "unit vector of the body (thrust) axis, inertial frame",
            val=0.5773502691896258, shape=(3,)),
    )
    outputs = (
        Var("aerodynamic_force", "N", "aerodynamic force vector, inertial frame", val=0.0,
            shape=(3,)),
        Var("relative_speed", "m/s", "regularized speed relative to the rotating planet",
            val=1000.0),
        Var("dynamic_pressure", "Pa", "dynamic pressure of the relative velocity", val=1.0e4),
    )

    def declare_options(self):
        self.options.declare("planet", types=Planet, default=EARTH, desc="planet constants")
        self.options.declare("speed_eps", types=float, default=eom3d_cartesian.SPEED_EPS,
                             lower=0.0, desc="relative speed regularization [m/s]")

    def kernel(self, inputs, derivs):
        return eom3d_cartesian.aero_force(inputs, derivs, self.options["planet"].rotation_rate,
                                          self.options["speed_eps"])
