"""The guidance design parameters: one declaration each, read by every layer.

Seed eq 6.32 lists the static design parameters of the guidance laws (section 6.1). Each is
declared here once: its name (the key of a phase's ``design`` table, unit in the name), the
seed's symbol, the SI factor, the default starting value and the default bounds. The phase
builders, the trajectory, the shooting propagation, the initial guess and the config docs all
read this table; nothing else states a bound.

Defaults: the starting values are the seed's table 7 optimum (the seed's shooting result, a
good start for every plan); the bounds are those of seed table 5, except the decay duration's
upper bound, 80 s as in the seed's pseudospectral run (section 7.2, table 10): with the 25 s of
table 5 the collocation optimum of the seed SSTO would sit on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pydantic import Field, model_validator

from launchtraj.mission.base import Section

DEG = math.pi / 180.0


@dataclass(frozen=True)
class DesignParameter:
    """Declaration of one guidance design parameter (values in the key's unit)."""

    key: str
    symbol: str
    factor: float
    default: float
    lower: float
    upper: float
    doc: str

    @property
    def name(self) -> str:
        """The SI name used inside the library (the key without its unit suffix)."""
        for suffix in ("_deg", "_m", "_s"):
            if self.key.endswith(suffix):
                return self.key[: -len(suffix)]
        return self.key


DESIGN_PARAMETERS = {p.key: p for p in (
    DesignParameter("liftoff_altitude_m", "h_lo", 1.0, 212.8, 150.0, 300.0,
                    "altitude ending the vertical lift-off (seed eq 6.5)"),
    DesignParameter("delta_theta_lpo_deg", "Delta theta_lpo", DEG, 1.77, 0.1, 8.0,
                    "pitch-over angle of the linear pitch-over and decay laws (eq 6.6-6.7)"),
    DesignParameter("pitch_over_duration_s", "Delta t_lpo", 1.0, 25.33, 1.0, 40.0,
                    "duration of the linear pitch-over (eq 6.6)"),
    DesignParameter("decay_duration_s", "Delta t_edp", 1.0, 20.0, 1.0, 80.0,
                    "duration of the exponential decay of the angle of attack (eq 6.7)"),
    DesignParameter("xi", "xi", 1.0, -0.01, -1.0, 1.0,
                    "shape parameter of the bilinear tangent law (eq 6.9)"),
    DesignParameter("delta_theta_btl_deg", "Delta theta_btl", DEG, 0.9, -60.0, 60.0,
                    "pitch step into the bilinear tangent law: theta_btl0 - theta(end of "
                    "the previous phase)"),
    DesignParameter("pitch_final_deg", "theta_btl_f", DEG, -36.4, -50.0, 60.0,
                    "final pitch of the bilinear tangent law (eq 6.9)"),
)}
"""Key -> declaration, in the order of seed eq 6.32 (the propellant mass is the stage's)."""

LAW_PARAMETERS = {
    "vertical_liftoff": ("liftoff_altitude_m",),
    "linear_pitch_over": ("delta_theta_lpo_deg", "pitch_over_duration_s"),
    "exponential_decay": ("decay_duration_s",),
    "gravity_turn": (),
    "bilinear_tangent": ("xi", "delta_theta_btl_deg", "pitch_final_deg"),
    "free_control": (),
    "coast": (),
}
"""Phase kind -> its design parameters (the decay shares the pitch-over's angle)."""


class DesignValue(Section):
    """A design parameter's starting value and bounds (unset: the declaration's); ``fixed``
    holds it at ``value`` instead of optimizing it."""

    value: float | None = Field(None, description="starting value (default: seed table 7)")
    lower: float | None = Field(None, description="lower bound (default: seed table 5)")
    upper: float | None = Field(None, description="upper bound (default: seed table 5)")
    fixed: bool = Field(False, description="hold at value instead of optimizing")

    @model_validator(mode="after")
    def _ordered(self):
        lo, hi, v = self.lower, self.upper, self.value
        if lo is not None and hi is not None and not lo < hi:
            raise ValueError(f"lower ({lo}) must be below upper ({hi})")
        for name, b, ok in (("lower", lo, lambda: v >= lo), ("upper", hi, lambda: v <= hi)):
            if v is not None and b is not None and not ok():
                raise ValueError(f"value {v} is outside the bounds ({name} {b})")
        return self


def resolved(key: str, given: DesignValue | None) -> tuple[float, float, float, bool]:
    """(value, lower, upper, fixed) of ``key`` in SI units: ``given`` over the declaration."""
    p = DESIGN_PARAMETERS[key]
    g = given or DesignValue()
    value = p.default if g.value is None else g.value
    lower = p.lower if g.lower is None else g.lower
    upper = p.upper if g.upper is None else g.upper
    if not lower <= value <= upper:
        raise ValueError(f"{key}: value {value} outside [{lower}, {upper}]")
    return value * p.factor, lower * p.factor, upper * p.factor, g.fixed
