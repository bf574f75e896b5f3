"""The wiring of every ODE, written once: which components, in which order, promoting what.

``ode_links(kind, num_nodes, options)`` lists the ``Link``s of an ODE ('ascent_2d',
'ascent_3d', 'ascent_3d_hold' or 'vertical_rise'); the OpenMDAO ODE groups add them as
subsystems (``odes.ascent_2d``, ``odes.ascent_3d``, ``odes.vertical_rise``) and the kernel
right-hand sides of the shooting propagator and of the verification evaluate the same
components' kernels in the same order (``KernelChain``). One
list, two consumers: the collocation model and the explicit integration cannot disagree on
how the models connect.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from launchtraj.components.aerodynamics.constant_drag_coefficient import (
    ConstantDragCoefficientComp,
)
from launchtraj.components.aerodynamics.drag_coefficient import DragCoefficientComp
from launchtraj.components.aerodynamics.drag_force import DragForceComp
from launchtraj.components.aerodynamics.dynamic_pressure import DynamicPressureComp
from launchtraj.components.atmosphere.exponential import ExponentialAtmosphereComp
from launchtraj.components.atmosphere.mach import MachNumberComp
from launchtraj.components.atmosphere.standard import StandardAtmosphereComp
from launchtraj.components.eom.alpha_bank_steering import AlphaBankSteeringComp
from launchtraj.components.eom.altitude import AltitudeComp
from launchtraj.components.eom.cartesian import CartesianEomComp
from launchtraj.components.eom.cartesian_aero_force import CartesianAeroForceComp
from launchtraj.components.eom.cartesian_kinematics import (
    CartesianRadiusComp,
    RelativeSpeedComp,
    ThrustAxisComp,
)
from launchtraj.components.eom.eom2d import Eom2DComp
from launchtraj.components.eom.heading_hold_steering import HeadingHoldSteeringComp
from launchtraj.components.eom.pitch_yaw_steering import PitchYawSteeringComp
from launchtraj.components.eom.spherical import SphericalEomComp
from launchtraj.components.eom.vertical_rise import VerticalRiseEomComp
from launchtraj.components.gravity.cartesian import CartesianGravityComp
from launchtraj.components.gravity.j2_spherical import J2SphericalGravityComp
from launchtraj.components.gravity.point_mass import PointMassGravityComp
from launchtraj.components.orbit.inertial_velocity import InertialVelocityComp
from launchtraj.components.path.angle_of_attack import AngleOfAttackComp
from launchtraj.components.path.axial_acceleration import AxialAccelerationComp
from launchtraj.components.path.dynamic_pressure_angle_of_attack import (
    DynamicPressureAngleOfAttackComp,
)
from launchtraj.components.path.free_molecular_heat_flux import FreeMolecularHeatFluxComp
from launchtraj.components.propulsion.mass_flow import MassFlowComp
from launchtraj.components.propulsion.thrust import ThrustComp
from launchtraj.variables import SHARED_INPUT_DEFAULTS

STATES = {"ascent_2d": ("radius", "longitude", "speed", "flight_path_angle", "mass"),
          "ascent_3d": ("radius", "longitude", "latitude", "speed", "flight_path_angle",
                        "heading", "mass"),
          "ascent_3d_hold": ("radius", "longitude", "latitude", "speed", "flight_path_angle",
                             "mass"),
          "vertical_rise": ("radius", "speed", "mass"),
          "ascent_cartesian": ("position", "velocity", "mass")}
"""The states of each ODE, in order (the vertical rise holds longitude and flight path; the
3D hold form holds the heading; the Cartesian form's position and velocity are inertial
vectors)."""

FULL_STATES = {2: STATES["ascent_2d"], 3: STATES["ascent_3d"]}
"""Every state of a flight of 2 or 3 dimensions, in order: what a propagation carries."""

STATE_UNITS = {"radius": "m", "longitude": "rad", "latitude": "rad", "speed": "m/s",
               "flight_path_angle": "rad", "heading": "rad", "mass": "kg", "position": "m",
               "velocity": "m/s"}


@dataclass(frozen=True)
class Link:
    """One subsystem of an ODE: its name, the component, what it promotes (None: all)."""

    name: str
    comp: object
    promotes_inputs: tuple | None = None
    promotes_outputs: tuple | None = None

    def add_to(self, group):
        if self.promotes_inputs is None and self.promotes_outputs is None:
            group.add_subsystem(self.name, self.comp, promotes=["*"])
        else:
            group.add_subsystem(self.name, self.comp,
                                promotes_inputs=list(self.promotes_inputs or ()),
                                promotes_outputs=list(self.promotes_outputs or ()))


def _air(nn, options) -> list[Link]:
    """Atmosphere, Mach and Cd. With a Cd table the Mach number needs a speed of sound; the
    exponential models give no temperature, so it comes from the standard atmosphere. With a
    constant ``drag_coefficient`` neither is computed: Cd = drag_coefficient_scale * Cd."""
    atmosphere = options["atmosphere"]
    extra = dict(options["atmosphere_options"])
    cd_const = options["drag_coefficient"]
    links = []
    if atmosphere == "standard":
        atmos = StandardAtmosphereComp(num_nodes=nn, **extra)
    else:
        if cd_const is None:
            links.append(Link("sound", StandardAtmosphereComp(num_nodes=nn), ("altitude",),
                              ("speed_of_sound",)))
        model = None if atmosphere == "exponential" else atmosphere[-1]
        if model is None and not {"rho_ref", "h_scale"} <= set(extra):
            raise ValueError("atmosphere 'exponential' needs atmosphere_options rho_ref and "
                             f"h_scale (and optionally p_ref), got {sorted(extra)}")
        atmos = ExponentialAtmosphereComp(num_nodes=nn, model=model, **extra)
    links.append(Link("atmosphere", atmos))
    if cd_const is None:
        links.append(Link("mach", MachNumberComp(num_nodes=nn)))
        links.append(Link("drag_coefficient",
                          DragCoefficientComp(num_nodes=nn, table=options["drag_table"])))
    else:
        links.append(Link("drag_coefficient",
                          ConstantDragCoefficientComp(num_nodes=nn, value=float(cd_const))))
    return links


def force_links(nn, options, j2: bool = True) -> list[Link]:
    """Altitude, atmosphere, Cd, dynamic pressure, drag, thrust, mass flow, gravity (point
    mass, or J2 with its northward component when ``j2`` allows it)."""
    planet = options["planet"]
    gravity = Link("gravity", PointMassGravityComp(num_nodes=nn, planet=planet))
    if j2 and options.get("gravity", "point_mass") == "j2":
        gravity = Link("gravity", J2SphericalGravityComp(num_nodes=nn, planet=planet))
    return [Link("altitude", AltitudeComp(num_nodes=nn, planet=planet)), *_air(nn, options),
            Link("dynamic_pressure", DynamicPressureComp(num_nodes=nn)),
            Link("drag", DragForceComp(num_nodes=nn)),
            Link("thrust", ThrustComp(num_nodes=nn)),
            Link("mass_flow", MassFlowComp(num_nodes=nn)), gravity]


def path_links(nn) -> list[Link]:
    """Axial acceleration, q alpha, free-molecular heat flux (``physics/path_quantities``);
    after whatever gives the ODE its angle of attack (the vertical rise: none, so the input
    keeps its shared default 0 and q alpha is 0)."""
    return [Link("axial_acceleration", AxialAccelerationComp(num_nodes=nn)),
            Link("dynamic_pressure_angle_of_attack",
                 DynamicPressureAngleOfAttackComp(num_nodes=nn)),
            Link("free_molecular_heat_flux", FreeMolecularHeatFluxComp(num_nodes=nn))]


def ode_links(kind: str, nn: int, options: dict) -> list[Link]:
    """The subsystems of the ODE ``kind`` in evaluation order.

    'ascent_2d': seed eq 6.1-6.4 with the steering from ``options['guidance']`` (a guidance
    component class, with ``guidance_options``) or, when None, ``pitch`` an input and the
    angle of attack pitch - flight path. 'vertical_rise': seed eq 6.5's 1D rise.
    'ascent_3d': the spherical EOM (``physics.eom3d_spherical``) with the same pitch steering
    and the thrust in the vertical plane of the velocity (bank 0), or with ``options['yaw']``
    'free' a ``yaw_offset`` input too (``physics.steering.pitch_yaw``); 'ascent_3d_hold': the thrust
    also steered sideways to hold the heading, an input (``physics.steering.heading_hold``:
    the phases that start vertical, where the heading equation is singular). The 3D forms
    add the inertial velocity of the orbit conditions (``physics.insertion``).
    """
    if kind == "ascent_cartesian":
        return cartesian_links(nn, options)
    # the 1D rise (a few seconds, latitude a static input) keeps point-mass gravity: J2
    # changes g there by about 0.2 % (``docs/models.md``)
    links = force_links(nn, options, j2=kind != "vertical_rise")
    planet = options["planet"]
    if kind not in STATES:
        raise ValueError(f"unknown ODE kind {kind!r}: one of {sorted(STATES)}")
    if kind != "vertical_rise":
        guidance = options.get("guidance")
        if guidance is not None:
            links.append(Link("guidance", guidance(num_nodes=nn,
                                                   **options.get("guidance_options", {}))))
        else:
            links.append(Link("angle_of_attack", AngleOfAttackComp(num_nodes=nn)))
    if kind == "ascent_2d":
        if options.get("gravity", "point_mass") != "point_mass":
            raise ValueError("the planar ODE has point-mass gravity only (J2 needs 3D)")
        links.append(Link("eom", Eom2DComp(num_nodes=nn, planet=planet)))
    elif kind == "vertical_rise":
        links.append(Link("eom", VerticalRiseEomComp(num_nodes=nn, planet=planet)))
    else:
        if kind == "ascent_3d_hold":
            steering = HeadingHoldSteeringComp(num_nodes=nn, planet=planet)
        elif options.get("yaw", "plane") == "free":
            steering = PitchYawSteeringComp(num_nodes=nn)
        else:
            steering = AlphaBankSteeringComp(num_nodes=nn)
        # the held heading is an input: its rate must not be declared a state rate to Dymos
        eom = SphericalEomComp(num_nodes=nn, planet=planet,
                               heading_state=kind != "ascent_3d_hold")
        links += [Link("steering", steering), Link("eom", eom),
                  Link("inertial_velocity", InertialVelocityComp(num_nodes=nn, planet=planet))]
    return links + path_links(nn)


def cartesian_links(nn, options) -> list[Link]:
    """'ascent_cartesian' (``physics.eom3d_cartesian``): radius, altitude and the speed
    relative to the rotating air from the inertial state, the atmosphere and Cd of the other
    forms, the dynamic pressure and heat flux, drag along the relative velocity (the vector
    form), thrust along the control ``thrust_vector`` normalized (``thrust_direction``; its
    squared norm an output for the path band), gravity (point mass or J2) and the inertial EOM."""
    planet = options["planet"]
    j2 = options.get("gravity", "point_mass") == "j2"
    aero = CartesianAeroForceComp(num_nodes=nn, planet=planet)
    return [Link("radius", CartesianRadiusComp(num_nodes=nn)),
            Link("altitude", AltitudeComp(num_nodes=nn, planet=planet)),
            Link("speed", RelativeSpeedComp(num_nodes=nn, planet=planet)),
            *_air(nn, options),
            Link("dynamic_pressure", DynamicPressureComp(num_nodes=nn)),
            Link("thrust_axis", ThrustAxisComp(num_nodes=nn)),
            Link("aerodynamic_force", aero, tuple(v.name for v in aero.inputs),
                 ("aerodynamic_force",)),
            Link("thrust", ThrustComp(num_nodes=nn)),
            Link("mass_flow", MassFlowComp(num_nodes=nn)),
            Link("gravity", CartesianGravityComp(num_nodes=nn, planet=planet, j2=j2)),
            Link("eom", CartesianEomComp(num_nodes=nn)),
            Link("free_molecular_heat_flux", FreeMolecularHeatFluxComp(num_nodes=nn))]


class KernelChain:
    """The kernels of an ODE's links evaluated in order on plain arrays (no OpenMDAO run).

    ``evaluate(values)`` takes the ODE's inputs by name (states, controls, vehicle quantities,
    anything with a shared default may be left out) and returns every promoted variable.
    ``rates(values)`` returns the state rates in ``STATES[kind]`` order, from the outputs
    tagged as each state's rate (``Var.rate_of``).
    """

    def __init__(self, kind: str, options: dict):
        self.kind = kind
        self.links = ode_links(kind, 1, options)
        self._steps = []
        rate = {}
        for link in self.links:
            comp = link.comp
            ins = [v.name for v in comp.inputs]
            outs = [v.name for v in comp.outputs
                    if link.promotes_outputs is None or v.name in link.promotes_outputs]
            for v in comp.outputs:
                if v.rate_of:
                    rate[v.rate_of] = v.name
            self._steps.append((comp.kernel, ins, outs))
        self.rate_names = [rate[s] for s in STATES[kind]]
        self.defaults = {name: np.atleast_1d(np.asarray(val, dtype=float))
                         for name, (_, val) in SHARED_INPUT_DEFAULTS.items()
                         if np.ndim(val) == 0}

    def evaluate(self, values: dict) -> dict:
        env = dict(self.defaults)
        env.update(values)
        for kernel, ins, outs in self._steps:
            out, _ = kernel({n: env[n] for n in ins}, False)
            for n in outs:
                env[n] = out[n]
        return env

    def rates(self, values: dict) -> np.ndarray:
        """The state rates, flattened in state order (a vector state: its components)."""
        env = self.evaluate(values)
        return np.concatenate([np.ravel(env[n]) for n in self.rate_names])
