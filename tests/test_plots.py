"""State-history plots (launchtraj.plots) on synthetic histories: panels, phase boundaries,
events, the downrange panel, held values of collocation_history, constant y-ranges."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from launchtraj import plots
from launchtraj.constants import EARTH, G0

R = EARTH.radius


def _two_phase_history(**extra):
    """Stage 1 for 0-100 s, stage 2 for 100-300 s (the boundary time appears twice)."""
    t = np.concatenate([np.linspace(0.0, 100.0, 21), np.linspace(100.0, 300.0, 41)])
    x = t / 300.0
    mass = np.where(np.arange(t.size) < 21, 400e3 - 3000.0 * t, 80e3 - 200.0 * (t - 100.0))
    hist = {
        "time": t, "altitude": 200e3 * x**2, "speed": 7000.0 * x,
        "flight_path_angle": np.radians(90.0 * (1.0 - x)), "pitch": np.radians(90.0 * (1 - x)),
        "mass": mass, "thrust": np.where(t < 100.0, 5e6, 1e6), "drag": 1e4 * np.sin(np.pi * x),
        "throttle": np.ones_like(t), "longitude": 0.05 * x**2, "planet_radius": R,
        "phase_ends": [100.0, 300.0],
        "events": [("separation 1", 100.0), ("fairing", 190.0)],
    }
    hist.update(extra)
    return hist


def _axes(fig):
    return {ax.get_gid(): ax for ax in fig.axes}


@pytest.fixture
def figure():
    fig = plots.make_figure({"synthetic": _two_phase_history()}, "two stages")
    yield fig
    plt.close(fig)


def test_plot_histories_writes_a_png(tmp_path):
    path = plots.plot_histories({"synthetic": _two_phase_history()}, tmp_path / "a" / "h.png",
                                "two stages")
    assert path == tmp_path / "a" / "h.png"
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_panels_present_and_absent_ones_skipped(figure):
    # no dynamic pressure and no angle of attack in the history: those panels are left out
    assert list(_axes(figure)) == ["altitude", "downrange", "speed", "flight_path_angle",
                                   "pitch", "mass", "thrust", "axial_acceleration",
                                   "throttle"]


def test_downrange_panel_is_altitude_against_planet_radius_times_longitude(figure):
    ax = _axes(figure)["downrange"]
    assert ax.get_xlabel() == "downrange [km]" and ax.get_ylabel() == "altitude [km]"
    (line,) = [ln for ln in ax.lines if ln.get_label() == "synthetic"]
    assert line.get_xdata()[-1] == pytest.approx(R * 0.05 / 1e3)
    assert line.get_ydata()[-1] == pytest.approx(200.0)
    # the phase boundary (100 s) marked on the path, where the history is at 100 s
    (marks,) = [ln for ln in ax.lines if ln.get_gid() == plots.PHASE_BOUNDARY_GID]
    assert marks.get_xdata()[0] == pytest.approx(R * 0.05 / 9.0 / 1e3)


def test_phase_boundaries_are_vertical_dotted_lines_on_every_time_panel(figure):
    for gid, ax in _axes(figure).items():
        if gid == "downrange":
            continue
        lines = [ln for ln in ax.lines if ln.get_gid() == plots.PHASE_BOUNDARY_GID]
        # one boundary between the two phases; the end of the flight is not a boundary
        assert len(lines) == 1, gid
        assert list(lines[0].get_xdata()) == [100.0, 100.0]
        assert lines[0].get_linestyle() == ":"


def test_events_are_labelled_markers(figure):
    axes = _axes(figure)
    for gid in ("altitude", "downrange"):
        labels = {t.get_text() for t in axes[gid].texts if t.get_gid() == plots.EVENT_GID}
        assert labels == {"separation 1", "fairing"}, gid
    markers = [ln for ln in axes["speed"].lines if ln.get_gid() == plots.EVENT_GID]
    assert sorted(float(ln.get_xdata()[0]) for ln in markers) == [100.0, 190.0]
    assert float(markers[1].get_ydata()[0]) == pytest.approx(7000.0 * 190.0 / 300.0)


def test_events_given_as_time_then_label():
    fig = plots.make_figure({"h": _two_phase_history(events=[(142.3, "separation 1")])})
    labels = [t.get_text() for t in _axes(fig)["altitude"].texts]
    plt.close(fig)
    assert labels == ["separation 1"]


def test_constant_throttle_axis_spans_0_to_105_percent(figure):
    assert _axes(figure)["throttle"].get_ylim() == pytest.approx((0.0, 1.05))
    # a varying quantity keeps matplotlib's range
    assert _axes(figure)["speed"].get_ylim()[0] < 0.0


def test_axial_acceleration_from_thrust_drag_and_mass_in_g(figure):
    h = _two_phase_history()
    (line,) = [ln for ln in _axes(figure)["axial_acceleration"].lines
               if ln.get_label() == "synthetic"]
    np.testing.assert_allclose(line.get_ydata(), (h["thrust"] - h["drag"]) / h["mass"] / G0)


def test_no_axial_acceleration_without_drag():
    h = _two_phase_history()
    del h["drag"]
    fig = plots.make_figure({"h": h})
    assert "axial_acceleration" not in _axes(fig)
    plt.close(fig)


class _Problem:
    """Stands for a solved Dymos problem: get_val of the timeseries a phase has."""

    def __init__(self, phases):
        self.values = {f"traj.{p}.timeseries.{k}": np.asarray(v, dtype=float)[:, None]
                       for p, series in phases.items() for k, v in series.items()}

    def get_val(self, name):
        return self.values[name]  # KeyError for what a phase lacks, like OpenMDAO


def test_collocation_history_reads_what_each_phase_has_and_holds_the_rest():
    rise = {"time": [0.0, 5.0, 10.0], "radius": R + np.array([0.0, 50.0, 200.0]),
            "speed": [0.0, 20.0, 40.0], "mass": [5e5, 4.9e5, 4.8e5], "thrust": [6e6] * 3}
    turn = {"time": [10.0, 60.0, 120.0], "altitude": [200.0, 2e4, 8e4],
            "longitude": [1e-4, 2e-3, 1e-2], "speed": [40.0, 800.0, 3000.0],
            "flight_path_angle": np.radians([89.0, 60.0, 30.0]),
            "pitch": np.radians([89.5, 61.0, 30.0]), "mass": [4.8e5, 3e5, 1e5],
            "thrust": [6e6, 6.5e6, 7e6], "throttle": [1.0, 0.8, 0.6],
            "axial_acceleration": [3.0, 20.0, 60.0]}
    h = plots.collocation_history(_Problem({"rise": rise, "turn": turn}), ["rise", "turn"],
                                  planet_radius=R)
    assert h["phase_ends"] == [10.0, 120.0]
    np.testing.assert_allclose(h["time"], rise["time"] + turn["time"])
    np.testing.assert_allclose(h["altitude"], [0.0, 50.0, 200.0, 200.0, 2e4, 8e4], atol=1e-6)
    # vertical rise: 90 deg, zero angle of attack, longitude held at the next phase's start
    np.testing.assert_allclose(np.degrees(h["flight_path_angle"][:3]), 90.0)
    np.testing.assert_allclose(np.degrees(h["pitch"][:3]), 90.0)
    np.testing.assert_allclose(h["angle_of_attack"], [0, 0, 0, *np.radians([0.5, 1.0, 0.0])],
                               atol=1e-12)
    np.testing.assert_allclose(h["longitude"][:3], 1e-4)
    np.testing.assert_allclose(h["downrange"], R * h["longitude"])
    np.testing.assert_allclose(h["throttle"], [1.0, 1.0, 1.0, 1.0, 0.8, 0.6])
    # a quantity one phase lacks and none can hold: NaN there; none has it: absent
    assert np.all(np.isnan(h["axial_acceleration"][:3]))
    assert "dynamic_pressure" not in h and "drag" not in h
    fig = plots.make_figure({"collocation": h})
    axes = _axes(fig)
    assert "dynamic_pressure" not in axes and "axial_acceleration" in axes
    assert len([ln for ln in axes["mass"].lines if ln.get_gid() == plots.PHASE_BOUNDARY_GID]) == 1
    plt.close(fig)


def test_collocation_history_without_longitude_anywhere_has_no_downrange():
    rise = {"time": [0.0, 10.0], "altitude": [0.0, 200.0], "speed": [0.0, 40.0],
            "mass": [5e5, 4.8e5]}
    h = plots.collocation_history(_Problem({"rise": rise}), ["rise"])
    assert "longitude" not in h and "downrange" not in h and "flight_path_angle" not in h
    np.testing.assert_allclose(h["throttle"], 1.0)
    fig = plots.make_figure({"rise": h})
    assert "downrange" not in _axes(fig)
    plt.close(fig)


def _three_d_problem():
    """A 3D flight: a vertical rise (radius, speed, mass only), a pitch-over whose heading is
    a parameter, then a turn with every state; the track crosses 180 deg east."""
    lon0, lat0 = np.radians(179.9), np.radians(28.5)
    rise = {"time": [0.0, 5.0, 10.0], "radius": R + np.array([0.0, 50.0, 200.0]),
            "speed": [0.0, 20.0, 40.0], "mass": [5e5, 4.9e5, 4.8e5]}
    pitch_over = {"time": [10.0, 15.0, 20.0], "radius": R + np.array([200.0, 400.0, 700.0]),
                  "longitude": lon0 + np.array([0.0, 1e-6, 4e-6]),
                  "latitude": lat0 + np.array([0.0, 1e-6, 3e-6]),
                  "heading": np.radians([45.0] * 3), "speed": [40.0, 60.0, 90.0],
                  "flight_path_angle": np.radians([90.0, 89.5, 89.0]), "mass": [4.8e5] * 3}
    lon = np.array([lon0 + 4e-6, lon0 + 1e-3, np.radians(180.3) - 2.0 * np.pi])  # wraps
    turn = {"time": [20.0, 80.0, 150.0], "radius": R + np.array([700.0, 3e4, 9e4]),
            "longitude": lon, "latitude": lat0 + np.array([3e-6, 8e-4, 5e-3]),
            "heading": np.radians([45.0, 46.0, 48.0]), "speed": [90.0, 900.0, 3000.0],
            "flight_path_angle": np.radians([89.0, 50.0, 20.0]), "mass": [4.8e5, 3e5, 1e5]}
    phases = {"rise": rise, "pitch_over": pitch_over, "turn": turn}
    return _Problem(phases), list(phases)


def _law_of_cosines_range(lon, lat):
    """Great-circle angle from the first point, by the spherical law of cosines."""
    c = (np.sin(lat[0]) * np.sin(lat) + np.cos(lat[0]) * np.cos(lat) * np.cos(lon - lon[0]))
    return np.arccos(np.clip(c, -1.0, 1.0))


def test_3d_collocation_history_fills_the_rise_with_the_next_phase_start():
    prob, names = _three_d_problem()
    h = plots.collocation_history(prob, names, planet_radius=R)
    po = prob.values
    for name in ("longitude", "latitude", "heading"):
        first = float(po[f"traj.pitch_over.timeseries.{name}"][0, 0])
        assert h[name].shape == h["time"].shape
        np.testing.assert_array_equal(h[name][:3], first)  # the rise: held at the pad
        np.testing.assert_array_equal(h[name][3:6], po[f"traj.pitch_over.timeseries.{name}"][:, 0])
    # the downrange is great-circle, not radius * longitude
    assert h["downrange"][:4] == pytest.approx([0.0] * 4, abs=1e-9)
    assert np.all(np.diff(h["downrange"]) >= 0.0) and h["downrange"][-1] > 0.0


def _along_track(lon, lat):
    """Sum of the law-of-cosines great-circle angles between consecutive points."""
    steps = [_law_of_cosines_range(lon[k:k + 2], lat[k:k + 2])[1] for k in range(lon.size - 1)]
    return np.concatenate([[0.0], np.cumsum(steps)])


def test_3d_downrange_is_the_ground_distance_flown():
    """Downrange of a 3D history: the great-circle arcs between consecutive points, summed
    (law of cosines here, haversine in plots.ground_range); on a great circle from the start
    it equals the distance from the start."""
    prob, names = _three_d_problem()
    h = plots.collocation_history(prob, names, planet_radius=R)
    k = slice(6, None)  # arcs long enough for the law of cosines to be well conditioned
    lon, lat = h["longitude"], h["latitude"]
    expected = R * _along_track(lon, lat)
    np.testing.assert_allclose(np.diff(h["downrange"][k]), np.diff(expected[k]), rtol=1e-6)
    # the same from make_figure's own derivation (a history without ``downrange``)
    lon, lat = np.radians([10.0, 20.0, 40.0]), np.radians([5.0, 30.0, -10.0])
    hist = {"time": np.array([0.0, 1.0, 2.0]), "altitude": np.array([0.0, 1e5, 2e5]),
            "longitude": lon, "latitude": lat}
    fig = plots.make_figure({"h": hist})
    (line,) = [ln for ln in _axes(fig)["downrange"].lines if ln.get_label() == "h"]
    np.testing.assert_allclose(line.get_xdata(), R * _along_track(lon, lat) / 1e3,
                               rtol=1e-9, atol=1e-12)
    plt.close(fig)
    # along the equator (a great circle) it is the distance from the start, R * longitude
    eq = np.radians([0.0, 30.0, 60.0, 90.0])
    np.testing.assert_allclose(plots.ground_range(eq, 0.0 * eq), eq, rtol=1e-12)


def test_3d_history_has_heading_and_ground_track_panels():
    prob, names = _three_d_problem()
    h = plots.collocation_history(prob, names, planet_radius=R)
    h["events"] = [("pitch-over", 15.0)]
    fig = plots.make_figure({"collocation": h})
    axes = _axes(fig)
    assert list(axes) == ["altitude", "downrange", "ground_track", "speed", "flight_path_angle",
                          "heading", "mass", "throttle"]
    (line,) = [ln for ln in axes["heading"].lines if ln.get_label() == "collocation"]
    assert axes["heading"].get_ylabel() == "heading [deg]"
    np.testing.assert_allclose(line.get_xdata(), h["time"])
    np.testing.assert_allclose(line.get_ydata(), np.degrees(h["heading"]))
    ax = axes["ground_track"]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("east longitude [deg]", "latitude [deg]")
    (track,) = [ln for ln in ax.lines if ln.get_label() == "collocation"]
    np.testing.assert_allclose(track.get_ydata(), np.degrees(h["latitude"]))
    # east longitude unwrapped: the last point, past 180 deg, reads 180.3, not -179.7
    np.testing.assert_allclose(track.get_xdata(), np.degrees(np.unwrap(h["longitude"])))
    assert track.get_xdata()[-1] == pytest.approx(180.3)
    (start,) = [ln for ln in ax.lines if ln.get_gid() == plots.START_GID]
    assert (start.get_xdata()[0], start.get_ydata()[0]) == pytest.approx((179.9, 28.5))
    (marks,) = [ln for ln in ax.lines if ln.get_gid() == plots.PHASE_BOUNDARY_GID]
    assert marks.get_ydata() == pytest.approx(np.degrees(h["latitude"][[2, 5]]))
    assert {t.get_text() for t in ax.texts if t.get_gid() == plots.EVENT_GID} == {"pitch-over"}
    plt.close(fig)


def test_2d_history_has_no_heading_nor_ground_track():
    fig = plots.make_figure({"2d": _two_phase_history()})
    assert "heading" not in _axes(fig) and plots.GROUND_TRACK_PANEL not in _axes(fig)
    plt.close(fig)
    rise = {"time": [0.0, 10.0], "radius": R + np.array([0.0, 200.0]), "speed": [0.0, 40.0],
            "mass": [5e5, 4.8e5]}
    turn = {"time": [10.0, 60.0], "radius": R + np.array([200.0, 2e4]),
            "longitude": [1e-4, 2e-3], "speed": [40.0, 800.0],
            "flight_path_angle": np.radians([89.0, 60.0]), "mass": [4.8e5, 3e5]}
    h = plots.collocation_history(_Problem({"rise": rise, "turn": turn}), ["rise", "turn"],
                                  planet_radius=R)
    assert "latitude" not in h and "heading" not in h
    np.testing.assert_array_equal(h["downrange"], R * h["longitude"])
    fig = plots.make_figure({"2d": h})
    assert list(_axes(fig)) == ["altitude", "downrange", "speed", "flight_path_angle", "mass",
                                "throttle"]
    plt.close(fig)
