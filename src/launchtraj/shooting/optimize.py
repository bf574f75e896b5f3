"""COBYLA optimization of the seed's design vector (seed sections 6.8 and 7.1).

Design vector (seed eq 6.32) ``DesignParameters``, normalized to [0, 1] by the bounds of seed
table 5 (``DESIGN_BOUNDS``: the declared bounds of ``launchtraj.mission.design`` with table 5's
decay duration and propellant mass). Objective: the propellant mass m_p (seed eq 6.33: with
burnout at propellant exhaustion J = m(t_f) - m_e = m_p), normalized the same way. Constraints: the
final radius, relative speed and flight-path angle within tolerances of their targets, each as
two one-sided inequalities scaled by the tolerance (seed eq 6.40: c_i >= 0)::

    1 - (x - x_target) / tol >= 0,   1 + (x - x_target) / tol >= 0

``converged`` in the result requires both COBYLA's success flag and these constraints met to
``catol`` (default 1e-3, in units of the tolerance: 2 m of the 2 km radius tolerance).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

from launchtraj.constants import EARTH, Planet
from launchtraj.mission.design import DESIGN_PARAMETERS
from launchtraj.shooting.propagate import (
    DEG,
    DESIGN_KEYS,
    SEED_TABLE5_GUESS,
    DesignParameters,
    ShootingHistory,
    propagate,
)
from launchtraj.shooting.rhs import AscentRHS
from launchtraj.shooting.vehicle import SEED_SSTO, SingleStageVehicle

SEED_TABLE5_UPPER = {"decay_duration_s": 25.0}
"""Where seed table 5 bounds a declared parameter differently from the declaration
(``launchtraj.mission.design``, which takes the 80 s of the seed's pseudospectral run for the
decay duration): the seed's shooting keeps table 5's 25 s."""

SEED_TABLE5_PROPELLANT_BOUNDS_KG = (370.0e3, 800.0e3)
"""Propellant mass bounds of seed table 5 [kg] (the stage's, not a declared parameter)."""


def design_bounds(upper: dict | None = None, propellant=SEED_TABLE5_PROPELLANT_BOUNDS_KG):
    """Bounds (8, 2) of the design vector in SI units, rows in the order of
    ``DesignParameters.NAMES``: the declared bounds (``upper`` replacing upper bounds, in the
    keys' units), then ``propellant``."""
    upper = upper or {}
    rows = []
    for key in DESIGN_KEYS:
        p = DESIGN_PARAMETERS[key]
        rows.append([p.lower * p.factor, upper.get(key, p.upper) * p.factor])
    return np.array([*rows, list(propellant)], dtype=float)


DESIGN_BOUNDS = design_bounds(SEED_TABLE5_UPPER)
"""Bounds of seed table 5 in SI units, rows in the order of ``DesignParameters.NAMES``: the
declaration's, with table 5's decay duration and propellant mass bounds."""


@dataclass(frozen=True)
class FinalConditions:
    """Targets and tolerances of the final boundary conditions (seed table 3).

    radius [m], speed [m/s] (relative to the rotating planet), flight_path_angle [rad] and
    their tolerances; the defaults are table 3's 2 km, 500 m/s and 15 deg.
    """

    radius: float
    speed: float
    flight_path_angle: float = 0.0
    tol_radius: float = 2.0e3
    tol_speed: float = 500.0
    tol_flight_path_angle: float = 15.0 * DEG

    @classmethod
    def circular_orbit(cls, altitude: float = 200.0e3, planet: Planet = EARTH,
                       speed_convention: str = "orbit", **tolerances) -> FinalConditions:
        """Circular equatorial orbit flown eastward at ``altitude``.

        speed_convention 'orbit': relative speed sqrt(mu/r) - w r (7304.58 m/s at 200 km);
        'seed': sqrt(mu/r) - w R_e, the seed's 7319.16 m/s (table 3), which is 14.6 m/s above
        the circular-orbit relative speed.
        """
        r = planet.radius + altitude
        v_in = np.sqrt(planet.mu / r)
        if speed_convention == "orbit":
            v = v_in - planet.rotation_rate * r
        elif speed_convention == "seed":
            v = v_in - planet.rotation_rate * planet.radius
        else:
            raise ValueError("speed_convention must be 'orbit' or 'seed'")
        return cls(radius=r, speed=float(v), flight_path_angle=0.0, **tolerances)

    def constraints(self, final_state: dict) -> np.ndarray:
        """Six values, all >= 0 when the final state is within tolerance."""
        e = np.array([(final_state["radius"] - self.radius) / self.tol_radius,
                      (final_state["speed"] - self.speed) / self.tol_speed,
                      (final_state["flight_path_angle"] - self.flight_path_angle)
                      / self.tol_flight_path_angle])
        return np.concatenate([1.0 - e, 1.0 + e])


@dataclass
class ShootingResult:
    """Outcome of ``optimize``.

    converged : COBYLA success and all final conditions met.
    success, message : COBYLA's flag and message. nfev : trajectory evaluations.
    design : best DesignParameters. final_state : its final state (SI). constraints : the six
    constraint values at the optimum (>= -catol feasible). wall_time [s]. history : its propagation.
    evaluations : (m_p [kg], max constraint violation) per evaluation.
    status : COBYLA's status code. x : the optimum's normalized design vector (in [0, 1]).
    """

    converged: bool
    success: bool
    constraints_satisfied: bool
    message: str
    nfev: int
    design: DesignParameters
    final_state: dict
    constraints: np.ndarray
    wall_time: float
    history: ShootingHistory
    evaluations: list = field(default_factory=list)
    status: int | None = None
    x: np.ndarray | None = None


def to_normalized(design: DesignParameters, bounds=DESIGN_BOUNDS) -> np.ndarray:
    return (design.as_array() - bounds[:, 0]) / (bounds[:, 1] - bounds[:, 0])


def from_normalized_x(x) -> np.ndarray:
    """The normalized vector as evaluated (clipped to [0, 1])."""
    return np.clip(np.asarray(x, dtype=float), 0.0, 1.0)


def from_normalized(x, bounds=DESIGN_BOUNDS) -> DesignParameters:
    # PRIMA's COBYLA may step slightly outside the bounds: evaluate at the clipped point.
    x = from_normalized_x(x)
    return DesignParameters.from_array(bounds[:, 0] + x * (bounds[:, 1] - bounds[:, 0]))


def optimize(initial: DesignParameters = SEED_TABLE5_GUESS,
             vehicle: SingleStageVehicle = SEED_SSTO, planet: Planet = EARTH,
             target: FinalConditions | None = None, bounds=DESIGN_BOUNDS,
             maxiter: int = 1000, rhobeg: float = 0.05, tol: float = 1e-4,
             catol: float = 1e-3, propagate_options: dict | None = None,
             rhs: AscentRHS | None = None, callback=None) -> ShootingResult:
    """Minimize m_p subject to the final conditions with COBYLA (scipy, PRIMA implementation).

    Parameters
    ----------
    initial : DesignParameters
        Starting design (default: seed table 5).
    target : FinalConditions
        Default: 200 km circular orbit, circular-orbit relative speed, table 3 tolerances.
    bounds : ndarray (8, 2)
        Normalization and bounds of the design vector (default seed table 5).
    maxiter, rhobeg, tol
        COBYLA budget of function evaluations, initial and final trust-region radius in
        normalized units.
    catol : float
        Accepted constraint violation, in units of each tolerance (COBYLA's ``catol`` too).
    propagate_options : dict
        Keyword arguments for ``propagate`` (e.g. ``max_step``, ``gravity_turn_altitude``).
    rhs : AscentRHS, optional
        The right-hand sides to fly with (default: ``vehicle`` in ``planet`` with
        ``propagate_options['atmosphere_model']``); a mission's models need their own.
    callback : callable, optional
        Called as ``callback(count, design, final_state, constraints)`` after every new
        trajectory evaluation (progress reports).
    """
    target = target or FinalConditions.circular_orbit(planet=planet)
    opts = {"dense_output": False, **(propagate_options or {})}
    opts["raise_on_failure"] = False
    model = opts.pop("atmosphere_model", "standard")
    rhs = rhs or AscentRHS(vehicle, planet, model)
    bounds = np.asarray(bounds, dtype=float)
    span = bounds[7, 1] - bounds[7, 0]
    cache: dict = {}
    evaluations: list = []

    def evaluate(x):
        key = np.asarray(x, dtype=float).tobytes()
        if key not in cache:
            design = from_normalized(x, bounds)
            hist = propagate(design, vehicle, planet, rhs=rhs, **opts)
            c = target.constraints(hist.final_state)
            if not hist.ok:
                c = np.minimum(c, -1.0)
            cache.clear()
            cache[key] = (design, hist, c)
            evaluations.append((design.m_p, float(max(0.0, -c.min()))))
            if callback is not None:
                callback(len(evaluations), design, hist.final_state, c)
        return cache[key]

    def objective(x):
        return (evaluate(x)[0].m_p - bounds[7, 0]) / span

    def constraint(x):
        return evaluate(x)[2]

    x0 = to_normalized(initial, bounds)
    t0 = time.perf_counter()
    res = minimize(objective, x0, method="COBYLA",
                   constraints=[{"type": "ineq", "fun": constraint}],
                   bounds=[(0.0, 1.0)] * 8,
                   options={"maxiter": maxiter, "rhobeg": rhobeg, "tol": tol, "catol": catol})
    wall = time.perf_counter() - t0
    design, hist, c = evaluate(res.x)
    feasible = bool(hist.ok and np.all(c >= -catol))
    return ShootingResult(converged=bool(res.success) and feasible, success=bool(res.success),
                          constraints_satisfied=feasible, message=str(res.message),
                          nfev=len(evaluations), design=design,
                          final_state=hist.final_state, constraints=c, wall_time=wall,
                          history=hist, evaluations=evaluations,
                          status=int(getattr(res, "status", -1)), x=from_normalized_x(res.x))
