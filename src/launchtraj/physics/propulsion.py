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


def cluster(inputs, derivs, boosters):
    """The core stage and its burning booster groups as one equivalent engine (engine count 1)
    at one throttle, exact for the thrust of eq 6.22-6.24 summed over all engines:

        mass_flow_max    = n_c mdot_c + sum_g N_g n_g mdot_g
        isp              = (n_c mdot_c Isp_c + sum_g N_g n_g mdot_g Isp_g) / mass_flow_max
        nozzle_exit_area = n_c A_c + sum_g N_g n_g A_g
        reference_area   = S_c + sum_g N_g S_g

    ``inputs``: the core's ``isp``, ``mass_flow_max``, ``nozzle_exit_area``, ``engine_count``,
    ``reference_area`` and each group's ``<group>:<same>`` (per booster); ``boosters`` maps
    each group to its booster count N_g (a structural integer, not an input)."""
    terms = [("", 1.0)] + [(f"{g}:", float(n)) for g, n in boosters.items()]
    flow = impulse = area = ref = 0.0
    for prefix, count in terms:
        n, m = inputs[prefix + "engine_count"], inputs[prefix + "mass_flow_max"]
        flow = flow + count * n * m
        impulse = impulse + count * n * m * inputs[prefix + "isp"]
        area = area + count * n * inputs[prefix + "nozzle_exit_area"]
        ref = ref + count * inputs[prefix + "reference_area"]
    isp = impulse / flow
    out = {"mass_flow_max": flow, "isp": isp, "nozzle_exit_area": area, "reference_area": ref}
    if not derivs:
        return out, None
    jac = {}
    for prefix, count in terms:
        n, m = inputs[prefix + "engine_count"], inputs[prefix + "mass_flow_max"]
        i_e, a_e = inputs[prefix + "isp"], inputs[prefix + "nozzle_exit_area"]
        # d flow, d impulse per input; d isp = (d impulse - isp d flow) / flow
        for wrt, d_flow, d_imp in ((prefix + "engine_count", count * m, count * m * i_e),
                                   (prefix + "mass_flow_max", count * n, count * n * i_e)):
            jac["mass_flow_max", wrt] = d_flow
            jac["isp", wrt] = (d_imp - isp * d_flow) / flow
        jac["isp", prefix + "isp"] = count * n * m / flow
        jac["nozzle_exit_area", prefix + "engine_count"] = count * a_e
        jac["nozzle_exit_area", prefix + "nozzle_exit_area"] = count * n
        jac["reference_area", prefix + "reference_area"] = count
    return out, jac


def burnout_error(inputs, derivs):
    """A booster burns out at full thrust after t_b = load / (n mdot):
    burnout_error = (burnout_time - ignition_time) - propellant_mass / (engine_count
    mass_flow_max), zero when the phases it burns through last exactly t_b."""
    load, n, m = inputs["propellant_mass"], inputs["engine_count"], inputs["mass_flow_max"]
    t_b = load / (n * m)
    out = {"burnout_error": inputs["burnout_time"] - inputs["ignition_time"] - t_b}
    if not derivs:
        return out, None
    return out, {("burnout_error", "burnout_time"): 1.0, ("burnout_error", "ignition_time"): -1.0,
                 ("burnout_error", "propellant_mass"): -1.0 / (n * m),
                 ("burnout_error", "engine_count"): t_b / n,
                 ("burnout_error", "mass_flow_max"): t_b / m}
