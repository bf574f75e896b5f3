"""The seed's SSTO ascent as a linked Dymos trajectory of guidance-law phases (seed 6.1, 7.2).

Phases: vertical lift-off to h_lo, linear pitch-over, exponential decay, gravity turn to
50 km, bilinear tangent to a circular orbit. Design variables are the seed's (table 5/10):
h_lo, delta_theta_lpo, delta_t_lpo, delta_t_edp, xi, delta_theta_btl, theta_btl_f and the
propellant mass (through the lift-off mass); the gravity-turn and bilinear-tangent durations
are free and fixed by their end events (50 km; all propellant burned). Objective: minimum
propellant mass m0 - m_dry.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

import dymos as dm
import numpy as np
import openmdao.api as om

from launchtraj.constants import EARTH, G0, Planet
from launchtraj.phases import (
    PhaseEstimate,
    bilinear_tangent_phase,
    exponential_decay_phase,
    gravity_turn_phase,
    linear_pitch_over_phase,
    set_phase_guess,
    vertical_liftoff_phase,
)
from launchtraj.phases.common import (
    STATES_2D,
    STATES_VERTICAL,
    VEHICLE_PARAMETERS,
    clustered_segment_ends,
)
from launchtraj.solvers import IpoptDriver

PHASES = ("liftoff", "pitch_over", "decay", "gravity_turn", "bilinear_tangent")

COARSE_SEGMENTS = {"liftoff": 3, "pitch_over": 4, "decay": 6, "gravity_turn": 6,
                   "bilinear_tangent": 10}
"""Default grid: order 3, the long bilinear-tangent phase gets the most segments."""

CLUSTER = {"pitch_over": 2.0, "decay": 2.0, "gravity_turn": 1.5}
"""Phases whose segments crowd towards their start, and how much (``clustered_segment_ends``)."""

SEED_SEGMENTS = {"liftoff": 7, "pitch_over": 7, "decay": 7, "gravity_turn": 7,
                 "bilinear_tangent": 20}
"""Seed section 7.2: LGL order 3, 7 segments per phase, 20 in the bilinear tangent phase."""

SEED_SSTO_VEHICLE = {"isp": 400.0, "mass_flow_max": 1990.0, "nozzle_exit_area": 10.0,
                     "engine_count": 1.0, "reference_area": 37.5,
                     "drag_coefficient_scale": 1.0, "dry_mass": 35.0e3}
"""Seed table 4: empty mass 35 t, 1990 kg/s, Isp 400 s, S 37.5 m^2, A_e 10 m^2."""

SEED_DESIGN = {"liftoff_altitude": 212.8, "delta_theta_lpo": np.deg2rad(1.77),
               "pitch_over_duration": 25.33, "decay_duration": 20.0, "xi": -0.01,
               "delta_theta_btl": np.deg2rad(0.9), "pitch_final": np.deg2rad(-36.4),
               "propellant_mass": 438.4e3}
"""Seed table 7/10: the shooting optimum, used as the starting design."""


def circular_relative_speed(altitude: float, planet: Planet = EARTH) -> float:
    """Eastward equatorial speed relative to the rotating planet on a circular orbit [m/s].

    v_rel = sqrt(mu / r) - w r. The seed's 7319.16 m/s (table 3) subtracts the rotation speed
    of the surface (w R) instead of w r, 14.5 m/s too fast for a circular orbit at 200 km.
    """
    r = planet.radius + altitude
    return float(np.sqrt(planet.mu / r) - planet.rotation_rate * r)


@dataclass
class AscentCase:
    """Vehicle, target orbit and phase-end event of an SSTO guidance-law ascent."""

    vehicle: dict = field(default_factory=lambda: dict(SEED_SSTO_VEHICLE))
    target_altitude: float = 200.0e3
    target_speed: float | None = None
    target_flight_path_angle: float = 0.0
    gravity_turn_end_altitude: float = 50.0e3
    design: dict = field(default_factory=lambda: dict(SEED_DESIGN))
    planet: Planet = EARTH

    def __post_init__(self):
        if self.target_speed is None:
            self.target_speed = circular_relative_speed(self.target_altitude, self.planet)


def rough_estimate(case: AscentCase) -> dict[str, PhaseEstimate]:
    """Phase-end states from a kinematic sketch of the ascent (no integration of the ODE).

    Mass is exact (full throttle: m = m0 - mdot t). The burn time is the propellant mass over
    the mass flow. Speed follows the ideal rocket equation scaled so that it reaches the
    target speed at burnout. The flight-path angle follows gamma = 90 deg (1 - x)**p on
    x = (t - t_lo) / (t_b - t_lo), with p chosen so that integrating h' = v sin(gamma) reaches
    the target altitude at burnout; the gravity turn ends where this h reaches 50 km. The
    lift-off is a constant-acceleration rise at the pad thrust-to-weight ratio.
    """
    v, d, pl = case.vehicle, case.design, case.planet
    mdot = v["mass_flow_max"] * v["engine_count"]
    m0 = v["dry_mass"] + d["propellant_mass"]
    t_b = d["propellant_mass"] / mdot
    thrust0 = G0 * v["isp"] * mdot - v["engine_count"] * v["nozzle_exit_area"] * 101325.0
    acc0 = thrust0 / m0 - pl.surface_gravity
    h_lo = d["liftoff_altitude"]
    t_lo = np.sqrt(2.0 * h_lo / acc0)
    v_lo = acc0 * t_lo

    t = np.linspace(t_lo, t_b, 2001)
    mass = m0 - mdot * t
    dv_ideal = G0 * v["isp"] * np.log(m0 / mass)
    speed = v_lo + (case.target_speed - v_lo) * (dv_ideal - dv_ideal[0]) / (dv_ideal[-1]
                                                                             - dv_ideal[0])
    x = (t - t_lo) / (t_b - t_lo)

    def altitude(p):
        rate = speed * np.sin(0.5 * np.pi * (1.0 - x) ** p)
        steps = 0.5 * (rate[1:] + rate[:-1]) * np.diff(t)
        return h_lo + np.concatenate(([0.0], np.cumsum(steps)))

    lo, hi = 0.05, 20.0
    for _ in range(60):
        p = np.sqrt(lo * hi)
        if altitude(p)[-1] > case.target_altitude:
            lo = p
        else:
            hi = p
    h = altitude(p)
    gamma = 0.5 * np.pi * (1.0 - x) ** p
    downrange = np.concatenate(([0.0], np.cumsum(0.5 * np.diff(t) * (
        (speed * np.cos(gamma) / (pl.radius + h))[1:]
        + (speed * np.cos(gamma) / (pl.radius + h))[:-1]))))

    def state_at(tk):
        return {"radius": pl.radius + np.interp(tk, t, h),
                "longitude": np.interp(tk, t, downrange),
                "speed": np.interp(tk, t, speed),
                "flight_path_angle": np.interp(tk, t, gamma),
                "mass": m0 - mdot * tk}

    t_po = t_lo + d["pitch_over_duration"]
    t_ed = t_po + d["decay_duration"]
    t_gt = np.interp(case.gravity_turn_end_altitude, h, t)
    lift = {"radius": pl.radius, "longitude": 0.0, "speed": 0.0,
            "flight_path_angle": 0.5 * np.pi, "mass": m0}
    at_lo = dict(state_at(t_lo), flight_path_angle=0.5 * np.pi, longitude=0.0)
    at_po, at_ed, at_gt = state_at(t_po), state_at(t_ed), state_at(t_gt)
    at_b = state_at(t_b)
    pitch_gt = at_gt["flight_path_angle"]
    return {
        "liftoff": PhaseEstimate(0.0, t_lo, lift, dict(at_lo, radius=pl.radius + h_lo),
                                 duration_bounds=(1.0, 60.0)),
        "pitch_over": PhaseEstimate(t_lo, d["pitch_over_duration"], at_lo, at_po,
                                    duration_bounds=(1.0, 40.0),
                                    parameters={"delta_theta_lpo": d["delta_theta_lpo"]}),
        "decay": PhaseEstimate(t_po, d["decay_duration"], at_po, at_ed,
                               duration_bounds=(1.0, 80.0),
                               parameters={"delta_theta_lpo": d["delta_theta_lpo"]}),
        "gravity_turn": PhaseEstimate(t_ed, t_gt - t_ed, at_ed, at_gt,
                                      duration_bounds=(5.0, 400.0)),
        "bilinear_tangent": PhaseEstimate(
            t_gt, t_b - t_gt, at_gt, at_b, duration_bounds=(10.0, 600.0),
            parameters={"xi": d["xi"], "pitch_initial": pitch_gt + d["delta_theta_btl"],
                        "pitch_final": d["pitch_final"]}),
    }


def build_trajectory(case: AscentCase, estimates: dict, transcription="radau",
                     num_segments: dict | int | None = None, order: int = 3,
                     atmosphere: str = "standard", drag_table=None,
                     cluster: dict | None = None) -> dm.Trajectory:
    """The linked five-phase trajectory with the seed's boundary conditions and design variables.

    Linkages: time and radius/speed/mass from the lift-off into the pitch-over (whose initial
    flight-path angle is fixed at 90 deg and longitude at 0), time and all states between the
    2D phases, and delta_theta_btl = pitch_initial(btl) - pitch(gravity-turn end) as a
    bounded linkage constraint (fixed with ``design['delta_theta_btl_fixed']``). h_lo is the
    lift-off phase's static parameter ``liftoff_altitude`` (design variable, 150-300 m) tied
    to the lift-off end altitude by a linkage constraint.
    """
    pl, veh = case.planet, case.vehicle
    cluster = CLUSTER if cluster is None else cluster
    if num_segments is None:
        num_segments = COARSE_SEGMENTS
    segs = num_segments if isinstance(num_segments, dict) else dict.fromkeys(PHASES,
                                                                             num_segments)
    common = {"transcription": transcription, "order": order, "planet": pl,
              "atmosphere": atmosphere, "drag_table": drag_table}
    builders = {"liftoff": vertical_liftoff_phase, "pitch_over": linear_pitch_over_phase,
                "decay": exponential_decay_phase, "gravity_turn": gravity_turn_phase,
                "bilinear_tangent": bilinear_tangent_phase}
    traj = dm.Trajectory()
    phases = {}
    for name in PHASES:
        ends = None
        if name in cluster:
            ends = clustered_segment_ends(segs[name], cluster[name])
        phases[name] = traj.add_phase(name, builders[name](estimates[name], veh,
                                                           num_segments=segs[name],
                                                           segment_ends=ends, **common))

    for name, units in VEHICLE_PARAMETERS.items():
        traj.add_parameter(name, val=veh[name], units=units, opt=False, static_target=True)
    traj.add_parameter("delta_theta_lpo", val=case.design["delta_theta_lpo"], units="rad",
                       opt=True, lower=np.deg2rad(0.1), upper=np.deg2rad(8.0),
                       ref=np.deg2rad(2.0), static_target=True,
                       targets={"pitch_over": ["delta_theta_lpo"],
                                "decay": ["delta_theta_lpo"]})

    lift = phases["liftoff"]
    lift.set_time_options(fix_initial=True)
    lift.set_state_options("radius", fix_initial=True)
    lift.set_state_options("speed", fix_initial=True)
    m0 = estimates["liftoff"].initial["mass"]
    lift.set_state_options("mass", fix_initial=False, lower=veh["dry_mass"], ref=m0)
    lift.add_parameter("liftoff_altitude", val=case.design["liftoff_altitude"], units="m",
                       opt=True, lower=150.0, upper=300.0, ref=100.0, static_target=True,
                       targets=[], include_timeseries=False)
    traj.add_linkage_constraint("liftoff", "liftoff", "altitude", "liftoff_altitude",
                                loc_a="final", loc_b="final", mult_a=1.0, mult_b=-1.0,
                                units="m", equals=0.0, ref=100.0)

    po = phases["pitch_over"]
    po.set_state_options("flight_path_angle", fix_initial=True)
    po.set_state_options("longitude", fix_initial=True)
    traj.link_phases(["liftoff", "pitch_over"], vars=["time", "radius", "speed", "mass"])
    traj.link_phases(["pitch_over", "decay", "gravity_turn", "bilinear_tangent"], vars=["*"])

    gt = phases["gravity_turn"]
    gt.add_boundary_constraint("altitude", loc="final", equals=case.gravity_turn_end_altitude,
                               units="m", ref=1.0e4)
    dtb_kw = {"lower": np.deg2rad(-60.0), "upper": np.deg2rad(60.0)}
    if case.design.get("delta_theta_btl_fixed") is not None:
        dtb_kw = {"equals": case.design["delta_theta_btl_fixed"]}
    traj.add_linkage_constraint("gravity_turn", "bilinear_tangent", "pitch", "pitch_initial",
                                loc_a="final", loc_b="initial", mult_a=-1.0, mult_b=1.0,
                                units="rad", ref=0.1, **dtb_kw)

    btl = phases["bilinear_tangent"]
    btl.add_boundary_constraint("radius", loc="final", units="m", ref=1.0e3,
                                equals=pl.radius + case.target_altitude)
    btl.add_boundary_constraint("speed", loc="final", units="m/s", ref=10.0,
                                equals=case.target_speed)
    btl.add_boundary_constraint("flight_path_angle", loc="final", units="rad", ref=1.0e-2,
                                equals=case.target_flight_path_angle)
    btl.add_boundary_constraint("mass", loc="final", units="kg", ref=1.0e3,
                                equals=veh["dry_mass"])
    # min m0 - m_dry: m_dry is fixed, so minimizing the lift-off mass is the same optimum.
    lift.add_objective("mass", loc="initial", ref=1.0e5)
    return traj


def set_guess(prob: om.Problem, traj: dm.Trajectory, estimates: dict, case: AscentCase):
    """Linear interpolation between the estimated phase-end values (seed section 7.2)."""
    for name in PHASES:
        phase = traj.phases._get_subsystem(name)
        states = STATES_VERTICAL if name == "liftoff" else STATES_2D
        set_phase_guess(phase, estimates[name], states)
        for pname, val in estimates[name].parameters.items():
            if name == "bilinear_tangent" or pname == "latitude":
                phase.set_parameter_val(pname, val)
    traj.phases.liftoff.set_parameter_val("liftoff_altitude", case.design["liftoff_altitude"])
    traj.set_parameter_val("delta_theta_lpo", case.design["delta_theta_lpo"])
    for name in VEHICLE_PARAMETERS:
        traj.set_parameter_val(name, case.vehicle[name])


def build_problem(case: AscentCase | None = None, transcription="radau",
                  num_segments: dict | int | None = None, order: int = 3, driver_options=None,
                  atmosphere: str = "standard", drag_table=None):
    """Problem with the trajectory, an IpoptDriver with coloring, and the initial guess set."""
    case = case or AscentCase()
    estimates = rough_estimate(case)
    prob = om.Problem(reports=False)
    traj = build_trajectory(case, estimates, transcription, num_segments, order, atmosphere,
                            drag_table)
    prob.model.add_subsystem("traj", traj)
    opts = {"print_level": 0, "max_iter": 500, "tol": 1e-6,
            "ipopt_options": {"mu_strategy": "adaptive", "constr_viol_tol": 1e-8}}
    opts.update(driver_options or {})
    prob.driver = IpoptDriver(**opts)
    prob.driver.declare_coloring()
    prob.setup()
    set_guess(prob, traj, estimates, case)
    return prob, traj, case


def final_state(prob_or_sim, phase="bilinear_tangent", prefix="traj"):
    """Final states of a phase (SI) read from its timeseries."""
    out = {}
    for name in STATES_2D if phase != "liftoff" else STATES_VERTICAL:
        out[name] = float(prob_or_sim.get_val(f"{prefix}.{phase}.timeseries.{name}")[-1, 0])
    out["time"] = float(prob_or_sim.get_val(f"{prefix}.{phase}.timeseries.time")[-1, 0])
    return out


def simulate_mismatch(prob, traj, case: AscentCase) -> dict:
    """Largest relative mismatch of every phase's final states, collocation vs solve_ivp.

    Relative to the change of the state over the whole ascent (radius: altitude above the
    pad; speed: target speed; flight-path angle: 90 deg; mass: propellant mass; longitude:
    its final value), so a state that ends near zero is not divided by zero.
    """
    sim = traj.simulate(times_per_seg=None, rtol=1e-10, atol=1e-10)
    m0 = float(prob.get_val("traj.liftoff.timeseries.mass")[0, 0])
    lon_f = float(prob.get_val("traj.bilinear_tangent.timeseries.longitude")[-1, 0])
    scale = {"radius": case.target_altitude, "speed": case.target_speed,
             "flight_path_angle": 0.5 * np.pi, "mass": m0 - case.vehicle["dry_mass"],
             "longitude": max(lon_f, 1e-6)}
    per_phase = {}
    for phase in PHASES:
        a = final_state(prob, phase)
        b = final_state(sim, phase)
        per_phase[phase] = {k: abs(a[k] - b[k]) / scale[k] for k in a if k != "time"}
    worst = max(max(v.values()) for v in per_phase.values())
    return {"worst": worst, "per_phase": per_phase, "sim": sim}


def _scalar(prob, path):
    return float(np.ravel(prob.get_val(path))[0])


def solve(case: AscentCase | None = None, transcription="radau",
          num_segments: dict | int | None = None, order: int = 3, simulate: bool = True,
          driver_options=None) -> dict:
    """Build, solve with IPOPT and (optionally) simulate; return the honest figures."""
    prob, traj, case = build_problem(case, transcription, num_segments, order, driver_options)
    t0 = _time.perf_counter()
    result = dm.run_problem(prob, run_driver=True, simulate=False)
    wall = _time.perf_counter() - t0
    drv = prob.driver
    m0 = float(prob.get_val("traj.liftoff.timeseries.mass")[0, 0])
    fin = final_state(prob)
    out = {
        "success": bool(result.success) if hasattr(result, "success") else not result,
        "ipopt_status": drv.ipopt_status, "ipopt_message": drv.ipopt_message,
        "ipopt_iterations": drv.ipopt_iterations, "wall_time": wall,
        "propellant_mass": m0 - case.vehicle["dry_mass"], "liftoff_mass": m0,
        "final": fin, "final_altitude": fin["radius"] - case.planet.radius,
        "design": {
            "liftoff_altitude": _scalar(prob, "traj.liftoff.parameter_vals:liftoff_altitude"),
            "delta_theta_lpo": _scalar(prob, "traj.parameter_vals:delta_theta_lpo"),
            "pitch_over_duration": _scalar(prob, "traj.pitch_over.t_duration"),
            "decay_duration": _scalar(prob, "traj.decay.t_duration"),
            "gravity_turn_duration": _scalar(prob, "traj.gravity_turn.t_duration"),
            "bilinear_tangent_duration": _scalar(prob, "traj.bilinear_tangent.t_duration"),
            "xi": _scalar(prob, "traj.bilinear_tangent.parameter_vals:xi"),
            "pitch_initial": _scalar(prob, "traj.bilinear_tangent.parameter_vals:pitch_initial"),
            "pitch_final": _scalar(prob, "traj.bilinear_tangent.parameter_vals:pitch_final"),
            "delta_theta_btl": (
                _scalar(prob, "traj.bilinear_tangent.parameter_vals:pitch_initial")
                - float(prob.get_val("traj.gravity_turn.timeseries.pitch")[-1, 0])),
        },
        "num_nodes": sum(int(prob.get_val(f"traj.{p}.timeseries.time").shape[0])
                         for p in PHASES),
        "prob": prob, "traj": traj, "case": case,
    }
    if simulate:
        out["simulate"] = simulate_mismatch(prob, traj, case)
    return out
