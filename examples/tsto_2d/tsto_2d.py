"""The two-stage seed vehicle of tsto_2d.toml (next to this script), solved from Python.

Stage 1: 25 t dry, the seed's engine (1990 kg/s, Isp 400 s, A_e 10 m^2); stage 2: 4 t dry,
250 kg/s, Isp 400 s, A_e 2 m^2; 10 t payload. The seed's five guidance laws (vertical rise,
linear pitch-over, exponential decay, gravity turn on stage 1, bilinear tangent on stage 2);
stage 1 burns out and separates at the end of the gravity turn; 200 km circular orbit; minimum
gross lift-off mass. The same solve as ``launchtraj solve examples/tsto_2d/tsto_2d.toml``.

    python examples/tsto_2d/tsto_2d.py                        # results into out/tsto_2d/
    python examples/tsto_2d/tsto_2d.py --out DIR              # results into DIR
    python examples/tsto_2d/tsto_2d.py --segments-factor 2    # twice the file's grid
    python examples/tsto_2d/tsto_2d.py --convergence          # also solve at 2x the grid and
                                                              # print the change in GLOW
    python examples/tsto_2d/tsto_2d.py --write-docs           # also copy histories.png to
                                                              # docs/results/tsto_2d.png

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

MISSION_FILE = Path(__file__).with_name("tsto_2d.toml")
RESULTS = Path(__file__).parents[2] / "docs" / "results"  # tracked: only with --write-docs
DEFAULT_OUT = Path("out") / "tsto_2d"  # relative to the working directory (ignored by git)
G0 = 9.80665


def _solve(segments_factor: float) -> tuple[dict, object]:
    """Solve the mission file with its own solver settings, the grid scaled by the factor."""
    mf = load(MISSION_FILE)
    return solve_file(mf, segments_factor), mf.mission


def _pitch_at_separation(res: dict) -> tuple[float, float] | None:
    """Pitch (deg) at the end of the gravity turn and at the start of the bilinear tangent."""
    try:
        before = np.ravel(res["prob"].get_val("traj.gravity_turn.timeseries.pitch"))[-1]
        after = np.ravel(res["prob"].get_val("traj.bilinear_tangent.timeseries.pitch"))[0]
    except KeyError:
        return None
    return math.degrees(float(before)), math.degrees(float(after))


def main(out=None, segments_factor: float = 1.0, convergence: bool = False) -> dict:
    """Solve, write summary.json/report.txt/histories.png into ``out``; return the figures.

    The returned dict is ``report.write``'s summary plus ``separation`` (time, altitude, speed,
    flight-path angle and pitch either side at the end of the gravity turn), ``out_dir`` and,
    with ``convergence``, ``grid_convergence`` (GLOW at the factor and twice it).
    """
    out_dir = Path(out) if out is not None else DEFAULT_OUT
    report.clear_outputs(out_dir)  # no previous run's files left beside this one's
    res, mission = _solve(segments_factor)
    s = report.write(res, mission, out_dir)
    gt = res["phases"]["gravity_turn"]
    s["separation"] = {
        "time_s": gt["t_end"], "altitude_m": gt["radius_end"] - mission.planet.radius,
        "speed_m_s": gt["speed_end"],
        "flight_path_angle_deg": math.degrees(gt["flight_path_angle_end"]),
        "pitch_deg": _pitch_at_separation(res)}
    s["out_dir"] = str(out_dir)
    if convergence:
        fine, _ = _solve(2.0 * segments_factor)
        a, b = res["gross_liftoff_mass"], fine["gross_liftoff_mass"]
        s["grid_convergence"] = {
            "factors": [segments_factor, 2.0 * segments_factor], "glow_kg": [a, b],
            "converged": [res["converged"], fine["converged"]],
            "relative_change": abs(b - a) / abs(b)}
    return s


def print_table(s: dict) -> None:
    sep = s["separation"]
    rows = [
        ("converged", f"{s['converged']} ({s['iterations']} IPOPT iterations, "
                      f"{s['wall_time_s']:.2f} s)"),
        ("gross lift-off mass", f"{s['gross_liftoff_mass_kg']:.1f} kg"),
        *[(f"propellant {k}", f"load {p['load']:.1f} kg, burned {p['used']:.1f} kg")
          for k, p in s["propellant_kg"].items()],
        ("separation", f"t {sep['time_s']:.2f} s, h {sep['altitude_m'] / 1e3:.2f} km, "
                       f"v {sep['speed_m_s']:.1f} m/s, gamma "
                       f"{sep['flight_path_angle_deg']:.2f} deg"),
    ]
    if sep["pitch_deg"] is not None:
        rows.append(("pitch at separation", "{:.2f} -> {:.2f} deg".format(*sep["pitch_deg"])))
    orb = s["orbit"]
    rows += [
        ("orbit", f"{orb['perigee_altitude'] / 1e3:.3f} x {orb['apogee_altitude'] / 1e3:.3f} km"),
        ("max dynamic pressure", f"{s['max_dynamic_pressure_pa'] / 1e3:.1f} kPa"),
        ("max axial acceleration", f"{s['max_axial_acceleration_g']:.2f} g"),
        ("re-integration mismatch", "-" if s["verification_max_rel_error"] is None
         else f"{s['verification_max_rel_error']:.1e} (worst)"),
        ("design variables at bounds", ", ".join(s["design_variables_at_bounds"]) or "none"),
    ]
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")
    gc = s.get("grid_convergence")
    if gc:
        print(f"grid convergence: GLOW {gc['glow_kg'][0]:.1f} kg (factor {gc['factors'][0]:g})"
              f", {gc['glow_kg'][1]:.1f} kg (factor {gc['factors'][1]:g}), relative change "
              f"{gc['relative_change']:.1e}")
    print(f"wrote {s['out_dir']}")


def cli() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None,
                    help=f"directory for summary.json, report.txt, histories.png "
                         f"(default: {DEFAULT_OUT}/)")
    ap.add_argument("--segments-factor", type=float, default=1.0, metavar="F",
                    help="scale the number of segments of every phase (default 1)")
    ap.add_argument("--convergence", action="store_true",
                    help="also solve at twice the segments and print the change in GLOW")
    ap.add_argument("--write-docs", action="store_true",
                    help="also copy histories.png to docs/results/tsto_2d.png")
    args = ap.parse_args()
    s = main(out=args.out, segments_factor=args.segments_factor, convergence=args.convergence)
    print_table(s)
    if args.write_docs:
        RESULTS.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(Path(s["out_dir"]) / report.PLOT_NAME, RESULTS / "tsto_2d.png")
        print(f"copied {report.PLOT_NAME} to {RESULTS / 'tsto_2d.png'}")
    return 0 if s["converged"] else 1


if __name__ == "__main__":
    raise SystemExit(cli())
