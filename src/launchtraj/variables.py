"""Default values of the inputs that several components share.

An ODE group promotes every component's inputs by name, so ``radius`` feeds gravity, altitude
and the EOM at once. OpenMDAO then needs one default per promoted name: this table is that
single source, used by ``KernelComponent.setup`` for every input listed here (a component's own
``Var.val`` still serves to probe its partials structure). Values are a plausible mid-ascent
state of a medium launcher, in the units given; a component declaring one of these names in
other units is an error. The table holds per-node inputs and the static vehicle-design inputs
listed in ``STATIC_INPUTS``; a component whose input of the same name differs in that respect
(the launch-site ``latitude`` of the vertical rise is static, the 3D state's is per node) keeps
its own default, since the two can never be promoted together.
"""

SHARED_INPUT_DEFAULTS: dict[str, tuple[str | None, float | tuple]] = {
    # name: (units, default); per-node inputs above "vehicle design", static ones below
    # states
    "radius": ("m", 6.42e6),
    "longitude": ("rad", 0.01),
    "latitude": ("rad", 0.1),
    "speed": ("m/s", 1500.0),
    "flight_path_angle": ("rad", 0.5),
    "heading": ("rad", 1.5),
    "mass": ("kg", 2.0e5),
    "position": ("m", (4.0e6, 4.5e6, 2.5e6)),
    "velocity": ("m/s", (-3.0e3, 3.0e3, 1.0e3)),
    # atmosphere and aerodynamics
    "altitude": ("m", 3.0e4),
    "density": ("kg/m**3", 0.018),
    "pressure": ("Pa", 1200.0),
    "speed_of_sound": ("m/s", 301.0),
    "mach": (None, 2.0),
    "dynamic_pressure": ("Pa", 2.0e4),
    "drag_coefficient": (None, 0.5),
    "lift_coefficient": (None, 0.0),
    "drag": ("N", 2.0e5),
    "lift": ("N", 0.0),
    "angle_of_attack": ("rad", 0.0),
    # propulsion and forces
    "throttle": (None, 1.0),
    "thrust": ("N", 3.0e6),
    "gravity": ("m/s**2", 9.7),
    "gravity_north": ("m/s**2", 0.0),
    "bank_angle": ("rad", 0.0),
    "lift_slope": ("1/rad", 0.0),  # the Cartesian aerodynamic force: no lift model yet
    "pitch": ("rad", 0.5),
    # vehicle design (static)
    "reference_area": ("m**2", 10.0),
    "isp": ("s", 300.0),
    "mass_flow_max": ("kg/s", 300.0),
    "nozzle_exit_area": ("m**2", 1.0),
    "engine_count": (None, 1.0),
    "drag_coefficient_scale": (None, 1.0),
    "lift_coefficient_scale": (None, 1.0),
    "t_duration": ("s", 30.0),
    # phase time (per node)
    "t_phase": ("s", 10.0),
}

STATIC_INPUTS = frozenset({"reference_area", "isp", "mass_flow_max", "nozzle_exit_area",
                           "engine_count", "drag_coefficient_scale", "lift_coefficient_scale",
                           "t_duration"})
