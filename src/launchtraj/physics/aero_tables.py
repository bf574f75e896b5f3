"""Aerodynamic coefficient tables: CSV loading, validation and smooth evaluation.

Two table kinds:

- ``DragCoefficientTable``: zero-lift Cd(Mach), interpolated with PCHIP (``Pchip1D``): C1 and
  shape preserving, so the curve never overshoots the transonic peak (a not-a-knot cubic spline,
  as MatRockSim's ``interp1(..., 'spline')`` uses, does). Held flat beyond the table ends.
- ``AeroCoefficientTable2D``: Cd and Cl over a rectangular (Mach, angle of attack) grid,
  interpolated with OpenMDAO's Akima ``InterpND`` and held flat beyond the grid.

Why ``InterpND`` and not ``om.MetaModelStructuredComp``: the kernel must be callable without
OpenMDAO by the single-shooting propagator (one kernel per relation), so the interpolator is a
plain object built once per table and evaluated by the kernel; MetaModelStructuredComp is a
component and exists only inside a Problem.

CSV format: ``#`` comment lines (provenance) and blank lines are ignored; the first other line is
the header naming the columns; then one row per table point. Errors name the file and line.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

import numpy as np
from openmdao.components.interp_util.interp import InterpND

from launchtraj.physics.tables import Pchip1D

DEFAULT_DRAG_TABLE_PATH = Path(__file__).resolve().parents[1] / "data" / "cd_mach_m5_launcher.csv"
"""Shipped zero-lift Cd(Mach): ISAS M-V launcher (MatRockSim ``aerodynamics/cd_Rocket.m``)."""

AKIMA_MIN_POINTS = 5
"""OpenMDAO's Akima interpolation needs at least 5 points per axis."""


class AeroTableError(ValueError):
    """An aerodynamic table file is missing or malformed; the message names file and line."""


# ---------------------------------------------------------------------------------- CSV reading
def _read_csv(path, columns: tuple[str, ...]):
    """Return ``(data (n, len(columns)), line_numbers (n,))`` in the order of ``columns``."""
    path = Path(path)
    if not path.is_file():
        raise AeroTableError(f"aerodynamic table file not found: {path}")
    header = None
    rows, lines = [], []
    with path.open(encoding="utf-8") as fh:
        for lineno, raw in enumerate(fh, start=1):
            text = raw.strip()
            if not text or text.startswith("#"):
                continue
            fields = [f.strip() for f in text.split(",")]
            if header is None:
                header = [f.lower() for f in fields]
                missing = [c for c in columns if c not in header]
                if missing or len(set(header)) != len(header):
                    raise AeroTableError(
                        f"{path}, line {lineno}: header {fields} must name the columns "
                        f"{list(columns)} once each (missing: {missing})")
                order = [header.index(c) for c in columns]
                continue
            if len(fields) != len(header):
                raise AeroTableError(f"{path}, line {lineno}: expected {len(header)} "
                                     f"comma-separated values {header}, found {len(fields)}")
            try:
                values = [float(fields[i]) for i in order]
            except ValueError:
                raise AeroTableError(f"{path}, line {lineno}: non-numeric value in "
                                     f"{[fields[i] for i in order]}") from None
            if not np.all(np.isfinite(values)):
                raise AeroTableError(f"{path}, line {lineno}: non-finite value in "
                                     f"{dict(zip(columns, values))}")
            rows.append(values)
            lines.append(lineno)
    if header is None:
        raise AeroTableError(f"{path}: no header line (expected columns {list(columns)})")
    return np.array(rows, dtype=float).reshape(-1, len(columns)), np.array(lines, dtype=int)


def _check_increasing(path, name, values, lines):
    """Strictly increasing axis values, with file and line of the first violation."""
    for k in range(1, values.size):
        if values[k] == values[k - 1]:
            raise AeroTableError(f"{path}, line {lines[k]}: duplicate {name} {values[k]:g} "
                                 f"(also on line {lines[k - 1]})")
        if values[k] < values[k - 1]:
            raise AeroTableError(f"{path}, line {lines[k]}: {name} {values[k]:g} is below the "
                                 f"previous {values[k - 1]:g} (line {lines[k - 1]}); {name} "
                                 "must be strictly increasing")


def _check_nonnegative(path, name, values, lines):
    bad = np.flatnonzero(values < 0.0)
    if bad.size:
        k = bad[0]
        raise AeroTableError(f"{path}, line {lines[k]}: negative {name} {values[k]:g}; a drag "
                             "coefficient must be >= 0")


# ---------------------------------------------------------------------------------- 1D Cd(Mach)
class DragCoefficientTable:
    """Zero-lift drag coefficient versus Mach number, PCHIP-interpolated, flat beyond the ends.

    Parameters
    ----------
    mach, drag_coefficient : array_like
        Strictly increasing Mach numbers (>= 2) and Cd >= 0 at them.
    source : str
        Where the data came from (file path or description), for messages and reports.
    """

    def __init__(self, mach, drag_coefficient, source: str = "<arrays>"):
        self.mach = np.asarray(mach, dtype=float)
        self.drag_coefficient = np.asarray(drag_coefficient, dtype=float)
        self.source = source
        self._curve = Pchip1D(self.mach, self.drag_coefficient, extrapolation="flat")

    def __call__(self, mach):
        """Return ``(cd, dcd/dmach)`` at ``mach`` (real or complex)."""
        return self._curve(mach)

    def __repr__(self):
        return (f"DragCoefficientTable({self.mach.size} points, Mach {self.mach[0]:g}.."
                f"{self.mach[-1]:g}, source={self.source!r})")


def load_drag_table(path) -> DragCoefficientTable:
    """Read and validate a Cd(Mach) CSV with columns ``mach, cd``.

    Raises ``AeroTableError`` naming the file and line for: a missing file, a missing header,
    non-numeric or non-finite values, fewer than 2 rows, non-increasing or duplicate Mach,
    negative Cd.
    """
    data, lines = _read_csv(path, ("mach", "cd"))
    if data.shape[0] < 2:
        raise AeroTableError(f"{path}: {data.shape[0]} data row(s); a Cd(Mach) table needs at "
                             "least 2")
    _check_increasing(path, "Mach", data[:, 0], lines)
    _check_nonnegative(path, "Cd", data[:, 1], lines)
    return DragCoefficientTable(data[:, 0], data[:, 1], source=str(path))


@lru_cache(maxsize=1)
def default_drag_table() -> DragCoefficientTable:
    """The shipped M-V launcher Cd(Mach) table, loaded once."""
    return load_drag_table(DEFAULT_DRAG_TABLE_PATH)


def resolve_drag_table(table) -> DragCoefficientTable:
    """Accept ``None`` (shipped table), a path or a ``DragCoefficientTable``."""
    if table is None:
        return default_drag_table()
    if isinstance(table, DragCoefficientTable):
        return table
    if isinstance(table, (str, os.PathLike)):
        return load_drag_table(table)
    raise TypeError(f"drag table must be None, a path or a DragCoefficientTable, not "
                    f"{type(table).__name__}")


# ---------------------------------------------------------------------------- 2D Cd, Cl(M, alpha)
class AeroCoefficientTable2D:
    """Cd and Cl on a rectangular (Mach, angle of attack) grid, Akima-interpolated.

    Beyond the grid the inputs are held at the grid bounds (selected on the real part, so the
    complex step survives inside), i.e. the coefficients are flat and their derivative with
    respect to the clamped input is zero there. The grid must therefore span the angles of attack
    flown, negative ones included (Cl is odd in alpha for a symmetric body).

    Parameters
    ----------
    mach : array_like, shape (nm,)
        Strictly increasing Mach numbers, nm >= 5.
    angle_of_attack : array_like, shape (na,)
        Strictly increasing angles of attack [rad], na >= 5.
    drag_coefficient, lift_coefficient : array_like, shape (nm, na)
        Coefficients at the grid points.
    source : str
        Provenance, for messages.
    """

    def __init__(self, mach, angle_of_attack, drag_coefficient, lift_coefficient,
                 source: str = "<arrays>"):
        self.mach = np.asarray(mach, dtype=float)
        self.angle_of_attack = np.asarray(angle_of_attack, dtype=float)
        self.drag_coefficient = np.asarray(drag_coefficient, dtype=float)
        self.lift_coefficient = np.asarray(lift_coefficient, dtype=float)
        self.source = source
        shape = (self.mach.size, self.angle_of_attack.size)
        for name, axis in (("Mach", self.mach), ("angle of attack", self.angle_of_attack)):
            if axis.ndim != 1 or axis.size < AKIMA_MIN_POINTS or np.any(np.diff(axis) <= 0.0):
                raise AeroTableError(f"{source}: the {name} axis must be strictly increasing "
                                     f"with at least {AKIMA_MIN_POINTS} values (Akima)")
        for name, vals in (("cd", self.drag_coefficient), ("cl", self.lift_coefficient)):
            if vals.shape != shape or not np.all(np.isfinite(vals)):
                raise AeroTableError(f"{source}: {name} must be finite with shape {shape}")
        # Built once per table: the Akima coefficients are computed here, not per call.
        points = (self.mach, self.angle_of_attack)
        self._cd = InterpND(method="akima", points=points, values=self.drag_coefficient,
                            extrapolate=True)
        self._cl = InterpND(method="akima", points=points, values=self.lift_coefficient,
                            extrapolate=True)

    def __call__(self, mach, angle_of_attack):
        """Return ``cd, cl, dcd/dmach, dcd/dalpha, dcl/dmach, dcl/dalpha``, shaped like inputs.

        Real or complex inputs of a common shape.
        """
        mach, alpha = np.broadcast_arrays(np.asarray(mach), np.asarray(angle_of_attack))
        shape = mach.shape
        held = []
        clamped = []
        for x, axis in ((mach.ravel(), self.mach), (alpha.ravel(), self.angle_of_attack)):
            below, above = x.real < axis[0], x.real > axis[-1]
            clamped.append(np.where(below, axis[0], np.where(above, axis[-1], x)))
            held.append(below | above)
        pts = np.stack(clamped, axis=-1)
        live = np.stack([~h for h in held], axis=-1)  # zero slope along a held input
        cd, dcd = self._cd.interpolate(pts, compute_derivative=True)
        cl, dcl = self._cl.interpolate(pts, compute_derivative=True)
        dcd, dcl = dcd * live, dcl * live
        return (cd.reshape(shape), cl.reshape(shape),
                dcd[:, 0].reshape(shape), dcd[:, 1].reshape(shape),
                dcl[:, 0].reshape(shape), dcl[:, 1].reshape(shape))

    def __repr__(self):
        return (f"AeroCoefficientTable2D({self.mach.size} x {self.angle_of_attack.size}, "
                f"source={self.source!r})")


def load_aero_table_2d(path) -> AeroCoefficientTable2D:
    """Read and validate a CSV with columns ``mach, alpha_deg, cd, cl`` on a full grid.

    Rows are ordered Mach-major: Mach non-decreasing down the file and, within each Mach block,
    ``alpha_deg`` strictly increasing; every Mach block has the same angles. Raises
    ``AeroTableError`` naming the file and line for a missing file, bad header, non-numeric or
    non-finite values, negative Cd, out-of-order axes, duplicates and a non-rectangular grid.
    """
    data, lines = _read_csv(path, ("mach", "alpha_deg", "cd", "cl"))
    if data.shape[0] == 0:
        raise AeroTableError(f"{path}: no data rows")
    mach_col, alpha_col = data[:, 0], data[:, 1]
    for k in range(1, mach_col.size):
        if mach_col[k] < mach_col[k - 1]:
            raise AeroTableError(f"{path}, line {lines[k]}: Mach {mach_col[k]:g} is below the "
                                 f"previous {mach_col[k - 1]:g} (line {lines[k - 1]}); rows must "
                                 "be ordered by increasing Mach")
    starts = np.flatnonzero(np.r_[True, np.diff(mach_col) > 0.0])
    ends = np.r_[starts[1:], mach_col.size]
    first = alpha_col[starts[0]:ends[0]]
    for s, e in zip(starts, ends):
        _check_increasing(path, f"alpha_deg (Mach {mach_col[s]:g} block)", alpha_col[s:e],
                          lines[s:e])
        block = alpha_col[s:e]
        if block.shape != first.shape or np.any(block != first):
            raise AeroTableError(
                f"{path}, lines {lines[s]}-{lines[e - 1]}: the Mach {mach_col[s]:g} block has "
                f"alpha_deg {block.tolist()} but the first block (Mach {mach_col[0]:g}) has "
                f"{first.tolist()}; the table must be a full rectangular grid")
    _check_nonnegative(path, "Cd", data[:, 2], lines)
    nm, na = starts.size, first.size
    for name, n in (("Mach", nm), ("alpha_deg", na)):
        if n < AKIMA_MIN_POINTS:
            raise AeroTableError(f"{path}: {n} distinct {name} value(s); Akima interpolation "
                                 f"needs at least {AKIMA_MIN_POINTS}")
    return AeroCoefficientTable2D(mach_col[starts], np.deg2rad(first),
                                  data[:, 2].reshape(nm, na), data[:, 3].reshape(nm, na),
                                  source=str(path))


def resolve_aero_table_2d(table) -> AeroCoefficientTable2D:
    """Accept a path or an ``AeroCoefficientTable2D``."""
    if isinstance(table, AeroCoefficientTable2D):
        return table
    if isinstance(table, (str, os.PathLike)):
        return load_aero_table_2d(table)
    raise TypeError(f"2D aero table must be a path or an AeroCoefficientTable2D, not "
                    f"{type(table).__name__}")
