"""Peer solver for benchmark P2 (two-stage extension of P1, free pitch): CasADi + IPOPT, LGR.

The two-stage counterpart of ``p1_casadi.py``, written the same idiomatic fast CasADi way: one
``casadi.Function`` for each stage's dynamics mapped over that phase's collocation points
(``.map``), and ``nlpsol('ipopt')`` with CasADi's exact Hessian of the Lagrangian. No launchtraj
code is used; the planet constants and the Radau IIA matrices are imported from ``p1_casadi``.

Problem P2
----------
The equations, planet, atmosphere b and drag of P1 (see ``p1_casadi``), flown in two phases, one
per stage burn (Cd 0.5, reference area 37.5 m^2 for both stages, no lift, full throttle,
T = g0 Isp mdot - Ae p(h)):

========  ============  ============  ========  ===============
stage     dry mass      mass flow     Isp       nozzle exit area
========  ============  ============  ========  ===============
1         25 000 kg     1990 kg/s     400 s     10 m^2
2         4 000 kg      250 kg/s      400 s     2 m^2
========  ============  ============  ========  ===============

Payload 10 000 kg. Phase 1 starts as P1 (t = 0, r = Re, lon = 0, v = 10 m/s, gam = 89.9 deg,
free mass) and ends at stage-1 burnout; at separation t, r, lon, v, gam are continuous and the
mass drops by the stage-1 dry mass (25 t). Phase 2 ends on the 200 km circular orbit
(r = Re + 200 km, v = sqrt(GM/r) - w r, gam = 0) with m = 14 t (payload + stage-2 dry, i.e.
stage-2 burnout). Both durations are free; the pitch is free in [-90, 90] deg in each phase and
may jump at separation. Minimise the gross lift-off mass m0 (the propellant loads
m0 - m_f1 and m_f1 - 25 t - 14 t are thereby free).

Transcription
-------------
Per phase, the LGR (Radau IIA, 3 points) collocation of ``p1_casadi`` on K uniform intervals:
3K + 1 state points, 3K control points, the phase duration an NLP variable. Both phases have the
same K. The NLP constraints are ordered phase-1 defects, the 5 separation linkage equations, then
phase-2 defects (banded KKT). ``mode='mx'`` (default) keeps an MX graph around the mapped SX
dynamics; ``mode='sx'`` passes ``expand=True`` (see ``p1_casadi`` for the trade-off).

Scaling: r / Re, lon [rad], v / 7.8 km/s, gam [rad], mass / 500 t in phase 1 and / 100 t in
phase 2, each duration / 200 s; the objective is m0 / 500 t. IPOPT: tol 1e-8, print_level 0.

Initial guess: in each phase the states linear in time between plausible ends (m0 = 360 t,
separation at 60 km, 2.5 km/s, gam 25 deg, lon 0.02 rad; orbit at lon 0.15 rad), durations
110 s and 330 s, mass linear at the stage's flow rate in phase 1 (m_f1 = 141.1 t) and from
m_f1 - 25 t to 14 t in phase 2, pitch linear 89 -> 25 deg and 25 -> -10 deg.

Check: as in ``p1_casadi``, the collocated pitch (per interval the quadratic through its 3
values) is re-integrated with scipy ``solve_ivp`` (DOP853, rtol 1e-11) per phase from the
collocated start of the phase; the final-state differences are reported. The maximum dynamic
pressure 0.5 rho v^2 over the state points of both phases is reported too.

Run::

    python benchmarks/p2_casadi.py              # K = 8, 16, 33, 66 per phase, median of 3
    python benchmarks/p2_casadi.py --repeats 1 --intervals 8 16 --modes mx

Timings exclude imports and one warm-up solve (loading the IPOPT plugin).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import casadi as ca
import numpy as np
from p1_casadi import (CD, G0, GM, H_SCALE, IPOPT_TOL, OMEGA, P0, RADAU_C, RADAU_D, RE, RHO0,
                       S_REF)
from scipy.integrate import solve_ivp

# Stages of P2: (dry mass kg, mass flow kg/s, Isp s, nozzle exit area m^2).
STAGES = ((25_000.0, 1990.0, 400.0, 10.0), (4_000.0, 250.0, 400.0, 2.0))
PAYLOAD = 10_000.0  # kg
M_BURNOUT2 = PAYLOAD + STAGES[1][0]  # 14 t, the mass on the orbit

R0, LON0, V0, GAM0 = RE, 0.0, 10.0, np.radians(89.9)
RF = RE + 200e3
VF = np.sqrt(GM / RF) - OMEGA * RF
GAMF = 0.0

# Scales of the NLP variables per phase: x_scaled = x / X_SCALES[p], t = tau * T_SCALE.
X_SCALES = (np.array([RE, 1.0, 7.8e3, 1.0, 5e5]), np.array([RE, 1.0, 7.8e3, 1.0, 1e5]))
T_SCALE = 200.0


def rates(x, theta, stage: int, lib=np):
    """Unscaled state rates [r', lon', v', gam', m'] of P1's equations for stage 0 or 1.

    ``lib`` is ``numpy`` (for scipy) or ``casadi`` (symbolic); x = [r, lon, v, gam, m].
    """
    _, mdot, isp, a_exit = STAGES[stage]
    r, v, gam, m = x[0], x[2], x[3], x[4]
    h = r - RE
    rho = RHO0 * lib.exp(-h / H_SCALE)
    thrust = G0 * isp * mdot - a_exit * P0 * lib.exp(-h / H_SCALE)
    drag = 0.5 * rho * v * v * CD * S_REF
    cen = OMEGA**2 * r - GM / r**2
    return [
        v * lib.sin(gam),
        v * lib.cos(gam) / r,
        (thrust * lib.cos(theta - gam) - drag) / m + cen * lib.sin(gam),
        thrust * lib.sin(theta - gam) / (m * v) + cen * lib.cos(gam) / v + 2 * OMEGA
        + v * lib.cos(gam) / r,
        -mdot,
    ]


def _dynamics_function(stage: int) -> ca.Function:
    """Scaled dynamics d(x_scaled)/d(t / T_SCALE) of one stage as an SX casadi.Function."""
    xs = ca.SX.sym("xs", 5)
    theta = ca.SX.sym("theta")
    scale = ca.DM(X_SCALES[stage])
    xdot = ca.vertcat(*rates(xs * scale, theta, stage, lib=ca))
    return ca.Function(f"f{stage + 1}", [xs, theta], [xdot * T_SCALE / scale], ["xs", "theta"],
                       ["xsdot"])


def _defects(xs, us, dur_s, k: int, stage: int):
    """LGR defects of one phase (K intervals), interval by interval (as in ``p1_casadi``)."""
    ncol = 3 * k
    f = _dynamics_function(stage).map(ncol)(xs[:, 1:], us)
    starts = xs[:, 0:ncol:3]
    stages = [xs[:, j:3 * k + 1:3] for j in (1, 2, 3)]
    defects = []
    for j in range(3):
        dx = RADAU_D[j, 0] * starts + sum(RADAU_D[j, i + 1] * stages[i] for i in range(3))
        defects.append(dx - (dur_s / k) * f[:, j::3])
    return ca.vec(ca.vertcat(*defects))


def _bounds_and_guess(k: int):
    """Scaled variable bounds and initial guess of one phase pair, in the NLP's order."""
    npts, ncol, inf = 3 * k + 1, 3 * k, np.inf
    tau = np.concatenate([[0.0], (np.arange(k)[:, None] + RADAU_C[None, :]).ravel() / k])
    m_f1 = 360e3 - STAGES[0][1] * 110.0
    sep = np.array([RE + 60e3, 0.02, 2500.0, np.radians(25.0)])
    ends = ((np.array([R0, LON0, V0, GAM0, 360e3]), np.append(sep, m_f1)),
            (np.append(sep, m_f1 - STAGES[0][0]), np.array([RF, 0.15, VF, GAMF, M_BURNOUT2])))
    pitch = ((89.0, 25.0), (25.0, -10.0))
    m_min = (M_BURNOUT2 + STAGES[0][0], M_BURNOUT2)
    lbx, ubx, w0 = [], [], []
    for p in range(2):
        sc = X_SCALES[p]
        lo = np.tile(np.array([[1.0], [-inf], [1.0 / sc[2]], [-np.pi / 2], [m_min[p] / sc[4]]]),
                     (1, npts))
        hi = np.tile(np.array([[(RF + 50e3) / RE], [inf], [1.2e4 / sc[2]], [np.pi / 2],
                               [2e6 / sc[4]]]), (1, npts))
        if p == 0:
            lo[:4, 0] = hi[:4, 0] = np.array([R0, LON0, V0, GAM0]) / sc[:4]
        else:
            idx = [0, 2, 3, 4]
            lo[idx, -1] = hi[idx, -1] = np.array([RF, VF, GAMF, M_BURNOUT2]) / sc[idx]
        a, b = ends[p][0] / sc, ends[p][1] / sc
        lbx += [lo.ravel(order="F"), np.full(ncol, -np.pi / 2), [5.0 / T_SCALE]]
        ubx += [hi.ravel(order="F"), np.full(ncol, np.pi / 2), [2000.0 / T_SCALE]]
        xg = a[:, None] + (b - a)[:, None] * tau[None, :]
        ug = np.radians(pitch[p][0] + (pitch[p][1] - pitch[p][0]) * tau[1:])
        w0 += [xg.ravel(order="F"), ug, [(110.0, 330.0)[p] / T_SCALE]]
    return np.concatenate(lbx), np.concatenate(ubx), np.concatenate(w0), tau


def solve_p2(num_intervals: int, mode: str = "mx", verify: bool = False) -> dict:
    """Build and solve P2 with ``num_intervals`` K LGR intervals (3 points) in each phase.

    Parameters
    ----------
    num_intervals : int
        K, the number of uniform intervals per phase (3K + 1 state points per phase).
    mode : {'mx', 'sx'}
        ``'mx'`` keeps an MX graph around the mapped SX dynamics; ``'sx'`` expands to SX.
    verify : bool
        Re-integrate the optimal pitch with ``solve_ivp`` (see :func:`reintegrate`).

    Returns
    -------
    dict
        objective_kg (m0), prop1_kg, prop2_kg, duration1_s, duration2_s, iterations, success,
        status, wall_time_s (build + solve), build_time_s, solve_time_s, num_intervals,
        num_nodes (per phase, 3K + 1), max_q_pa with max_q_time_s and max_q_alt_m, and per
        phase the time points, unscaled states and pitch (``t``, ``x``, ``theta``: 2-tuples);
        with ``verify`` the re-integration errors.
    """
    if mode not in ("mx", "sx"):
        raise ValueError(f"mode must be 'mx' or 'sx', not {mode!r}")
    t_start = time.perf_counter()
    k = num_intervals
    npts, ncol = 3 * k + 1, 3 * k
    xs = [ca.MX.sym(f"X{p + 1}", 5, npts) for p in range(2)]
    us = [ca.MX.sym(f"U{p + 1}", 1, ncol) for p in range(2)]
    durs = [ca.MX.sym(f"T{p + 1}") for p in range(2)]

    # Separation: states continuous except the mass, which loses the stage-1 dry mass.
    drop = ca.DM([0.0, 0.0, 0.0, 0.0, STAGES[0][0]])
    link = (xs[1][:, 0] - (xs[0][:, -1] * ca.DM(X_SCALES[0]) - drop) / ca.DM(X_SCALES[1]))
    g = ca.vertcat(_defects(xs[0], us[0], durs[0], k, 0), link,
                   _defects(xs[1], us[1], durs[1], k, 1))
    w = ca.vertcat(*[ca.veccat(xs[p], us[p], durs[p]) for p in range(2)])
    opts = {"expand": mode == "sx", "print_time": False,
            "ipopt": {"tol": IPOPT_TOL, "print_level": 0, "sb": "yes", "max_iter": 3000}}
    solver = ca.nlpsol("p2", "ipopt", {"x": w, "f": xs[0][4, 0], "g": g}, opts)
    lbx, ubx, w0, tau = _bounds_and_guess(k)
    t_built = time.perf_counter()

    sol = solver(x0=w0, lbx=lbx, ubx=ubx, lbg=0, ubg=0)
    t_end = time.perf_counter()
    stats = solver.stats()

    wopt = np.asarray(sol["x"]).ravel()
    nper = 5 * npts + ncol + 1
    x, theta, dur = [], [], []
    for p in range(2):
        wp = wopt[p * nper:(p + 1) * nper]
        x.append(wp[:5 * npts].reshape((5, npts), order="F") * X_SCALES[p][:, None])
        theta.append(wp[5 * npts:5 * npts + ncol])
        dur.append(float(wp[-1] * T_SCALE))
    t = (tau * dur[0], dur[0] + tau * dur[1])
    q = [0.5 * RHO0 * np.exp(-(xp[0] - RE) / H_SCALE) * xp[2] ** 2 for xp in x]
    iq = [int(np.argmax(qp)) for qp in q]
    pq = int(q[1][iq[1]] > q[0][iq[0]])
    out = {
        "num_intervals": k, "num_nodes": npts,
        "objective_kg": float(x[0][4, 0]),
        "prop1_kg": float(x[0][4, 0] - x[0][4, -1]),
        "prop2_kg": float(x[1][4, 0] - x[1][4, -1]),
        "duration1_s": dur[0], "duration2_s": dur[1],
        "iterations": int(stats["iter_count"]), "success": bool(stats["success"]),
        "status": stats["return_status"],
        "wall_time_s": t_end - t_start, "build_time_s": t_built - t_start,
        "solve_time_s": t_end - t_built,
        "max_q_pa": float(q[pq][iq[pq]]), "max_q_time_s": float(t[pq][iq[pq]]),
        "max_q_alt_m": float(x[pq][0, iq[pq]] - RE),
        "t": t, "x": tuple(x), "theta": tuple(theta),
    }
    if verify:
        out.update(reintegrate(out))
    return out


def _propagate(x0, theta, t0: float, dur: float, stage: int):
    """solve_ivp of one phase, interval by interval, with the per-interval quadratic pitch."""
    k = len(theta) // 3
    h = dur / k
    x = np.array(x0, dtype=float)
    for i in range(k):
        coeffs = np.polyfit(RADAU_C, theta[3 * i:3 * i + 3], 2)
        ti = t0 + i * h

        def rhs(t, y, c=coeffs, ti=ti):
            return rates(y, np.polyval(c, (t - ti) / h), stage)

        x = solve_ivp(rhs, (ti, ti + h), x, method="DOP853", rtol=1e-11, atol=1e-9).y[:, -1]
    return x


def reintegrate(res: dict) -> dict:
    """Final-state differences (IVP - collocation) of each phase started from its collocated start.

    Also ``chain_err_*``: phase 2 started from phase 1's propagated end minus the stage-1 dry
    mass, against the orbit target (the whole trajectory flown open loop).
    """
    out = {}
    t0 = (0.0, res["duration1_s"])
    durs = (res["duration1_s"], res["duration2_s"])
    ends = []
    for p in range(2):
        xp = res["x"][p]
        xe = _propagate(xp[:, 0], res["theta"][p], t0[p], durs[p], p)
        ends.append(xe)
        d = xe - xp[:, -1]
        out[f"err{p + 1}"] = {"alt_m": d[0], "lon_deg": np.degrees(d[1]), "v_mps": d[2],
                              "gam_deg": np.degrees(d[3]), "mass_kg": d[4]}
    start2 = ends[0] - np.array([0.0, 0.0, 0.0, 0.0, STAGES[0][0]])
    xe = _propagate(start2, res["theta"][1], t0[1], durs[1], 1)
    out["chain_err"] = {"alt_m": xe[0] - RF, "v_mps": xe[2] - VF,
                        "gam_deg": np.degrees(xe[3] - GAMF)}
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--intervals", type=int, nargs="+", default=[8, 16, 33, 66],
                        help="K, LGR intervals per phase (3K + 1 state points per phase)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--modes", nargs="+", choices=["mx", "sx"], default=["mx", "sx"],
                        help="mx: MX graph with the mapped dynamics (default); sx: expand=True")
    args = parser.parse_args(argv)

    solve_p2(4)  # warm-up outside the timings (loads the IPOPT plugin)
    print(f"P2 CasADi {ca.__version__} + IPOPT, LGR (Radau IIA) 3 points/interval, K per phase, "
          f"tol {IPOPT_TOL:g}; wall = build + solve, median of {args.repeats}")
    print(f"{'mode':4s} {'K':>3s} {'nodes':>5s} {'m0 [kg]':>13s} {'mp1 [kg]':>12s} "
          f"{'mp2 [kg]':>11s} {'t1 [s]':>9s} {'t2 [s]':>9s} {'iter':>4s} {'ok':>2s} "
          f"{'wall s':>6s} {'build s':>7s} {'solve s':>7s}")
    checks, ok = [], True
    for mode, k in ((mode, k) for mode in args.modes for k in args.intervals):
        runs = [solve_p2(k, mode=mode, verify=(i == 0 and mode == args.modes[0]))
                for i in range(args.repeats)]
        r = runs[0]
        ok &= all(x["success"] for x in runs)
        wall, build, solve = (statistics.median(x[key] for x in runs)
                              for key in ("wall_time_s", "build_time_s", "solve_time_s"))
        print(f"{mode:4s} {k:3d} {r['num_nodes']:5d} {r['objective_kg']:13.3f} "
              f"{r['prop1_kg']:12.3f} {r['prop2_kg']:11.3f} {r['duration1_s']:9.4f} "
              f"{r['duration2_s']:9.4f} {r['iterations']:4d} {'y' if r['success'] else 'n':>2s} "
              f"{wall:6.3f} {build:7.3f} {solve:7.3f}", flush=True)
        if mode == args.modes[0]:
            checks.append(r)
    if len(checks) > 1:
        a, b = checks[-2], checks[-1]
        print(f"\nrelative change of m0 from K = {a['num_intervals']} to {b['num_intervals']}: "
              f"{(b['objective_kg'] - a['objective_kg']) / b['objective_kg']:+.2e}")
    print("\nsolve_ivp re-integration of the collocated pitch per phase (IVP - collocation at "
          "the phase end); chain: both phases flown open loop, against the orbit")
    print(f"{'K':>3s} {'ph':>2s} {'d alt [m]':>11s} {'d v [m/s]':>11s} {'d gam [deg]':>12s} "
          f"{'d lon [deg]':>12s} {'d m [kg]':>10s}")
    for r in checks:
        for p in (1, 2):
            e = r[f"err{p}"]
            print(f"{r['num_intervals']:3d} {p:2d} {e['alt_m']:11.4f} {e['v_mps']:11.5f} "
                  f"{e['gam_deg']:12.6f} {e['lon_deg']:12.6f} {e['mass_kg']:10.2e}")
        c = r["chain_err"]
        print(f"{r['num_intervals']:3d} {'ch':>2s} {c['alt_m']:11.4f} {c['v_mps']:11.5f} "
              f"{c['gam_deg']:12.6f}")
    print("\nmax dynamic pressure 0.5 rho v^2 over the state points:")
    for r in checks:
        print(f"K {r['num_intervals']:3d}: {r['max_q_pa'] / 1e3:8.3f} kPa at t = "
              f"{r['max_q_time_s']:7.2f} s, h = {r['max_q_alt_m'] / 1e3:6.2f} km")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
