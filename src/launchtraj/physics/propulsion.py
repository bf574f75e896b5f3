"""Propulsion kernels: throttled mass flow, vacuum and ambient thrust (seed eq 6.22-6.24).

Per stage with ``engine_count`` identical engines, each with vacuum specific impulse ``isp``,
full-throttle mass flow ``mass_flow_max`` and nozzle exit area ``nozzle_exit_area``:

    mass_flow     = throttle * n * mass_flow_max                      (the seed's mu)
    mass_rate     = -mass_flow                                        (seed eq 6.24)
    thrust_vacuum = G0 * isp * mass_flow                              (seed eq 6.23)
    thrust        = thrust_vacuum - n * nozzle_exit_area * pressure   (seed eq 6.22)

G0 is the standard gravity that defines Isp (``launchtraj.constants.G0``), not local gravity.
Isp is taken independent of throttle. The mass-flow relation exists once (``mass_flow``) and
the vacuum thrust once (``thrust``), which builds on it.

Thrust is not clipped: a vacuum-optimised engine with a large exit area has negative thrust at
sea level, and the optimiser must see the smooth function. Configurations are checked before a
solve with ``sea_level_thrust_positive``.
"""

import numpy as np

from launchtraj.constants import G0, SEA_LEVEL_PRESSURE

"""Standard sea-level pressure [Pa] (US76), used by the sea-level thrust check."""


def mass_flow(inputs, derivs):
    """mass_flow = throttle * n * mdot_max, mass_rate = -mass_flow (seed eq 6.24)."""
    tau = inputs["throttle"]
    n = inputs["engine_count"]
    mdot_max = inputs["mass_flow_max"]
    mdot = tau * n * mdot_max
    out = {"mass_flow": mdot, "mass_rate": -mdot}
    if not derivs:
        return out, None
    d = {"throttle": n * mdot_max, "engine_count": tau * mdot_max, "mass_flow_max": tau * n}
    jac = {}
    for wrt, val in d.items():
        jac["mass_flow", wrt] = val
        jac["mass_rate", wrt] = -val
    return out, jac


def thrust(inputs, derivs):
    """T_vac = G0 Isp mass_flow (eq 6.23), T = T_vac - n A_e p_a (eq 6.22)."""
    flow, dflow = mass_flow(inputs, derivs)
    mdot = flow["mass_flow"]
    isp = inputs["isp"]
    n = inputs["engine_count"]
    ae = inputs["nozzle_exit_area"]
    p = inputs["pressure"]
    t_vac = G0 * isp * mdot
    out = {"thrust_vacuum": t_vac, "thrust": t_vac - n * ae * p}
    if not derivs:
        return out, None
    jac = {("thrust_vacuum", "isp"): G0 * mdot, ("thrust", "isp"): G0 * mdot}
    for wrt in ("throttle", "engine_count", "mass_flow_max"):
        d_vac = G0 * isp * dflow["mass_flow", wrt]
        jac["thrust_vacuum", wrt] = d_vac
        jac["thrust", wrt] = d_vac
    jac["thrust", "engine_count"] = jac["thrust", "engine_count"] - ae * p
    jac["thrust", "nozzle_exit_area"] = -n * p
    jac["thrust", "pressure"] = -n * ae
    return out, jac


def sea_level_thrust_positive(isp, mass_flow_max, nozzle_exit_area, engine_count=1.0,
                              throttle=1.0, pressure=SEA_LEVEL_PRESSURE) -> bool:
    """True when the stage has positive thrust at ``pressure`` (default sea level) and throttle.

    For a config validator: a vacuum engine (large exit area, e.g. Ae = 10 m^2 against
    G0 Isp mdot) can give T < 0 at sea level, which the smooth thrust model does not clip.
    """
    inputs = {name: np.asarray(val, dtype=float) for name, val in (
        ("isp", isp), ("mass_flow_max", mass_flow_max), ("nozzle_exit_area", nozzle_exit_area),
        ("engine_count", engine_count), ("throttle", throttle), ("pressure", pressure))}
    out, _ = thrust(inputs, False)
    return bool(np.all(out["thrust"] > 0.0))
