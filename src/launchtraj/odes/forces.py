"""The model options every ascent ODE declares (planet, atmosphere, drag) and the names of the
path-constraint outputs every ODE has. Which components an ODE holds and how they connect is
``odes.wiring`` (one list for the ODE groups and the kernel right-hand sides).
"""

from launchtraj.constants import EARTH, Planet

GRAVITY_MODELS = ("point_mass", "j2")
"""Gravity model names: point mass (seed eq 6.10), point mass + J2 (spherical 3D)."""

ATMOSPHERES = ("standard", "exponential_a", "exponential_b", "exponential")
"""Atmosphere model names: seed 6.3.2 layered (smoothed), seed 6.3.1 a/b, custom exponential."""


def declare_force_options(options):
    """The planet, atmosphere and drag options shared by the ODE groups."""
    options.declare("planet", types=Planet, default=EARTH)
    options.declare("atmosphere", default="standard", values=ATMOSPHERES,
                    desc="seed 6.3.2 standard atmosphere, seed 6.3.1 exponential a/b, or "
                         "'exponential' with atmosphere_options rho_ref, h_scale, p_ref")
    options.declare("atmosphere_options", types=dict, default={},
                    desc="'exponential': rho_ref [kg/m**3], h_scale [m], p_ref [Pa]; "
                         "'standard': gamma; 'exponential_a/b': p_ref")
    options.declare("drag_table", default=None, allow_none=True,
                    desc="Cd(Mach) table object or CSV path; None: the shipped table")
    options.declare("gravity", default="point_mass", values=GRAVITY_MODELS,
                    desc="'point_mass' (seed eq 6.10) or 'j2' (3D only: radial and northward "
                         "components)")
    options.declare("drag_coefficient", default=None, allow_none=True, types=(int, float),
                    desc="constant Cd (times drag_coefficient_scale); when set, no table and "
                         "no Mach number")


PATH_OUTPUTS = {"axial_acceleration": "m/s**2", "dynamic_pressure_angle_of_attack": "Pa*rad",
                "free_molecular_heat_flux": "W/m**2"}
"""The outputs ``add_path_models`` gives every ODE, with their units (for timeseries)."""
