"""The models every ascent ODE shares: altitude, atmosphere, aerodynamics, propulsion, gravity.

``declare_force_options`` declares the model choices on an ODE group's options and
``add_force_models`` adds the components, promoted by name, so that the 2D ascent ODE and the
vertical-rise ODE differ only in their equations of motion. ``add_path_models`` adds the
path-constraint outputs (``physics/path_quantities.py``), the same names in every ODE so that
every phase's timeseries can carry them.
"""

from launchtraj.components.aerodynamics.constant_drag_coefficient import (
    ConstantDragCoefficientComp,
)
from launchtraj.components.aerodynamics.drag_coefficient import DragCoefficientComp
from launchtraj.components.aerodynamics.drag_force import DragForceComp
from launchtraj.components.aerodynamics.dynamic_pressure import DynamicPressureComp
from launchtraj.components.atmosphere.exponential import ExponentialAtmosphereComp
from launchtraj.components.atmosphere.mach import MachNumberComp
from launchtraj.components.atmosphere.standard import StandardAtmosphereComp
from launchtraj.components.eom.altitude import AltitudeComp
from launchtraj.components.gravity.point_mass import PointMassGravityComp
from launchtraj.components.path.axial_acceleration import AxialAccelerationComp
from launchtraj.components.path.dynamic_pressure_angle_of_attack import (
    DynamicPressureAngleOfAttackComp,
)
from launchtraj.components.path.free_molecular_heat_flux import FreeMolecularHeatFluxComp
from launchtraj.components.propulsion.mass_flow import MassFlowComp
from launchtraj.components.propulsion.thrust import ThrustComp
from launchtraj.constants import EARTH, Planet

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
    options.declare("drag_coefficient", default=None, allow_none=True, types=(int, float),
                    desc="constant Cd (times drag_coefficient_scale); when set, no table and "
                         "no Mach number")


def _add_air_models(group, nn, options):
    """Atmosphere, Mach and drag coefficient subsystems of an ODE group (all promoted).

    With a Cd table the Mach number needs a speed of sound; the exponential models give no
    temperature, so it comes from the standard atmosphere (only density and pressure change
    model). With a constant ``drag_coefficient`` neither Mach nor a speed of sound is computed:
    Cd = drag_coefficient_scale * drag_coefficient (the scale keeps its meaning for MDAO).
    """
    atmosphere = options["atmosphere"]
    extra = dict(options["atmosphere_options"])
    cd_const = options["drag_coefficient"]
    if atmosphere == "standard":
        atmos = StandardAtmosphereComp(num_nodes=nn, **extra)
    else:
        if cd_const is None:
            group.add_subsystem("sound", StandardAtmosphereComp(num_nodes=nn),
                                promotes_inputs=["altitude"],
                                promotes_outputs=["speed_of_sound"])
        model = None if atmosphere == "exponential" else atmosphere[-1]
        if model is None and not {"rho_ref", "h_scale"} <= set(extra):
            raise ValueError("atmosphere 'exponential' needs atmosphere_options rho_ref and "
                             f"h_scale (and optionally p_ref), got {sorted(extra)}")
        atmos = ExponentialAtmosphereComp(num_nodes=nn, model=model, **extra)
    group.add_subsystem("atmosphere", atmos, promotes=["*"])
    if cd_const is None:
        group.add_subsystem("mach", MachNumberComp(num_nodes=nn), promotes=["*"])
        group.add_subsystem("drag_coefficient",
                            DragCoefficientComp(num_nodes=nn, table=options["drag_table"]),
                            promotes=["*"])
    else:
        group.add_subsystem("drag_coefficient",
                            ConstantDragCoefficientComp(num_nodes=nn, value=float(cd_const)),
                            promotes=["*"])


def add_force_models(group, nn, options):
    """Altitude, atmosphere, Cd, dynamic pressure, drag, thrust, mass flow and gravity."""
    planet = options["planet"]
    group.add_subsystem("altitude", AltitudeComp(num_nodes=nn, planet=planet), promotes=["*"])
    _add_air_models(group, nn, options)
    group.add_subsystem("dynamic_pressure", DynamicPressureComp(num_nodes=nn), promotes=["*"])
    group.add_subsystem("drag", DragForceComp(num_nodes=nn), promotes=["*"])
    group.add_subsystem("thrust", ThrustComp(num_nodes=nn), promotes=["*"])
    group.add_subsystem("mass_flow", MassFlowComp(num_nodes=nn), promotes=["*"])
    group.add_subsystem("gravity", PointMassGravityComp(num_nodes=nn, planet=planet),
                        promotes=["*"])


PATH_OUTPUTS = {"axial_acceleration": "m/s**2", "dynamic_pressure_angle_of_attack": "Pa*rad",
                "free_molecular_heat_flux": "W/m**2"}
"""The outputs ``add_path_models`` gives every ODE, with their units (for timeseries)."""


def add_path_models(group, nn):
    """Axial acceleration (T - D)/m, q alpha and free-molecular heat flux 0.5 rho v^3.

    Eq PQ-2 to PQ-4 of ``physics/path_quantities.py``, for path constraints and the
    fairing-jettison condition. Call it after ``add_force_models`` and after whatever gives
    the group its ``angle_of_attack`` (guidance or ``AngleOfAttackComp``): the group runs its
    subsystems in order. Nothing in the ODE depends on these outputs. Where no component gives
    ``angle_of_attack`` (the vertical rise) the input keeps its shared default, 0 rad
    (``launchtraj.variables``), and q alpha is 0.
    """
    group.add_subsystem("axial_acceleration", AxialAccelerationComp(num_nodes=nn),
                        promotes=["*"])
    group.add_subsystem("dynamic_pressure_angle_of_attack",
                        DynamicPressureAngleOfAttackComp(num_nodes=nn), promotes=["*"])
    group.add_subsystem("free_molecular_heat_flux", FreeMolecularHeatFluxComp(num_nodes=nn),
                        promotes=["*"])
