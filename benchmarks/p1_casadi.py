"""Peer solver for benchmark P1 (the seed's SSTO, free pitch): CasADi + IPOPT, LGR collocation.

An independent reference written the idiomatic fast CasADi way, to compare launchtraj's Dymos
problem against: the same physics, one ``casadi.Function`` for the dynamics mapped over all
collocation points (``.map``), and ``nlpsol('ipopt')`` with CasADi's exact Hessian of the
Lagrangian. No launchtraj code is used.

Problem P1
----------
2D equatorial rotating-planet point mass, eastward launch; states r, lon, v (relative to the
rotating planet), gam (flight-path angle), m; control theta (thrust pitch above the local
horizontal, in [-90, 90] deg)::

    r'   = v sin(gam)
    lon' = v cos(gam) / r
    v'   = (T cos(theta - gam) - D) / m + (w^2 r - g) sin(gam)
    gam' = T sin(theta - gam) / (m v) + (w^2 r - g) cos(gam) / v + 2 w + v cos(gam) / r
    m'   = -mdot

g = GM/r^2, exponential atmosphere (rho = 1.225 exp(-h/8400), p = 101325 exp(-h/8400)),
D = 0.5 rho v^2 Cd S, T = g0 Isp mdot - Ae p. Start: r = Re, lon = 0, v = 10 m/s,
gam = 89.9 deg, free mass. End: r = Re + 200 km, v = sqrt(GM/r) - w r, gam = 0, m = 35 t.
Minimise the initial mass; the final time is free (it equals (m0 - 35 t) / mdot).

Transcription and node count
----------------------------
Radau IIA / LGR collocation, K uniform intervals of 3 collocation points each (c = (4 - sqrt 6)/10,
(4 + sqrt 6)/10, 1; a degree-3 state polynomial per interval through its start point and the
3 collocation points), the same local scheme as Dymos' Radau transcription of order 3 on equal
segments. States live at the 3K + 1 distinct time points (interval starts + collocation points,
the end of an interval being the start of the next), the control at the 3K collocation points.

``num_nodes`` N counts the distinct state points: K = round((N - 1) / 3), giving 3K + 1 points
(N = 50 -> K = 16, 49 points; 100 -> 33, 100; 200 -> 66, 199; 400 -> 133, 400). Dymos' Radau
timeseries of K order-3 segments has 4K rows (segment ends duplicated) for the same 3K + 1
distinct points; ``solve_p1`` returns K and both counts so the sides can be matched exactly
(pass ``num_intervals`` to choose K directly).

Two CasADi builds of the same NLP are timed: ``mx`` (default) keeps an MX graph around the mapped
SX dynamics, so derivatives are generated once for the point function and evaluated through the
map; ``sx`` passes ``expand=True`` and unrolls everything to SX. ``sx`` iterates ~2x faster, but
building its symbolic Hessian costs more than IPOPT's whole solve (at 400 nodes 0.7-1.1 s build vs
~0.06 s for ``mx``), so ``mx`` has the lower build + solve time at every N measured.

Scaling: r / Re, lon [rad], v / 7.8 km/s, gam [rad], m / 500 t, time / 200 s; the NLP has the
scaled values as variables (the objective is m0 / 500 t). IPOPT: tol = 1e-8 (the default
acceptable-tolerance settings and MUMPS), print_level 0.

Initial guess: states linear in time between the initial and final conditions (m0 = 470 t,
lon from 0 to 0.1 rad since its end is free), tf = 220 s, pitch linear from 89 deg to -30 deg.

Check: the optimal pitch (per interval, the degree-2 polynomial through its 3 collocation values,
which is what the collocation implies) is re-integrated with scipy ``solve_ivp`` (DOP853,
rtol 1e-11) from the optimal initial state; the final-state differences are reported.

Run::

    python benchmarks/p1_casadi.py            # 50, 100, 200, 400 nodes, median of 3, both modes
    python benchmarks/p1_casadi.py --repeats 1 --nodes 50 100 --modes mx

Timings exclude imports and one warm-up solve (loading the IPOPT plugin).
"""

from __future__ import annotations

import argparse
import statistics
import time

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

# Planet, atmosphere (model b) and vehicle of P1.
GM = 3.986004e14  # m^3/s^2
RE = 6378.135e3  # m
OMEGA = 7.2921159e-5  # rad/s
G0 = 9.80665  # m/s^2, only in the Isp -> exhaust speed conversion
RHO0, P0, H_SCALE = 1.225, 101325.0, 8400.0  # kg/m^3, Pa, m
M_DRY = 35_000.0  # kg
MDOT = 1990.0  # kg/s
ISP = 400.0  # s
S_REF = 37.5  # m^2
A_EXIT = 10.0  # m^2
CD = 0.5

R0, LON0, V0, GAM0 = RE, 0.0, 10.0, np.radians(89.9)
RF = RE + 200e3
VF = np.sqrt(GM / RF) - OMEGA * RF
GAMF = 0.0

# Scales of the NLP variables: x_scaled = x / X_SCALE, t = tau * T_SCALE.
X_SCALE = np.array([RE, 1.0, 7.8e3, 1.0, 5e5])
T_SCALE = 200.0

IPOPT_TOL = 1e-8

# Radau IIA, 3 stages: collocation abscissae on [0, 1] and the 3x4 differentiation matrix that
# maps the values at (0, c1, c2, c3) to the derivative of their interpolating cubic at c1..c3.
RADAU_C = np.array([(4 - np.sqrt(6)) / 10, (4 + np.sqrt(6)) / 10, 1.0])
_TAU = np.concatenate(([0.0], RADAU_C))


def _lagrange_derivative_matrix(nodes, points):
    """D[j, k] = l_k'(points[j]) for the Lagrange basis l_k on ``nodes``."""
    d = np.empty((len(points), len(nodes)))
    for k in range(len(nodes)):
        others = np.delete(nodes, k)
        coeffs = np.poly(others) / np.prod(nodes[k] - others)
        d[:, k] = np.polyval(np.polyder(coeffs), points)
    return d


RADAU_D = _lagrange_derivative_matrix(_TAU, RADAU_C)


def dynamics_numpy(x, theta):
    """Unscaled state rates for scipy (x = [r, lon, v, gam, m], theta in rad)."""
    r, _, v, gam, m = x
    h = r - RE
    rho = RHO0 * np.exp(-h / H_SCALE)
    p = P0 * np.exp(-h / H_SCALE)
    thrust = G0 * ISP * MDOT - A_EXIT * p
    drag = 0.5 * rho * v * v * CD * S_REF
    g = GM / r**2
    cen = OMEGA**2 * r - g
    return np.array([
        v * np.sin(gam),
        v * np.cos(gam) / r,
        (thrust * np.cos(theta - gam) - drag) / m + cen * np.sin(gam),
        thrust * np.sin(theta - gam) / (m * v) + cen * np.cos(gam) / v + 2 * OMEGA
        + v * np.cos(gam) / r,
        -MDOT,
    ])


def _dynamics_function():
    """Scaled dynamics d(x_scaled)/d(t / T_SCALE) as one SX casadi.Function."""
    xs = ca.SX.sym("xs", 5)
    theta = ca.SX.sym("theta")
    x = xs * ca.DM(X_SCALE)
    r, v, gam, m = x[0], x[2], x[3], x[4]
    h = r - RE
    rho = RHO0 * ca.exp(-h / H_SCALE)
    p = P0 * ca.exp(-h / H_SCALE)
    thrust = G0 * ISP * MDOT - A_EXIT * p
    drag = 0.5 * rho * v * v * CD * S_REF
    g = GM / r**2
    cen = OMEGA**2 * r - g
    xdot = ca.vertcat(
        v * ca.sin(gam),
        v * ca.cos(gam) / r,
        (thrust * ca.cos(theta - gam) - drag) / m + cen * ca.sin(gam),
        thrust * ca.sin(theta - gam) / (m * v) + cen * ca.cos(gam) / v + 2 * OMEGA
        + v * ca.cos(gam) / r,
        -MDOT,
    )
    return ca.Function("f", [xs, theta], [xdot * T_SCALE / ca.DM(X_SCALE)], ["xs", "theta"],
                       ["xsdot"])


def intervals_for(num_nodes: int) -> int:
    """Number of 3-point LGR intervals K whose 3K + 1 distinct points are closest to num_nodes."""
    return max(1, round((num_nodes - 1) / 3))


def solve_p1(num_nodes: int, num_intervals: int | None = None, expand: bool = False,
             verify: bool = False) -> dict:
    """Build and solve P1 on K = intervals_for(num_nodes) LGR intervals (3 points each).

    ``expand=False`` (default) keeps the NLP as an MX graph around the mapped SX dynamics, whose
    derivatives CasADi builds once per point function; ``expand=True`` unrolls everything to SX
    (faster IPOPT iterations, but the symbolic Hessian of the unrolled graph costs more to build
    than it saves here: see the module docstring).

    Returns objective_kg (initial mass), final_time_s, iterations, success, status,
    wall_time_s (build + solve), build_time_s, solve_time_s, num_intervals, num_nodes (distinct
    state points, 3K + 1), dymos_rows (4K), and with ``verify`` the re-integration errors.
    """
    t_start = time.perf_counter()
    k = num_intervals if num_intervals is not None else intervals_for(num_nodes)
    npts = 3 * k + 1
    ncol = 3 * k

    xs = ca.MX.sym("X", 5, npts)  # scaled states at the distinct points
    us = ca.MX.sym("U", 1, ncol)  # pitch [rad] at the collocation points
    tfs = ca.MX.sym("tf")  # final time / T_SCALE

    fmap = _dynamics_function().map(ncol)
    f = fmap(xs[:, 1:], us)  # 5 x 3K, stage j of interval i in column 3i + j
    starts = xs[:, 0:ncol:3]
    stages = [xs[:, j:npts:3] for j in (1, 2, 3)]
    defects = []
    for j in range(3):  # the 3 Radau stages, each vectorised over all K intervals
        dx = RADAU_D[j, 0] * starts + sum(RADAU_D[j, i + 1] * stages[i] for i in range(3))
        defects.append(dx - (tfs / k) * f[:, j::3])
    # Interleave stage defects so each interval's rows are adjacent (banded KKT ordering).
    g = ca.vec(ca.vertcat(*defects))

    w = ca.veccat(xs, us, tfs)
    nlp = {"x": w, "f": xs[4, 0], "g": g}
    opts = {"expand": expand, "print_time": False,
            "ipopt": {"tol": IPOPT_TOL, "print_level": 0, "sb": "yes", "max_iter": 3000}}
    solver = ca.nlpsol("p1", "ipopt", nlp, opts)

    # Bounds (scaled). Free: lon, m0, gam inside (-90, 90) deg, v above 1 m/s.
    inf = np.inf
    lbx_x = np.tile(np.array([[RE / RE], [-inf], [1.0 / X_SCALE[2]], [-np.pi / 2],
                              [M_DRY / X_SCALE[4]]]), (1, npts))
    ubx_x = np.tile(np.array([[(RF + 50e3) / RE], [inf], [1.2e4 / X_SCALE[2]], [np.pi / 2],
                              [2e6 / X_SCALE[4]]]), (1, npts))
    x0 = np.array([R0, LON0, V0, GAM0]) / X_SCALE[:4]
    xf = np.array([RF, VF, GAMF, M_DRY]) / X_SCALE[[0, 2, 3, 4]]
    lbx_x[:4, 0] = ubx_x[:4, 0] = x0
    lbx_x[[0, 2, 3, 4], -1] = ubx_x[[0, 2, 3, 4], -1] = xf
    lbx = np.concatenate([lbx_x.ravel(order="F"), np.full(ncol, -np.pi / 2), [50.0 / T_SCALE]])
    ubx = np.concatenate([ubx_x.ravel(order="F"), np.full(ncol, np.pi / 2), [1000.0 / T_SCALE]])

    # Initial guess: linear in normalised time.
    tau_pts = np.concatenate([[0.0], (np.arange(k)[:, None] + RADAU_C[None, :]).ravel() / k])
    guess_0 = np.array([R0, LON0, V0, GAM0, 470e3]) / X_SCALE
    guess_f = np.array([RF, 0.1, VF, GAMF, M_DRY]) / X_SCALE
    xg = guess_0[:, None] + (guess_f - guess_0)[:, None] * tau_pts[None, :]
    ug = np.radians(89.0 + (-30.0 - 89.0) * tau_pts[1:])
    w0 = np.concatenate([xg.ravel(order="F"), ug, [220.0 / T_SCALE]])
    t_built = time.perf_counter()

    sol = solver(x0=w0, lbx=lbx, ubx=ubx, lbg=0, ubg=0)
    t_end = time.perf_counter()
    stats = solver.stats()

    wopt = np.asarray(sol["x"]).ravel()
    xopt = wopt[:5 * npts].reshape((5, npts), order="F") * X_SCALE[:, None]
    uopt = wopt[5 * npts:5 * npts + ncol]
    tf = wopt[-1] * T_SCALE
    out = {
        "num_intervals": k, "num_nodes": npts, "dymos_rows": 4 * k,
        "objective_kg": float(xopt[4, 0]), "final_time_s": float(tf),
        "iterations": int(stats["iter_count"]), "success": bool(stats["success"]),
        "status": stats["return_status"],
        "wall_time_s": t_end - t_start, "build_time_s": t_built - t_start,
        "solve_time_s": t_end - t_built,
        "t": tau_pts * tf, "x": xopt, "theta": uopt,
    }
    if verify:
        out.update(reintegrate(out))
    return out


def reintegrate(res: dict) -> dict:
    """Propagate the optimal pitch with solve_ivp; final-state differences to the collocation.

    The pitch inside interval i is the quadratic through its 3 collocation values (the control
    representation of 3-stage Radau collocation); each interval is integrated separately so the
    control is smooth in every solve_ivp call.
    """
    k, tf = res["num_intervals"], res["final_time_s"]
    h = tf / k
    x = res["x"][:, 0].copy()
    for i in range(k):
        coeffs = np.polyfit(RADAU_C, res["theta"][3 * i:3 * i + 3], 2)
        t0 = i * h

        def rhs(t, y, c=coeffs, t0=t0):
            return dynamics_numpy(y, np.polyval(c, (t - t0) / h))

        sol = solve_ivp(rhs, (t0, t0 + h), x, method="DOP853", rtol=1e-11, atol=1e-9)
        x = sol.y[:, -1]
    xc = res["x"][:, -1]
    return {
        "ivp_final": x,
        "err_alt_m": float(x[0] - xc[0]),
        "err_v_mps": float(x[2] - xc[2]),
        "err_gam_deg": float(np.degrees(x[3] - xc[3])),
        "err_lon_deg": float(np.degrees(x[1] - xc[1])),
        "err_mass_kg": float(x[4] - xc[4]),
        "err_target_alt_m": float(x[0] - RF),
        "err_target_v_mps": float(x[2] - VF),
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--nodes", type=int, nargs="+", default=[50, 100, 200, 400])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--modes", nargs="+", choices=["mx", "sx"], default=["mx", "sx"],
                        help="mx: MX graph with the mapped dynamics (default); sx: expand=True")
    args = parser.parse_args(argv)

    # Warm-up outside the timings: loads the IPOPT plugin and CasADi's lazily built parts once
    # (the counterpart of the excluded imports).
    solve_p1(4)
    print(f"P1 CasADi {ca.__version__} + IPOPT, LGR (Radau IIA) 3 points/interval, "
          f"tol {IPOPT_TOL:g}; wall = build + solve, median of {args.repeats}")
    hdr = (f"{'mode':4s} {'N req':>5s} {'K':>4s} {'nodes':>5s} {'rows4K':>6s} {'m0 [kg]':>14s} "
           f"{'tf [s]':>10s} {'iter':>5s} {'ok':>3s} {'wall s':>7s} {'build s':>7s} "
           f"{'solve s':>7s}")
    print(hdr)
    checks = []
    for mode, n in ((mode, n) for mode in args.modes for n in args.nodes):
        runs = [solve_p1(n, expand=(mode == "sx"), verify=(i == 0 and mode == args.modes[0]))
                for i in range(args.repeats)]
        r = runs[0]
        wall = statistics.median(x["wall_time_s"] for x in runs)
        build = statistics.median(x["build_time_s"] for x in runs)
        solve = statistics.median(x["solve_time_s"] for x in runs)
        print(f"{mode:4s} {n:5d} {r['num_intervals']:4d} {r['num_nodes']:5d} {r['dymos_rows']:6d} "
              f"{r['objective_kg']:14.3f} {r['final_time_s']:10.4f} {r['iterations']:5d} "
              f"{'y' if r['success'] else 'n':>3s} {wall:7.3f} {build:7.3f} {solve:7.3f}",
              flush=True)
        if mode == args.modes[0]:
            checks.append(r)
    print("\nsolve_ivp re-integration of the collocated pitch (IVP - collocation at tf):")
    print(f"{'nodes':>5s} {'d alt [m]':>11s} {'d v [m/s]':>11s} {'d gam [deg]':>12s} "
          f"{'d lon [deg]':>12s} {'d m [kg]':>10s}")
    for r in checks:
        print(f"{r['num_nodes']:5d} {r['err_alt_m']:11.4f} {r['err_v_mps']:11.5f} "
              f"{r['err_gam_deg']:12.6f} {r['err_lon_deg']:12.6f} {r['err_mass_kg']:10.2e}")


if __name__ == "__main__":
    main()
