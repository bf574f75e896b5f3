"""The mission: vehicle, site, start, target, models, plan, objective and path constraints.

``Mission`` is the one data model of the library: the Python API builds it, a mission file
loads into it (``launchtraj.mission.files``), and the trajectory builder, the initial guess,
the results and the plots read it. Its validators check each section alone (pydantic) and then
the sections against each other (``_cross_checks``): every error names its location.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pydantic import Field, model_validator

from launchtraj.constants import EARTH, G0, SEA_LEVEL_PRESSURE
from launchtraj.mission import checks, orbits, staging
from launchtraj.mission.base import Section
from launchtraj.mission.environment import Environment
from launchtraj.mission.plan import Plan
from launchtraj.mission.target import (
    InitialState,
    LaunchSite,
    Objective,
    PathConstraints,
    Target,
)
from launchtraj.mission.vehicle import Vehicle
from launchtraj.physics import propulsion

CLUSTER_QUANTITIES = ("isp", "mass_flow_max", "nozzle_exit_area", "engine_count",
                      "reference_area")
"""The engine quantities of a core stage and its boosters that a booster phase combines."""


@dataclass(frozen=True)
class Drop:
    """Masses dropped at the end of ascent phase ``after`` (index): separated stages, burned-out
    booster groups and/or the fairing."""

    after: int
    stages: tuple[str, ...]
    fairing: bool
    boosters: tuple[str, ...] = ()


def _elements_radii(data):
    """An 'elements' target's perigee and apogee altitudes above this mission's planet."""
    if not isinstance(data, dict) or "target" not in data:
        return data
    target = data["target"]
    env = data.get("environment") or {}
    planet = env.get("planet") if isinstance(env, dict) else env.planet
    radius = EARTH.radius if planet is None else (
        planet.get("radius_m", EARTH.radius) if isinstance(planet, dict) else planet.radius_m)
    if isinstance(target, Target):
        return {**data, "target": target.with_radius(radius)}
    if isinstance(target, dict) and target.get("kind") == "elements":
        a, e = target.get("semi_major_axis_m"), target.get("eccentricity")
        if isinstance(a, (int, float)) and isinstance(e, (int, float)):
            return {**data, "target": {**target, "perigee_altitude_m": a * (1.0 - e) - radius,
                                       "apogee_altitude_m": a * (1.0 + e) - radius}}
    return data


class Mission(Section):
    """A launcher mission (module docstring)."""

    name: str = Field("mission", min_length=1, description="mission name")
    description: str = Field("", description="one line on the mission")
    vehicle: Vehicle = Field(description="stages, payload, fairing")
    launch_site: LaunchSite = Field(default_factory=LaunchSite, description="the pad")
    initial_state: InitialState = Field(default_factory=InitialState, description=(
        "start of the flight"))
    target: Target = Field(description="the orbit to reach")
    environment: Environment = Field(default_factory=Environment, description=(
        "planet, gravity, atmosphere, aerodynamics"))
    plan: Plan = Field(description="the phases")
    objective: Objective = Field("min_propellant", description=(
        "'min_propellant', 'min_gross_mass', 'max_payload' or 'max_final_mass'"))
    path_constraints: PathConstraints = Field(default_factory=PathConstraints, description=(
        "limits held at every node"))

    @model_validator(mode="before")
    @classmethod
    def _starting_loads(cls, data):
        return staging.fill_starting_loads(_elements_radii(data))

    @model_validator(mode="after")
    def _cross_checks(self):
        checks.plan_against_vehicle(self)
        checks.design_values(self)
        checks.start_and_site(self)
        checks.objective_has_freedom(self)
        checks.reachable(self)
        return self

    @property
    def planet(self):
        return self.environment.planet.planet

    @property
    def in_flight(self) -> bool:
        return self.initial_state.kind == "in_flight"

    def flying_stage(self, i: int):
        """The stage ascent phase ``i`` flies with: its own, else (a coast) the next stage to
        burn, else the last one burned."""
        phases = self.plan.phases
        for p in list(phases[i:]) + list(reversed(phases[:i])):
            if p.stage is not None:
                return self.vehicle.stage(p.stage)
        raise ValueError("the plan burns no stage")

    def drops(self) -> tuple[Drop, ...]:
        """Where masses leave the vehicle along the ascent chain.

        A stage separates at the end of its last burning phase when a later phase burns
        another stage (the last stage to burn stays on: it is in the final mass); the fairing
        at the end of the phase whose end is 'fairing'.
        """
        phases = self.plan.phases
        last_burn = {}
        for i, p in enumerate(phases):
            if p.stage is not None:
                last_burn[p.stage] = i
        final_stage = max(last_burn, key=last_burn.get)
        out = []
        boosters = {g.name: self.plan.booster_phases(g.name)[-1] for g in self.vehicle.boosters
                    if self.plan.booster_phases(g.name)}
        for i, p in enumerate(phases[:-1]):
            stages = tuple(s for s, j in last_burn.items() if j == i and s != final_stage)
            fairing = p.end == "fairing"
            groups = tuple(g for g, j in boosters.items() if j == i)
            if stages or fairing or groups:
                out.append(Drop(i, stages, fairing, groups))
        return tuple(out)

    def phase_values(self, i: int, stages: dict | None = None,
                     boosters: dict | None = None) -> dict:
        """The ODE vehicle quantities ascent phase ``i`` flies with (``Stage.ode_values``):
        its flying stage's, or with booster groups burning the equivalent engine of core and
        boosters (``physics.propulsion.cluster``). ``stages`` / ``boosters`` ({name: values})
        replace the mission's values (a sizing model's)."""
        stage = self.flying_stage(i)
        core = dict((stages or {}).get(stage.name) or stage.ode_values())
        groups = self.plan.phases[i].boosters
        if not groups:
            return core
        inputs = {q: np.array([core[q]]) for q in CLUSTER_QUANTITIES}
        for g in groups:
            vals = (boosters or {}).get(g) or self.vehicle.booster(g).ode_values()
            inputs.update({f"{g}:{q}": np.array([vals[q]]) for q in CLUSTER_QUANTITIES})
        out, _ = propulsion.cluster(inputs, False, {g: self.vehicle.booster(g).count
                                                    for g in groups})
        return {**core, **{q: float(v[0]) for q, v in out.items()}, "engine_count": 1.0}

    def ideal_delta_v(self) -> float:
        """Largest ideal (rocket-equation) delta-v of all stages [m/s]: at the propellant
        loads, or at their upper bounds when free. A free first-stage load without an upper
        bound is bounded on the pad by lift-off (the weight stays below the sea-level thrust;
        ``checks.flyable_delta_v`` keeps a thrust-to-weight margin); any other free load
        without one: infinite."""
        v = self.vehicle
        above = v.payload_mass_kg + (v.fairing.mass_kg if v.fairing else 0.0)
        total = 0.0
        for k in reversed(range(len(v.stages))):
            stage = v.stages[k]
            # booster groups beside the stage: an upper bound (the ideal delta-v must not
            # reject a feasible mission), their dry masses dropped at the start and all the
            # propellant burned at the best exhaust speed
            groups = [self.vehicle.booster(g) for g in {g for p in self.plan.phases_of(
                stage.name) for g in p.boosters}]
            boost = sum(b.count * b.propellant_mass_kg for b in groups)
            isp = max([stage.engine.isp_vacuum_s] + [b.engine.isp_vacuum_s for b in groups])
            load = stage.propellant_mass_kg
            if stage.propellant_mass_free:
                load = stage.propellant_bounds[1]
                if load is None and (k > 0 or self.in_flight):
                    return math.inf
                if load is None:
                    liftoff = self.liftoff_thrust_n() / self.planet.surface_gravity
                    load = max(liftoff - above - stage.dry_mass_kg - sum(
                        b.gross_mass_kg for b in groups), 0.0)
            mf = above + stage.dry_mass_kg
            total += G0 * isp * math.log((mf + load + boost) / mf)
            above = mf + load + sum(b.gross_mass_kg for b in groups)
        return total

    def liftoff_thrust_n(self) -> float:
        """Sea-level thrust at lift-off [N]: the first phase's stage and booster groups."""
        first = self.plan.phases[0]
        thrust = self.vehicle.stage(first.stage).engine.thrust_n(SEA_LEVEL_PRESSURE)
        return thrust + sum(self.vehicle.booster(g).count * self.vehicle.booster(
            g).engine.thrust_n(SEA_LEVEL_PRESSURE) for g in first.boosters)

    def required_delta_v(self) -> float:
        """Delta-v to reach the target from the pad with no losses [m/s]
        (``orbits.insertion_delta_v``; with the circularization, finite or impulsive)."""
        return orbits.insertion_delta_v(self.target, self.planet, orbits.flies_transfer(self)
                                        or orbits.impulsive_delta_v(self) > 0.0,
                                        orbits.pad_rotation_gain(self))
