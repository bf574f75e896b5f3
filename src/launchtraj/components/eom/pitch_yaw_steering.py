"""Wind-frame force components for thrust steered by pitch and yaw."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import steering

_FORCES = (
    Var("force_along", "N", "applied force along the relative velocity", val=1.0e6),
    Var("force_normal", "N", "applied force normal to the relative velocity in the vertical "
        "plane, towards increasing flight-path angle", val=0.0),
    Var("force_lateral", "N", "applied horizontal force normal to the relative velocity, "
        "towards increasing heading", val=0.0),
)


class PitchYawSteeringComp(KernelComponent):
    """Thrust at elevation ``pitch`` and azimuth heading + ``yaw_offset``; lift along the normal
    axis only (exact for a zero offset). See ``physics/steering.py``.
    """

    inputs = (
        Var("thrust", "N", "thrust magnitude", val=1.5e6),
        Var("drag", "N", "drag, opposite to the relative velocity", val=1.0e4),
        Var("lift", "N", "signed lift along the normal axis", val=1.0e3),
        Var("pitch", "rad", "thrust axis angle above the local horizontal", val=0.35),
        Var("yaw_offset", "rad", "thrust axis azimuth less the velocity's, clockwise",
            val=0.1),
        Var("flight_path_angle", "rad", "relative velocity angle above the local horizontal",
            val=0.3),
    )
    outputs = _FORCES

    def kernel(self, inputs, derivs):
        return steering.pitch_yaw(inputs, derivs)
