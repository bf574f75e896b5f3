"""Read a TOML mission file, validate every section, return a frozen ``MissionConfig``.

All problems are collected (type, range, unknown key, missing key, cross-section consistency)
and raised together as one ``ConfigError``; each message names the file, the key path, the
value and the reason. ``check(path)`` returns the messages instead of raising.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from launchtraj.config import checks
from launchtraj.config.errors import ConfigError, ConfigIssue
from launchtraj.config.reader import REQUIRED, Collector, Section, closest, type_name
from launchtraj.config.schema import (
    ATMOSPHERE_MODELS,
    DESIGN_PARAMETERS,
    DRAG_MODELS,
    GRIDS,
    INITIAL_STATE_KINDS,
    METHODS,
    OPTIMIZERS,
    PHASE_NAMES,
    PLAN_PHASES,
    SECTION_KEYS,
    TARGET_KINDS,
    TRANSCRIPTIONS,
    Aerodynamics,
    Atmosphere,
    DesignParameter,
    Engine,
    InitialState,
    LaunchSite,
    MissionConfig,
    MissionInfo,
    Output,
    Payload,
    Plan,
    Solver,
    Stage,
    Target,
    _frozen_map,
)
from launchtraj.constants import EARTH, SEA_LEVEL_PRESSURE, Planet
from launchtraj.physics.aero_tables import (
    DEFAULT_DRAG_TABLE_PATH,
    AeroTableError,
    load_aero_table_2d,
    load_drag_table,
)
from launchtraj.physics.atmosphere import EXPONENTIAL_MODELS, GAMMA_SEED


def load(path) -> MissionConfig:
    """Load and validate a TOML mission file; relative table paths are relative to its folder.

    Raises
    ------
    ConfigError
        With every problem found (``.issues``, ``.messages``).
    """
    path = Path(path)
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError([ConfigIssue(source, "<file>", f"cannot read: {exc.strerror}")]) \
            from None
    return loads(text, source=source, base_dir=path.resolve().parent, _path=path)


def loads(text: str, source: str = "<string>", base_dir=None, _path=None) -> MissionConfig:
    """Validate TOML text (``base_dir``: folder for relative paths, default the cwd)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([ConfigIssue(source, "<file>", f"not valid TOML: {exc}")]) from None
    return from_dict(data, source=source, base_dir=base_dir, _path=_path)


def from_dict(data: dict, source: str = "<dict>", base_dir=None, _path=None) -> MissionConfig:
    """Validate an already-parsed mission (the dict ``tomllib`` gives)."""
    base_dir = Path.cwd() if base_dir is None else Path(base_dir)
    col = Collector(source)
    config = _Loader(col, data, base_dir, _path).run()
    if col.errors:
        raise ConfigError(col.errors)
    return config


def check(path) -> list[str]:
    """Error messages of a mission file (empty when it is valid), for ``launchtraj check``."""
    try:
        load(path)
    except ConfigError as exc:
        return exc.messages
    return []


class _Loader:
    def __init__(self, col: Collector, data: dict, base_dir: Path, path):
        self.col = col
        self.root = Section(col, data, "", SECTION_KEYS[""])
        self.base_dir = base_dir
        self.path = path
        self.engine_keys: dict[int, str] = {}

    def section(self, name: str, required: bool = False) -> Section | None:
        """A top-level section; when absent and optional, an empty one (so defaults apply)."""
        sec = self.root.table(name, SECTION_KEYS[name], required=required)
        if sec is None and not required and not self.root.has(name):
            sec = Section(self.col, {}, name, SECTION_KEYS[name])
        return sec

    def run(self) -> MissionConfig | None:
        mission = self.mission()
        planet = self.planet()
        site = self.launch_site()
        stages = self.stages()
        payload = self.payload()
        aero = self.aerodynamics()
        atmos = self.atmosphere()
        initial = self.initial_state(site)
        target = self.target(planet)
        plan = self.plan(initial)
        solver = self.solver(plan)
        output = self.output()
        self.root.finish()
        parts = (mission, planet, site, stages, payload, aero, atmos, initial, target, plan,
                 solver, output)
        if any(p is None for p in parts):
            return None
        config = MissionConfig(
            source=self.path, mission=mission, planet=planet, launch_site=site, stages=stages,
            payload=payload, aerodynamics=aero, atmosphere=atmos, initial_state=initial,
            target=target, plan=plan, solver=solver, output=output)
        checks.cross_checks(config, self.col, self.engine_keys)
        return MissionConfig(**{**config.__dict__, "warnings": tuple(self.col.warnings)})

    # ------------------------------------------------------------------------------ sections
    def mission(self):
        sec = self.section("mission", required=True)
        if sec is None:
            return None
        name = sec.string("name")
        if name is not None and not name.strip():
            sec.error("name", "must not be empty", name)
            name = None
        description = sec.string("description", "")
        sec.finish()
        return None if name is None else MissionInfo(name, description)

    def planet(self):
        sec = self.section("planet")
        if sec is None:
            return None
        vals = {
            "mu": sec.number("mu_m3_s2", EARTH.mu, gt=0.0),
            "radius": sec.number("radius_m", EARTH.radius, gt=0.0),
            "rotation_rate": sec.number("rotation_rate_rad_s", EARTH.rotation_rate),
            "j2": sec.number("j2", EARTH.j2),
        }
        sec.finish()
        if None in vals.values():
            return None
        planet = Planet(**vals)
        return EARTH if planet == EARTH else planet  # the library's own object when unchanged

    def launch_site(self):
        sec = self.section("launch_site")
        if sec is None:
            return None
        lat = sec.number("latitude_deg", 0.0, ge=-90.0, le=90.0, why="a latitude")
        lon = sec.number("longitude_deg", 0.0, ge=-180.0, le=360.0, why="a longitude")
        alt = sec.number("altitude_m", 0.0)
        if alt is not None and alt != 0.0:
            sec.error("altitude_m", "must be 0 for now: the ascent starts on the planet's "
                                    "reference radius (a launch-site altitude is not modelled)",
                      alt)
            alt = None
        sec.finish()
        return None if None in (lat, lon, alt) else LaunchSite(lat, lon, alt)

    def stages(self):
        secs = self.root.tables("stages", SECTION_KEYS["stages[]"], required=True)
        if secs is None:
            return None
        if not secs:
            self.col.error("stages", "at least one [[stages]] table is needed", [])
            return None
        stages = [self.stage(i, sec) for i, sec in enumerate(secs)]
        return None if None in stages else tuple(stages)

    def stage(self, i: int, sec: Section):
        name = sec.string("name", f"stage{i + 1}")
        dry = sec.number("dry_mass_kg", gt=0.0, why="a mass")
        area = sec.number("reference_area_m2", gt=0.0, why="the drag reference area")
        prop = sec.number("propellant_mass_kg", None, gt=0.0, why="a mass")
        gross = sec.number("gross_mass_kg", None, gt=0.0, why="a mass")
        free = sec.boolean("propellant_mass_free", True)
        ok = None not in (name, dry, area, free)
        ok = ok and not (sec.has("propellant_mass_kg") and prop is None)
        ok = ok and not (sec.has("gross_mass_kg") and gross is None)
        pmin = pmax = None
        if free:
            pmin = sec.number("propellant_mass_min_kg", None, ge=0.0, why="a mass")
            pmax = sec.number("propellant_mass_max_kg", None, gt=0.0, why="a mass")
            ok = ok and not any(sec.has(k) and v is None for k, v in (
                ("propellant_mass_min_kg", pmin), ("propellant_mass_max_kg", pmax)))
        elif free is False:
            sec.context = "propellant_mass_free = false"
        if ok and gross is not None:
            if gross <= dry:
                sec.error("gross_mass_kg", f"inconsistent masses: the dry mass {dry:g} kg is not "
                                           f"below the gross mass (dry + propellant)", gross)
                ok = False
            elif prop is not None and not math.isclose(dry + prop, gross, rel_tol=1e-9):
                sec.error("gross_mass_kg", f"inconsistent masses: dry_mass_kg + "
                                           f"propellant_mass_kg = {dry + prop:g} kg, not the "
                                           "gross mass (give one of propellant_mass_kg and "
                                           "gross_mass_kg)", gross)
                ok = False
            elif prop is None:
                prop = gross - dry
        if ok and free is False and prop is None:
            sec.error("propellant_mass_kg", "missing required key: propellant_mass_free = false "
                                            "needs the fixed propellant mass (or gross_mass_kg)")
            ok = False
        if ok and pmin is not None and pmax is not None and pmin >= pmax:
            sec.error("propellant_mass_max_kg", f"must be above propellant_mass_min_kg = {pmin:g}",
                      pmax)
            ok = False
        if ok and prop is not None:
            for bound, key, bad in ((pmin, "propellant_mass_min_kg", lambda b: prop < b),
                                    (pmax, "propellant_mass_max_kg", lambda b: prop > b)):
                if bound is not None and bad(bound):
                    sec.error("propellant_mass_kg", f"outside its bounds: {key} = {bound:g}",
                              prop)
                    ok = False
        engines = self.engines(i, sec)
        sec.finish()
        if not ok or engines is None:
            return None
        return Stage(name=name, dry_mass_kg=dry, reference_area_m2=area, engines=engines,
                     propellant_mass_kg=prop, propellant_mass_free=free,
                     propellant_mass_min_kg=pmin, propellant_mass_max_kg=pmax,
                     gross_mass_kg=gross)

    def engines(self, i: int, sec: Section):
        keys = SECTION_KEYS["stages[].engine"]
        if sec.has("engine") and sec.has("engines"):
            sec.used.update(("engine", "engines"))
            self.col.error(sec.path, "give either [stages.engine] or [[stages.engines]], not "
                                     "both")
            return None
        if sec.has("engines"):
            subs = sec.tables("engines", keys)
            if subs is not None and not subs:
                sec.error("engines", "at least one engine is needed", [])
                return None
        else:
            sub = sec.table("engine", keys)
            if sub is None and not sec.has("engine"):
                sec.error("engine", "missing required key: a stage needs [stages.engine] (or "
                                    "[[stages.engines]])")
            subs = None if sub is None else [sub]
        if subs is None:
            return None
        self.engine_keys[i] = f"{sec.path}.engine" if sec.has("engine") else f"{sec.path}.engines"
        out = []
        for sub in subs:
            e = (sub.number("isp_vacuum_s", gt=0.0, why="specific impulse"),
                 sub.number("mass_flow_max_kg_s", gt=0.0, why="full-throttle mass flow"),
                 sub.number("nozzle_exit_area_m2", ge=0.0, why="an area"),
                 sub.integer("count", 1, ge=1, why="number of engines"),
                 sub.number("throttle_min", 0.1, ge=0.0, le=1.0, why="a throttle fraction"))
            sub.finish()
            out.append(None if None in e else Engine(*e))
        return None if None in out else tuple(out)

    def payload(self):
        sec = self.section("payload")
        if sec is None:
            return None
        mass = sec.number("mass_kg", 0.0, ge=0.0, why="a mass")
        sec.finish()
        return None if mass is None else Payload(mass)

    def table_path(self, sec: Section, name: str, default=None):
        raw = sec.string(name, None)
        if raw is None:
            return None if sec.has(name) else default, sec.has(name)
        if not raw.strip():
            sec.error(name, "must name a CSV file", raw)
            return None, True
        p = Path(raw)
        return (p if p.is_absolute() else self.base_dir / p), False

    def aerodynamics(self):
        sec = self.section("aerodynamics")
        if sec is None:
            return None
        drag = sec.string("drag", "table", choices=DRAG_MODELS)
        scale = sec.number("drag_scale", 1.0, gt=0.0, why="a scale factor on Cd")
        ok = drag is not None and scale is not None
        cd = table_path = table = None
        if drag == "table":
            sec.context = 'drag = "table"'
            table_path, failed = self.table_path(sec, "drag_table", DEFAULT_DRAG_TABLE_PATH)
            ok = ok and not failed
            if table_path is not None:
                table = self.load_table(sec, "drag_table", table_path, load_drag_table)
                ok = ok and table is not None
        elif drag == "constant":
            sec.context = 'drag = "constant"'
            cd = sec.number("drag_coefficient", ge=0.0, why="a drag coefficient")
            ok = ok and cd is not None
        else:
            sec.used.update(("drag_table", "drag_coefficient"))
        lift_path, failed = self.table_path(sec, "lift_table")
        lift = None
        ok = ok and not failed
        if lift_path is not None:
            lift = self.load_table(sec, "lift_table", lift_path, load_aero_table_2d)
            ok = ok and lift is not None
        sec.finish()
        if not ok:
            return None
        return Aerodynamics(drag=drag, drag_table_path=table_path, drag_coefficient=cd,
                            drag_scale=scale, lift_table_path=lift_path, drag_table=table,
                            lift_table=lift)

    def load_table(self, sec: Section, name: str, path: Path, loader):
        try:
            return loader(path)
        except AeroTableError as exc:
            sec.error(name, f"bad aerodynamic table: {exc}", sec.data.get(name, str(path)))
            return None

    def atmosphere(self):
        sec = self.section("atmosphere")
        if sec is None:
            return None
        model = sec.string("model", "standard", choices=ATMOSPHERE_MODELS)
        gamma = sec.number("gamma", GAMMA_SEED, gt=1.0, le=5.0 / 3.0,
                           why="adiabatic index of the speed of sound")
        rho = h = p = None
        ok = model is not None and gamma is not None
        if model is not None:
            sec.context = f'model = "{model}"'
        else:
            sec.used.update(SECTION_KEYS["atmosphere"])
        if model == "exponential":
            rho = sec.number("density_ref_kg_m3", gt=0.0, why="a density")
            h = sec.number("scale_height_m", gt=0.0, why="a scale height")
            p = sec.number("pressure_ref_pa", SEA_LEVEL_PRESSURE, ge=0.0, why="a pressure")
            ok = ok and None not in (rho, h, p)
        elif model in ("exponential_a", "exponential_b"):
            ref = EXPONENTIAL_MODELS[model[-1]]
            rho, h = ref["rho_ref"], ref["h_scale"]
            p = sec.number("pressure_ref_pa", SEA_LEVEL_PRESSURE, ge=0.0, why="a pressure")
            ok = ok and p is not None
        sec.finish()
        if not ok:
            return None
        return Atmosphere(model=model, density_ref_kg_m3=rho, scale_height_m=h,
                          pressure_ref_pa=p, gamma=gamma)

    def initial_state(self, site):
        sec = self.section("initial_state")
        if sec is None:
            return None
        kind = sec.string("kind", "pad", choices=INITIAL_STATE_KINDS)
        if kind is None:  # the kind-specific keys cannot be judged
            sec.used.update(SECTION_KEYS["initial_state"])
            sec.finish()
            return None
        sec.context = f'kind = "{kind}"'
        if kind == "pad":
            sec.finish()
            return InitialState("pad", 0.0 if site is None else site.altitude_m, 0.0, 90.0)
        alt = sec.number("altitude_m", 0.0, ge=0.0, why="an altitude above the surface")
        speed = sec.number("speed_m_s", gt=0.0, why='the 2D equations of motion divide by the '
                                                    'speed (seed eq 6.4); start from rest with '
                                                    'kind = "pad"')
        fpa = sec.number("flight_path_angle_deg", ge=-90.0, le=90.0, why="a flight-path angle")
        sec.finish()
        return None if None in (alt, speed, fpa) else InitialState(kind, alt, speed, fpa)

    def target(self, planet):
        sec = self.section("target", required=True)
        if sec is None:
            return None
        kind = sec.string("kind", choices=TARGET_KINDS)
        final = sec.number("final_mass_kg", None, gt=0.0, why="a mass")
        ok = kind is not None and not (sec.has("final_mass_kg") and final is None)
        incl = raan = argp = None
        if kind is not None:
            sec.context = f'kind = "{kind}"'
        else:  # the kind-specific keys cannot be judged
            sec.used.update(SECTION_KEYS["target"])
        r = None if planet is None else planet.radius
        alt_key = None
        if kind == "circular":
            hp = ha = sec.number("altitude_m")
            alt_key = "altitude_m"
        elif kind == "perigee_apogee":
            hp = sec.number("perigee_altitude_m")
            ha = sec.number("apogee_altitude_m")
            alt_key = "perigee_altitude_m"
            if hp is not None and ha is not None and ha < hp:
                sec.error("apogee_altitude_m", f"must be >= perigee_altitude_m = {hp:g}", ha)
                ha = None
        elif kind == "elements":
            a = sec.number("semi_major_axis_m", gt=0.0, why="a length")
            e = sec.number("eccentricity", ge=0.0, lt=1.0,
                           why="a closed orbit: 1 is a parabola, above it a hyperbola")
            hp = ha = None
            if a is not None and e is not None and r is not None:
                hp, ha = a * (1.0 - e) - r, a * (1.0 + e) - r
            alt_key = "semi_major_axis_m"
            raan = sec.number("raan_deg", None, ge=0.0, lt=360.0, why="an angle")
            argp = sec.number("argument_of_perigee_deg", None, ge=0.0, lt=360.0, why="an angle")
            ok = ok and not any(sec.has(k) and v is None for k, v in (
                ("raan_deg", raan), ("argument_of_perigee_deg", argp)))
        else:
            hp = ha = None
        if kind is not None:
            incl = sec.number("inclination_deg", REQUIRED if kind == "elements" else None,
                              ge=0.0, le=180.0, why="an inclination")
            ok = ok and not (sec.has("inclination_deg") and incl is None)
        if hp is not None:
            where = "" if kind != "elements" else f" (perigee altitude a (1 - e) - R = {hp:g} m)"
            if hp < 0.0:
                sec.error(alt_key, f"target below the surface{where}", sec.data[alt_key])
                hp = None
            elif hp < checks.MIN_ORBIT_ALTITUDE_M:
                sec.error(alt_key, f"target below {checks.MIN_ORBIT_ALTITUDE_M / 1e3:g} km"
                                   f"{where}: no orbit survives there (drag)", sec.data[alt_key])
                hp = None
        sec.finish()
        if not ok or hp is None or ha is None or r is None:
            return None
        a = r + 0.5 * (hp + ha)
        e = (ha - hp) / (2.0 * r + hp + ha)
        if kind == "elements":
            a, e = sec.data["semi_major_axis_m"], sec.data["eccentricity"]
        return Target(kind=kind, perigee_altitude_m=hp, apogee_altitude_m=ha,
                      semi_major_axis_m=float(a), eccentricity=float(e), inclination_deg=incl,
                      raan_deg=raan, argument_of_perigee_deg=argp, final_mass_kg=final)

    def plan(self, initial):
        sec = self.section("plan", required=True)
        if sec is None:
            return None
        kind = sec.string("kind", choices=tuple(PLAN_PHASES))
        if kind is None:
            sec.used.update(SECTION_KEYS["plan"])
            sec.finish()
            return None
        sec.context = f'kind = "{kind}"'
        pad = initial is None or initial.kind == "pad"
        lift = sec.boolean("vertical_liftoff", pad)
        # A broken [initial_state] is reported already: the start-dependent checks are skipped.
        known = initial is not None
        ok = lift is not None and known
        if known and lift is False and pad:
            sec.error("vertical_liftoff", "a start at rest on the pad needs the vertical "
                                          "lift-off phase (the 2D equations of motion divide by "
                                          "the speed)", False)
            ok = False
        elif known and lift and not pad:
            sec.error("vertical_liftoff", 'the vertical lift-off phase starts at rest: use it '
                                          'with initial_state.kind = "pad"', True)
            ok = False
        expected = tuple(p for p in PLAN_PHASES[kind] if lift or p != "liftoff")
        phases = expected
        listed = sec.string_list("phases", None)
        if sec.has("phases") and listed is None:
            ok = False
        elif listed is not None and lift is not None:
            unknown = [p for p in listed if p not in PHASE_NAMES]
            if not listed:
                sec.error("phases", f'empty phase plan: kind = "{kind}" flies '
                                    f'{list(expected)}', listed)
                ok = False
            elif unknown:
                for p in unknown:
                    sec.error("phases", f'unknown phase "{p}"; '
                                        + closest(p, PHASE_NAMES, "phases"), listed)
                ok = False
            elif ok and tuple(listed) != expected:
                sec.error("phases", f'not a plan the library can build: kind = "{kind}" '
                                    f"(vertical_liftoff = {str(lift).lower()}) flies "
                                    f"{list(expected)} in this order", listed)
                ok = False
        pmin = pmax = None
        # Every plan reads it: the free plans' automatic initial guess flies the guidance laws
        # (with [plan.design]) up to this altitude, so switching plan needs no other edit.
        gt_end = sec.number("gravity_turn_end_altitude_m", 50.0e3, gt=0.0, why="an altitude")
        ok = ok and gt_end is not None
        if kind != "guidance":
            pmin = sec.number("pitch_min_deg", -90.0, ge=-90.0, le=90.0, why="a pitch angle")
            pmax = sec.number("pitch_max_deg", 90.0, ge=-90.0, le=90.0, why="a pitch angle")
            ok = ok and None not in (pmin, pmax)
            if ok and pmin >= pmax:
                sec.error("pitch_max_deg", f"must be above pitch_min_deg = {pmin:g}", pmax)
                ok = False
        design = self.design(sec)
        sec.finish()
        if not ok or design is None:
            return None
        return Plan(kind=kind, vertical_liftoff=lift, phases=phases,
                    gravity_turn_end_altitude_m=gt_end, pitch_min_deg=pmin, pitch_max_deg=pmax,
                    design=_frozen_map(design))

    def design(self, plan_sec: Section):
        sec = plan_sec.table("design", SECTION_KEYS["plan.design"])
        if sec is None and plan_sec.has("design"):
            return None
        data = {} if sec is None else sec.data
        out = {}
        for name, (_, value, lower, upper) in DESIGN_PARAMETERS.items():
            if sec is not None:
                sec.used.add(name)
            key = f"plan.design.{name}"
            raw = data.get(name)
            if raw is None:
                out[name] = DesignParameter(value, lower, upper)
                continue
            if isinstance(raw, dict):
                sub = Section(self.col, raw, key, SECTION_KEYS["plan.design.*"])
                v = sub.number("value")
                lo = sub.number("lower", lower)
                hi = sub.number("upper", upper)
                fixed = sub.boolean("fixed", False)
                sub.finish()
            elif isinstance(raw, bool) or not isinstance(raw, (int, float)):
                self.col.error(key, "expected a number or a table {value, lower, upper, "
                                    f"fixed}}, got {type_name(raw)}", raw)
                out[name] = None
                continue
            else:
                v, lo, hi, fixed = float(raw), lower, upper, False
            if None in (v, lo, hi, fixed):
                out[name] = None
                continue
            if lo >= hi:
                self.col.error(f"{key}.upper", f"must be above lower = {lo:g}", hi)
                out[name] = None
            elif not lo <= v <= hi:
                self.col.error(key, f"initial value outside its bounds [{lo:g}, {hi:g}]", v)
                out[name] = None
            else:
                out[name] = DesignParameter(v, lo, hi, fixed)
        if sec is not None:
            sec.finish()
        return None if None in out.values() else out

    def solver(self, plan):
        sec = self.section("solver")
        if sec is None:
            return None
        method = sec.string("method", "collocation", choices=METHODS)
        if method is None:
            sec.used.update(SECTION_KEYS["solver"])
            sec.finish()
            return None
        sec.context = f'method = "{method}"'
        if method == "shooting":
            sec.other_variant.update(("transcription", "order", "grid", "segments", "ipopt"))
            if sec.data.get("optimizer") in OPTIMIZERS["collocation"]:
                sec.other_variant.add("optimizer")  # a collocation optimizer: COBYLA is used
        if "optimizer" in sec.other_variant:
            optimizer = OPTIMIZERS[method][0]
        else:
            optimizer = sec.string("optimizer", OPTIMIZERS[method][0],
                                   choices=OPTIMIZERS[method])
        max_iter = sec.integer("max_iter", 500, ge=1)
        tol = sec.number("tol", 1.0e-6, gt=0.0, lt=1.0)
        simulate = sec.boolean("simulate", True)
        vals = [optimizer, max_iter, tol, simulate]
        transcription, grid, segments, order = "radau", "default", None, 3
        if method == "shooting" and plan is not None and plan.kind != "guidance":
            sec.error("method", f'single shooting optimizes the guidance-law parameters only; '
                                f'plan kind = "{plan.kind}" needs method = "collocation"', method)
            vals.append(None)
        if method == "collocation":
            transcription = sec.string("transcription", "radau", choices=TRANSCRIPTIONS)
            order = sec.integer("order", 3, ge=1, le=15, why="the transcription order")
            if transcription == "gauss-lobatto" and order is not None and order % 2 == 0:
                sec.error("order", "Gauss-Lobatto needs an odd order", order)
                order = None
            if sec.has("grid") and sec.has("segments"):
                sec.used.update(("grid", "segments"))
                sec.error("segments", "give either grid or segments, not both", sec.data["segments"])
                vals.append(None)
            else:
                grid = sec.string("grid", "default", choices=GRIDS)
                segments = self.segments(sec, plan)
                if sec.has("segments"):
                    grid = "explicit"
                    vals.append(segments)
            vals += [transcription, order, grid]
        ipopt = {}
        if optimizer is not None and "ipopt" in optimizer:
            ipopt = self.ipopt_options(sec)
            vals.append(ipopt)
        elif sec.has("ipopt") and method != "shooting":
            sec.used.add("ipopt")
            if optimizer is not None:  # an unknown optimizer is reported already
                sec.error("ipopt", f'IPOPT options given but optimizer = "{optimizer}"',
                          sec.data["ipopt"])
        sec.finish()
        if None in vals:
            return None
        return Solver(method=method, transcription=transcription, grid=grid,
                      segments=None if segments is None else _frozen_map(segments), order=order,
                      optimizer=optimizer, max_iter=max_iter, tol=tol, simulate=simulate,
                      ipopt_options=_frozen_map(ipopt))

    def segments(self, sec: Section, plan):
        phases = () if plan is None else plan.phases
        sub = sec.table("segments", phases)
        if sub is None:
            return None
        if plan is None:  # a broken plan is reported already; its phases are unknown
            sub.used.update(sub.data)
            return None
        out = {}
        for p in phases:
            n = sub.integer(p, REQUIRED, ge=1, why="segments in the phase")
            out[p] = n
        sub.finish()
        return None if None in out.values() else out

    def ipopt_options(self, sec: Section):
        sub = sec.table("ipopt", ())
        if sub is None:
            return None if sec.has("ipopt") else {}
        out = {}
        for k, v in sub.data.items():
            sub.used.add(k)
            if not isinstance(v, (str, int, float)):
                sub.error(k, f"an IPOPT option is a string or a number, got {type_name(v)}", v)
                out[k] = None
            else:
                out[k] = v
        return None if None in out.values() else out

    def output(self):
        sec = self.section("output")
        if sec is None:
            return None
        raw = sec.string("directory", "results")
        plots = sec.boolean("plots", True)
        report = sec.boolean("report", True)
        record = sec.boolean("record", True)
        sec.finish()
        if None in (raw, plots, report, record):
            return None
        d = Path(raw)
        return Output(d if d.is_absolute() else self.base_dir / d, plots, report, record)

