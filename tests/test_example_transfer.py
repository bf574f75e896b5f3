"""examples/tsto_2d_transfer/tsto_2d_transfer.py: the Falcon 9-like vehicle into a 200 x 400 km
transfer orbit, fairing jettison at 1135 W/m^2, coast to apogee, circularization at 400 km.

One solve (module fixture, about 30 s on 2 shared cores). The CLI run of the same toml is not
repeated here: it would double the cost (see docs/results/tsto_2d_transfer.md).
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).parents[1] / "examples" / "tsto_2d_transfer" / "tsto_2d_transfer.py"
G0 = 9.80665


def _import_script():
    spec = importlib.util.spec_from_file_location("tsto_2d_transfer_example", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def solved():
    mod = _import_script()
    res, mission = mod._solve()
    return mod, res, mission


def _series(res, phase, name):
    return np.ravel(res["prob"].get_val(f"traj.{phase}.timeseries.{name}"))


def _vis_viva(r, v, fpa, planet):
    """Perigee/apogee altitude of a 2D state, computed here independently of the library."""
    vh = v * math.cos(fpa) + planet.rotation_rate * r
    vr = v * math.sin(fpa)
    energy = 0.5 * (vh**2 + vr**2) - planet.mu / r
    a = -planet.mu / (2.0 * energy)
    h = r * vh
    e = math.sqrt(1.0 + 2.0 * energy * h**2 / planet.mu**2)
    return a * (1.0 - e) - planet.radius, a * (1.0 + e) - planet.radius


def test_converged(solved):
    _, res, _ = solved
    assert res["converged"], (res["ipopt_status"], res["ipopt_message"])


def test_drops_equal_their_inputs(solved):
    _, res, mission = solved
    stages = {s.name: s for s in mission.vehicle.stages}
    drops = res["drops"]
    assert len(drops) == 2
    for d in drops:
        expected = 0.0
        for name in d["stages"]:
            p = res["propellant"][name]
            expected += stages[name].dry_mass_kg + p["load"] - p["used"]
        if d["fairing"]:
            assert mission.vehicle.fairing.mass_kg == 1900.0
            expected += 1900.0
        assert d["mass_step"] == pytest.approx(expected, rel=1e-6), d
        assert d["dropped_mass"] == pytest.approx(expected, rel=1e-6), d
    fairing = [d for d in drops if d["fairing"]]
    assert len(fairing) == 1 and not fairing[0]["stages"]
    assert fairing[0]["mass_step"] == pytest.approx(1900.0, rel=1e-6)
    assert fairing[0]["after"] == "upper_to_fairing"


def test_fairing_jettison_at_heat_flux(solved):
    _, res, _ = solved
    q = _series(res, "upper_to_fairing", "free_molecular_heat_flux")
    assert q[-1] == pytest.approx(1135.0, rel=1e-6)
    assert np.all(q[:-1] > 1135.0), q


def test_coast(solved):
    _, res, _ = solved
    m = _series(res, "coast", "mass")
    assert np.all(np.abs(m - m[0]) <= 1e-9 * m[0]), (m.min(), m.max())
    thrust = _series(res, "coast", "thrust")
    assert np.all(thrust == 0.0), thrust
    assert _series(res, "coast", "flight_path_angle")[-1] == pytest.approx(0.0, abs=1e-8)


def test_transfer_orbit_by_vis_viva(solved):
    _, res, mission = solved
    ph = "upper_to_transfer"
    r, v, fpa = (_series(res, ph, k)[-1] for k in ("radius", "speed", "flight_path_angle"))
    perigee, apogee = _vis_viva(r, v, fpa, mission.planet)
    assert perigee == pytest.approx(200e3, abs=100.0)
    assert apogee == pytest.approx(400e3, abs=100.0)


def test_final_orbit_circular_400km(solved):
    _, res, mission = solved
    ph = "circularization"
    r, v, fpa = (_series(res, ph, k)[-1] for k in ("radius", "speed", "flight_path_angle"))
    perigee, apogee = _vis_viva(r, v, fpa, mission.planet)
    assert perigee == pytest.approx(400e3, abs=100.0)
    assert apogee == pytest.approx(400e3, abs=100.0)
    assert res["orbit"]["perigee_altitude"] == pytest.approx(400e3, abs=100.0)
    assert res["orbit"]["apogee_altitude"] == pytest.approx(400e3, abs=100.0)


def test_reintegration_per_phase(solved):
    _, res, mission = solved
    per_phase = res["verification"]["per_phase"]
    assert set(per_phase) == set(mission.plan.names)
    worst = {p: max(errs.values()) for p, errs in per_phase.items()}
    assert all(w < 1e-3 for w in worst.values()), worst


def test_payload_is_objective_and_margin(solved):
    _, res, _ = solved
    name, value = res["objective"]
    assert name == "max_payload"
    assert res["payload_mass"] == pytest.approx(value, rel=1e-12)
    # the margin >= 0 constraint (ref 1e3 kg, MissionTrajectoryGroup) holds to IPOPT's
    # constr_viol_tol 1e-8 in scaled units, i.e. 1e-5 kg; and within what solve() reports
    tol = 1.0e-8 * 1.0e3
    assert res["propellant"]["second"]["margin"] >= -tol
    assert -res["propellant"]["second"]["margin"] <= res["constraint_violation"] * 1.0e3 + 1e-12


def test_main_writes_outputs(tmp_path, monkeypatch, solved):
    """main() of the script (its own solve is replaced by the fixture's to save ~30 s)."""
    mod, res, mission = solved
    monkeypatch.setattr(mod, "_solve", lambda: (res, mission))
    s = mod.main(out=tmp_path)
    for name in ("summary.json", "report.txt", "histories.png"):
        assert (tmp_path / name).is_file()
    assert s["payload_mass_kg"] == pytest.approx(res["payload_mass"], rel=1e-12)
    assert s["fairing"]["heat_flux_w_m2"] == pytest.approx(1135.0, rel=1e-6)
    assert s["transfer"]["orbit"]["perigee_altitude"] == pytest.approx(200e3, abs=100.0)
    assert s["transfer"]["orbit"]["apogee_altitude"] == pytest.approx(400e3, abs=100.0)
