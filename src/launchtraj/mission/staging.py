"""Starting propellant loads of free stages: the ideal-staging estimate.

A free propellant load without a starting value gets the load of minimum total propellant
that gives the vehicle the delta-v the target needs (``orbits.insertion_delta_v``), by the
rocket equation at each stage's vacuum Isp less a gravity loss of ``GRAVITY_LOSS_FACTOR``
g0 per second of full-thrust burn (fixed loads and the masses above each stage as given):

    sum_i [ G0 Isp_i ln(m0_i / mf_i) - c G0 load_i / mdot_i ] = delta-v needed

the classical optimal-staging problem with a burn-time penalty, solved with scipy's SLSQP on
the loads. Without the penalty the rocket equation alone prefers to drop a heavy first stage
unburned (an upper stage that could not lift itself); with it, a long low-thrust burn costs
what it costs in flight. It puts the trajectory optimization in the right basin: the
guidance-law TSTO started from 240 t / 80 t converged to a 282 t local optimum.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

from launchtraj.constants import G0

GRAVITY_LOSS_FACTOR = 0.4
"""c of the burn-time penalty: the sine of a mean flight-path angle of about 24 deg. For the
two-stage benchmark P2 it gives loads of 72 t / 59 t (its optimum: 78 t / 75 t)."""


def net_delta_v(stages, payload: float, loads) -> float:
    """Sum over ``stages`` (dicts with dry_mass_kg and engine isp_vacuum_s,
    mass_flow_max_kg_s, count; in firing order) of G0 Isp ln(m0 / mf) - c G0 t_burn, with
    ``loads`` the propellant masses [kg]."""
    above, total = payload, 0.0
    for stage, load in zip(reversed(stages), reversed(list(loads))):
        e = stage["engine"]
        mf = above + stage["dry_mass_kg"]
        burn = load / (e["mass_flow_max_kg_s"] * e.get("count", 1))
        total += G0 * (e["isp_vacuum_s"] * math.log((mf + load) / mf)
                       - GRAVITY_LOSS_FACTOR * burn)
        above = mf + load
    return total


def minimum_mass_loads(stages, payload: float, delta_v: float) -> list[float]:
    """Loads [kg] of minimum total propellant giving the net ``delta_v``; stages whose dict
    has a ``propellant_mass_kg`` keep it; bounds ``propellant_mass_min_kg``/``_max_kg``
    respected. Raises ValueError when no loads within the bounds reach ``delta_v``."""
    fixed = [s.get("propellant_mass_kg") for s in stages]
    free = [i for i, f in enumerate(fixed) if f is None]
    scale = 1.0e5

    def loads(x):
        out = list(fixed)
        for k, i in enumerate(free):
            out[i] = float(x[k]) * scale
        return out

    bounds = [((stages[i].get("propellant_mass_min_kg") or 1.0) / scale,
               None if stages[i].get("propellant_mass_max_kg") is None
               else stages[i]["propellant_mass_max_kg"] / scale) for i in free]
    x0 = np.array([max(b[0], 1.0) for b in bounds])  # 100 t each
    res = minimize(lambda x: float(np.sum(x)), x0, method="SLSQP", bounds=bounds,
                   constraints=[{"type": "eq", "fun": lambda x: (net_delta_v(
                       stages, payload, loads(x)) - delta_v) / 1.0e3}],
                   options={"maxiter": 200, "ftol": 1e-10})
    if not res.success or abs(net_delta_v(stages, payload, loads(res.x)) - delta_v) > 1.0:
        raise ValueError(f"no propellant loads within their bounds give the {delta_v:.0f} m/s "
                         f"the target needs with losses ({res.message})")
    return loads(res.x)


def _plain(value):
    """A section given as a model or a dict, as a dict (lists of either, as lists)."""
    if hasattr(value, "model_dump"):
        return value.model_dump()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def fill_starting_loads(data):
    """Mission input data with every free load lacking a starting value filled in by
    ``minimum_mass_loads`` (module docstring); anything malformed is left for the model's
    own validation to report."""
    from launchtraj.mission.environment import PlanetModel
    from launchtraj.mission.orbits import insertion_delta_v, site_rotation_gain
    from launchtraj.mission.target import LaunchSite, Target

    if not isinstance(data, dict) or data.get("vehicle") is None:
        return data
    vehicle = _plain(data.get("vehicle"))
    stages = vehicle.get("stages") if isinstance(vehicle, dict) else None
    if not isinstance(stages, list) or not all(isinstance(s, dict) for s in stages):
        return data
    if not any(s.get("propellant_mass_free") and s.get("propellant_mass_kg") is None
               for s in stages):
        return data
    try:
        target = Target.model_validate(_plain(data["target"]))
        env = _plain(data.get("environment", {}))
        planet = PlanetModel.model_validate(env.get("planet", {})).planet
        phases = _plain(data.get("plan", {})).get("phases", [])
        circularize = any(isinstance(p, dict) and p.get("end") == "transfer" for p in phases) \
            or target.circularization == "impulsive"
        site = LaunchSite.model_validate(_plain(data.get("launch_site", {})))
        need = insertion_delta_v(target, planet, circularize,
                                 site_rotation_gain(site, target, planet))
        fairing = (vehicle.get("fairing") or {}).get("mass_kg", 0.0)
        payload = vehicle.get("payload_mass_kg", 0.0) + fairing
        loads = minimum_mass_loads(stages, payload, need)
    except (KeyError, TypeError, ValueError, AttributeError):
        return data
    vehicle["stages"] = [dict(s, propellant_mass_kg=load) for s, load in zip(stages, loads)]
    return {**data, "vehicle": vehicle}
