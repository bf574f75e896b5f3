"""Map a validated ``MissionConfig`` onto the solvers: ``AscentCase`` + settings, or shooting.

``to_ascent_case(config)`` gives the ``launchtraj.ascent.AscentCase``; ``solver_settings(config)``
the ``solve()`` settings (transcription, grid, order, optimizer, driver options, simulate);
``to_shooting(config)`` the arguments of ``launchtraj.shooting.optimize`` for
``method = "shooting"``; ``prepare(config)`` does the one that applies. Every config option is
either honoured or rejected with a ``ConfigError`` naming its key: an option the library cannot
solve yet (several stages, a non-equatorial or inclined mission, a lift table, an elliptic
``elements`` target, ...) is never dropped silently.

Mapping (docs/config.md, "Mapping to the solver"):

- ``vehicle`` from the single stage: Isp = the flow-weighted vacuum Isp, per-engine mass flow and
  exit area with ``engine_count`` = count for one engine type (totals with count 1 for several
  types), ``drag_coefficient_scale`` = ``drag_scale``, ``dry_mass`` = stage dry + payload;
- target: insertion at perigee, horizontal (flight-path angle 0), speed relative to the
  rotating planet vis-viva - w r (``circular_relative_speed`` for a circular orbit);
- design: degrees to radians; m_p = the stage's propellant guess, or when the file gives none a
  rocket-equation estimate (``propellant_estimate``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from launchtraj import ascent
from launchtraj.config.errors import MISSING, ConfigError, ConfigIssue
from launchtraj.config.schema import MissionConfig
from launchtraj.constants import EARTH, G0, SEA_LEVEL_PRESSURE
from launchtraj.physics.aero_tables import DragCoefficientTable
from launchtraj.physics.atmosphere import EXPONENTIAL_MODELS, GAMMA_SEED
from launchtraj.solvers.ipopt_driver import rejected_ipopt_options

DESIGN_NAMES = {
    # config key: (AscentCase.design key, factor from the file's unit to SI/rad)
    "liftoff_altitude_m": ("liftoff_altitude", 1.0),
    "delta_theta_lpo_deg": ("delta_theta_lpo", math.pi / 180.0),
    "pitch_over_duration_s": ("pitch_over_duration", 1.0),
    "decay_duration_s": ("decay_duration", 1.0),
    "xi": ("xi", 1.0),
    "delta_theta_btl_deg": ("delta_theta_btl", math.pi / 180.0),
    "pitch_final_deg": ("pitch_final", math.pi / 180.0),
}
"""``[plan.design]`` keys -> ``AscentCase.design`` / ``design_bounds`` names."""

SHOOTING_ORDER = ("liftoff_altitude_m", "delta_theta_lpo_deg", "pitch_over_duration_s",
                  "decay_duration_s", "xi", "delta_theta_btl_deg", "pitch_final_deg")
"""The design keys in the order of ``shooting.DesignParameters`` (m_p last)."""

SHOOTING_TOLERANCES = {"tol_radius": 2.0e3, "tol_speed": 1.0,
                       "tol_flight_path_angle": 0.1 * math.pi / 180.0}
"""Final-condition tolerances of ``method = "shooting"`` [m, m/s, rad]: the seed's 2 km radius
band (table 3) with tight speed and angle tolerances, as variant (a) of
examples/ssto_seed/ssto_seed.py. The file has no keys for them (see docs/config.md)."""

PROPELLANT_LOSS_ESTIMATE_M_S = 2.0e3
"""Gravity + drag losses [m/s] of the rocket-equation propellant estimate used as the starting
point when the file gives no propellant mass (the seed SSTO loses about 1.9 km/s)."""

GRIDS = {"guidance": (ascent.COARSE_SEGMENTS, ascent.SEED_SEGMENTS),
         "free_pitch": (ascent.FREE_COARSE_SEGMENTS, ascent.FREE_SEED_SEGMENTS),
         "free_pitch_throttle": (ascent.THROTTLE_COARSE_SEGMENTS, ascent.FREE_SEED_SEGMENTS)}
"""Plan -> (the library's default coarse grid, the seed's grid): ``grid = "default"`` and
``"coarse"`` are both the library's default coarse grid, ``"seed"`` the seed section 7.2 grid."""


@dataclass(frozen=True)
class SolverSettings:
    """How to solve a collocation case: the keywords of ``launchtraj.ascent.solve``."""

    transcription: str
    grid: str
    num_segments: dict | None
    order: int
    optimizer: str
    max_iter: int
    tol: float
    driver_options: dict
    simulate: bool

    def solve_kwargs(self) -> dict:
        kw = {"transcription": self.transcription, "num_segments": self.num_segments,
              "order": self.order, "simulate": self.simulate,
              "driver_options": dict(self.driver_options)}
        if self.optimizer != "ipopt":
            kw["optimizer"] = self.optimizer
        return kw


@dataclass(frozen=True)
class ShootingSetup:
    """Arguments of ``launchtraj.shooting.optimize`` (``kwargs``) and what they stand for."""

    kwargs: dict
    tolerances: dict
    atmosphere_model: str


@dataclass(frozen=True)
class Prepared:
    """A config ready to solve: ``method`` 'collocation' (``case``, ``settings``) or
    'shooting' (``case`` for reference, ``shooting``)."""

    config: MissionConfig
    method: str
    case: ascent.AscentCase
    settings: SolverSettings | None = None
    shooting: ShootingSetup | None = None


class _Issues:
    def __init__(self, config: MissionConfig):
        self.source = str(config.source) if config.source is not None else "<config>"
        self.items: list[ConfigIssue] = []

    def add(self, key, reason, value=MISSING):
        self.items.append(ConfigIssue(self.source, key, reason, value))

    def unsupported(self, key, what, value=MISSING):
        self.add(key, f"not supported by the solver yet: {what}", value)

    def raise_if_any(self):
        if self.items:
            raise ConfigError(self.items)


def perigee_relative_speed(config: MissionConfig) -> float:
    """Horizontal speed at perigee relative to the rotating planet [m/s]: vis-viva - w r
    (eastward equatorial insertion)."""
    pl, tg = config.planet, config.target
    rp = pl.radius + tg.perigee_altitude_m
    if tg.apogee_altitude_m == tg.perigee_altitude_m:
        return ascent.circular_relative_speed(tg.perigee_altitude_m, pl)
    a = pl.radius + 0.5 * (tg.perigee_altitude_m + tg.apogee_altitude_m)
    return math.sqrt(pl.mu * (2.0 / rp - 1.0 / a)) - pl.rotation_rate * rp


def propellant_estimate(config: MissionConfig) -> float:
    """Starting propellant mass when the file gives none [kg]: the rocket equation to the
    perigee speed (inertial) + ``PROPELLANT_LOSS_ESTIMATE_M_S`` - the surface rotation speed,
    capped so that the pad thrust-to-weight ratio stays >= 1.1 and within the file's bounds."""
    stage = config.stages[0]
    pl, tg = config.planet, config.target
    rp = pl.radius + tg.perigee_altitude_m
    a = pl.radius + 0.5 * (tg.perigee_altitude_m + tg.apogee_altitude_m)
    dv = (math.sqrt(pl.mu * (2.0 / rp - 1.0 / a)) + PROPELLANT_LOSS_ESTIMATE_M_S
          - pl.rotation_rate * pl.radius)
    m_final = _final_mass(config)
    m0 = m_final * math.exp(dv / (G0 * stage.isp_vacuum_s))
    if config.initial_state.kind == "pad":
        m0 = min(m0, stage.thrust_n(SEA_LEVEL_PRESSURE) / (1.1 * pl.surface_gravity))
    mp = m0 - m_final
    if stage.propellant_mass_min_kg is not None:
        mp = max(mp, stage.propellant_mass_min_kg)
    if stage.propellant_mass_max_kg is not None:
        mp = min(mp, stage.propellant_mass_max_kg)
    return float(mp)


def _dry_mass(config):
    return config.stages[0].dry_mass_kg + config.payload.mass_kg


def _final_mass(config):
    fm = config.target.final_mass_kg
    return _dry_mass(config) if fm is None else fm


def _vehicle(config: MissionConfig) -> dict:
    stage = config.stages[0]
    if len(stage.engines) == 1:
        eng = stage.engines[0]
        flow, area, count = eng.mass_flow_max_kg_s, eng.nozzle_exit_area_m2, float(eng.count)
    else:  # several engine types at one common throttle: the totals, as one engine
        flow, area, count = stage.mass_flow_max_kg_s, stage.nozzle_exit_area_m2, 1.0
    return {"isp": stage.isp_vacuum_s, "mass_flow_max": flow, "nozzle_exit_area": area,
            "engine_count": count, "reference_area": stage.reference_area_m2,
            "drag_coefficient_scale": config.aerodynamics.drag_scale,
            "dry_mass": _dry_mass(config)}


def _common_checks(config: MissionConfig, issues: _Issues):
    """Options neither solver can honour (both fly one stage, 2D, equatorial, eastward)."""
    if len(config.stages) > 1:
        issues.unsupported("stages", f"{len(config.stages)} stages: the ascent flies one stage "
                                     "(SSTO) for now; give one [[stages]] table")
    site = config.launch_site
    if site.latitude_deg != 0.0:
        issues.unsupported("launch_site.latitude_deg", "the 2D ascent is equatorial (launch "
                                                       "from latitude 0, due east)",
                           site.latitude_deg)
    tg = config.target
    if tg.inclination_deg is not None and tg.inclination_deg != 0.0:
        issues.unsupported("target.inclination_deg", "the 2D ascent flies due east from the "
                                                     "equator into an equatorial orbit "
                                                     "(inclination 0)", tg.inclination_deg)
    if tg.kind == "elements":
        if tg.eccentricity != 0.0:
            issues.unsupported("target.eccentricity", 'an "elements" target must be circular '
                               "(eccentricity 0): the ascent inserts at perigee and cannot "
                               "place the line of apsides; for insertion at the perigee of "
                               'an ellipse use kind = "perigee_apogee"', tg.eccentricity)
        for key in ("raan_deg", "argument_of_perigee_deg"):
            if getattr(tg, key) is not None:
                issues.unsupported(f"target.{key}", "the equatorial 2D ascent cannot choose "
                                                    "the orbit's orientation", getattr(tg, key))
    if config.aerodynamics.lift_table is not None:
        issues.unsupported("aerodynamics.lift_table", "the ascent models drag only (no lift "
                                                      "force); remove the lift table",
                           str(config.aerodynamics.lift_table_path))
    pl = config.planet
    if pl is not EARTH and pl.j2 != 0.0:
        issues.unsupported("planet.j2", "the 2D ascent uses point-mass gravity (seed eq "
                                        "6.10); set j2 = 0", pl.j2)


def _atmosphere(config: MissionConfig, issues: _Issues) -> tuple[str, dict]:
    """(model name, atmosphere_options) in the library's terms."""
    atm = config.atmosphere
    options = {}
    model = atm.model
    if model in ("exponential_a", "exponential_b") and atm.pressure_ref_pa != SEA_LEVEL_PRESSURE:
        ref = EXPONENTIAL_MODELS[model[-1]]
        model = "exponential"
        options = {"rho_ref": ref["rho_ref"], "h_scale": ref["h_scale"],
                   "p_ref": atm.pressure_ref_pa}
    elif model == "exponential":
        options = {"rho_ref": atm.density_ref_kg_m3, "h_scale": atm.scale_height_m,
                   "p_ref": atm.pressure_ref_pa}
    if atm.gamma != GAMMA_SEED:
        if model == "standard":
            options["gamma"] = atm.gamma
        else:
            issues.unsupported("atmosphere.gamma", "the exponential models take the speed of "
                                                   f"sound from the standard atmosphere with "
                                                   f"gamma = {GAMMA_SEED}", atm.gamma)
    return model, options


def _design(config: MissionConfig):
    """(design, design_bounds, design_fixed) in AscentCase terms (SI, rad)."""
    stage = config.stages[0]
    design, bounds, fixed = {}, {}, set()
    for key, (name, factor) in DESIGN_NAMES.items():
        p = config.plan.design[key]
        design[name] = p.value * factor
        bounds[name] = (p.lower * factor, p.upper * factor)
        if p.fixed:
            fixed.add(name)
    mp = stage.propellant_mass_kg
    design["propellant_mass"] = propellant_estimate(config) if mp is None else mp
    if not stage.propellant_mass_free:
        fixed.add("propellant_mass")
    elif stage.propellant_mass_min_kg is not None or stage.propellant_mass_max_kg is not None:
        # None keeps the library's side (no upper bound; the final mass below)
        bounds["propellant_mass"] = (stage.propellant_mass_min_kg, stage.propellant_mass_max_kg)
    return design, bounds, frozenset(fixed)


def to_ascent_case(config: MissionConfig) -> ascent.AscentCase:
    """The ``AscentCase`` of a validated mission (see the module docstring for the mapping).

    Raises ``ConfigError`` naming every key the library cannot honour.
    """
    issues = _Issues(config)
    case = _case(config, issues)
    issues.raise_if_any()
    return case


def _case(config: MissionConfig, issues: _Issues):
    """The AscentCase, or None with the problems in ``issues``."""
    _common_checks(config, issues)
    stage = config.stages[0]
    plan = config.plan
    design, bounds, fixed = _design(config)
    kw = {"vehicle": _vehicle(config), "target_altitude": config.target.perigee_altitude_m,
          "target_speed": perigee_relative_speed(config), "target_flight_path_angle": 0.0,
          "design": design, "planet": config.planet, "plan": plan.kind,
          "throttle_min": stage.throttle_min}
    kw["gravity_turn_end_altitude"] = plan.gravity_turn_end_altitude_m
    if plan.kind != "guidance":
        if (plan.pitch_min_deg, plan.pitch_max_deg) != (-90.0, 90.0):
            issues.unsupported("plan.pitch_min_deg" if plan.pitch_min_deg != -90.0
                               else "plan.pitch_max_deg",
                               "the free-pitch control is bounded to [-90, 90] deg",
                               plan.pitch_min_deg if plan.pitch_min_deg != -90.0
                               else plan.pitch_max_deg)
        # In the free plans the guidance parameters only seed the guess (docs/config.md);
        # holding one fixed has no meaning except the lift-off altitude.
        for key, p in plan.design.items():
            if p.fixed and key != "liftoff_altitude_m":
                issues.add(f"plan.design.{key}.fixed", f'plan kind = "{plan.kind}" has no '
                           "such design variable (the guidance-law parameters only seed its "
                           "initial guess)", True)
    if plan.kind == "free_pitch_throttle" and stage.throttle_min >= 1.0:
        # a throttle bounded to [1, 1] is the free_pitch plan: say so rather than fail setup
        issues.add("stages[0].engine.throttle_min", 'plan kind = "free_pitch_throttle" needs '
                   'a throttle range: throttle_min < 1 (or use kind = "free_pitch")',
                   stage.throttle_min)

    # Options that need the AscentCase fields of the extended interface (docs/config.md).
    atmosphere, atmosphere_options = _atmosphere(config, issues)
    aero = config.aerodynamics
    drag_table = aero.drag_table if aero.drag == "table" else None
    cd = aero.drag_coefficient if aero.drag == "constant" else None
    initial = None
    if config.initial_state.kind == "in_flight":
        if plan.kind == "guidance":
            issues.unsupported("initial_state.kind", "the guidance-law plan starts at rest "
                               "on the pad with the vertical lift-off; an in-flight start "
                               'needs plan kind = "free_pitch" or "free_pitch_throttle"',
                               "in_flight")
        s = config.initial_state
        initial = {"altitude": s.altitude_m, "speed": s.speed_m_s,
                   "flight_path_angle": math.radians(s.flight_path_angle_deg)}
    final_mass = config.target.final_mass_kg
    if final_mass is not None and final_mass == kw["vehicle"]["dry_mass"]:
        final_mass = None  # the library's default: burn to the dry mass

    kw.update(atmosphere=atmosphere, atmosphere_options=atmosphere_options,
              drag_table=drag_table, drag_coefficient=cd, initial_state=initial,
              final_mass=final_mass, design_bounds=bounds, design_fixed=fixed)
    if issues.items:
        return None
    try:
        return ascent.AscentCase(**kw)
    except ValueError as exc:  # the library names the field; the file key is close to it
        issues.add("<config>", f"the solver rejects this case: {exc}")
        return None


def solver_settings(config: MissionConfig) -> SolverSettings:
    """``solve()`` settings of a collocation config."""
    issues = _Issues(config)
    settings = _settings(config, issues)
    issues.raise_if_any()
    return settings


def _settings(config: MissionConfig, issues: _Issues) -> SolverSettings:
    s = config.solver
    if s.grid == "explicit":
        segments = dict(s.segments)
    else:
        coarse, seed = GRIDS[config.plan.kind]
        segments = dict(seed if s.grid == "seed" else coarse)
        if not config.plan.vertical_liftoff:
            segments.pop("liftoff", None)
    # driver_options are the chosen driver's own constructor options (launchtraj.solvers)
    for key in ("max_iter", "tol"):
        if key in s.ipopt_options:
            issues.add(f"solver.ipopt.{key}", f"give it as solver.{key} (one value for every "
                       "optimizer)", s.ipopt_options[key])
    if s.optimizer == "ipopt":
        driver = {"max_iter": s.max_iter, "tol": s.tol}
        if s.ipopt_options:  # merged over the library's IPOPT settings (ascent.solve)
            driver["ipopt_options"] = dict(s.ipopt_options)
            for key, val in rejected_ipopt_options(s.ipopt_options).items():
                issues.add(f"solver.ipopt.{key}", "IPOPT rejects this option (unknown name "
                           "or wrong type; IPOPT's own message is printed above)", val)
    elif s.optimizer == "slsqp":
        driver = {"maxiter": s.max_iter, "tol": s.tol}
    else:  # pyoptsparse-ipopt: the IPOPT options go to opt_settings
        driver = {"opt_settings": {"mu_strategy": "adaptive", "constr_viol_tol": 1e-8,
                                   "max_iter": s.max_iter, "tol": s.tol,
                                   **dict(s.ipopt_options)}}
        try:
            import pyoptsparse  # noqa: F401
        except ImportError:
            issues.add("solver.optimizer", "pyOptSparse is not installed (it is not on PyPI: "
                       "conda-forge or a source build); use optimizer = \"ipopt\"",
                       s.optimizer)
    return SolverSettings(transcription=s.transcription, grid=s.grid, num_segments=segments,
                          order=s.order, optimizer=s.optimizer, max_iter=s.max_iter, tol=s.tol,
                          driver_options=driver, simulate=s.simulate)


def to_shooting(config: MissionConfig) -> ShootingSetup:
    """Arguments of ``launchtraj.shooting.optimize`` for ``method = "shooting"``.

    COBYLA over the eq 6.32 vector normalized by the file's bounds (propellant bounds
    required), full throttle, burning to the dry mass, final conditions
    ``SHOOTING_TOLERANCES``. Raises ``ConfigError`` for what single shooting cannot do.
    """
    from launchtraj.shooting import DesignParameters, FinalConditions, SingleStageVehicle

    issues = _Issues(config)
    _common_checks(config, issues)
    stage = config.stages[0]
    plan = config.plan
    if plan.kind != "guidance":  # the loader rejects this already; kept for from_dict users
        issues.add("solver.method", "single shooting flies the guidance-law plan only",
                   "shooting")
    if config.initial_state.kind != "pad":
        issues.unsupported("initial_state.kind", "single shooting starts at rest on the pad",
                           config.initial_state.kind)
    for key, p in plan.design.items():
        if p.fixed:
            issues.unsupported(f"plan.design.{key}.fixed", "single shooting optimizes every "
                               "parameter of eq 6.32 (COBYLA over the normalized vector)", True)
    if not stage.propellant_mass_free:
        issues.unsupported("stages[0].propellant_mass_free", "single shooting optimizes the "
                           "propellant mass", False)
    for key in ("propellant_mass_min_kg", "propellant_mass_max_kg"):
        if getattr(stage, key) is None and stage.propellant_mass_free:
            issues.add(f"stages[0].{key}", "missing: single shooting normalizes the propellant "
                       "mass by its bounds (seed table 5: 370000 to 800000 kg)")
    fm = config.target.final_mass_kg
    if fm is not None and fm != _dry_mass(config):
        issues.unsupported("target.final_mass_kg", "single shooting burns all the propellant: "
                           "the final mass is the dry mass + payload", fm)
    atm = config.atmosphere
    model = atm.model
    if model == "exponential":
        issues.unsupported("atmosphere.model", "single shooting has the standard and "
                           "exponential_a/b atmospheres only", model)
    if model != "standard" and atm.pressure_ref_pa != SEA_LEVEL_PRESSURE:
        issues.unsupported("atmosphere.pressure_ref_pa", "single shooting uses 101325 Pa",
                           atm.pressure_ref_pa)
    if atm.gamma != GAMMA_SEED:
        issues.unsupported("atmosphere.gamma", f"single shooting uses gamma = {GAMMA_SEED}",
                           atm.gamma)
    issues.raise_if_any()

    vehicle = _vehicle(config)
    aero = config.aerodynamics
    table = aero.drag_table
    if aero.drag == "constant":
        table = DragCoefficientTable([0.0, 10.0], [aero.drag_coefficient] * 2,
                                     source=f"constant Cd {aero.drag_coefficient:g}")
    design, _, _ = _design(config)
    veh = SingleStageVehicle(dry_mass=vehicle["dry_mass"],
                             propellant_mass=design["propellant_mass"], isp=vehicle["isp"],
                             mass_flow_max=vehicle["mass_flow_max"],
                             nozzle_exit_area=vehicle["nozzle_exit_area"],
                             engine_count=vehicle["engine_count"],
                             reference_area=vehicle["reference_area"], drag_table=table,
                             drag_coefficient_scale=vehicle["drag_coefficient_scale"])
    values, rows = [], []
    for key in SHOOTING_ORDER:
        _name, factor = DESIGN_NAMES[key]
        p = plan.design[key]
        values.append(p.value * factor)
        rows.append((p.lower * factor, p.upper * factor))
    values.append(design["propellant_mass"])
    rows.append((stage.propellant_mass_min_kg, stage.propellant_mass_max_kg))
    pl = config.planet
    target = FinalConditions(radius=pl.radius + config.target.perigee_altitude_m,
                             speed=perigee_relative_speed(config), flight_path_angle=0.0,
                             **SHOOTING_TOLERANCES)
    kwargs = {"initial": DesignParameters(*values), "vehicle": veh, "planet": pl,
              "target": target, "bounds": np.array(rows), "maxiter": config.solver.max_iter,
              "rhobeg": 0.1, "tol": config.solver.tol,
              "propagate_options": {"gravity_turn_altitude": plan.gravity_turn_end_altitude_m,
                                    "atmosphere_model": model}}
    return ShootingSetup(kwargs=kwargs, tolerances=dict(SHOOTING_TOLERANCES),
                         atmosphere_model=model)


def prepare(config: MissionConfig) -> Prepared:
    """Everything needed to solve ``config``; raises ``ConfigError`` (all issues) otherwise."""
    if config.solver.method == "shooting":
        shooting = to_shooting(config)
        # the reference case (same vehicle and target) for the summary
        case = dataclasses.replace(ascent.AscentCase(), vehicle=_vehicle(config),
                                   target_altitude=config.target.perigee_altitude_m,
                                   target_speed=perigee_relative_speed(config),
                                   planet=config.planet,
                                   gravity_turn_end_altitude=(
                                       config.plan.gravity_turn_end_altitude_m))
        return Prepared(config, "shooting", case, shooting=shooting)
    issues = _Issues(config)
    case = _case(config, issues)
    settings = _settings(config, issues)
    issues.raise_if_any()
    return Prepared(config, "collocation", case, settings=settings)
