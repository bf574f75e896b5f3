"""Atmosphere kernels: exponential models (seed eq 6.12), the layered standard atmosphere of seed
table 2 (eq 6.13-6.18) made C1 for NLP solvers, and the Mach number (eq 6.19).

Layered model (``layered_standard_atmosphere``, exact, not smooth)
------------------------------------------------------------------
Geometric altitude h, layer i = [h_i, h_{i+1}) of ``SEED_TABLE_2``:

- Temperature (eq 6.13) T = T_i + a_i (h - h_i) with the *node-to-node* lapse rate
  a_i = (T_{i+1} - T_i) / (h_{i+1} - h_i) (layer 21 and h < 0: the printed rate). The printed
  lapse rates do not carry T_i into T_{i+1}: with them the temperature jumps at every boundary
  (up to 275 K at 400 km, 1.1 K at 71.8 km), so density would jump *up* by up to 18 % where the
  temperature jumps down and could not be monotone. The node-to-node rates differ from the
  printed ones by < 2.5 % below 86 km, make T continuous, hit US76 exactly at the nodes, and
  feed the same T into the pressure, so p and T stay hydrostatically consistent.
- Pressure, eq 6.14 with the minus sign the seed's print drops (docs/models.md,
  "Atmosphere"):
  p = p_i [1 + a (h - h_i)/T_i]^(-(g0/(a R_i)) (1 + beta (T_i/a - h_i))) exp(beta g0 (h - h_i)/(a R_i)),
  and for isothermal layers
  p = p_i exp(-(g0 (h - h_i)/(R_i T_i)) (1 - beta (h + h_i)/2)),
  beta = 2 / r_e (eq 6.16). Both come from integrating dp/p = -g0 (1 - beta h) dh / (R T). The
  seed's eq 6.15 prints ``(h - h_i)`` in the last factor, which is the a -> 0 limit of eq 6.14
  only for h_i = 0 (second misprint; as printed it costs 2.1 % in density at 86 km against US76,
  0.1 % with the fix). Base pressures p_i are chained from 101325 Pa through the layers.
- Constants: g0 = 9.80665 m/s^2 (US76's value, ``launchtraj.constants.G0``) and r_e =
  6378.135 km (the seed's planet, ``EARTH.radius``). Measured against US76 0-86 km: g0 = GM/r_e^2
  = 9.798 gives 1.1 % in density instead of 0.11 %; r_e = 6356.766 km (US76) would give 0.08 %.
- Density (eq 6.17) rho = p / (R T) with R interpolated linearly in h between the layer-base
  values (R_i is constant in the pressure formula of a layer, as the seed has it); this keeps
  density continuous where R changes from layer to layer above 71.8 km.
- Speed of sound (eq 6.18) sqrt(gamma R T), same R; gamma = 1.405 (seed) by default.

Smooth model (``standard_atmosphere``, the kernel)
--------------------------------------------------
The layered model is only C0 (kinks at every layer base). It is evaluated once, at import, on a
50 m grid (plus the layer bases) from -5 km to 710 km and PCHIP curves (``Pchip1D``) are fitted to
T, log p, log rho and sqrt(R T); PCHIP keeps monotone data monotone, so density and pressure
decrease strictly. The grid goes 10 km into the isothermal layer 21 so the held temperature
above it joins with zero slope. Outside the grid: log p and log rho continue linearly (exponential
decay with the end scale heights: 710 km above, -5 km below); T and sqrt(R T) are held
(at -5 km that is a kink in T and speed of sound only; no trajectory goes there).
"""

from __future__ import annotations

import numpy as np

from launchtraj.constants import EARTH, G0, SEA_LEVEL_PRESSURE
from launchtraj.physics.atmosphere_table import SEED_TABLE_2
from launchtraj.physics.tables import Pchip1D

GAMMA_SEED = 1.405
"""Adiabatic index of the seed (section 6.3.2); US76 uses 1.4."""

EXPONENTIAL_MODELS = {
    "a": {"rho_ref": 1.725, "h_scale": 6.7e3},
    "b": {"rho_ref": 1.225, "h_scale": 8.4e3},
}
"""Seed section 6.3.1 exponential atmospheres: reference density [kg/m^3], scale height [m]."""

FIT_STEP = 50.0
"""Grid step of the smooth fit [m]."""
FIT_RANGE = (-5.0e3, 710.0e3)
"""Altitude range of the smooth fit [m]; outside it the curves are extrapolated."""

# Table 2 in SI units.
_H = SEED_TABLE_2[:, 0] * 1e3
_T = SEED_TABLE_2[:, 1]
_R = SEED_TABLE_2[:, 2]
_LAPSE = np.append(np.diff(_T) / np.diff(_H), SEED_TABLE_2[-1, 3] * 1e-3)  # K/m


# ---------------------------------------------------------------------------------- exponential
def exponential_atmosphere(inputs, derivs, rho_ref, h_scale, p_ref=SEA_LEVEL_PRESSURE):
    """rho = rho_ref exp(-h / h_scale) (seed eq 6.12) and p = p_ref exp(-h / h_scale).

    Parameters
    ----------
    inputs : dict
        ``altitude`` [m].
    rho_ref, h_scale, p_ref : float
        Reference density [kg/m^3], scale height [m], reference pressure [Pa].
    """
    h = inputs["altitude"]
    e = np.exp(-h / h_scale)
    rho = rho_ref * e
    p = p_ref * e
    out = {"density": rho, "pressure": p}
    if not derivs:
        return out, None
    return out, {("density", "altitude"): -rho / h_scale,
                 ("pressure", "altitude"): -p / h_scale}


# ---------------------------------------------------------------------------------- layered
def _layer_index(h):
    return np.clip(np.searchsorted(_H, h, side="right") - 1, 0, _H.size - 1)


def _base_pressures(g0, r_e):
    """p_i chained from sea level: p_{i+1} = pressure of layer i at h_{i+1}."""
    p = [SEA_LEVEL_PRESSURE]
    for i in range(_H.size - 1):
        p.append(_layer_pressure(i, _H[i + 1], p[i], g0, r_e))
    return np.array(p)


def _layer_pressure(i, h, p_i, g0, r_e):
    """Eq 6.14 (sign fixed) or the isothermal form, layer i, at h (arrays broadcast)."""
    beta = 2.0 / r_e  # eq 6.16
    h_i, t_i, r, a = _H[i], _T[i], _R[i], _LAPSE[i]
    d = h - h_i
    iso = np.abs(a) < 1e-9
    a_safe = np.where(iso, 1.0, a)
    ln_grad = (-(g0 / (a_safe * r)) * (1.0 + beta * (t_i / a_safe - h_i))
               * np.log1p(a_safe * d / t_i) + beta * g0 * d / (a_safe * r))
    ln_iso = -(g0 * d / (r * t_i)) * (1.0 - 0.5 * beta * (h + h_i))
    return p_i * np.exp(np.where(iso, ln_iso, ln_grad))


def layered_standard_atmosphere(altitude, gamma=GAMMA_SEED, g0=G0, r_e=EARTH.radius):
    """Exact (C0) layered model of seed table 2, eq 6.13-6.18, for real altitudes [m].

    Used to build the smooth fit and by the tests; see the module docstring for the formulae
    and the choices (node-to-node lapse rate, corrected eq 6.14/6.15, interpolated R).

    Returns
    -------
    dict
        ``temperature`` [K], ``pressure`` [Pa], ``density`` [kg/m^3], ``speed_of_sound`` [m/s],
        ``gas_constant`` [J/(kg K)], arrays shaped like ``altitude``.
    """
    h = np.asarray(altitude, dtype=float)
    i = _layer_index(h)
    p_base = _base_pressures(g0, r_e)
    p = np.empty_like(h)
    for k in np.unique(i):
        sel = i == k
        p[sel] = _layer_pressure(k, h[sel], p_base[k], g0, r_e)
    t = _T[i] + _LAPSE[i] * (h - _H[i])
    # R linear between layer bases (constant beyond the last base and below sea level's layer).
    j = np.minimum(i, _H.size - 2)
    frac = np.where(i == _H.size - 1, 0.0, (h - _H[j]) / (_H[j + 1] - _H[j]))
    r = np.where(i == _H.size - 1, _R[-1], _R[j] + frac * (_R[j + 1] - _R[j]))
    return {"temperature": t, "pressure": p, "density": p / (r * t),
            "speed_of_sound": np.sqrt(gamma * r * t), "gas_constant": r}


# ---------------------------------------------------------------------------------- smooth fit
def _fit_grid():
    grid = np.arange(FIT_RANGE[0], FIT_RANGE[1] + 0.5 * FIT_STEP, FIT_STEP)
    nodes = _H[_H <= FIT_RANGE[1]]
    # Drop grid points within a fifth of a step of a layer base: a very short cell next to a
    # kink would bend the curve sharply (PCHIP stays C1, but its second derivative ~ 1/cell).
    gap = np.min(np.abs(grid[:, None] - nodes[None, :]), axis=1)
    return np.union1d(grid[gap >= 0.2 * FIT_STEP], nodes)


def _build_fits():
    x = _fit_grid()
    ex = layered_standard_atmosphere(x, gamma=1.0)
    return {
        "temperature": Pchip1D(x, ex["temperature"], "flat"),
        "log_pressure": Pchip1D(x, np.log(ex["pressure"]), "linear"),
        "log_density": Pchip1D(x, np.log(ex["density"]), "linear"),
        "sqrt_rt": Pchip1D(x, ex["speed_of_sound"], "flat"),  # sqrt(R T), gamma = 1
    }


_FITS = _build_fits()  # built once at import; evaluation is polynomial arithmetic


def standard_atmosphere(inputs, derivs, gamma=GAMMA_SEED):
    """C1 standard atmosphere of seed table 2 (fit of ``layered_standard_atmosphere``).

    Parameters
    ----------
    inputs : dict
        ``altitude`` [m], geometric.
    gamma : float
        Adiabatic index for the speed of sound (seed 1.405; US76 1.4).

    Returns
    -------
    outputs : dict
        ``temperature`` [K], ``pressure`` [Pa], ``density`` [kg/m^3], ``speed_of_sound`` [m/s].
    partials : dict or None
        d(output)/d(altitude), keyed ``(output, "altitude")``.
    """
    h = inputs["altitude"]
    t, dt = _FITS["temperature"](h)
    lp, dlp = _FITS["log_pressure"](h)
    lr, dlr = _FITS["log_density"](h)
    s, ds = _FITS["sqrt_rt"](h)
    sg = np.sqrt(gamma)
    p = np.exp(lp)
    rho = np.exp(lr)
    out = {"temperature": t, "pressure": p, "density": rho, "speed_of_sound": sg * s}
    if not derivs:
        return out, None
    return out, {
        ("temperature", "altitude"): dt,
        ("pressure", "altitude"): p * dlp,
        ("density", "altitude"): rho * dlr,
        ("speed_of_sound", "altitude"): sg * ds,
    }


# ---------------------------------------------------------------------------------- Mach
def mach_number(inputs, derivs):
    """M = v / a (seed eq 6.19); ``speed`` relative to the air [m/s], ``speed_of_sound`` [m/s]."""
    v = inputs["speed"]
    c = inputs["speed_of_sound"]
    m = v / c
    out = {"mach": m}
    if not derivs:
        return out, None
    return out, {("mach", "speed"): 1.0 / c, ("mach", "speed_of_sound"): -m / c}
