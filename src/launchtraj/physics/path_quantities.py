"""Path-constraint and fairing-jettison quantities of a point-mass ascent.

Four relations, each used by a constraint rather than by the equations of motion (nothing in
the ODE depends on them)::

    angle_of_attack                  = pitch - flight_path_angle                   (PQ-1)
    dynamic_pressure_angle_of_attack = q alpha                                     (PQ-2)
    axial_acceleration               = (T - D) / m                                 (PQ-3)
    free_molecular_heat_flux         = 0.5 rho v^3                                 (PQ-4)

(PQ-1) is the convention of ``docs/models.md`` (pitch and flight-path angle both measured
above the local horizontal, in the vertical plane of the velocity); the guidance kernels
(``physics/guidance.py``) return it too, this kernel serves the free-control phase whose
pitch is a Dymos control.

(PQ-2) is the signed product q alpha [Pa rad], the usual bending-load indicator of the
atmospheric ascent: a path constraint bounds it on both sides, -qa_max <= q alpha <= qa_max.

(PQ-3) is the acceleration an accelerometer on the body axis senses (gravity is not sensed).
In the point-mass model the thrust is along the body axis and the drag against the velocity,
at angle of attack alpha from the axis, so the exact axial component would be
(T - D cos(alpha) + L sin(alpha)) / m. The models here have no lift (seed section 6.4) and
their drag comes from a zero-lift Cd(Mach), which is the axial-force coefficient at alpha = 0;
for the small angles of attack of an ascent (|alpha| <= 5 deg: 1 - cos(alpha) <= 0.4 %) the
axial load is therefore taken as (T - D) / m. That keeps it independent of the steering, so
it is the same relation in every phase (the vertical rise has alpha = 0 anyway).

(PQ-4) is the free-molecular-flow heat flux on a surface normal to the flow with full
accommodation, Q = 0.5 rho v^3 = q v (kinetic energy flux of the oncoming molecules). Launcher
user's manuals state the fairing-jettison condition on it (the 1135 W/m^2 limit they quote).
``speed`` is the speed relative to the atmosphere, as for the dynamic pressure (seed eq 6.21).

All kernels follow the contract of ``components/kernel_component.py``: every output at a node
depends on the inputs at that node only (diagonal partials), and the arithmetic is
complex-step safe (products only).
"""


def angle_of_attack(inputs, derivs):
    """Angle of attack in the vertical plane (PQ-1).

    Parameters
    ----------
    inputs : dict
        ``pitch`` [rad], thrust-axis angle above the local horizontal;
        ``flight_path_angle`` [rad], relative-velocity angle above the local horizontal.
    derivs : bool
        Also return the partials.

    Returns
    -------
    outputs : dict
        ``angle_of_attack`` [rad] = pitch - flight_path_angle.
    partials : dict or None
        Constant partials +1 (pitch) and -1 (flight_path_angle).
    """
    out = {"angle_of_attack": inputs["pitch"] - inputs["flight_path_angle"]}
    if not derivs:
        return out, None
    return out, {("angle_of_attack", "pitch"): 1.0,
                 ("angle_of_attack", "flight_path_angle"): -1.0}


def dynamic_pressure_angle_of_attack(inputs, derivs):
    """Signed load indicator q alpha (PQ-2).

    Parameters
    ----------
    inputs : dict
        ``dynamic_pressure`` [Pa]; ``angle_of_attack`` [rad].
    derivs : bool
        Also return the partials.

    Returns
    -------
    outputs : dict
        ``dynamic_pressure_angle_of_attack`` [Pa rad] = q alpha, with the sign of alpha.
    partials : dict or None
        d/dq = alpha, d/dalpha = q.
    """
    q = inputs["dynamic_pressure"]
    alpha = inputs["angle_of_attack"]
    out = {"dynamic_pressure_angle_of_attack": q * alpha}
    if not derivs:
        return out, None
    return out, {("dynamic_pressure_angle_of_attack", "dynamic_pressure"): alpha,
                 ("dynamic_pressure_angle_of_attack", "angle_of_attack"): q}


def axial_acceleration(inputs, derivs):
    """Sensed acceleration along the body axis, (T - D) / m (PQ-3; see the module docstring).

    Parameters
    ----------
    inputs : dict
        ``thrust`` [N] (along the body axis); ``drag`` [N] (magnitude, against the velocity,
        taken along the axis: zero lift, small angle of attack); ``mass`` [kg].
    derivs : bool
        Also return the partials.

    Returns
    -------
    outputs : dict
        ``axial_acceleration`` [m/s**2], positive forwards; divide by G0 for the load in g.
    partials : dict or None
        d/dT = 1/m, d/dD = -1/m, d/dm = -(T - D)/m^2.
    """
    thrust = inputs["thrust"]
    drag = inputs["drag"]
    m = inputs["mass"]
    net = thrust - drag
    out = {"axial_acceleration": net / m}
    if not derivs:
        return out, None
    inv_m = 1.0 / m
    return out, {("axial_acceleration", "thrust"): inv_m,
                 ("axial_acceleration", "drag"): -inv_m,
                 ("axial_acceleration", "mass"): -net * inv_m * inv_m}


def free_molecular_heat_flux(inputs, derivs):
    """Free-molecular-flow heat flux 0.5 rho v^3 (PQ-4).

    Parameters
    ----------
    inputs : dict
        ``density`` [kg/m**3]; ``speed`` [m/s] relative to the atmosphere.
    derivs : bool
        Also return the partials.

    Returns
    -------
    outputs : dict
        ``free_molecular_heat_flux`` [W/m**2].
    partials : dict or None
        d/drho = 0.5 v^3, d/dv = 1.5 rho v^2.
    """
    rho = inputs["density"]
    v = inputs["speed"]
    v2 = v * v
    out = {"free_molecular_heat_flux": 0.5 * rho * v2 * v}
    if not derivs:
        return out, None
    return out, {("free_molecular_heat_flux", "density"): 0.5 * v2 * v,
                 ("free_molecular_heat_flux", "speed"): 1.5 * rho * v2}
