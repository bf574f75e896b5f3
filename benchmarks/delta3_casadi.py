"""Peer solver of the Delta III-like launch benchmark (examples/delta3_gto): CasADi + IPOPT,
inertial Cartesian states, the thrust direction a unit vector, as the benchmark is published.

No launchtraj code is used: the data below are the published ones (J. T. Betts, Practical
Methods for Optimal Control and Estimation Using Nonlinear Programming, 2nd ed., SIAM 2010,
section 6.15; M. A. Patterson and A. V. Rao, GPOPS-II, ACM TOMS 41(1), 2014: optimum final mass
7529.712 kg at t_f = 924.139 s); the Radau IIA matrices are imported from ``p1_casadi``.

Problem
-------
States r (3), v (3) in the Earth-centred inertial frame, mass m; control u (3), |u| = 1 at
every collocation point:

    r' = v,   v' = -mu r / |r|^3 + (T u + D) / m,   m' = -mdot,
    D = -1/2 rho(h) Cd S |v_r| v_r,   v_r = v - w x r,   rho = rho0 exp(-(|r| - Re) / H)

Four phases: 6 boosters + core for 75.2 s, 3 boosters + core for 75.2 s, the core to 261 s,
the upper stage to a free final time (at most its 700 s). At rest on the pad at 28.5 deg N on
the inertial x axis at t = 0 (v = w x r); r, v continuous at every phase boundary, the mass
less the dropped dry masses (6 x 2280, 3 x 2280, 8830 kg). Final conditions: the angular
momentum vector h = r x v of the target (a, e, i, RAAN) and the eccentricity vector's
components along the target's perigee and in-plane normal directions (e, 0): five smooth
equations for the five elements. Maximise the final mass.

Transcription: per phase, LGR (Radau IIA, 3 points) on K uniform intervals (3K + 1 state
points). Scaling: r / Re, v / 7.9 km/s, m / 300 t, time / 100 s. Guess: the position along the
great circle from the pad to the target's perigee with the altitude rising to the perigee's,
the velocity linear from the pad's to the perigee's, u along the guessed velocity (upward at
the start), the mass at the full-thrust rates, t_f = 924 s.

Run::

    python benchmarks/delta3_casadi.py                 # K = 13 per phase (40 state points)
    python benchmarks/delta3_casadi.py --intervals 7 13 27
"""

from __future__ import annotations

import argparse
import time

import casadi as ca
import numpy as np
from p1_casadi import RADAU_C, RADAU_D

MU, RE, OMEGA = 3.986012e14, 6378145.0, 7.29211585e-5
RHO0, H_SCALE, CD, S_REF = 1.225, 7200.0, 0.5, 4.0 * np.pi
G0 = 9.80665
# (thrust N, mass flow kg/s) of one booster, the core and the upper stage
BOOSTER = (628500.0, 17010.0 / 75.2)
CORE = (1083100.0, 95550.0 / 261.0)
UPPER = (110094.0, 16820.0 / 700.0)
M0 = 9 * 19290.0 + 104380.0 + 19300.0 + 4164.0  # 301 454 kg
DROPS = (6 * 2280.0, 3 * 2280.0, 104380.0 - 95550.0)
DURATIONS = (75.2, 75.2, 261.0 - 150.4)  # the fourth is free, at most 700 s
THRUST = (CORE[0] + 6 * BOOSTER[0], CORE[0] + 3 * BOOSTER[0], CORE[0], UPPER[0])
MDOT = (CORE[1] + 6 * BOOSTER[1], CORE[1] + 3 * BOOSTER[1], CORE[1], UPPER[1])
TARGET = {"a": 24361140.0, "e": 0.7308, "i": np.radians(28.5), "raan": np.radians(269.8),
          "aop": np.radians(130.5)}
LAT0 = np.radians(28.5)
PUBLISHED_FINAL_MASS = 7529.712412
SCALE = np.array([RE, RE, RE, 7.9e3, 7.9e3, 7.9e3, 3.0e5])
T_SCALE = 100.0


def target_frame():
    """Unit vectors to the target's perigee (P), 90 deg ahead in its plane (Q), its normal (W)
    and the magnitude of its angular momentum."""
    o, w, i = TARGET["raan"], TARGET["aop"], TARGET["i"]
    node = np.array([np.cos(o), np.sin(o), 0.0])
    normal = np.array([np.sin(i) * np.sin(o), -np.sin(i) * np.cos(o), np.cos(i)])
    ahead = np.cross(normal, node)
    p = np.cos(w) * node + np.sin(w) * ahead
    h = np.sqrt(MU * TARGET["a"] * (1.0 - TARGET["e"] ** 2))
    return p, np.cross(normal, p), normal, h


def rates(x, u, phase: int, lib=np):
    """Unscaled [r', v', m'] of one phase; x = [r (3), v (3), m]."""
    r, v, m = x[0:3], x[3:6], x[6]
    rn = lib.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
    vr = [v[0] + OMEGA * r[1], v[1] - OMEGA * r[0], v[2]]
    vrn = lib.sqrt(vr[0] ** 2 + vr[1] ** 2 + vr[2] ** 2 + 1e-12)
    q = 0.5 * RHO0 * lib.exp(-(rn - RE) / H_SCALE) * CD * S_REF * vrn
    acc = [-MU * r[k] / rn ** 3 + (THRUST[phase] * u[k] - q * vr[k]) / m for k in range(3)]
    return [v[0], v[1], v[2], *acc, -MDOT[phase]]


def _dynamics(phase: int) -> ca.Function:
    xs, u = ca.SX.sym("xs", 7), ca.SX.sym("u", 3)
    sc = ca.DM(SCALE)
    xdot = ca.vertcat(*rates(xs * sc, u, phase, lib=ca))
    return ca.Function(f"f{phase}", [xs, u], [xdot * T_SCALE / sc])


def _defects(xs, us, dur_s, k, phase):
    ncol = 3 * k
    f = _dynamics(phase).map(ncol)(xs[:, 1:], us)
    starts = xs[:, 0:ncol:3]
    pts = [xs[:, j:3 * k + 1:3] for j in (1, 2, 3)]
    out = []
    for j in range(3):
        dx = RADAU_D[j, 0] * starts + sum(RADAU_D[j, i + 1] * pts[i] for i in range(3))
        out.append(dx - (dur_s / k) * f[:, j::3])
    return ca.vec(ca.vertcat(*out))


def _guess(k):
    """(state guesses (7, 3K + 1) unscaled, control guesses (3, 3K), duration) per phase."""
    p_hat, q_hat, _, h = target_frame()
    r_p = TARGET["a"] * (1.0 - TARGET["e"])
    r0 = RE * np.array([np.cos(LAT0), 0.0, np.sin(LAT0)])
    v0 = np.cross([0.0, 0.0, OMEGA], r0)
    vf = (h / r_p) * q_hat
    angle = np.arccos(r0 @ p_hat / RE)
    axis = np.cross(r0, p_hat)
    axis /= np.linalg.norm(axis)
    t_f = 924.0
    tau = np.concatenate([[0.0], (np.arange(k)[:, None] + RADAU_C[None, :]).ravel() / k])
    starts = np.concatenate([[0.0], np.cumsum(DURATIONS)])
    out, m = [], M0
    for ph in range(4):
        dur = DURATIONS[ph] if ph < 3 else t_f - starts[3]
        t = starts[ph] + dur * tau
        s = t / t_f
        th = angle * s
        d = (np.cos(th)[:, None] * (r0 / RE) + np.sin(th)[:, None] * np.cross(axis, r0 / RE))
        r = d * (RE + (r_p - RE) * np.sqrt(s))[:, None]
        v = v0 + (vf - v0) * s[:, None] + 300.0 * d * (1.0 - s)[:, None]
        mass = m - MDOT[ph] * (t - starts[ph])
        u = v / np.linalg.norm(v, axis=1)[:, None]
        out.append((np.column_stack([r, v, mass]).T, u[1:].T, dur))
        m = mass[-1] - (DROPS[ph] if ph < 3 else 0.0)
    return out


def solve_delta3(num_intervals: int = 13) -> dict:
    """Build and solve with K = ``num_intervals`` intervals per phase; returns final_mass_kg,
    final_time_s, iterations, success, status, build_time_s, solve_time_s, wall_time_s,
    num_nodes (per phase, 3K + 1)."""
    t_start = time.perf_counter()
    k = num_intervals
    npts, ncol = 3 * k + 1, 3 * k
    xs = [ca.MX.sym(f"X{p}", 7, npts) for p in range(4)]
    us = [ca.MX.sym(f"U{p}", 3, ncol) for p in range(4)]
    t4 = ca.MX.sym("T4")
    sc = ca.DM(SCALE)
    g, lbg, ubg = [], [], []

    def eq(expr):
        g.append(expr)
        lbg.append(np.zeros(expr.shape[0]))
        ubg.append(np.zeros(expr.shape[0]))

    for p in range(4):
        dur = DURATIONS[p] / T_SCALE if p < 3 else t4
        eq(_defects(xs[p], us[p], dur, k, p))
        norm = ca.sum1(us[p] ** 2)  # |u| = 1 at every collocation point
        eq(ca.vec(norm - 1.0))
        if p < 3:
            drop = ca.DM([0, 0, 0, 0, 0, 0, DROPS[p]])
            eq(xs[p + 1][:, 0] - (xs[p][:, -1] * sc - drop) / sc)
    p_hat, q_hat, _, h = target_frame()
    w_hat = target_frame()[2]
    xf = xs[3][:, -1] * sc
    rf, vf = xf[0:3], xf[3:6]
    hv = ca.cross(rf, vf)
    ev = ca.cross(vf, hv) / MU - rf / ca.norm_2(rf)
    eq(ca.vertcat((hv - h * ca.DM(w_hat)) / 1e9,
                  ca.dot(ev, ca.DM(p_hat)) - TARGET["e"], ca.dot(ev, ca.DM(q_hat))))
    w = ca.vertcat(*[ca.veccat(xs[p], us[p]) for p in range(4)], t4)
    r0 = RE * np.array([np.cos(LAT0), 0.0, np.sin(LAT0)])
    x0 = np.concatenate([r0, np.cross([0.0, 0.0, OMEGA], r0), [M0]]) / SCALE
    lbx, ubx, w0 = [], [], []
    for p, (xg, ug, dur) in enumerate(_guess(k)):
        lo = np.tile(np.array([-2.0] * 6 + [1e3 / SCALE[6]])[:, None], (1, npts))
        hi = np.tile(np.array([2.0] * 6 + [M0 / SCALE[6]])[:, None], (1, npts))
        if p == 0:
            lo[:, 0] = hi[:, 0] = x0
        lbx += [lo.ravel(order="F"), np.full(3 * ncol, -1.1)]
        ubx += [hi.ravel(order="F"), np.full(3 * ncol, 1.1)]
        w0 += [(xg / SCALE[:, None]).ravel(order="F"), ug.ravel(order="F")]
    lbx.append([1.0 / T_SCALE])
    ubx.append([700.0 / T_SCALE])
    w0.append([_guess(k)[3][2] / T_SCALE])
    opts = {"print_time": False, "ipopt": {"tol": 1e-8, "print_level": 0, "sb": "yes",
                                           "max_iter": 3000}}
    solver = ca.nlpsol("delta3", "ipopt", {"x": w, "f": -xs[3][6, -1], "g": ca.vertcat(*g)},
                       opts)
    t_built = time.perf_counter()
    sol = solver(x0=np.concatenate(w0), lbx=np.concatenate(lbx), ubx=np.concatenate(ubx),
                 lbg=np.concatenate(lbg), ubg=np.concatenate(ubg))
    t_end = time.perf_counter()
    stats = solver.stats()
    wv = np.asarray(sol["x"]).ravel()
    return {"final_mass_kg": float(-sol["f"]) * SCALE[6],
            "final_time_s": float(sum(DURATIONS) + wv[-1] * T_SCALE),
            "iterations": int(stats["iter_count"]), "success": bool(stats["success"]),
            "status": stats["return_status"], "build_time_s": t_built - t_start,
            "solve_time_s": t_end - t_built, "wall_time_s": t_end - t_start,
            "num_nodes": npts}


def main(argv=None):
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--intervals", type=int, nargs="+", default=[13])
    args = ap.parse_args(argv)
    for k in args.intervals:
        r = solve_delta3(k)
        print(f"K = {k} ({r['num_nodes']} points per phase): {r['status']}, "
              f"{r['iterations']} iterations, final mass {r['final_mass_kg']:.3f} kg "
              f"(published {PUBLISHED_FINAL_MASS:.3f}), t_f {r['final_time_s']:.2f} s, "
              f"build {r['build_time_s']:.2f} s + solve {r['solve_time_s']:.2f} s")


if __name__ == "__main__":
    main()
