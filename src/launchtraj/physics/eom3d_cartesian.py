"""Inertial Cartesian 3-DOF equations of motion and the aerodynamic force vector.

States: inertial position p (3,), inertial velocity v (3,) and mass m (mass rate from the
propulsion model). With the thrust magnitude T along the unit vector u (inertial frame), the
aerodynamic force F_a and the gravitational acceleration g(p)::

    p' = v
    v' = g + (T u + F_a) / m

This form has none of the singularities of the spherical form (v = 0, vertical flight, poles;
seed section 3.1 after Volo): use it for lift-off from the pad, boost-back and landing. ``u`` is
taken as given; an NLP that controls its three components must constrain |u| = 1.

Aerodynamic force, with the Earth-relative velocity v_r = v - w x p (w = rotation_rate z)::

    s   = sqrt(|v_r|^2 + eps^2)                        relative_speed (regularized)
    F_D = -1/2 rho S C_D s v_r                          drag, C1 through v_r = 0
    F_L = 1/2 rho S C_La (|v_r|^2 u - (u . v_r) v_r)     lift, |F_L| = q S C_La sin(alpha)

The lift lies in the plane of u and v_r, perpendicular to v_r, towards the thrust axis, with
alpha the angle between them: no 1/|v_r| and no arccos, so it is regular at alpha = 0 and at
v_r = 0. eps (default 1e-6 m/s) only keeps ds/dv_r defined at rest; its effect on drag is a
relative eps^2 / (2 |v_r|^2), below 1e-12 above 1 mm/s.
"""

import numpy as np

_EYE3 = np.eye(3)
SPEED_EPS = 1.0e-6
"""Regularization of the relative speed [m/s]."""


def rates(inputs, derivs):
    """position_rate = velocity, velocity_rate = g + (T u + F_a) / m."""
    vel = inputs["velocity"]
    m = inputs["mass"][..., None]
    thrust = inputs["thrust"][..., None]
    u = inputs["thrust_direction"]
    f_aero = inputs["aerodynamic_force"]
    force = thrust * u + f_aero
    out = {
        "position_rate": vel + 0.0 * m,
        "velocity_rate": inputs["gravity_acceleration"] + force / m,
    }
    if not derivs:
        return out, None
    inv_m = (1.0 / m)[..., None]
    jac = {
        ("position_rate", "velocity"): _EYE3 + 0.0 * inv_m,
        ("velocity_rate", "gravity_acceleration"): _EYE3 + 0.0 * inv_m,
        ("velocity_rate", "mass"): -force / m**2,
        ("velocity_rate", "thrust"): u / m,
        ("velocity_rate", "thrust_direction"): thrust[..., None] * inv_m * _EYE3,
        ("velocity_rate", "aerodynamic_force"): inv_m * _EYE3,
    }
    return out, jac


def _relative(p, vel, w, speed_eps):
    """v_r = v - w x p, |v_r|^2 (keepdims), s = sqrt(|v_r|^2 + eps^2), dv_r/dp = -w [z]x."""
    zero = 0.0 * p[..., 2]
    v_r = vel - w * np.stack([-p[..., 1], p[..., 0], zero], axis=-1)
    vv = np.sum(v_r * v_r, axis=-1, keepdims=True)
    # v_r = (vx + w py, vy - w px, vz)
    dvr_dp = w * np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    return v_r, vv, np.sqrt(vv + speed_eps**2), dvr_dp


def radius(inputs, derivs):
    """radius = |p|, the distance from the planet centre."""
    p = inputs["position"]
    r = np.sqrt(np.sum(p * p, axis=-1))
    out = {"radius": r}
    return (out, None) if not derivs else (out, {("radius", "position"): p / r[..., None]})


def relative_speed(inputs, derivs, rotation_rate, speed_eps=SPEED_EPS):
    """speed = sqrt(|v - w x p|^2 + eps^2): the speed relative to the rotating planet (and
    its air), regularized at rest as in ``aero_force``."""
    v_r, _, s, dvr_dp = _relative(inputs["position"], inputs["velocity"], rotation_rate,
                                  speed_eps)
    out = {"speed": s[..., 0]}
    if not derivs:
        return out, None
    ds_dvr = v_r / s
    return out, {("speed", "velocity"): ds_dvr, ("speed", "position"): ds_dvr @ dvr_dp}


def thrust_axis(inputs, derivs):
    """thrust_direction = c / |c| of the control vector c, and its squared norm c . c.

    The NLP controls c, any nonzero vector: a path constraint |c| = 1 at every node would
    repeat itself at the nodes a compressed transcription shares between segments (too few
    degrees of freedom); normalized here, the direction is exact whatever |c|, and a loose
    band on c . c keeps c away from zero."""
    c = inputs["thrust_vector"]
    n2 = np.sum(c * c, axis=-1, keepdims=True)
    n = np.sqrt(n2)
    u = c / n
    out = {"thrust_direction": u, "thrust_vector_norm": n2[..., 0]}
    if not derivs:
        return out, None
    du = (_EYE3 - u[..., :, None] * u[..., None, :]) / n[..., None]
    return out, {("thrust_direction", "thrust_vector"): du,
                 ("thrust_vector_norm", "thrust_vector"): 2.0 * c}


def aero_force(inputs, derivs, rotation_rate, speed_eps=SPEED_EPS):
    """Drag + lift vector, relative speed and dynamic pressure (module docstring)."""
    p = inputs["position"]
    vel = inputs["velocity"]
    rho = inputs["density"][..., None]
    cd = inputs["drag_coefficient"][..., None]
    area = inputs["reference_area"][..., None]
    cla = inputs["lift_slope"][..., None]
    u = inputs["thrust_direction"]
    v_r, vv, s, dvr_dp = _relative(p, vel, rotation_rate, speed_eps)
    uv = np.sum(u * v_r, axis=-1, keepdims=True)
    half_rs = 0.5 * rho * area
    drag_vec = -half_rs * cd * s * v_r
    perp = vv * u - uv * v_r
    lift_vec = half_rs * cla * perp
    out = {
        "aerodynamic_force": drag_vec + lift_vec,
        "relative_speed": s[..., 0],
        "dynamic_pressure": 0.5 * rho[..., 0] * vv[..., 0],
    }
    if not derivs:
        return out, None

    ex = (lambda a: a[..., None])  # (nn, 1) -> (nn, 1, 1) against 3 x 3 blocks
    outer_vv = v_r[..., :, None] * v_r[..., None, :]
    d_drag = -ex(half_rs * cd) * (ex(s) * _EYE3 + outer_vv / ex(s))
    d_lift = ex(half_rs * cla) * (2.0 * u[..., :, None] * v_r[..., None, :]
                                  - v_r[..., :, None] * u[..., None, :] - ex(uv) * _EYE3)
    d_force_dvr = d_drag + d_lift
    ds_dvr = v_r / s
    jac = {
        ("aerodynamic_force", "velocity"): d_force_dvr,
        ("aerodynamic_force", "position"): d_force_dvr @ dvr_dp,
        ("aerodynamic_force", "density"): 0.5 * area * (cla * perp - cd * s * v_r),
        ("aerodynamic_force", "drag_coefficient"): -half_rs * s * v_r,
        ("aerodynamic_force", "reference_area"): 0.5 * rho * (cla * perp - cd * s * v_r),
        ("aerodynamic_force", "lift_slope"): half_rs * perp,
        ("aerodynamic_force", "thrust_direction"): ex(half_rs * cla) * (
            ex(vv) * _EYE3 - outer_vv),
        ("relative_speed", "velocity"): ds_dvr,
        ("relative_speed", "position"): ds_dvr @ dvr_dp,
        ("dynamic_pressure", "density"): 0.5 * vv[..., 0],
        ("dynamic_pressure", "velocity"): rho * v_r,
        ("dynamic_pressure", "position"): (rho * v_r) @ dvr_dp,
    }
    return out, jac
