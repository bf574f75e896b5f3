"""Wind-frame force components from thrust, drag, lift and the steering angles.

The spherical EOM (``eom3d_spherical``) takes the non-gravitational force as components along
the relative velocity (``force_along``), normal to it in the vertical plane towards increasing
flight-path angle (``force_normal``) and horizontal to the right, towards increasing heading
(``force_lateral``). Three steering parametrizations produce them:

pitch / yaw
    Thrust axis at elevation ``pitch`` above the local horizontal and azimuth heading + d
    (``yaw_offset`` d, clockwise, from the velocity's azimuth). Its direction cosines in the
    wind frame are::

        u_along   = cos(pitch) cos(gam) cos(d) + sin(pitch) sin(gam)
        u_normal  = sin(pitch) cos(gam) - cos(pitch) sin(gam) cos(d)
        u_lateral = cos(pitch) sin(d)

    Lift acts along the normal axis only (signed, as in seed eq 6.4): exact when the thrust axis
    lies in the vertical plane of the velocity (d = 0), the case of the seed's guidance laws;
    with a yaw offset the aerodynamic side force is neglected. The offset, not the absolute
    azimuth, is the control: bounded to +-90 deg it cannot wind through a full turn (an
    absolute thrust azimuth did, in a GTO ascent, to a local optimum 10 % short).

angle of attack / bank
    Thrust at total angle of attack ``angle_of_attack`` from the velocity, the plane of thrust and
    velocity rotated by ``bank_angle`` from the vertical plane (positive to the right); lift lies
    in the same plane::

        force_along   = T cos(alpha) - D
        force_normal  = (T sin(alpha) + L) cos(bank)
        force_lateral = (T sin(alpha) + L) sin(bank)

    Regular at alpha = 0 (no arccos of a direction cosine).

heading hold
    For 3D phases that start vertical, where psi' = (a_lateral + b) / (V cos(gam)) is singular:
    the lateral thrust component cancels the non-thrust part b of the heading equation
    (``eom3d_spherical.lateral_balance``), so psi' = 0 and the heading keeps its initial value;
    the rest of the thrust is at angle of attack ``angle_of_attack`` in the vertical plane, with
    lift::

        force_lateral = -m b
        T_v           = sqrt(T^2 - force_lateral^2)
        force_along   = T_v cos(alpha) - D
        force_normal  = T_v sin(alpha) + L

    b is regular at vertical flight, so the forces are too. It needs T > |force_lateral| (T_v is
    NaN otherwise, and its partials blow up as T -> |force_lateral|): the hold is for burning
    phases. The aerodynamic side force is neglected, as for pitch / yaw.
"""

import numpy as np

from launchtraj.physics import eom3d_spherical


def pitch_yaw(inputs, derivs):
    """Wind-frame forces for thrust steered by pitch and yaw (module docstring)."""
    thrust = inputs["thrust"]
    drag = inputs["drag"]
    lift = inputs["lift"]
    th = inputs["pitch"]
    gam = inputs["flight_path_angle"]
    d = inputs["yaw_offset"]
    st, ct = np.sin(th), np.cos(th)
    sg, cg = np.sin(gam), np.cos(gam)
    sd, cd = np.sin(d), np.cos(d)
    u_a = ct * cg * cd + st * sg
    u_n = st * cg - ct * sg * cd
    u_l = ct * sd
    out = {
        "force_along": thrust * u_a - drag,
        "force_normal": thrust * u_n + lift,
        "force_lateral": thrust * u_l,
    }
    if not derivs:
        return out, None
    one = np.ones_like(u_a)
    da_dd = -thrust * ct * cg * sd
    dn_dd = thrust * ct * sg * sd
    dl_dd = thrust * ct * cd
    jac = {
        ("force_along", "thrust"): u_a,
        ("force_along", "drag"): -one,
        ("force_along", "pitch"): thrust * (-st * cg * cd + ct * sg),
        ("force_along", "flight_path_angle"): thrust * (-ct * sg * cd + st * cg),
        ("force_along", "yaw_offset"): da_dd,
        ("force_normal", "thrust"): u_n,
        ("force_normal", "lift"): one,
        ("force_normal", "pitch"): thrust * (ct * cg + st * sg * cd),
        ("force_normal", "flight_path_angle"): thrust * (-st * sg - ct * cg * cd),
        ("force_normal", "yaw_offset"): dn_dd,
        ("force_lateral", "thrust"): u_l,
        ("force_lateral", "pitch"): -thrust * st * sd,
        ("force_lateral", "yaw_offset"): dl_dd,
    }
    return out, jac


def alpha_bank(inputs, derivs):
    """Wind-frame forces for thrust at angle of attack and bank (module docstring)."""
    thrust = inputs["thrust"]
    drag = inputs["drag"]
    lift = inputs["lift"]
    alpha = inputs["angle_of_attack"]
    bank = inputs["bank_angle"]
    sa, ca = np.sin(alpha), np.cos(alpha)
    sb, cb = np.sin(bank), np.cos(bank)
    f_perp = thrust * sa + lift
    out = {
        "force_along": thrust * ca - drag,
        "force_normal": f_perp * cb,
        "force_lateral": f_perp * sb,
    }
    if not derivs:
        return out, None
    jac = {
        ("force_along", "thrust"): ca,
        ("force_along", "drag"): -np.ones_like(ca),
        ("force_along", "angle_of_attack"): -thrust * sa,
        ("force_normal", "thrust"): sa * cb,
        ("force_normal", "lift"): cb,
        ("force_normal", "angle_of_attack"): thrust * ca * cb,
        ("force_normal", "bank_angle"): -f_perp * sb,
        ("force_lateral", "thrust"): sa * sb,
        ("force_lateral", "lift"): sb,
        ("force_lateral", "angle_of_attack"): thrust * ca * sb,
        ("force_lateral", "bank_angle"): f_perp * cb,
    }
    return out, jac


_BALANCE_INPUTS = ("radius", "latitude", "speed", "flight_path_angle", "heading", "gravity_north")


def heading_hold(inputs, derivs, rotation_rate):
    """Wind-frame forces with the lateral thrust that holds the heading (module docstring)."""
    thrust = inputs["thrust"]
    drag = inputs["drag"]
    lift = inputs["lift"]
    alpha = inputs["angle_of_attack"]
    m = inputs["mass"]
    bal, bal_jac = eom3d_spherical.lateral_balance(inputs, derivs, rotation_rate)
    b = bal["lateral_balance"]
    sa, ca = np.sin(alpha), np.cos(alpha)
    f_l = -m * b  # a_lateral = -b: psi' = 0
    t_v = np.sqrt(thrust * thrust - f_l * f_l)  # in-plane thrust
    out = {
        "force_along": t_v * ca - drag,
        "force_normal": t_v * sa + lift,
        "force_lateral": f_l,
    }
    if not derivs:
        return out, None
    dtv_dt = thrust / t_v
    dtv_dfl = -f_l / t_v
    jac = {
        ("force_along", "thrust"): dtv_dt * ca,
        ("force_along", "drag"): -np.ones_like(t_v),
        ("force_along", "angle_of_attack"): -t_v * sa,
        ("force_normal", "thrust"): dtv_dt * sa,
        ("force_normal", "lift"): np.ones_like(t_v),
        ("force_normal", "angle_of_attack"): t_v * ca,
    }
    # force_lateral depends on mass and the state through -m b; T_v through force_lateral.
    dfl = {"mass": -b}
    dfl.update({wrt: -m * bal_jac["lateral_balance", wrt] for wrt in _BALANCE_INPUTS})
    for wrt, d in dfl.items():
        jac["force_lateral", wrt] = d
        jac["force_along", wrt] = dtv_dfl * d * ca
        jac["force_normal", wrt] = dtv_dfl * d * sa
    return out, jac
