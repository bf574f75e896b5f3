"""Aerodynamic kernels: dynamic pressure, table coefficients, drag and lift (seed eq 6.20-6.21).

Drag acts against the velocity relative to the atmosphere; lift is normal to it, in the vertical
plane of the velocity, positive towards increasing flight-path angle when the angle of attack
(``pitch - flight_path_angle``) is positive. Both are magnitudes along those axes here; the
equations of motion resolve them.

Coefficients come either from a zero-lift Cd(Mach) table (``DragCoefficientTable``, PCHIP) or
from a Cd, Cl(Mach, alpha) grid (``AeroCoefficientTable2D``, Akima); each is multiplied by a
scale factor that is a model input, so an MDAO study can vary the aerodynamics without a new
table. A constant Cd (``constant_drag_coefficient``) is scaled the same way.
"""

import numpy as np


def dynamic_pressure(inputs, derivs):
    """q = 0.5 rho v^2 (seed eq 6.21)."""
    rho = inputs["density"]
    v = inputs["speed"]
    q = 0.5 * rho * v * v
    out = {"dynamic_pressure": q}
    if not derivs:
        return out, None
    return out, {("dynamic_pressure", "density"): 0.5 * v * v,
                 ("dynamic_pressure", "speed"): rho * v}


def drag_coefficient(inputs, derivs, table):
    """Cd = scale * Cd_table(M), Cd_table a ``DragCoefficientTable`` (flat beyond its ends)."""
    cd0, dcd0 = table(inputs["mach"])
    s = inputs["drag_coefficient_scale"]
    out = {"drag_coefficient": s * cd0}
    if not derivs:
        return out, None
    return out, {("drag_coefficient", "mach"): s * dcd0,
                 ("drag_coefficient", "drag_coefficient_scale"): cd0}


def constant_drag_coefficient(inputs, derivs, value):
    """Cd = scale * value: a Mach-independent drag coefficient (benchmark P1's Cd = 0.5)."""
    s = inputs["drag_coefficient_scale"]
    out = {"drag_coefficient": s * value}
    if not derivs:
        return out, None
    return out, {("drag_coefficient", "drag_coefficient_scale"): np.full_like(s, value)}


def aero_coefficients(inputs, derivs, table):
    """Cd, Cl = scales * table(M, alpha), table an ``AeroCoefficientTable2D`` (flat beyond)."""
    cd0, cl0, dcd_dm, dcd_da, dcl_dm, dcl_da = table(inputs["mach"], inputs["angle_of_attack"])
    sd = inputs["drag_coefficient_scale"]
    sl = inputs["lift_coefficient_scale"]
    out = {"drag_coefficient": sd * cd0, "lift_coefficient": sl * cl0}
    if not derivs:
        return out, None
    return out, {
        ("drag_coefficient", "mach"): sd * dcd_dm,
        ("drag_coefficient", "angle_of_attack"): sd * dcd_da,
        ("drag_coefficient", "drag_coefficient_scale"): cd0,
        ("lift_coefficient", "mach"): sl * dcl_dm,
        ("lift_coefficient", "angle_of_attack"): sl * dcl_da,
        ("lift_coefficient", "lift_coefficient_scale"): cl0,
    }


def _force(inputs, derivs, coefficient, force):
    q = inputs["dynamic_pressure"]
    c = inputs[coefficient]
    s = inputs["reference_area"]
    out = {force: q * c * s}
    if not derivs:
        return out, None
    return out, {(force, "dynamic_pressure"): c * s,
                 (force, coefficient): q * s,
                 (force, "reference_area"): q * c}


def drag_force(inputs, derivs):
    """D = q Cd S (seed eq 6.20)."""
    return _force(inputs, derivs, "drag_coefficient", "drag")


def lift_force(inputs, derivs):
    """L = q Cl S (same form as seed eq 6.20; the seed neglects lift)."""
    return _force(inputs, derivs, "lift_coefficient", "lift")
