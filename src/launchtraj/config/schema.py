"""The mission-file data model: frozen dataclasses, the keys of every section, the constants.

Units are in the key names (SI with suffixes: ``_kg``, ``_s``, ``_m``, ``_m2``, ``_kg_s``,
``_deg``, ``_pa``...); the dataclass fields carry the same names and units as the file, so a
value reads the same in both. Angles stay in degrees here; the solver mapping converts them.
Only ``MissionConfig.planet`` is a library object (``launchtraj.constants.Planet``, SI).
See docs/config.md for every key, default and constraint.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from launchtraj.constants import G0, Planet

MIN_ORBIT_ALTITUDE_M = 80.0e3
"""Lowest target (perigee) altitude accepted [m]: below ~80 km drag decays any orbit at once."""

DELTA_V_LOSS_ALLOWANCE_M_S = 1200.0
"""Gravity + drag + steering losses added to the insertion speed in the reachability check
[m/s]. Real ascents lose 1.2-2 km/s; the seed SSTO loses about 1.9 km/s. The lower end is used so
the check rejects only vehicles that cannot reach orbit, never a marginal but feasible one."""

PHASE_NAMES = ("liftoff", "pitch_over", "decay", "gravity_turn", "bilinear_tangent", "ascent")
"""Every phase name a plan may list."""

PLAN_PHASES = {
    "guidance": ("liftoff", "pitch_over", "decay", "gravity_turn", "bilinear_tangent"),
    "free_pitch": ("liftoff", "ascent"),
    "free_pitch_throttle": ("liftoff", "ascent"),
}
"""Plan kind -> its phases with a vertical lift-off (same names as ``launchtraj.ascent.PLANS``)."""

DESIGN_PARAMETERS = {
    # name: (seed symbol, table 5 value, lower, upper)
    "liftoff_altitude_m": ("h_lo", 222.45, 150.0, 300.0),
    "delta_theta_lpo_deg": ("Delta theta_lpo", 1.47, 0.1, 8.0),
    "pitch_over_duration_s": ("Delta t_lpo", 20.32, 1.0, 40.0),
    "decay_duration_s": ("Delta t_edp", 18.4, 1.0, 25.0),
    "xi": ("xi", -0.01, -1.0, 1.0),
    "delta_theta_btl_deg": ("Delta theta_btl", -1.66, -60.0, 60.0),
    "pitch_final_deg": ("theta_btl_f", -33.56, -50.0, 60.0),
}
"""Guidance-law design parameters of seed eq 6.32 (m_p is the stage's propellant mass) with the
seed's table 5 initial guess and bounds: the defaults of ``[plan.design]``."""

SEED_PROPELLANT_BOUNDS_KG = (370.0e3, 800.0e3)
"""Seed table 5 bounds of m_p (472.6 t initial guess), quoted in docs/config.md."""

ATMOSPHERE_MODELS = ("standard", "exponential_a", "exponential_b", "exponential")
TRANSCRIPTIONS = ("radau", "gauss-lobatto")
GRIDS = ("default", "coarse", "seed")
METHODS = ("collocation", "shooting")
OPTIMIZERS = {"collocation": ("ipopt", "slsqp", "pyoptsparse-ipopt"), "shooting": ("cobyla",)}
TARGET_KINDS = ("circular", "perigee_apogee", "elements")
DRAG_MODELS = ("table", "constant")
INITIAL_STATE_KINDS = ("pad", "in_flight")

SECTION_KEYS = {
    "": ("mission", "planet", "launch_site", "stages", "payload", "aerodynamics", "atmosphere",
         "initial_state", "target", "plan", "solver", "output"),
    "mission": ("name", "description"),
    "planet": ("mu_m3_s2", "radius_m", "rotation_rate_rad_s", "j2"),
    "launch_site": ("latitude_deg", "longitude_deg", "altitude_m"),
    "stages[]": ("name", "dry_mass_kg", "propellant_mass_kg", "propellant_mass_free",
                 "propellant_mass_min_kg", "propellant_mass_max_kg", "gross_mass_kg",
                 "reference_area_m2", "engine", "engines"),
    "stages[].engine": ("isp_vacuum_s", "mass_flow_max_kg_s", "nozzle_exit_area_m2", "count",
                        "throttle_min"),
    "payload": ("mass_kg",),
    "aerodynamics": ("drag", "drag_table", "drag_coefficient", "drag_scale", "lift_table"),
    "atmosphere": ("model", "density_ref_kg_m3", "scale_height_m", "pressure_ref_pa", "gamma"),
    "initial_state": ("kind", "altitude_m", "speed_m_s", "flight_path_angle_deg"),
    "target": ("kind", "altitude_m", "perigee_altitude_m", "apogee_altitude_m",
               "semi_major_axis_m", "eccentricity", "inclination_deg", "raan_deg",
               "argument_of_perigee_deg", "final_mass_kg"),
    "plan": ("kind", "vertical_liftoff", "phases", "gravity_turn_end_altitude_m",
             "pitch_min_deg", "pitch_max_deg", "design"),
    "plan.design": tuple(DESIGN_PARAMETERS),
    "plan.design.*": ("value", "lower", "upper", "fixed"),
    "solver": ("method", "transcription", "grid", "segments", "order", "optimizer",
               "max_iter", "tol", "simulate", "ipopt"),
    "output": ("directory", "plots", "report", "record"),
}
"""Every key of every section (``stages[]``: each ``[[stages]]`` table; ``stages[].engine``:
``[stages.engine]`` and each ``[[stages.engines]]``). ``solver.segments`` takes phase names and
``solver.ipopt`` any IPOPT option. docs/config.md documents each (a test checks it)."""


def _frozen_map(d: Mapping | None) -> Mapping:
    return MappingProxyType(dict(d or {}))


@dataclass(frozen=True)
class MissionInfo:
    name: str
    description: str = ""


@dataclass(frozen=True)
class LaunchSite:
    latitude_deg: float = 0.0
    longitude_deg: float = 0.0
    altitude_m: float = 0.0


@dataclass(frozen=True)
class Engine:
    """One engine type of a stage; ``count`` identical engines (seed eq 6.22-6.24, per engine)."""

    isp_vacuum_s: float
    mass_flow_max_kg_s: float
    nozzle_exit_area_m2: float
    count: int = 1
    throttle_min: float = 0.1

    @property
    def thrust_vacuum_n(self) -> float:
        """Full-throttle vacuum thrust of all ``count`` engines, G0 Isp n mdot [N]."""
        return G0 * self.isp_vacuum_s * self.count * self.mass_flow_max_kg_s


@dataclass(frozen=True)
class Stage:
    """A stage: masses, reference area and its engines (``[stages.engine]`` is one entry).

    ``propellant_mass_kg`` is the fixed value (``propellant_mass_free = false``) or the initial
    guess of a free propellant mass; None when free without a guess.
    """

    name: str
    dry_mass_kg: float
    reference_area_m2: float
    engines: tuple[Engine, ...]
    propellant_mass_kg: float | None = None
    propellant_mass_free: bool = True
    propellant_mass_min_kg: float | None = None
    propellant_mass_max_kg: float | None = None
    gross_mass_kg: float | None = None

    @property
    def mass_flow_max_kg_s(self) -> float:
        """Full-throttle mass flow of all engines [kg/s]."""
        return sum(e.count * e.mass_flow_max_kg_s for e in self.engines)

    @property
    def thrust_vacuum_n(self) -> float:
        return sum(e.thrust_vacuum_n for e in self.engines)

    @property
    def isp_vacuum_s(self) -> float:
        """Mass-flow-weighted vacuum Isp: the one Isp that gives the stage's thrust [s]."""
        return self.thrust_vacuum_n / (G0 * self.mass_flow_max_kg_s)

    @property
    def nozzle_exit_area_m2(self) -> float:
        """Total exit area of all engines [m^2] (the ambient-pressure term of eq 6.22)."""
        return sum(e.count * e.nozzle_exit_area_m2 for e in self.engines)

    @property
    def engine_count(self) -> int:
        return sum(e.count for e in self.engines)

    @property
    def throttle_min(self) -> float:
        """The highest of the engines' minimum throttles (a common throttle must satisfy all)."""
        return max(e.throttle_min for e in self.engines)

    def thrust_n(self, pressure_pa: float) -> float:
        """Full-throttle thrust at ambient pressure, T = G0 Isp mdot - A_e p (eq 6.22) [N]."""
        return self.thrust_vacuum_n - self.nozzle_exit_area_m2 * pressure_pa


@dataclass(frozen=True)
class Payload:
    mass_kg: float = 0.0


@dataclass(frozen=True)
class Aerodynamics:
    """Drag model. ``drag_table`` / ``lift_table`` are the loaded, validated table objects."""

    drag: str = "table"
    drag_table_path: Path | None = None
    drag_coefficient: float | None = None
    drag_scale: float = 1.0
    lift_table_path: Path | None = None
    drag_table: Any = field(default=None, compare=False, repr=False)
    lift_table: Any = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Atmosphere:
    """``exponential*``: density_ref exp(-h / H) and pressure_ref exp(-h / H) (seed eq 6.12)."""

    model: str = "standard"
    density_ref_kg_m3: float | None = None
    scale_height_m: float | None = None
    pressure_ref_pa: float | None = None
    gamma: float = 1.405


@dataclass(frozen=True)
class InitialState:
    """``pad``: at rest on the launch site. ``in_flight``: speed relative to the rotating
    planet and flight-path angle given (benchmark P1: 10 m/s, 89.9 deg)."""

    kind: str = "pad"
    altitude_m: float = 0.0
    speed_m_s: float = 0.0
    flight_path_angle_deg: float = 90.0


@dataclass(frozen=True)
class Target:
    """Insertion target, always also expressed as perigee/apogee, a and e (insertion at perigee).

    ``inclination_deg`` None: the plane through the launch site flown due east (i = |latitude|).
    """

    kind: str
    perigee_altitude_m: float
    apogee_altitude_m: float
    semi_major_axis_m: float
    eccentricity: float
    inclination_deg: float | None = None
    raan_deg: float | None = None
    argument_of_perigee_deg: float | None = None
    final_mass_kg: float | None = None

    @property
    def altitude_m(self) -> float:
        """Insertion (perigee) altitude [m]; the circular altitude for ``kind = "circular"``."""
        return self.perigee_altitude_m


@dataclass(frozen=True)
class DesignParameter:
    """Initial value and bounds of one guidance design parameter (``fixed``: not optimized)."""

    value: float
    lower: float
    upper: float
    fixed: bool = False


@dataclass(frozen=True)
class Plan:
    kind: str
    vertical_liftoff: bool
    phases: tuple[str, ...]
    gravity_turn_end_altitude_m: float | None = None
    pitch_min_deg: float | None = None
    pitch_max_deg: float | None = None
    design: Mapping[str, DesignParameter] = field(default_factory=_frozen_map)


@dataclass(frozen=True)
class Solver:
    method: str = "collocation"
    transcription: str = "radau"
    grid: str = "default"
    segments: Mapping[str, int] | None = None
    order: int = 3
    optimizer: str = "ipopt"
    max_iter: int = 500
    tol: float = 1.0e-6
    simulate: bool = True
    ipopt_options: Mapping[str, Any] = field(default_factory=_frozen_map)


@dataclass(frozen=True)
class Output:
    directory: Path
    plots: bool = True
    report: bool = True
    record: bool = True


@dataclass(frozen=True)
class MissionConfig:
    """A validated mission file. ``warnings``: accepted but notable issues (ConfigIssue)."""

    source: Path | None
    mission: MissionInfo
    planet: Planet
    launch_site: LaunchSite
    stages: tuple[Stage, ...]
    payload: Payload
    aerodynamics: Aerodynamics
    atmosphere: Atmosphere
    initial_state: InitialState
    target: Target
    plan: Plan
    solver: Solver
    output: Output
    warnings: tuple = ()

    @property
    def liftoff_mass_kg(self) -> float | None:
        """Initial mass (all stages, propellant and payload) when every propellant mass is
        given (fixed or as a guess); None otherwise."""
        if any(s.propellant_mass_kg is None for s in self.stages):
            return None
        return sum(s.dry_mass_kg + s.propellant_mass_kg for s in self.stages) + self.payload.mass_kg
