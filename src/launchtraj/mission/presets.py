"""Ready-made missions: the seed's SSTO (three plans), its two-stage version, benchmarks P1/P2.

Each is an ordinary ``Mission``: the same model a config file loads into, so the seed case is
one mission among others.
"""

from __future__ import annotations

from launchtraj.mission.mission import Mission
from launchtraj.mission.plan import PhaseSpec

SEED_STAGE = {"name": "ssto", "dry_mass_kg": 35.0e3, "propellant_mass_kg": 438.4e3,
              "propellant_mass_free": True, "reference_area_m2": 37.5,
              "engine": {"isp_vacuum_s": 400.0, "mass_flow_max_kg_s": 1990.0,
                         "nozzle_exit_area_m2": 10.0}}
"""Seed table 4 (35 t empty, 1990 kg/s, Isp 400 s, S 37.5 m^2, A_e 10 m^2), the table 7
propellant mass as the starting value."""

SEED_GRID = {"vertical_liftoff": 7, "linear_pitch_over": 7, "exponential_decay": 7,
             "gravity_turn": 7, "bilinear_tangent": 20, "free_control": 48}
"""Seed section 7.2: LGL order 3, 7 segments per phase, 20 in the bilinear tangent phase; 48
(about the same node count) for one free-control ascent."""


def guidance_phases(stage: str, gravity_turn_end: str = "altitude",
                    gravity_turn_altitude_m: float = 50.0e3, grid: dict | None = None,
                    upper_stage: str | None = None) -> list[dict]:
    """The seed's five guidance-law phases (section 6.1) burning ``stage``.

    With ``upper_stage``, ``stage`` burns out at the end of the gravity turn
    (``gravity_turn_end = 'burnout'``) and ``upper_stage`` flies the bilinear tangent law: the
    separation between the two, the seed's next step (section 9).
    """
    grid = grid or {}
    btl_stage = upper_stage or stage
    gt = {"name": "gravity_turn", "kind": "gravity_turn", "stage": stage,
          "end": gravity_turn_end}
    if gravity_turn_end == "altitude":
        gt["end_altitude_m"] = gravity_turn_altitude_m
    phases = [
        {"name": "liftoff", "kind": "vertical_liftoff", "stage": stage, "end": "law"},
        {"name": "pitch_over", "kind": "linear_pitch_over", "stage": stage, "end": "law"},
        {"name": "decay", "kind": "exponential_decay", "stage": stage, "end": "law"},
        gt,
        {"name": "bilinear_tangent", "kind": "bilinear_tangent", "stage": btl_stage,
         "end": "orbit"},
    ]
    for p in phases:
        if p["kind"] in grid:
            p["segments"] = grid[p["kind"]]
    return phases


def seed_ssto(plan: str = "guidance", grid: str = "coarse", **changes) -> Mission:
    """The seed's SSTO: 200 km circular, equatorial, minimum propellant, from the pad.

    ``plan``: 'guidance' (the five laws, gravity turn to 50 km), 'free_pitch' (lift-off, then
    pitch a control) or 'free_pitch_throttle' (and throttle in [0.1, 1]). ``grid``: 'coarse'
    (the library's defaults) or 'seed' (section 7.2). ``changes`` replace top-level fields.
    """
    seed_grid = SEED_GRID if grid == "seed" else {}
    stage = dict(SEED_STAGE)
    if plan == "guidance":
        phases = guidance_phases("ssto", grid=seed_grid)
    elif plan in ("free_pitch", "free_pitch_throttle"):
        throttle = "free" if plan == "free_pitch_throttle" else "full"
        if throttle == "free":
            stage["engine"] = dict(stage["engine"], throttle_min=0.1)
            stage["propellant_mass_min_kg"] = 200.0e3
        segments = seed_grid.get("free_control", 30 if throttle == "free" else 20)
        phases = [{"name": "liftoff", "kind": "vertical_liftoff", "stage": "ssto", "end": "law",
                   **({"segments": seed_grid["vertical_liftoff"]} if seed_grid else {})},
                  {"name": "ascent", "kind": "free_control", "stage": "ssto", "end": "orbit",
                   "throttle": throttle, "segments": segments, "cluster": 1.5}]
    else:
        raise ValueError(f"unknown seed plan {plan!r}: 'guidance', 'free_pitch' or "
                         "'free_pitch_throttle'")
    data = {"name": f"ssto_seed_{plan}", "description": "the seed report's SSTO (tables 3-4)",
            "vehicle": {"stages": [stage]},
            "target": {"kind": "circular", "altitude_m": 200.0e3},
            "plan": {"phases": phases}, "objective": "min_propellant"}
    data.update(changes)
    return Mission.model_validate(data)


SEED_TSTO_STAGES = [
    {"name": "first", "dry_mass_kg": 25.0e3, "propellant_mass_free": True,
     "reference_area_m2": 37.5,
     "engine": {"isp_vacuum_s": 400.0, "mass_flow_max_kg_s": 1990.0,
                "nozzle_exit_area_m2": 10.0}},
    {"name": "second", "dry_mass_kg": 4.0e3, "propellant_mass_free": True,
     "reference_area_m2": 37.5,
     "engine": {"isp_vacuum_s": 400.0, "mass_flow_max_kg_s": 250.0,
                "nozzle_exit_area_m2": 2.0}},
]
"""The seed vehicle split in two (the P2 vehicle): the seed's first-stage engine with 25 t dry,
a 250 kg/s, 2 m^2 upper stage of 4 t dry; propellant loads free, starting from the staging
estimate (``mission.staging``)."""


TSTO_GRID = {"bilinear_tangent": 20}
"""The upper stage's bilinear tangent phase burns about 300 s: 20 segments (with the default
10 its re-integration mismatch is 3.6e-3, with 20 1.5e-4, and GLOW changes by 7.7e-5 when the
grid doubles)."""


def seed_tsto(payload_mass_kg: float = 10.0e3, **changes) -> Mission:
    """Two-stage seed vehicle on the seed's five laws, separation at the end of the gravity
    turn, 200 km circular, minimum gross lift-off mass for a 10 t payload."""
    data = {"name": "tsto_seed", "description": "two-stage version of the seed SSTO",
            "vehicle": {"stages": SEED_TSTO_STAGES, "payload_mass_kg": payload_mass_kg},
            "target": {"kind": "circular", "altitude_m": 200.0e3},
            "plan": {"phases": guidance_phases("first", "burnout", upper_stage="second",
                                               grid=TSTO_GRID)},
            "objective": "min_gross_mass"}
    data.update(changes)
    return Mission.model_validate(data)


def seed_tsto_3d(latitude_deg: float = 28.5, inclination_deg: float | None = 51.6,
                 gravity: str = "point_mass", **changes) -> Mission:
    """``seed_tsto`` in 3D (``plan.dimensions = 3``) from a site at ``latitude_deg`` into the
    200 km circular orbit inclined at ``inclination_deg`` (None: due east, the inclination is
    what the launch gives), with ``gravity`` 'point_mass' or 'j2'."""
    target = {"kind": "circular", "altitude_m": 200.0e3}
    if inclination_deg is not None:
        target["inclination_deg"] = inclination_deg
    data = {"name": "tsto_seed_3d", "launch_site": {"latitude_deg": latitude_deg},
            "target": target, "environment": {"gravity": gravity},
            "plan": {"dimensions": 3,
                     "phases": guidance_phases("first", "burnout", upper_stage="second",
                                               grid=TSTO_GRID)}}
    data.update(changes)
    return seed_tsto(**data)


P1_ENVIRONMENT = {"planet": {"mu_m3_s2": 3.986004e14, "radius_m": 6378.135e3,
                             "rotation_rate_rad_s": 7.2921159e-5, "j2": 0.0},
                  "atmosphere": {"model": "exponential_b"},
                  "aerodynamics": {"drag": "constant", "drag_coefficient": 0.5}}
"""Benchmarks P1/P2 (benchmarks/README.md): exponential atmosphere b, Cd 0.5, point mass."""

P1_START = {"kind": "in_flight", "altitude_m": 0.0, "speed_m_s": 10.0,
            "flight_path_angle_deg": 89.9}


def p1(segments: int = 16) -> Mission:
    """Benchmark P1: the seed SSTO with free pitch from an in-flight start, 35 t at orbit."""
    stage = dict(SEED_STAGE, propellant_mass_kg=435.0e3)
    return Mission.model_validate({
        "name": "p1", "vehicle": {"stages": [stage]}, "initial_state": P1_START,
        "target": {"kind": "circular", "altitude_m": 200.0e3}, "environment": P1_ENVIRONMENT,
        "plan": {"phases": [PhaseSpec(name="ascent", kind="free_control", stage="ssto",
                                      end="orbit", segments=segments, cluster=1.0)]},
        "objective": "min_propellant"})


def p2(segments: int = 16) -> Mission:
    """Benchmark P2: P1's start and models, the two-stage seed vehicle, free pitch in each
    stage, separation at first-stage burnout, minimum GLOW for a 10 t payload."""
    phases = [PhaseSpec(name=f"{s['name']}_stage", kind="free_control", stage=s["name"],
                        end=end, segments=segments, cluster=1.0)
              for s, end in zip(SEED_TSTO_STAGES, ("burnout", "orbit"))]
    return Mission.model_validate({
        "name": "p2", "vehicle": {"stages": SEED_TSTO_STAGES, "payload_mass_kg": 10.0e3},
        "initial_state": P1_START, "target": {"kind": "circular", "altitude_m": 200.0e3},
        "environment": P1_ENVIRONMENT, "plan": {"phases": phases},
        "objective": "min_gross_mass"})

