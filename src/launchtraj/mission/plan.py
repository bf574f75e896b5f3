"""The flight plan: the ordered phases of the ascent, and branches after a separation.

The plan is the only place that knows phase names, which stage burns where, how each phase
ends and how many dimensions the flight has; the trajectory builder, the initial guess, the
results, the plots and the simulate check iterate over it.

A plan is a graph: ``phases`` is the ascent chain (its last phase ends on the target orbit);
each entry of ``branches`` is a second chain that leaves the end of one ascent phase with the
stage that separates there (stage recovery). Dymos links any two phases by name, so a branch is
two linkages leaving the same phase end.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from launchtraj.mission.base import Section
from launchtraj.mission.design import LAW_PARAMETERS, DesignValue

PhaseKind = Literal["vertical_liftoff", "linear_pitch_over", "exponential_decay",
                    "gravity_turn", "bilinear_tangent", "free_control", "coast"]
EndKind = Literal["law", "altitude", "burnout", "boosters", "duration", "free", "fairing",
                  "apoapsis", "transfer", "orbit"]

END_EVENTS = {
    "law": "the guidance law's own end: the lift-off altitude h_lo (vertical lift-off) or the "
           "law's duration (pitch-over, decay), design parameters",
    "altitude": "the altitude end_altitude_m (the seed's gravity turn ends at 50 km)",
    "burnout": "the burning stage's propellant load is used up (separation follows when a "
               "later phase burns another stage)",
    "boosters": "the booster groups dropped here burn out (the group's burn time from its "
                "ignition: propellant load over full-thrust mass flow); they are dropped",
    "duration": "a fixed duration duration_s",
    "free": "a free duration, set by the conditions of the later phases",
    "fairing": "the fairing jettison condition of vehicle.fairing; its mass is dropped",
    "apoapsis": "the flight-path angle is zero (a coast to the apoapsis)",
    "transfer": "insertion at the perigee of the target's transfer orbit (perigee_apogee)",
    "orbit": "the target orbit (the last ascent phase)",
}
"""End event -> what it means (docs/config.md)."""

DEFAULT_SEGMENTS = {"vertical_liftoff": 3, "linear_pitch_over": 4, "exponential_decay": 6,
                    "gravity_turn": 6, "bilinear_tangent": 10, "free_control": 20, "coast": 6}
"""Coarse default grid per phase kind (order 3): the long bilinear tangent phase gets most."""

DEFAULT_CLUSTER = {"linear_pitch_over": 2.0, "exponential_decay": 2.0, "gravity_turn": 1.5}
"""Kinds whose segments crowd towards the phase start (``phases.common.clustered_segment_ends``):
right after lift-off the flight-path angle turns fastest."""


KIND_OPTIONS = {"decay_rate": "exponential_decay", "normalized_decay": "exponential_decay",
                "amplitude_base": "bilinear_tangent", "pitch_min_deg": "free_control",
                "pitch_max_deg": "free_control", "throttle": "free_control",
                "yaw": "free_control", "frame": "free_control"}
"""Phase options that apply to one kind only."""


class PhaseSpec(Section):
    """One phase: its guidance law (kind), the stage that burns, its end event and grid."""

    name: str = Field(min_length=1, description="phase name (unique in the plan)")
    kind: PhaseKind = Field(description="guidance law, free control or coast")
    stage: str | None = Field(None, description="the stage that burns (none for a coast)")
    boosters: list[str] = Field(default_factory=list, description=(
        "booster groups (vehicle.boosters) burning beside the stage, at full thrust"))
    end: EndKind = Field(description="how the phase ends (END_EVENTS)")
    end_altitude_m: float | None = Field(None, gt=0.0, description="altitude of end = altitude")
    duration_s: float | None = Field(None, gt=0.0, description=(
        "duration of end = duration; for other ends a starting value"))
    throttle: Literal["full", "free"] = Field("full", description=(
        "free_control: 'free' makes the throttle a control in [throttle_min, 1]"))
    yaw: Literal["plane", "free"] = Field("plane", description=(
        "3D free_control: 'free' makes the thrust azimuth a control (a dogleg); 'plane' keeps "
        "the thrust in the vertical plane of the velocity, as the guidance laws do"))
    frame: Literal["spherical", "cartesian"] = Field("spherical", description=(
        "3D free_control: 'cartesian' flies the inertial Cartesian equations (position, "
        "velocity, mass) with the thrust direction a unit-vector control, from rest on the "
        "pad or in flight; 'spherical' the rotating spherical ones with pitch (and yaw)"))
    segments: int | None = Field(None, ge=1, description="grid segments (default by kind)")
    cluster: float | None = Field(None, ge=1.0, description=(
        "segment crowding towards the start (1: uniform; default by kind)"))
    design: dict[str, DesignValue] = Field(default_factory=dict, description=(
        "starting values and bounds of the law's design parameters"))
    decay_rate: float = Field(3.0, gt=0.0, description=(
        "exponential_decay: k of seed eq 6.7"))
    normalized_decay: bool = Field(True, description=(
        "exponential_decay: the angle of attack reaches exactly 0 at the end (false: the "
        "seed's law, which ends at exp(-k) of the pitch-over angle, a pitch jump)"))
    amplitude_base: float = Field(100.0, gt=1.0, description=(
        "bilinear_tangent: the base a of seed eq 6.9"))
    pitch_min_deg: float = Field(-90.0, ge=-90.0, le=90.0, description=(
        "free_control: lower bound of the pitch control"))
    pitch_max_deg: float = Field(90.0, ge=-90.0, le=90.0, description=(
        "free_control: upper bound of the pitch control"))

    @model_validator(mode="after")
    def _consistent(self):
        allowed = LAW_PARAMETERS[self.kind]
        extra = sorted(set(self.design) - set(allowed))
        if extra:
            raise ValueError(f"design: {extra} are not parameters of a {self.kind} phase "
                             f"(it has {list(allowed) or 'none'})")
        if self.kind == "coast" and self.stage is not None:
            raise ValueError("a coast phase burns no stage: remove stage")
        if self.kind != "coast" and self.stage is None:
            raise ValueError(f"a {self.kind} phase needs the stage that burns")
        if self.end == "altitude" and self.end_altitude_m is None:
            raise ValueError("end = 'altitude' needs end_altitude_m")
        if self.end == "duration" and self.duration_s is None:
            raise ValueError("end = 'duration' needs duration_s")
        if self.end == "law" and self.kind not in ("vertical_liftoff", "linear_pitch_over",
                                                   "exponential_decay"):
            raise ValueError(f"end = 'law' only ends a law with its own end (vertical lift-off, "
                             f"pitch-over, decay), not {self.kind}")
        if self.kind in ("vertical_liftoff", "linear_pitch_over", "exponential_decay") and \
                self.end != "law":
            raise ValueError(f"a {self.kind} phase ends by its law: end = 'law'")
        if self.end == "burnout" and self.kind == "coast":
            raise ValueError("a coast burns nothing: it cannot end at burnout")
        if self.boosters and self.stage is None:
            raise ValueError("boosters burn beside a stage: a coast cannot burn them")
        if len(set(self.boosters)) != len(self.boosters):
            raise ValueError(f"boosters: {self.boosters} names a group twice")
        if self.end == "boosters" and not self.boosters:
            raise ValueError("end = 'boosters' ends the phase when booster groups burn out: "
                             "name them in boosters")
        if self.boosters and self.throttle == "free":
            raise ValueError("throttle = 'free' throttles the core stage, and boosters burn at "
                             "full thrust: not with boosters burning")
        for key, kind in KIND_OPTIONS.items():
            if key in self.model_fields_set and self.kind != kind:
                raise ValueError(f"{key} applies to {kind} phases, not {self.kind}")
        if not self.pitch_min_deg < self.pitch_max_deg:
            raise ValueError(f"pitch_min_deg ({self.pitch_min_deg}) must be below "
                             f"pitch_max_deg ({self.pitch_max_deg})")
        if self.frame == "cartesian" and ({"yaw", "pitch_min_deg", "pitch_max_deg"}
                                          & self.model_fields_set):
            raise ValueError("a Cartesian phase steers a thrust direction vector: yaw and the "
                             "pitch bounds do not apply")
        if self.throttle == "free" and self.kind != "free_control":
            raise ValueError("throttle = 'free' needs kind = 'free_control' (the guidance laws "
                             "fly at full throttle)")
        return self

    def law_options(self) -> dict:
        """Keyword options of the phase's guidance kernel (``physics.guidance``)."""
        if self.kind == "exponential_decay":
            return {"decay_rate": self.decay_rate, "normalized": self.normalized_decay}
        if self.kind == "bilinear_tangent":
            return {"amplitude_base": self.amplitude_base}
        return {}

    @property
    def out_of_plane(self) -> bool:
        """The thrust may leave the velocity's vertical plane (free yaw, or a Cartesian
        phase's thrust direction): the plane can turn (a dogleg, a node condition)."""
        return self.yaw == "free" or self.frame == "cartesian"

    @property
    def num_segments(self) -> int:
        return self.segments or DEFAULT_SEGMENTS[self.kind]

    @property
    def segment_cluster(self) -> float:
        return self.cluster or DEFAULT_CLUSTER.get(self.kind, 1.0)


class Branch(Section):
    """A chain of phases flown by a stage after it separates (stage recovery)."""

    name: str = Field(min_length=1, description="branch name")
    after: str = Field(description="the ascent phase at whose end the branch starts")
    stage: str = Field(description="the stage that separates there and flies the branch")
    phases: list[PhaseSpec] = Field(min_length=1, description="the branch's phases")


class Plan(Section):
    """The ascent chain and the branches."""

    dimensions: Literal[2, 3] = Field(2, description=(
        "2: planar flight over the equator, due east; 3: spherical flight over the rotating "
        "planet from any site, at any launch azimuth"))
    phases: list[PhaseSpec] = Field(min_length=1, description="ascent phases in order")
    branches: list[Branch] = Field(default_factory=list, description="chains after a separation")

    @model_validator(mode="after")
    def _chain(self):
        names = [p.name for p in self.phases] + [p.name for b in self.branches
                                                 for p in b.phases]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"phase names must be unique, repeated: {dup}")
        kinds = [p.kind for p in self.phases]
        for i, p in enumerate(self.phases):
            if p.kind == "vertical_liftoff" and i != 0:
                raise ValueError(f"phases.{i}: the vertical lift-off can only be the first phase")
            if p.kind == "linear_pitch_over" and (i == 0 or kinds[i - 1] != "vertical_liftoff"):
                raise ValueError(f"phases.{i}: the linear pitch-over follows the vertical "
                                 "lift-off (it starts at 90 deg)")
            if p.kind == "exponential_decay" and (i == 0 or kinds[i - 1] != "linear_pitch_over"):
                raise ValueError(f"phases.{i}: the exponential decay follows the linear "
                                 "pitch-over (it decays the pitch-over angle)")
            if p.end == "orbit" and i != len(self.phases) - 1:
                raise ValueError(f"phases.{i}: end = 'orbit' is the last ascent phase's end")
        for i, p in enumerate(self.phases):
            if self.dimensions == 3 and i and self.phases[i - 1].kind == "vertical_liftoff" \
                    and p.kind not in ("linear_pitch_over", "free_control"):
                raise ValueError(f"phases.{i}.kind: in 3D the vertical lift-off is followed by "
                                 "a linear_pitch_over or a free_control phase (they hold the "
                                 f"launch azimuth while near vertical), not {p.kind}")
            if p.frame == "cartesian" and self.dimensions == 2:
                raise ValueError(f"phases.{i}.frame: 'cartesian' needs plan.dimensions = 3")
            if p.frame == "cartesian" and i and self.ode(i - 1) == "ascent_3d_hold":
                raise ValueError(f"phases.{i}.frame: a Cartesian phase cannot follow a phase "
                                 "that holds the launch azimuth (pitch-over, decay, a spherical "
                                 "free-control phase after the lift-off): make that one "
                                 "Cartesian too, or put a phase with the heading a state "
                                 "between them")
            if p.yaw != "free":
                continue
            if self.dimensions == 2:
                raise ValueError(f"phases.{i}.yaw: 'free' needs plan.dimensions = 3")
            if self.ode(i) != "ascent_3d":
                raise ValueError(f"phases.{i}.yaw: 'free' cannot start vertical (right after "
                                 "the lift-off the thrust holds the launch azimuth): put it on "
                                 "a later free_control phase")
        if self.phases[-1].end != "orbit":
            raise ValueError(f"the last ascent phase ({self.phases[-1].name!r}) must end on "
                             "the target: end = 'orbit'")
        groups = {g for p in self.phases for g in p.boosters}
        for g in sorted(groups):
            burns = self.booster_phases(g)
            if list(burns) != list(range(burns[0], burns[-1] + 1)):
                raise ValueError(f"phases.{burns[0]}.boosters: booster group {g!r} burns in "
                                 f"phases {list(burns)}: a group burns in consecutive phases")
            if burns[-1] == len(self.phases) - 1:
                raise ValueError(f"phases.{burns[-1]}.boosters: booster group {g!r} is "
                                 "dropped at burnout, before the last phase's end on the target")
            if self.phases[burns[-1]].end != "boosters":
                raise ValueError(f"phases.{burns[-1]}.end: booster group {g!r} burns out "
                                 "and is dropped at the end of this phase: end = 'boosters'")
        for i, p in enumerate(self.phases):
            if p.end == "boosters" and not any(self.booster_phases(g)[-1] == i
                                               for g in p.boosters):
                raise ValueError(f"phases.{i}.end: 'boosters' but every group burning here "
                                 "burns on in the next phase")
        ascent = [p.name for p in self.phases]
        for b in self.branches:
            if b.after not in ascent[:-1]:
                raise ValueError(f"branch {b.name!r}: after = {b.after!r} is not an ascent "
                                 f"phase before the last (one of {ascent[:-1]})")
        return self

    def phase(self, name: str) -> PhaseSpec:
        for p in self.phases:
            if p.name == name:
                return p
        raise KeyError(f"no phase named {name!r} in the plan")

    @property
    def names(self) -> tuple[str, ...]:
        """Ascent phase names in flight order."""
        return tuple(p.name for p in self.phases)

    def ode(self, i: int) -> str:
        """The ODE ascent phase ``i`` flies (``odes.wiring.STATES``): 'vertical_rise' for the
        vertical lift-off; in 2D 'ascent_2d'; in 3D 'ascent_3d_hold' for the phases that start
        (nearly) vertical, the pitch-over, the decay and a free-control phase right after the
        lift-off (the heading equation is singular at 90 deg: their thrust holds the launch
        azimuth), else 'ascent_3d' with the heading a state."""
        p = self.phases[i]
        if p.frame == "cartesian":
            return "ascent_cartesian"
        if p.kind == "vertical_liftoff":
            return "vertical_rise"
        if self.dimensions == 2:
            return "ascent_2d"
        after_liftoff = i > 0 and self.phases[i - 1].kind == "vertical_liftoff"
        if p.kind in ("linear_pitch_over", "exponential_decay") or (
                p.kind == "free_control" and after_liftoff):
            return "ascent_3d_hold"
        return "ascent_3d"

    def guess_ode(self, i: int) -> str:
        """The spherical ODE the propagation that seeds phase ``i`` flies: ``ode(i)``, or for
        a Cartesian phase the spherical form of its place in the plan (the hold form when it
        starts vertical: first on the pad, or right after the lift-off)."""
        if self.phases[i].frame != "cartesian":
            return self.ode(i)
        vertical = i == 0 or self.phases[i - 1].kind == "vertical_liftoff"
        return "ascent_3d_hold" if vertical else "ascent_3d"

    def phases_of(self, stage: str) -> tuple[PhaseSpec, ...]:
        """The ascent phases in which ``stage`` burns, in order."""
        return tuple(p for p in self.phases if p.stage == stage)

    def booster_phases(self, group: str) -> tuple[int, ...]:
        """Indices of the ascent phases in which booster ``group`` burns, in order."""
        return tuple(i for i, p in enumerate(self.phases) if group in p.boosters)
