"""Exponential atmosphere: density (seed eq 6.12) and pressure with one scale height."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.constants import SEA_LEVEL_PRESSURE
from launchtraj.physics import atmosphere


class ExponentialAtmosphereComp(KernelComponent):
    """rho = rho_ref exp(-h/h_scale), p = p_ref exp(-h/h_scale) at each node.

    Inputs: altitude (nn,) [m]. Outputs: density (nn,) [kg/m**3], pressure (nn,) [Pa].
    Options: ``model`` 'a' (h_scale 6.7 km, rho_ref 1.725 kg/m^3) or 'b' (8.4 km, 1.225 kg/m^3)
    of seed section 6.3.1, or None with explicit ``rho_ref`` and ``h_scale``; explicit values
    override the model's. These are model constants, not vehicle quantities, hence options.
    """

    inputs = (Var("altitude", "m", "geometric altitude above the reference sphere", val=1.0e4),)
    outputs = (
        Var("density", "kg/m**3", "air density", val=0.4),
        Var("pressure", "Pa", "ambient pressure", val=3.0e4),
    )

    def declare_options(self):
        self.options.declare("model", default="b", values=("a", "b", None),
                             desc="seed exponential model, or None for custom constants")
        self.options.declare("rho_ref", default=None, types=(int, float), allow_none=True,
                             desc="reference density [kg/m**3] (overrides the model's)")
        self.options.declare("h_scale", default=None, types=(int, float), allow_none=True,
                             desc="scale height [m] (overrides the model's)")
        self.options.declare("p_ref", default=SEA_LEVEL_PRESSURE, types=(int, float),
                             desc="reference pressure [Pa]")

    def kernel(self, inputs, derivs):
        opt = self.options
        base = atmosphere.EXPONENTIAL_MODELS[opt["model"]] if opt["model"] else {}
        params = {k: opt[k] if opt[k] is not None else base.get(k) for k in ("rho_ref", "h_scale")}
        missing = [k for k, v in params.items() if v is None]
        if missing:
            raise ValueError(f"{self.msginfo}: model=None needs options {missing}")
        return atmosphere.exponential_atmosphere(inputs, derivs, p_ref=opt["p_ref"], **params)
