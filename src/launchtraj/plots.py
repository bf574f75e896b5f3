"""State-history plots of an ascent, like the seed's figures 15, 19 and 20, for any flight plan.

A *history* is a dict of 1D arrays keyed by ``time`` and quantity names (SI units, angles in
rad):

- the quantities of ``TIME_PANELS`` (``altitude``, ``speed``, ``flight_path_angle``,
  ``heading`` (3D, clockwise from north), ``pitch``, ``yaw_offset`` (3D free yaw: the thrust
  azimuth less the heading), ``angle_of_attack``, ``mass``, ``thrust``,
  ``axial_acceleration`` [m/s^2], ``dynamic_pressure``, ``throttle``), each optional;
- ``drag`` [N] (optional): without ``axial_acceleration``, the plot computes it as
  (thrust - drag) / mass;
- ``downrange`` [m], or ``longitude`` [rad] with ``planet_radius`` [m] (downrange = planet
  radius * longitude; with ``latitude`` [rad] too, planet radius * the great-circle angle from
  the first point, ``ground_range``): the altitude-against-downrange panel;
- ``longitude`` and ``latitude`` [rad] (3D): the ground-track panel, latitude against east
  longitude [deg] (unwrapped: a track across 180 deg stays continuous), after the downrange
  panel, its start marked;
- ``phase_ends`` (optional): list of phase end times [s]; the boundaries between phases are
  drawn as vertical dotted lines;
- ``events`` (optional): list of (label, time) or (time, label) pairs, for example
  ``[("separation 1", 142.3), ("fairing", 190.0)]``, drawn as labelled markers.

``collocation_history`` reads one from a solved Dymos problem (or its ``simulate()`` problem),
``shooting_history`` from a single-shooting propagation. ``make_figure`` overlays several
histories and returns the figure; ``plot_histories`` writes it to a PNG. A panel whose quantity
no history carries is left out.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: the library never opens a window
import matplotlib.pyplot as plt
import numpy as np

from launchtraj.constants import EARTH, G0
from launchtraj.physics import frames

DEG = 180.0 / np.pi

# name: (axis label, scale from SI to the plotted unit); plotted against time, in this order
TIME_PANELS = {
    "altitude": ("altitude [km]", 1e-3),
    "speed": ("relative speed [m/s]", 1.0),
    "flight_path_angle": ("flight-path angle [deg]", DEG),
    "heading": ("heading [deg]", DEG),
    "pitch": ("pitch [deg]", DEG),
    "yaw_offset": ("thrust azimuth - heading [deg]", DEG),
    "angle_of_attack": ("angle of attack [deg]", DEG),
    "mass": ("mass [t]", 1e-3),
    "thrust": ("thrust [kN]", 1e-3),
    "axial_acceleration": ("axial acceleration [g]", 1.0 / G0),
    "dynamic_pressure": ("dynamic pressure [kPa]", 1e-3),
    "throttle": ("throttle [-]", 1.0),
}
PANELS = TIME_PANELS  # the former name
DOWNRANGE_PANEL = "downrange"  # altitude [km] against downrange [km], after the altitude panel
GROUND_TRACK_PANEL = "ground_track"  # latitude [deg] against longitude [deg], after downrange

# Timeseries ``collocation_history`` reads from each phase when the phase has them.
TIMESERIES = ("altitude", "speed", "flight_path_angle", "pitch", "angle_of_attack", "mass",
              "thrust", "dynamic_pressure", "throttle", "longitude", "axial_acceleration",
              "drag", "latitude", "heading", "yaw_offset")

# Held by a phase without them (the vertical rise, at the launch site, on the launch azimuth):
# the value at the start of the next phase that has one.
_HELD_NEXT = ("longitude", "latitude", "heading")

# Values of quantities a phase does not carry: the vertical rise flies at 90 deg; phases
# without a throttle control burn at full throttle.
_HELD = {"flight_path_angle": 0.5 * np.pi, "pitch": 0.5 * np.pi, "throttle": 1.0}

PHASE_BOUNDARY_GID = "phase_boundary"
EVENT_GID = "event"
START_GID = "start"


def ground_range(longitude, latitude) -> np.ndarray:
    """Ground distance flown [rad of arc]: the great-circle angles between consecutive points
    (the haversine form, well conditioned at small angles), summed from the first point. The
    downrange of a 3D flight over a sphere (a half-orbit coast keeps growing past 180 deg of
    arc, where the distance from the start would turn back)."""
    longitude, latitude = np.asarray(longitude, dtype=float), np.asarray(latitude, dtype=float)
    h = np.sin(0.5 * np.diff(latitude)) ** 2 + np.cos(latitude[:-1]) * np.cos(
        latitude[1:]) * np.sin(0.5 * np.diff(longitude)) ** 2
    steps = 2.0 * np.arcsin(np.sqrt(np.clip(h, 0.0, 1.0)))
    return np.concatenate([[0.0], np.cumsum(steps)])


def collocation_history(prob, phases, prefix: str = "traj", planet_radius: float | None = None,
                        rotation_rate: float = 0.0):
    """Concatenate the timeseries of ``phases`` (names, in flight order) of a Dymos problem.

    Works on the optimization problem and on the problem ``traj.simulate()`` returns. Each
    phase contributes the ``TIMESERIES`` it has; where a phase lacks one, the value is held
    (flight-path angle and pitch 90 deg, as in a vertical rise; throttle 1; angle of attack
    pitch - flight-path angle; longitude, latitude and heading the value at the start of the
    next phase that has one, else at the end of the last one before, as the vertical rise sits
    at the launch site on the launch azimuth; altitude radius - ``planet_radius``), or NaN; a
    Cartesian phase's spherical states, pitch and yaw offset come from its position, velocity
    and thrust direction (``physics.frames.spherical_of_nodes``, ``thrust_angles``, with the
    planet's ``rotation_rate``). A
    quantity no phase has is absent. The history also carries ``phase_ends`` (the end time of
    every phase) and, with ``planet_radius``, ``planet_radius`` and ``downrange`` (great-circle
    when the history has a latitude).
    """
    times, read = [], []
    for phase in phases:
        base = f"{prefix}.{phase}.timeseries."
        times.append(np.ravel(prob.get_val(base + "time")))
        values = {}
        for name in (*TIMESERIES, "radius"):
            try:
                values[name] = np.ravel(prob.get_val(base + name))
            except KeyError:
                pass
        _cartesian_values(prob, base, times[-1], values, rotation_rate)
        read.append(values)

    # position and heading of a phase without them: held at the start of the next phase that
    # has them (else at the end of the last one before)
    for name in _HELD_NEXT:
        have = [k for k, r in enumerate(read) if name in r]
        for k, values in enumerate(read):
            if name not in values and have:
                after = [j for j in have if j > k]
                values["held_" + name] = (float(read[after[0]][name][0]) if after
                                          else float(read[have[-1]][name][-1]))

    out = {"time": np.concatenate(times), "phase_ends": [float(t[-1]) for t in times]}
    for name in TIMESERIES:
        # held values fill the phases that lack a quantity some other phase has; only the
        # throttle is held everywhere (no throttle control: full throttle)
        if name != "throttle" and not any(name in r for r in read):
            derivable = {"altitude": ("radius",), "angle_of_attack": ("pitch",)}.get(name)
            if derivable is None or not any(all(k in r for k in derivable) for r in read):
                continue
        column = np.concatenate([_phase_values(name, time, values, planet_radius)
                                 for time, values in zip(times, read, strict=True)])
        if not np.all(np.isnan(column)):
            out[name] = column
    if planet_radius is not None:
        out["planet_radius"] = float(planet_radius)
        if "longitude" in out:
            out["downrange"] = planet_radius * (
                ground_range(out["longitude"], out["latitude"]) if "latitude" in out
                else out["longitude"])
    return out


def _cartesian_values(prob, base, time, values, rotation_rate) -> None:
    """A Cartesian phase's spherical states and thrust angles, derived into ``values``."""
    try:
        pos, vel, u = (prob.get_val(base + n) for n in ("position", "velocity",
                                                         "thrust_direction"))
    except KeyError:
        return
    sph = frames.spherical_of_nodes(time, pos, vel, rotation_rate)
    for name in ("longitude", "latitude", "flight_path_angle", "heading"):
        values[name] = sph[name]
    values.update(frames.thrust_angles(pos, u, sph["heading"]))


def _phase_values(name, time, values, planet_radius):
    """One phase's values of ``name``: read, derived or held (NaN if none applies)."""
    if name in values:
        return values[name]
    if name == "altitude" and planet_radius is not None and "radius" in values:
        return values["radius"] - planet_radius
    if name == "angle_of_attack" and "pitch" in values and "flight_path_angle" in values:
        return values["pitch"] - values["flight_path_angle"]
    if name == "angle_of_attack" and "flight_path_angle" not in values:
        return np.zeros_like(time)  # vertical rise: pitch = flight-path angle = 90 deg
    if name == "yaw_offset":
        return np.zeros_like(time)  # no yaw control: the thrust in the velocity's plane
    if "held_" + name in values:
        return np.full_like(time, values["held_" + name])
    if name in _HELD and (name == "throttle" or "flight_path_angle" not in values):
        return np.full_like(time, _HELD[name])
    return np.full_like(time, np.nan)


def shooting_history(history, rhs, planet_radius: float):
    """History of a ``launchtraj.shooting`` propagation, with forces from its RHS object."""
    time, states = history.concatenated()
    radius, longitude, speed, fpa, mass = states
    pitch = history.pitch(time)
    forces = rhs.forces(radius, speed)
    return {
        "time": time, "altitude": radius - planet_radius, "speed": speed,
        "flight_path_angle": fpa, "pitch": pitch, "angle_of_attack": pitch - fpa,
        "mass": mass, "thrust": np.broadcast_to(forces["thrust"], time.shape),
        "drag": np.broadcast_to(forces["drag"], time.shape),
        "dynamic_pressure": forces["dynamic_pressure"], "throttle": np.ones_like(time),
        "longitude": longitude, "downrange": planet_radius * longitude,
        "planet_radius": float(planet_radius),
        "phase_ends": [p.t_end for p in history.phases],
    }


def _quantity(hist: dict, name: str, planet_radius: float):
    """SI values of ``name`` in ``hist``, derived where the plot layer can; None if absent."""
    if name in hist:
        return np.asarray(hist[name], dtype=float)
    if name == "axial_acceleration" and all(k in hist for k in ("thrust", "drag", "mass")):
        return ((np.asarray(hist["thrust"], dtype=float) - np.asarray(hist["drag"], dtype=float))
                / np.asarray(hist["mass"], dtype=float))
    if name == DOWNRANGE_PANEL and "longitude" in hist:
        lon = np.asarray(hist["longitude"], dtype=float)
        if "latitude" in hist:
            lon = ground_range(lon, hist["latitude"])
        return hist.get("planet_radius", planet_radius) * lon
    return None


def _unwrapped(angle) -> np.ndarray:
    """``angle`` [rad] with its 2 pi jumps removed (NaN entries left in place)."""
    out = np.array(angle, dtype=float)
    finite = np.isfinite(out)
    out[finite] = np.unwrap(out[finite])
    return out


def _ground_track(hist: dict):
    """(east longitude, latitude) [deg] of ``hist``, the longitude unwrapped; None in 2D."""
    if "longitude" not in hist or "latitude" not in hist:
        return None
    return (_unwrapped(hist["longitude"]) * DEG,
            np.asarray(hist["latitude"], dtype=float) * DEG)


def _events(hist: dict) -> list[tuple[str, float]]:
    """(label, time) pairs of ``hist['events']``, given in either order."""
    out = []
    for a, b in hist.get("events", ()):
        label, t = (a, b) if isinstance(a, str) else (b, a)
        out.append((str(label), float(t)))
    return out


def _boundaries(hist: dict) -> list[float]:
    """Phase boundaries: the phase end times strictly inside the history's time span."""
    time = np.asarray(hist["time"], dtype=float)
    t0, t1 = float(np.min(time)), float(np.max(time))
    eps = 1e-9 * max(1.0, abs(t1))
    return sorted({float(t) for t in hist.get("phase_ends", ()) if t0 + eps < t < t1 - eps})


def _constant_range(ax, ys: list[np.ndarray]) -> None:
    """A constant quantity gets a y-range from 0 to 5 % beyond its value (not +-4 %)."""
    vals = np.concatenate([y[np.isfinite(y)] for y in ys]) if ys else np.empty(0)
    if vals.size == 0:
        return
    lo, hi = float(vals.min()), float(vals.max())
    if hi - lo > 1e-9 * max(1.0, abs(lo), abs(hi)):
        return
    v = 0.5 * (lo + hi)
    if v > 0.0:
        ax.set_ylim(0.0, 1.05 * v)
    elif v < 0.0:
        ax.set_ylim(1.05 * v, 0.0)
    else:
        ax.set_ylim(-1.0, 1.0)


def make_figure(histories: dict[str, dict], title: str = "",
                planet_radius: float = EARTH.radius):
    """Figure of every history in ``histories`` (label -> history); see the module docstring.

    ``planet_radius`` [m] turns ``longitude`` into downrange for histories that carry neither
    ``downrange`` nor ``planet_radius``. Each axes' ``gid`` is its panel name (``TIME_PANELS``
    keys, ``DOWNRANGE_PANEL`` and ``GROUND_TRACK_PANEL``); phase-boundary lines and event
    markers have the gids ``PHASE_BOUNDARY_GID`` and ``EVENT_GID``, the start of a ground track
    ``START_GID``.
    """
    hists = list(histories.items())
    names = []
    for name in TIME_PANELS:
        if any(_quantity(h, name, planet_radius) is not None for _, h in hists):
            names.append(name)
        if name == "altitude" and any(
                "altitude" in h and _quantity(h, DOWNRANGE_PANEL, planet_radius) is not None
                for _, h in hists):
            names.append(DOWNRANGE_PANEL)
        if name == "altitude" and any(_ground_track(h) is not None for _, h in hists):
            names.append(GROUND_TRACK_PANEL)
    ncols = 4 if len(names) > 6 else 3
    nrows = max(1, -(-len(names) // ncols))
    fig, grid = plt.subplots(nrows, ncols, figsize=(4.0 * ncols, 3.3 * nrows + 0.6),
                             squeeze=False)
    for ax in grid.flat[len(names):]:
        ax.remove()
    styles = ["-", "--", "-.", ":"]
    colors = [f"C{k}" for k in range(10)]
    time_axes = []
    for ax, name in zip(grid.flat, names, strict=False):
        ax.set_gid(name)
        ax.grid(True, alpha=0.3)
        if name == DOWNRANGE_PANEL:
            _path_panel(ax, hists, styles, colors, _downrange_path(planet_radius),
                        "downrange [km]", "altitude [km]")
            continue
        if name == GROUND_TRACK_PANEL:
            _path_panel(ax, hists, styles, colors, _ground_track, "east longitude [deg]",
                        "latitude [deg]", mark_start=True)
            continue
        if time_axes:
            ax.sharex(time_axes[0])
        time_axes.append(ax)
        ylabel, scale = TIME_PANELS[name]
        ys = []
        for k, (label, hist) in enumerate(hists):
            values = _quantity(hist, name, planet_radius)
            if values is None:
                continue
            if name == "heading":
                values = _unwrapped(values)  # no 360 deg jump on a track through north
            t = np.asarray(hist["time"], dtype=float)
            y = values * scale
            ys.append(y)
            color = colors[k % len(colors)]
            ax.plot(t, y, styles[k % len(styles)], color=color, label=label, linewidth=1.4)
            for tb in _boundaries(hist):
                ax.axvline(tb, color=color, linestyle=":", linewidth=0.9, alpha=0.7,
                           gid=PHASE_BOUNDARY_GID)
            for ev_label, te in _events(hist):
                ax.plot([te], [np.interp(te, t, y)], "v", color=color, markersize=6,
                        gid=EVENT_GID)
                if name == "altitude":
                    ax.annotate(ev_label, (te, np.interp(te, t, y)), textcoords="offset points",
                                xytext=(4, 6), fontsize=7, color=color, gid=EVENT_GID)
        ax.set_ylabel(ylabel)
        ax.set_xlabel("time [s]")
        _constant_range(ax, ys)
    if names:
        grid.flat[0].legend(loc="best", fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def _downrange_path(planet_radius):
    """(downrange, altitude) [km] of a history, or None: the downrange panel's path."""
    def path(hist):
        x = _quantity(hist, DOWNRANGE_PANEL, planet_radius)
        if x is None or "altitude" not in hist:
            return None
        return x * 1e-3, np.asarray(hist["altitude"], dtype=float) * 1e-3
    return path


def _path_panel(ax, hists, styles, colors, path, xlabel, ylabel, mark_start=False):
    """``path(hist)`` = (x, y) of every history, phase boundaries and events marked on it
    (and with ``mark_start`` its first point)."""
    for k, (label, hist) in enumerate(hists):
        xy = path(hist)
        if xy is None:
            continue
        x, y = xy
        t = np.asarray(hist["time"], dtype=float)
        color = colors[k % len(colors)]
        ax.plot(x, y, styles[k % len(styles)], color=color, label=label, linewidth=1.4)
        if mark_start:
            ax.plot(x[:1], y[:1], "s", color=color, markersize=5, linestyle="none",
                    gid=START_GID)
        tb = np.array(_boundaries(hist))
        if tb.size:
            ax.plot(np.interp(tb, t, x), np.interp(tb, t, y), "o", markerfacecolor="none",
                    color=color, markersize=5, linestyle="none", gid=PHASE_BOUNDARY_GID)
        for ev_label, te in _events(hist):
            xe, ye = np.interp(te, t, x), np.interp(te, t, y)
            ax.plot([xe], [ye], "v", color=color, markersize=6, gid=EVENT_GID)
            ax.annotate(ev_label, (xe, ye), textcoords="offset points", xytext=(4, 6),
                        fontsize=7, color=color, gid=EVENT_GID)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)


def plot_histories(histories: dict[str, dict], path, title: str = "",
                   planet_radius: float = EARTH.radius) -> Path:
    """Write ``make_figure(histories, title, planet_radius)`` to the PNG ``path``."""
    fig = make_figure(histories, title, planet_radius)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
