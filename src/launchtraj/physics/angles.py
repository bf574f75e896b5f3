"""The error of an angle against a target, smooth across the 0 / 2 pi wrap."""

import numpy as np


def error(inputs, derivs, target):
    """sin_error = sin(angle - target), cos_error = cos(angle - target): the angle equals the
    target (modulo 2 pi) exactly when sin_error = 0 and cos_error > 0, with no jump where the
    angle wraps (a RAAN or an argument of perigee in [0, 2 pi))."""
    d = inputs["angle"] - target
    out = {"sin_error": np.sin(d), "cos_error": np.cos(d)}
    if not derivs:
        return out, None
    return out, {("sin_error", "angle"): np.cos(d), ("cos_error", "angle"): -np.sin(d)}
