"""The models a mission flies through: planet, gravity, atmosphere, aerodynamics."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from launchtraj.constants import EARTH, Planet
from launchtraj.mission.base import Section


class PlanetModel(Section):
    """Planet constants (default: the seed's Earth, ``launchtraj.constants.EARTH``)."""

    mu_m3_s2: float = Field(EARTH.mu, gt=0.0, description="gravitational parameter GM")
    radius_m: float = Field(EARTH.radius, gt=0.0, description="reference (sea-level) radius")
    rotation_rate_rad_s: float = Field(EARTH.rotation_rate, ge=0.0, description=(
        "sidereal rotation rate"))
    j2: float = Field(EARTH.j2, ge=0.0, description="J2 (3D gravity only)")

    @property
    def planet(self) -> Planet:
        return Planet(mu=self.mu_m3_s2, radius=self.radius_m,
                      rotation_rate=self.rotation_rate_rad_s, j2=self.j2)


class AtmosphereModel(Section):
    """'standard': seed table 2 made C1 (seed 6.3.2); 'exponential_a'/'_b': seed 6.3.1;
    'exponential': density_ref exp(-h / H) and pressure_ref exp(-h / H)."""

    model: Literal["standard", "exponential_a", "exponential_b", "exponential"] = Field(
        "standard", description="atmosphere model")
    gamma: float | None = Field(None, gt=1.0, description=(
        "'standard': ratio of specific heats of the speed of sound (default 1.405, the seed's)"))
    density_ref_kg_m3: float | None = Field(None, gt=0.0, description=(
        "'exponential': sea-level density"))
    scale_height_m: float | None = Field(None, gt=0.0, description="'exponential': scale height")
    pressure_ref_pa: float | None = Field(None, gt=0.0, description=(
        "'exponential*': sea-level pressure (default 101325 Pa)"))

    @model_validator(mode="after")
    def _keys(self):
        given = {k for k in ("gamma", "density_ref_kg_m3", "scale_height_m", "pressure_ref_pa")
                 if getattr(self, k) is not None}
        allowed = {"standard": {"gamma"},
                   "exponential": {"density_ref_kg_m3", "scale_height_m", "pressure_ref_pa"}
                   }.get(self.model, {"pressure_ref_pa"})
        extra = sorted(given - allowed)
        if extra:
            raise ValueError(f"{extra} do not apply to model = {self.model!r}")
        if self.model == "exponential" and not {"density_ref_kg_m3", "scale_height_m"} <= given:
            raise ValueError("model = 'exponential' needs density_ref_kg_m3 and scale_height_m")
        return self

    def ode_options(self) -> dict:
        """The ODE groups' ``atmosphere`` / ``atmosphere_options`` (``odes.forces``)."""
        opts = {}
        if self.gamma is not None:
            opts["gamma"] = self.gamma
        if self.density_ref_kg_m3 is not None:
            opts["rho_ref"] = self.density_ref_kg_m3
        if self.scale_height_m is not None:
            opts["h_scale"] = self.scale_height_m
        if self.pressure_ref_pa is not None:
            opts["p_ref"] = self.pressure_ref_pa
        return {"atmosphere": self.model, "atmosphere_options": opts}


class AerodynamicsModel(Section):
    """Drag: a Cd(Mach) table (PCHIP, flat past its ends) or a constant Cd; no lift."""

    drag: Literal["table", "constant"] = Field("table", description="drag model")
    drag_table: str | None = Field(None, description=(
        "CSV of Mach, Cd (default: the shipped M-V launcher table)"))
    drag_coefficient: float | None = Field(None, ge=0.0, description="constant Cd")

    @model_validator(mode="after")
    def _keys(self):
        if self.drag == "constant" and self.drag_coefficient is None:
            raise ValueError("drag = 'constant' needs drag_coefficient")
        if self.drag == "constant" and self.drag_table is not None:
            raise ValueError("drag = 'constant' takes no drag_table")
        if self.drag == "table" and self.drag_coefficient is not None:
            raise ValueError("drag = 'table' takes no drag_coefficient (use drag = 'constant')")
        return self

    def ode_options(self) -> dict:
        """The ODE groups' ``drag_table`` / ``drag_coefficient`` options."""
        return {"drag_table": None if self.drag_table is None else str(self.drag_table),
                "drag_coefficient": self.drag_coefficient}


class Environment(Section):
    """Planet, gravity, atmosphere and aerodynamics."""

    planet: PlanetModel = Field(default_factory=PlanetModel, description="planet constants")
    gravity: Literal["point_mass", "j2"] = Field("point_mass", description=(
        "gravity model: point mass (seed eq 6.10) or, in 3D, point mass + J2 oblateness "
        "(radial and northward components)"))
    atmosphere: AtmosphereModel = Field(default_factory=AtmosphereModel, description=(
        "atmosphere model"))
    aerodynamics: AerodynamicsModel = Field(default_factory=AerodynamicsModel, description=(
        "aerodynamic model"))

    def ode_options(self) -> dict:
        """Every model option the ODE groups take (``odes.forces.declare_force_options``)."""
        return {"planet": self.planet.planet, **self.atmosphere.ode_options(),
                **self.aerodynamics.ode_options(), "gravity": self.gravity}
