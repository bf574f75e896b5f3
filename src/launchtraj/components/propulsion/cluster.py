"""A core stage with strap-on booster groups as one equivalent engine
(``physics.propulsion.cluster``)."""

from launchtraj.components.kernel_component import KernelComponent, Var
from launchtraj.physics import propulsion

_ENGINE = (("isp", "s", "vacuum specific impulse", 300.0),
           ("mass_flow_max", "kg/s", "full-throttle mass flow per engine", 100.0),
           ("nozzle_exit_area", "m**2", "nozzle exit area per engine", 0.5),
           ("engine_count", None, "number of engines", 1.0),
           ("reference_area", "m**2", "reference area (a booster: its share)", 10.0))


class PropulsionClusterComp(KernelComponent):
    """The engine quantities a phase flies with while booster groups burn beside the core.

    Option ``boosters``: {group: number of boosters}. Inputs: the core stage's ``isp`` [s],
    ``mass_flow_max`` [kg/s], ``nozzle_exit_area`` [m**2], ``engine_count``,
    ``reference_area`` [m**2], and each group's ``<group>:<same>`` (one booster's).
    Outputs: ``isp``, ``mass_flow_max``, ``nozzle_exit_area``, ``reference_area`` of the
    equivalent single engine (the phase's engine count is 1).
    """

    outputs = (
        Var("out:isp", "s", "equivalent vacuum specific impulse", val=300.0),
        Var("out:mass_flow_max", "kg/s", "total full-thrust mass flow", val=1000.0),
        Var("out:nozzle_exit_area", "m**2", "total nozzle exit area", val=5.0),
        Var("out:reference_area", "m**2", "core and boosters' reference area", val=20.0),
    )

    def declare_options(self):
        self.options.declare("boosters", types=dict, desc="group name -> booster count")

    @property
    def inputs(self):
        prefixes = [""] + [f"{g}:" for g in self.options["boosters"]]
        return tuple(Var(p + name, units, desc, val=val)
                     for p in prefixes for name, units, desc, val in _ENGINE)

    def kernel(self, inputs, derivs):
        out, jac = propulsion.cluster(inputs, derivs, self.options["boosters"])
        out = {f"out:{k}": v for k, v in out.items()}
        return out, None if jac is None else {(f"out:{o}", i): v for (o, i), v in jac.items()}


class BoosterBurnoutComp(KernelComponent):
    """burnout_error [s] = (burnout_time - ignition_time) - load / (n mdot) of one booster
    group (``physics.propulsion.burnout_error``): zero when the group burns out exactly at
    the end of its last phase."""

    inputs = (
        Var("ignition_time", "s", "start of the group's first phase", val=0.0),
        Var("burnout_time", "s", "end of the group's last phase", val=100.0),
        Var("propellant_mass", "kg", "propellant load of one booster", val=1.0e4),
        Var("mass_flow_max", "kg/s", "full-thrust mass flow per engine", val=100.0),
        Var("engine_count", None, "engines per booster", val=1.0),
    )
    outputs = (Var("burnout_error", "s", "time past burnout at the group's drop", val=0.0),)

    def kernel(self, inputs, derivs):
        return propulsion.burnout_error(inputs, derivs)
