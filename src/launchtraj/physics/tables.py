"""Smooth 1D table lookup with analytic derivative, complex-step safe.

scipy's ``PchipInterpolator`` fits the table once (shape-preserving, C1: a monotone table gives a
monotone curve, which the atmosphere's density needs). Its evaluation casts complex abscissae to
real, which would silently drop complex-step perturbations, so the piecewise cubic is evaluated
here from scipy's coefficients: the interval index comes from the real part, the polynomial is
complex arithmetic. Beyond the table the curve is either held flat (aerodynamic tables) or
continued linearly with the end slope (used on logarithms, e.g. log-density, so density decays
exponentially with the end scale height).
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator


class Pchip1D:
    """Piecewise cubic Hermite (PCHIP) curve through ``(x, y)`` with C1 extrapolation.

    Parameters
    ----------
    x : array_like
        Strictly increasing abscissae (at least 2).
    y : array_like
        Ordinates.
    extrapolation : {'flat', 'linear'}
        'flat' holds the end values (zero slope outside); 'linear' continues with the end slope.
    """

    def __init__(self, x, y, extrapolation: str = "flat"):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if x.ndim != 1 or x.size < 2 or x.shape != y.shape:
            raise ValueError("Pchip1D needs 1D x and y of the same length >= 2")
        if np.any(np.diff(x) <= 0.0):
            bad = int(np.argmax(np.diff(x) <= 0.0))
            raise ValueError(f"Pchip1D: x must be strictly increasing (x[{bad}]={x[bad]} >= "
                             f"x[{bad + 1}]={x[bad + 1]})")
        if extrapolation not in ("flat", "linear"):
            raise ValueError(f"extrapolation must be 'flat' or 'linear', not {extrapolation!r}")
        if np.any(~np.isfinite(y)):
            raise ValueError("Pchip1D: y contains non-finite values")
        spline = PchipInterpolator(x, y)
        self.x = x
        self._c = spline.c  # shape (4, n-1): c[0]*dx^3 + c[1]*dx^2 + c[2]*dx + c[3]
        self.extrapolation = extrapolation
        d_end = spline.derivative()(x[[0, -1]])
        self._end_slope = (np.zeros(2) if extrapolation == "flat" else d_end)
        self._end_value = y[[0, -1]]

    def __call__(self, xq):
        """Return ``(y, dy/dx)`` at ``xq`` (real or complex), same shape as ``xq``."""
        xq = np.asarray(xq)
        xr = xq.real
        idx = np.clip(np.searchsorted(self.x, xr, side="right") - 1, 0, self.x.size - 2)
        dx = xq - self.x[idx]
        c0, c1, c2, c3 = self._c[:, idx]
        y = ((c0 * dx + c1) * dx + c2) * dx + c3
        dy = (3.0 * c0 * dx + 2.0 * c1) * dx + c2
        below = xr < self.x[0]
        above = xr > self.x[-1]
        if np.any(below) or np.any(above):
            y = np.where(below, self._end_value[0] + self._end_slope[0] * (xq - self.x[0]), y)
            y = np.where(above, self._end_value[1] + self._end_slope[1] * (xq - self.x[-1]), y)
            dy = np.where(below, self._end_slope[0], np.where(above, self._end_slope[1], dy))
        return y, dy
