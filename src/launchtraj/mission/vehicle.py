"""The vehicle of a mission: stages in firing order, payload, fairing (seed sections 6.4-6.6).

A stage carries its engines (``count`` identical engines, seed eq 6.22-6.24 per engine), its
dry and propellant masses and its aerodynamic reference area. While a stage burns, the vehicle
is that stage plus everything above it (the later stages, the fairing until it is jettisoned,
the payload); the stage's reference area is the vehicle's.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

import numpy as np

from launchtraj.constants import SEA_LEVEL_PRESSURE
from launchtraj.mission.base import Section
from launchtraj.physics import propulsion


class Engine(Section):
    """One engine type; the stage has ``count`` of them, all burning at one throttle."""

    isp_vacuum_s: float = Field(gt=0.0, description="vacuum specific impulse")
    mass_flow_max_kg_s: float = Field(gt=0.0, description="full-throttle mass flow per engine")
    nozzle_exit_area_m2: float = Field(0.0, ge=0.0, description=(
        "nozzle exit area per engine (ambient-pressure thrust loss, seed eq 6.22)"))
    count: int = Field(1, ge=1, description="number of engines")
    throttle_min: float = Field(1.0, ge=0.0, le=1.0, description=(
        "lowest throttle; 1: full throttle only (free-control phases may throttle down to it)"))

    def _thrust(self, pressure_pa: float) -> dict:
        """The thrust kernel (seed eq 6.22-6.23) at full throttle for all engines."""
        inputs = {"throttle": np.array([1.0]), "engine_count": np.array([float(self.count)]),
                  "mass_flow_max": np.array([self.mass_flow_max_kg_s]),
                  "isp": np.array([self.isp_vacuum_s]),
                  "nozzle_exit_area": np.array([self.nozzle_exit_area_m2]),
                  "pressure": np.array([float(pressure_pa)])}
        return propulsion.thrust(inputs, False)[0]

    @property
    def thrust_vacuum_n(self) -> float:
        """Full-throttle vacuum thrust of all engines [N] (seed eq 6.23)."""
        return float(self._thrust(0.0)["thrust_vacuum"][0])

    def thrust_n(self, pressure_pa: float = SEA_LEVEL_PRESSURE) -> float:
        """Full-throttle thrust of all engines at ambient pressure [N] (seed eq 6.22)."""
        return float(self._thrust(pressure_pa)["thrust"][0])


class Stage(Section):
    """A stage: masses, reference area, engines."""

    name: str = Field(min_length=1, description="stage name, used by the plan")
    dry_mass_kg: float = Field(gt=0.0, description="dry (empty) mass, dropped at separation")
    propellant_mass_kg: float | None = Field(None, gt=0.0, description=(
        "propellant load; when free its starting value (omitted: the ideal-staging estimate "
        "of launchtraj.mission.staging)"))
    propellant_mass_free: bool = Field(False, description=(
        "the propellant load is a design variable (objectives minimum propellant / GLOW)"))
    propellant_mass_min_kg: float | None = Field(None, gt=0.0, description=(
        "lower bound of a free propellant load"))
    propellant_mass_max_kg: float | None = Field(None, gt=0.0, description=(
        "upper bound of a free propellant load"))
    reference_area_m2: float = Field(gt=0.0, description="aerodynamic reference area")
    drag_scale: float = Field(1.0, ge=0.0, description="multiplier on the drag coefficient")
    engine: Engine = Field(description="the stage's engines")

    @model_validator(mode="after")
    def _bounds(self):
        lo, hi, mp = (self.propellant_mass_min_kg, self.propellant_mass_max_kg,
                      self.propellant_mass_kg)
        if mp is None:
            if not self.propellant_mass_free:
                raise ValueError("propellant_mass_kg is required for a fixed load "
                                 "(propellant_mass_free = false)")
            return self
        if lo is not None and hi is not None and not lo < hi:
            raise ValueError(f"propellant_mass_min_kg ({lo}) must be below "
                             f"propellant_mass_max_kg ({hi})")
        if (lo is not None and mp < lo) or (hi is not None and mp > hi):
            raise ValueError(f"propellant_mass_kg ({mp}) is outside its bounds "
                             f"[{lo}, {hi}]")
        return self

    def ode_values(self) -> dict:
        """The ODE's vehicle quantities (``phases.common.VEHICLE_PARAMETERS``), SI."""
        e = self.engine
        return {"isp": e.isp_vacuum_s, "mass_flow_max": e.mass_flow_max_kg_s,
                "nozzle_exit_area": e.nozzle_exit_area_m2, "engine_count": float(e.count),
                "reference_area": self.reference_area_m2, "drag_coefficient_scale": self.drag_scale}

    @property
    def mass_flow_max_kg_s(self) -> float:
        """Full-throttle mass flow of all engines [kg/s]."""
        return self.engine.count * self.engine.mass_flow_max_kg_s

    @property
    def burn_time_s(self) -> float:
        """Full-throttle time to burn the propellant load [s]."""
        return self.propellant_mass_kg / self.mass_flow_max_kg_s

    @property
    def propellant_bounds(self) -> tuple[float, float | None]:
        """(lower, upper) of the propellant load as a design variable [kg]."""
        lo = self.propellant_mass_min_kg or 0.05 * self.propellant_mass_kg
        return lo, self.propellant_mass_max_kg


class Fairing(Section):
    """The payload fairing, jettisoned at the end of the phase whose end event is 'fairing',
    when the condition below is met (one of the three)."""

    mass_kg: float = Field(gt=0.0, description="fairing mass, dropped at jettison")
    jettison: Literal["altitude", "dynamic_pressure", "heat_flux"] = Field(
        "heat_flux", description="jettison condition: an altitude, or the dynamic pressure "
                                 "or the free-molecular heat flux 0.5 rho v^3 falling to a limit")
    altitude_m: float | None = Field(None, gt=0.0, description="jettison altitude")
    dynamic_pressure_pa: float | None = Field(None, gt=0.0, description=(
        "jettison dynamic pressure"))
    heat_flux_w_m2: float | None = Field(1135.0, gt=0.0, description=(
        "jettison free-molecular heat flux (1135 W/m^2 is the value launchers quote)"))

    @model_validator(mode="after")
    def _condition(self):
        key = {"altitude": "altitude_m", "dynamic_pressure": "dynamic_pressure_pa",
               "heat_flux": "heat_flux_w_m2"}[self.jettison]
        if getattr(self, key) is None:
            raise ValueError(f"jettison = {self.jettison!r} needs {key}")
        return self

    @property
    def condition(self) -> tuple[str, float, str]:
        """(ODE output name, value, units) of the jettison condition."""
        return {"altitude": ("altitude", self.altitude_m, "m"),
                "dynamic_pressure": ("dynamic_pressure", self.dynamic_pressure_pa, "Pa"),
                "heat_flux": ("free_molecular_heat_flux", self.heat_flux_w_m2, "W/m**2"),
                }[self.jettison]


class Vehicle(Section):
    """Stages in firing order, payload and an optional fairing."""

    stages: list[Stage] = Field(min_length=1, description="stages, first to fire first")
    payload_mass_kg: float = Field(0.0, ge=0.0, description=(
        "payload mass (the starting value when the objective is maximum payload)"))
    fairing: Fairing | None = Field(None, description="payload fairing (none by default)")

    @model_validator(mode="after")
    def _names(self):
        names = [s.name for s in self.stages]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"stage names must be unique, repeated: {dup}")
        return self

    def stage(self, name: str) -> Stage:
        for s in self.stages:
            if s.name == name:
                return s
        raise KeyError(f"no stage named {name!r}: the vehicle has "
                       f"{[s.name for s in self.stages]}")

    def index(self, name: str) -> int:
        return [s.name for s in self.stages].index(name)

    @property
    def gross_mass_kg(self) -> float:
        """Gross lift-off mass at the starting values [kg]."""
        fairing = self.fairing.mass_kg if self.fairing else 0.0
        return self.payload_mass_kg + fairing + sum(s.dry_mass_kg + s.propellant_mass_kg
                                                    for s in self.stages)
