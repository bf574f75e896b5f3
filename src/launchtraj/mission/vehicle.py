"""The vehicle of a mission: stages in firing order, strap-on booster groups, payload, fairing
(seed sections 6.4-6.6).

A stage carries its engines (``count`` identical engines, seed eq 6.22-6.24 per engine), its
dry and propellant masses and its aerodynamic reference area. While a stage burns, the vehicle
is that stage plus everything above it (the later stages, the fairing until it is jettisoned,
the payload); the stage's reference area is the vehicle's. A booster group (``BoosterGroup``)
is ``count`` identical strap-on boosters that burn, at full thrust, beside the core stage in
the phases that name the group, and are dropped when they burn out; while attached they add
their reference-area share to the core's.

An engine is given by its vacuum Isp and mass flow, or by its vacuum thrust with one of them;
a sea-level thrust gives the nozzle exit area (seed eq 6.22 at sea-level pressure).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

import numpy as np

from launchtraj.constants import G0, SEA_LEVEL_PRESSURE
from launchtraj.mission.base import Section
from launchtraj.physics import propulsion


CONSISTENCY_RTOL = 1.0e-6
"""Relative tolerance between an engine's thrusts and its Isp, mass flow and exit area when
all are given (a dumped and reloaded engine has all; figures rounded to 7 digits pass)."""


def _engine_from_thrust(data):
    """Isp, mass flow and nozzle exit area of an engine given by its thrusts (per engine):
    T_vac = G0 Isp mdot (seed eq 6.23), T_sl = T_vac - A_e p_sl (eq 6.22)."""
    if not isinstance(data, dict) or data.get("thrust_vacuum_n") is None:
        if isinstance(data, dict) and data.get("thrust_sea_level_n") is not None:
            raise ValueError("thrust_sea_level_n needs thrust_vacuum_n (the exit area is "
                             "their difference over the sea-level pressure)")
        return data
    t_vac, t_sl = data["thrust_vacuum_n"], data.get("thrust_sea_level_n")
    if not isinstance(t_vac, (int, float)) or t_vac <= 0 or (
            t_sl is not None and (not isinstance(t_sl, (int, float)) or t_sl <= 0)):
        return data  # the field validation reports it
    isp, mdot = data.get("isp_vacuum_s"), data.get("mass_flow_max_kg_s")
    out = dict(data)
    if isp is None and mdot is None:
        raise ValueError("an engine given by thrust_vacuum_n needs isp_vacuum_s or "
                         "mass_flow_max_kg_s too")
    derived = {}
    if isp is None:
        derived["isp_vacuum_s"] = t_vac / (G0 * mdot)
    elif mdot is None:
        derived["mass_flow_max_kg_s"] = t_vac / (G0 * isp)
    elif abs(G0 * isp * mdot - t_vac) > CONSISTENCY_RTOL * t_vac:
        raise ValueError(f"thrust_vacuum_n ({t_vac:.7g} N) differs from G0 isp_vacuum_s "
                         f"mass_flow_max_kg_s ({G0 * isp * mdot:.7g} N) by more than "
                         f"{CONSISTENCY_RTOL:g} of it: give two of the three")
    if t_sl is not None:
        if t_sl > t_vac:
            raise ValueError(f"thrust_sea_level_n ({t_sl:g} N) exceeds thrust_vacuum_n "
                             f"({t_vac:g} N)")
        area = (t_vac - t_sl) / SEA_LEVEL_PRESSURE
        given = data.get("nozzle_exit_area_m2")
        if given is not None and abs(given - area) > CONSISTENCY_RTOL * max(area, 1.0):
            raise ValueError(f"nozzle_exit_area_m2 ({given:g} m^2) differs from the "
                             f"{area:g} m^2 the two thrusts give: give one")
        derived["nozzle_exit_area_m2"] = area
    out.update(derived)
    return out


class Engine(Section):
    """One engine type; the stage (or booster) has ``count`` of them, all burning at one
    throttle. Give two of vacuum thrust, Isp and mass flow (the table's required Isp or mass
    flow may be the one thrust_vacuum_n gives); a sea-level thrust, or the nozzle exit area,
    for the ambient-pressure loss."""

    isp_vacuum_s: float = Field(gt=0.0, description="vacuum specific impulse")
    mass_flow_max_kg_s: float = Field(gt=0.0, description="full-throttle mass flow per engine")
    nozzle_exit_area_m2: float = Field(0.0, ge=0.0, description=(
        "nozzle exit area per engine (ambient-pressure thrust loss, seed eq 6.22)"))
    thrust_vacuum_n: float | None = Field(None, gt=0.0, description=(
        "vacuum thrust per engine at full throttle: with isp_vacuum_s or mass_flow_max_kg_s, "
        "gives the other"))
    thrust_sea_level_n: float | None = Field(None, gt=0.0, description=(
        "sea-level thrust per engine at full throttle: with thrust_vacuum_n, gives "
        "nozzle_exit_area_m2"))
    count: int = Field(1, ge=1, description="number of engines")
    throttle_min: float = Field(1.0, ge=0.0, le=1.0, description=(
        "lowest throttle; 1: full throttle only (free-control phases may throttle down to it)"))

    @model_validator(mode="before")
    @classmethod
    def _from_thrust(cls, data):
        return _engine_from_thrust(data)

    def _thrust(self, pressure_pa: float) -> dict:
        """The thrust kernel (seed eq 6.22-6.23) at full throttle for all engines."""
        inputs = {"throttle": np.array([1.0]), "engine_count": np.array([float(self.count)]),
                  "mass_flow_max": np.array([self.mass_flow_max_kg_s]),
                  "isp": np.array([self.isp_vacuum_s]),
                  "nozzle_exit_area": np.array([self.nozzle_exit_area_m2]),
                  "pressure": np.array([float(pressure_pa)])}
        return propulsion.thrust(inputs, False)[0]

    @property
    def total_thrust_vacuum_n(self) -> float:
        """Full-throttle vacuum thrust of all engines [N] (seed eq 6.23)."""
        return float(self._thrust(0.0)["thrust_vacuum"][0])

    def thrust_n(self, pressure_pa: float = SEA_LEVEL_PRESSURE) -> float:
        """Full-throttle thrust of all engines at ambient pressure [N] (seed eq 6.22)."""
        return float(self._thrust(pressure_pa)["thrust"][0])


def _engine_values(unit) -> dict:
    """The engine and area quantities of the ODE of a stage or one booster (``unit``)."""
    e = unit.engine
    return {"isp": e.isp_vacuum_s, "mass_flow_max": e.mass_flow_max_kg_s,
            "nozzle_exit_area": e.nozzle_exit_area_m2, "engine_count": float(e.count),
            "reference_area": unit.reference_area_m2}


def _mass_flow(unit) -> float:
    """Full-throttle mass flow of all the engines of a stage or one booster [kg/s]."""
    return unit.engine.count * unit.engine.mass_flow_max_kg_s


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
        return {**_engine_values(self), "drag_coefficient_scale": self.drag_scale}

    @property
    def mass_flow_max_kg_s(self) -> float:
        """Full-throttle mass flow of all engines [kg/s]."""
        return _mass_flow(self)

    @property
    def burn_time_s(self) -> float:
        """Full-throttle time to burn the propellant load [s]."""
        return self.propellant_mass_kg / _mass_flow(self)

    @property
    def propellant_bounds(self) -> tuple[float, float | None]:
        """(lower, upper) of the propellant load as a design variable [kg]."""
        lo = self.propellant_mass_min_kg or 0.05 * self.propellant_mass_kg
        return lo, self.propellant_mass_max_kg


class BoosterGroup(Section):
    """``count`` identical strap-on boosters: they ignite at the start of the first phase that
    names the group (ground-lit: the lift-off; air-lit: later), burn at full thrust beside the
    core stage through the consecutive phases that name it, and are dropped, empty, when they
    burn out at the end of the last (its end = 'boosters')."""

    name: str = Field(min_length=1, description="group name, used by the plan's phases")
    count: int = Field(ge=1, description="number of boosters in the group")
    dry_mass_kg: float = Field(gt=0.0, description="dry mass of one booster, dropped at burnout")
    propellant_mass_kg: float = Field(gt=0.0, description="propellant load of one booster")
    reference_area_m2: float = Field(0.0, ge=0.0, description=(
        "one booster's share of the reference area, added to the core's while attached"))
    engine: Engine = Field(description="one booster's engines")

    @model_validator(mode="after")
    def _full_thrust(self):
        if "throttle_min" in self.engine.model_fields_set and self.engine.throttle_min != 1.0:
            raise ValueError("engine.throttle_min: boosters burn at full thrust (1)")
        return self

    @property
    def mass_flow_max_kg_s(self) -> float:
        """Full-thrust mass flow of one booster [kg/s]."""
        return _mass_flow(self)

    @property
    def burn_time_s(self) -> float:
        """Time to burn out at full thrust [s] (``physics.propulsion.burnout_error``)."""
        return self.propellant_mass_kg / _mass_flow(self)

    @property
    def gross_mass_kg(self) -> float:
        """Dry and propellant mass of the whole group [kg]."""
        return self.count * (self.dry_mass_kg + self.propellant_mass_kg)

    def ode_values(self) -> dict:
        """One booster's ODE quantities (``Stage.ode_values`` without the drag scale)."""
        return _engine_values(self)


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
    """Stages in firing order, strap-on booster groups, payload and an optional fairing."""

    stages: list[Stage] = Field(min_length=1, description="stages, first to fire first")
    boosters: list[BoosterGroup] = Field(default_factory=list, description=(
        "strap-on booster groups (none by default)"))
    payload_mass_kg: float = Field(0.0, ge=0.0, description=(
        "payload mass (the starting value when the objective is maximum payload)"))
    fairing: Fairing | None = Field(None, description="payload fairing (none by default)")

    @model_validator(mode="after")
    def _names(self):
        names = [s.name for s in self.stages] + [b.name for b in self.boosters]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"stage and booster group names must be unique, repeated: {dup}")
        return self

    def booster(self, name: str) -> BoosterGroup:
        for b in self.boosters:
            if b.name == name:
                return b
        raise KeyError(f"no booster group named {name!r}: the vehicle has "
                       f"{[b.name for b in self.boosters]}")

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
        return self.payload_mass_kg + fairing + sum(
            s.dry_mass_kg + s.propellant_mass_kg for s in self.stages) + sum(
            b.gross_mass_kg for b in self.boosters)
