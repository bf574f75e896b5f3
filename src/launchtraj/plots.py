"""State-history plots of an ascent, like the seed's figures 15, 19 and 20.

A *history* is a dict of 1D arrays keyed by ``time`` and the names of ``PANELS`` (SI units);
``collocation_history`` reads one from a solved Dymos problem (or its ``simulate()`` problem),
``shooting_history`` from a single-shooting propagation. ``plot_histories`` overlays several.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: the library never opens a window
import matplotlib.pyplot as plt
import numpy as np

# name: (axis label, scale from SI to the plotted unit)
PANELS = {
    "altitude": ("altitude [km]", 1e-3),
    "speed": ("relative speed [m/s]", 1.0),
    "flight_path_angle": ("flight-path angle [deg]", 180.0 / np.pi),
    "pitch": ("pitch [deg]", 180.0 / np.pi),
    "angle_of_attack": ("angle of attack [deg]", 180.0 / np.pi),
    "mass": ("mass [t]", 1e-3),
    "thrust": ("thrust [kN]", 1e-3),
    "dynamic_pressure": ("dynamic pressure [kPa]", 1e-3),
    "throttle": ("throttle [-]", 1.0),
}

# Values of quantities a phase does not carry: the vertical rise flies at 90 deg with zero
# angle of attack; phases without a throttle control burn at full throttle.
_HELD = {"flight_path_angle": 0.5 * np.pi, "pitch": 0.5 * np.pi, "angle_of_attack": 0.0,
         "throttle": 1.0}


def collocation_history(prob, phases, prefix: str = "traj", planet_radius: float | None = None):
    """Concatenate the timeseries of ``phases`` (names, in flight order) of a Dymos problem.

    Works on the optimization problem and on the problem ``traj.simulate()`` returns.
    """
    parts: dict[str, list] = {k: [] for k in ("time", *PANELS)}
    for phase in phases:
        base = f"{prefix}.{phase}.timeseries."
        time = np.ravel(prob.get_val(base + "time"))
        parts["time"].append(time)
        for name in PANELS:
            try:
                values = np.ravel(prob.get_val(base + name))
            except KeyError:
                if name == "altitude" and planet_radius is not None:
                    values = np.ravel(prob.get_val(base + "radius")) - planet_radius
                elif name == "angle_of_attack":  # a pitch control: alpha = pitch - gamma
                    values = parts["pitch"][-1] - parts["flight_path_angle"][-1]
                elif name in _HELD:
                    values = np.full_like(time, _HELD[name])
                else:
                    values = np.full_like(time, np.nan)
            parts[name].append(values)
    return {k: np.concatenate(v) for k, v in parts.items()}


def shooting_history(history, rhs, planet_radius: float):
    """History of a ``launchtraj.shooting`` propagation, with forces from its RHS object."""
    time, states = history.concatenated()
    radius, _, speed, fpa, mass = states
    pitch = history.pitch(time)
    forces = rhs.forces(radius, speed)
    return {
        "time": time, "altitude": radius - planet_radius, "speed": speed,
        "flight_path_angle": fpa, "pitch": pitch, "angle_of_attack": pitch - fpa,
        "mass": mass, "thrust": np.broadcast_to(forces["thrust"], time.shape),
        "dynamic_pressure": forces["dynamic_pressure"], "throttle": np.ones_like(time),
    }


def plot_histories(histories: dict[str, dict], path, title: str = "") -> Path:
    """Write a 3 x 3 panel PNG of every history in ``histories`` (label -> history)."""
    fig, axes = plt.subplots(3, 3, figsize=(13, 10), sharex=True)
    styles = ["-", "--", ":", "-."]
    for k, (label, hist) in enumerate(histories.items()):
        for ax, (name, (ylabel, scale)) in zip(axes.flat, PANELS.items(), strict=True):
            ax.plot(hist["time"], np.asarray(hist[name]) * scale, styles[k % len(styles)],
                    label=label, linewidth=1.4)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes.flat[0].legend(loc="best", fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
