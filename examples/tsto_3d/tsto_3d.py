"""The Falcon 9-like two-stage vehicle of tsto_3d.toml (next to this script) from Cape
Canaveral (28.5 deg N) into a 400 km circular orbit at 51.6 deg, solved from Python.

The vehicle of examples/tsto_2d_transfer (approximate public figures, cited there) over the
rotating Earth: vertical lift-off, pitch-over and decay holding the launch azimuth (a design
variable), gravity turn to first-stage burnout and separation, free-control upper stage to the
fairing jettison (0.5 rho v^3 = 1135 W/m^2) and to the orbit, the inclination constrained at
insertion. Maximum payload. The same solve as ``launchtraj solve examples/tsto_3d/tsto_3d.toml``.

    python examples/tsto_3d/tsto_3d.py               # results into out/tsto_3d/
    python examples/tsto_3d/tsto_3d.py --out DIR     # results into DIR
    python examples/tsto_3d/tsto_3d.py --write-docs  # also copy histories.png to
                                                     # docs/results/tsto_3d.png

summary.json, report.txt and histories.png go into the output directory only; the tracked
figure is written only with --write-docs.
"""

from __future__ import annotations

import math
import shutil
import sys
from pathlib import Path

from launchtraj.mission.files import load
from launchtraj.trajectory import report
from launchtraj.trajectory.solve import solve_file

MISSION_FILE = Path(__file__).with_name("tsto_3d.toml")
RESULTS = Path(__file__).parents[2] / "docs" / "results"  # tracked: only with --write-docs
DEFAULT_OUT = Path("out") / "tsto_3d"  # relative to the working directory


def phase_ends(res: dict, mission) -> dict:
    """Per phase: end time [s], altitude [km], speed [m/s], flight-path angle, latitude,
    longitude and heading [deg] (the vertical rise and the azimuth-holding phases carry what
    they have), mass [kg]."""
    out = {}
    for name, p in res["phases"].items():
        row = {"t_end_s": p["t_end"], "altitude_km": (p["radius_end"] - mission.planet.radius)
               / 1e3, "speed_m_s": p["speed_end"], "mass_kg": p["mass_end"]}
        for k in ("flight_path_angle", "latitude", "longitude", "heading"):
            if f"{k}_end" in p:
                row[f"{k}_deg"] = math.degrees(p[f"{k}_end"])
        out[name] = row
    return out


def main(out=None, mission_file: Path = MISSION_FILE, default_out: Path = DEFAULT_OUT) -> dict:
    """Solve, write summary.json/report.txt/histories.png into ``out``; return the summary
    (``report.write``'s, with the optimized ``launch_azimuth_deg``) plus ``phase_ends`` and
    ``out_dir``."""
    out_dir = Path(out) if out is not None else default_out
    mf = load(mission_file)
    report.clear_outputs(out_dir)  # no previous run's files left beside this one's
    res = solve_file(mf)
    s = report.write(res, mf.mission, out_dir)
    s["phase_ends"] = phase_ends(res, mf.mission)
    s["out_dir"] = str(out_dir)
    return s


def _or_dash(value, spec: str) -> str:
    """``value`` formatted, or '-' when the model does not compute it (None)."""
    return "-" if value is None else format(value, spec)


def print_table(s: dict) -> None:
    orb = s["orbit"]
    print(f"converged {s['converged']} ({s['iterations']} IPOPT iterations, "
          f"{s['wall_time_s']:.2f} s); payload {s['payload_mass_kg']:.1f} kg, GLOW "
          f"{s['gross_liftoff_mass_kg']:.1f} kg; launch azimuth {s['launch_azimuth_deg']:.3f} "
          "deg")
    print(f"orbit {orb['perigee_altitude'] / 1e3:.3f} x {orb['apogee_altitude'] / 1e3:.3f} km, "
          f"inclination {orb['inclination_deg']:.4f} deg, RAAN {orb['raan_deg']:.3f} deg; "
          f"max q {s['max_dynamic_pressure_pa'] / 1e3:.1f} kPa, max axial "
          f"{_or_dash(s['max_axial_acceleration_g'], '.2f')} g; re-integration "
          f"{s['verification_max_rel_error']}")
    for name, row in s["phase_ends"].items():
        print(f"  {name:<18} " + ", ".join(f"{k} {v:.3f}" for k, v in row.items()))
    print(f"wrote {s['out_dir']}")


def cli(argv=None, mission_file: Path = MISSION_FILE, default_out: Path = DEFAULT_OUT,
        plot_name: str = "tsto_3d.png") -> int:
    import argparse

    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--out", type=Path, default=None,
                    help=f"directory for summary.json, report.txt, histories.png "
                         f"(default: {default_out}/)")
    ap.add_argument("--write-docs", action="store_true",
                    help=f"also copy histories.png to docs/results/{plot_name}")
    args = ap.parse_args(argv)
    s = main(args.out, mission_file, default_out)
    print_table(s)
    if args.write_docs:
        RESULTS.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(Path(s["out_dir"]) / report.PLOT_NAME, RESULTS / plot_name)
        print(f"copied {report.PLOT_NAME} to {RESULTS / plot_name}")
    return 0 if s["converged"] else 1


if __name__ == "__main__":
    sys.exit(cli())
