"""The Falcon 9-like two-stage vehicle of tsto_2d_transfer.toml (next to this script), solved
from Python.

Stage 1: 22.2 t dry, 411 t propellant, 9 engines (Isp 311 s vacuum); stage 2: 4 t dry, 107.5 t
propellant, one vacuum engine (Isp 348 s, throttle down to 39 %); 1.9 t fairing jettisoned when
0.5 rho v^3 falls to 1135 W/m^2. Equatorial, 2D: the four stage-1 guidance laws to burnout and
separation, free-control stage 2 to fairing jettison and to the 200 km perigee of a
200 x 400 km transfer orbit, a coast to its apogee and a circularization burn at 400 km.
Maximum payload. The same solve as ``launchtraj solve examples/tsto_2d_transfer/
tsto_2d_transfer.toml``.

    python examples/tsto_2d_transfer/tsto_2d_transfer.py               # into out/tsto_2d_transfer/
    python examples/tsto_2d_transfer/tsto_2d_transfer.py --out DIR     # results into DIR
    python examples/tsto_2d_transfer/tsto_2d_transfer.py --write-docs  # also copy histories.png
                                                    # to docs/results/tsto_2d_transfer.png

summary.json, report.txt and histories.png go into the output directory only; the tracked
figure is written only with --write-docs.
"""

from __future__ import annotations

import argparse
import math
import shutil
from pathlib import Path

import numpy as np

from launchtraj.mission.files import load
from launchtraj.trajectory import report
from launchtraj.trajectory.solve import solve_file

MISSION_FILE = Path(__file__).with_name("tsto_2d_transfer.toml")
RESULTS = Path(__file__).parents[2] / "docs" / "results"  # tracked: only with --write-docs
DOCS_PLOT = "tsto_2d_transfer.png"
DEFAULT_OUT = Path("out") / "tsto_2d_transfer"  # relative to the working directory
G0 = 9.80665


def _solve() -> tuple[dict, object]:
    """Solve the mission file with its own solver settings."""
    mf = load(MISSION_FILE)
    return solve_file(mf), mf.mission


def planar_orbit_of_state(radius: float, speed: float, fpa: float, planet) -> dict:
    """Perigee/apogee altitude [m] of a 2D equatorial state (relative speed ``speed``,
    flight-path angle ``fpa`` relative to the rotating planet) by vis-viva: inertial horizontal
    speed v cos(fpa) + w r, radial v sin(fpa)."""
    vh = speed * math.cos(fpa) + planet.rotation_rate * radius
    vr = speed * math.sin(fpa)
    v2 = vh * vh + vr * vr
    a = 1.0 / (2.0 / radius - v2 / planet.mu)
    h = radius * vh
    e = math.sqrt(max(0.0, 1.0 - h * h / (planet.mu * a)))
    return {"perigee_altitude": a * (1.0 - e) - planet.radius,
            "apogee_altitude": a * (1.0 + e) - planet.radius,
            "eccentricity": e, "semi_major_axis": a}


def _last(res: dict, phase: str, name: str) -> float:
    return float(np.ravel(res["prob"].get_val(f"traj.{phase}.timeseries.{name}"))[-1])


def main(out=None) -> dict:
    """Solve, write summary.json/report.txt/histories.png into ``out``; return the figures.

    The returned dict is ``report.write``'s summary plus ``separation`` (end of the gravity
    turn), ``fairing`` (end of upper_to_fairing, with the heat flux there), ``transfer`` (the
    state and the vis-viva orbit at the end of upper_to_transfer), ``coast``,
    ``circularization`` (duration and propellant) and ``out_dir``.
    """
    out_dir = Path(out) if out is not None else DEFAULT_OUT
    report.clear_outputs(out_dir)  # no previous run's files left beside this one's
    res, mission = _solve()
    s = report.write(res, mission, out_dir)
    planet = mission.planet
    ph = res["phases"]
    R = planet.radius

    def at_end(name):
        p = ph[name]
        return {"time_s": p["t_end"], "altitude_m": p["radius_end"] - R,
                "speed_m_s": p["speed_end"],
                "flight_path_angle_deg": math.degrees(p["flight_path_angle_end"]),
                "mass_kg": p["mass_end"]}

    s["separation"] = at_end("gravity_turn")
    s["fairing"] = at_end("upper_to_fairing")
    s["fairing"]["heat_flux_w_m2"] = _last(res, "upper_to_fairing", "free_molecular_heat_flux")
    tr = ph["upper_to_transfer"]
    s["transfer"] = at_end("upper_to_transfer")
    s["transfer"]["orbit"] = planar_orbit_of_state(
        tr["radius_end"], tr["speed_end"], tr["flight_path_angle_end"], planet)
    co = ph["coast"]
    s["coast"] = {"duration_s": co["t_end"] - co["t_start"], **at_end("coast")}
    ci = ph["circularization"]
    s["circularization"] = {"duration_s": ci["t_end"] - ci["t_start"],
                            "propellant_kg": ci["mass_start"] - ci["mass_end"]}
    s["out_dir"] = str(out_dir)
    return s


def print_table(s: dict) -> None:
    def where(d):
        return (f"t {d['time_s']:.2f} s, h {d['altitude_m'] / 1e3:.2f} km, "
                f"v {d['speed_m_s']:.1f} m/s, gamma {d['flight_path_angle_deg']:.2f} deg")

    tr, orb = s["transfer"], s["orbit"]
    rows = [
        ("converged", f"{s['converged']} ({s['iterations']} IPOPT iterations, "
                      f"{s['wall_time_s']:.2f} s)"),
        ("payload", f"{s['payload_mass_kg']:.1f} kg"),
        ("gross lift-off mass", f"{s['gross_liftoff_mass_kg']:.1f} kg"),
        *[(f"propellant {k}", f"load {p['load']:.1f} kg, burned {p['used']:.1f} kg, "
                              f"margin {p['margin']:.1f} kg")
          for k, p in s["propellant_kg"].items()],
        ("separation", where(s["separation"])),
        ("fairing jettison", where(s["fairing"])
         + f", 0.5 rho v^3 {s['fairing']['heat_flux_w_m2']:.3f} W/m^2"),
        ("transfer insertion", where(tr)),
        ("transfer orbit", f"{tr['orbit']['perigee_altitude'] / 1e3:.3f} x "
                           f"{tr['orbit']['apogee_altitude'] / 1e3:.3f} km"),
        ("coast", f"{s['coast']['duration_s']:.2f} s, to {where(s['coast'])}"),
        ("circularization", f"{s['circularization']['duration_s']:.2f} s, "
                            f"{s['circularization']['propellant_kg']:.1f} kg"),
        ("final orbit", f"{orb['perigee_altitude'] / 1e3:.3f} x "
                        f"{orb['apogee_altitude'] / 1e3:.3f} km"),
        ("max dynamic pressure", f"{s['max_dynamic_pressure_pa'] / 1e3:.1f} kPa"),
        ("max axial acceleration", f"{s['max_axial_acceleration_g']:.2f} g"),
        ("re-integration mismatch", "-" if s["verification_max_rel_error"] is None
         else f"{s['verification_max_rel_error']:.1e} (worst)"),
    ]
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")
    print(f"wrote {s['out_dir']}")


def cli() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None,
                    help=f"directory for summary.json, report.txt, histories.png "
                         f"(default: {DEFAULT_OUT}/)")
    ap.add_argument("--write-docs", action="store_true",
                    help=f"also copy histories.png to docs/results/{DOCS_PLOT}")
    args = ap.parse_args()
    s = main(out=args.out)
    print_table(s)
    if args.write_docs:
        RESULTS.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(Path(s["out_dir"]) / report.PLOT_NAME, RESULTS / DOCS_PLOT)
        print(f"copied {report.PLOT_NAME} to {RESULTS / DOCS_PLOT}")
    return 0 if s["converged"] else 1


if __name__ == "__main__":
    raise SystemExit(cli())
