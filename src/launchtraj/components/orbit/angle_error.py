"""The error of an orbital angle against its target (``physics.angles.error``)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import angles


class AngleErrorComp(KernelComponent):
    """sin and cos of ``angle`` - ``target`` (option, rad): a RAAN or argument of perigee
    constrained by sin_error = 0, cos_error >= 0, smooth across the wrap at 2 pi."""

    inputs = (Var("angle", "rad", "the angle (any branch)", val=1.0),)
    outputs = (
        Var("sin_error", None, "sine of angle - target", val=0.0),
        Var("cos_error", None, "cosine of angle - target", val=1.0),
    )

    def declare_options(self):
        self.options.declare("target", types=float, default=0.0, desc="target angle [rad]")

    def kernel(self, inputs, derivs):
        return angles.error(inputs, derivs, self.options["target"])
