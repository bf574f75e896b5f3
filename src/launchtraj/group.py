"""The ascent trajectory as an OpenMDAO group: the MDAO face of launchtraj.

``AscentTrajectoryGroup`` holds the linked Dymos trajectory of an ``AscentCase`` (the same
assembly ``ascent.build_problem`` solves: one source of truth) and exposes the vehicle as
PROMOTED INPUTS with units, so a vehicle-sizing model upstream can connect to them, and the
quantities a vehicle study needs as outputs. Inside the group the trajectory's own design
variables (states, controls, times, guidance parameters) and constraints (collocation defects,
linkages, target orbit) are declared, plus the final-mass constraint

    final_mass_margin = m(t_f) - dry_mass = 0

computed from the ``dry_mass`` INPUT (so its total derivative with respect to dry_mass is
right), and, with ``objective=True``, the objective ``liftoff_mass`` (initial mass; with the
final mass fixed, minimum lift-off mass is minimum propellant).

Inputs (promoted): isp [s], mass_flow_max [kg/s], nozzle_exit_area [m**2], engine_count [-],
reference_area [m**2], drag_coefficient_scale [-], dry_mass [kg].

Outputs: liftoff_mass [kg] (initial mass of the first phase), propellant_mass [kg]
(liftoff_mass - dry_mass: the propellant loaded, all burned at the optimum),
final_altitude [m], final_speed [m/s], final_flight_path_angle [rad], final_mass_margin [kg],
max_dynamic_pressure [Pa] (a KS aggregate over every node of every phase: smooth, an upper
bound of the nodal maximum by at most ln(N) / ks_rho * ``KS_Q_REF``, see ``AscentOutputsComp``).

Example::

    import openmdao.api as om
    from launchtraj import ascent
    from launchtraj.group import AscentTrajectoryGroup

    prob = om.Problem()
    sizing = prob.model.add_subsystem("sizing", om.ExecComp(
        "dry_mass = 20000.0 + 0.03 * tank_volume_kg", dry_mass={"units": "kg"},
        tank_volume_kg={"units": "kg", "val": 4.0e5}))
    prob.model.add_subsystem("ascent", AscentTrajectoryGroup(case=ascent.AscentCase()))
    prob.model.connect("sizing.dry_mass", "ascent.dry_mass")
    prob.driver = ...
    prob.setup()
    ascent.set_group_guess(prob, prob.model.ascent)   # the automatic initial guess
    prob.run_driver()
"""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from launchtraj.phases.common import VEHICLE_PARAMETERS

VEHICLE_INPUTS = {**VEHICLE_PARAMETERS, "dry_mass": "kg"}
"""Promoted vehicle inputs of ``AscentTrajectoryGroup`` and their units."""

KS_RHO = 50.0
"""KS aggregation parameter on q / KS_Q_REF."""
KS_Q_REF = 1.0e4
"""Dynamic-pressure reference [Pa] of the KS aggregate."""


class AscentOutputsComp(om.ExplicitComponent):
    """Scalar ascent figures from the trajectory's boundary values, with analytic partials.

    Inputs: initial_mass [kg] (first phase start), final_radius [m], final_speed_in [m/s],
    final_flight_path_angle_in [rad], final_mass [kg] (last phase end), dry_mass [kg],
    ``q_<i>`` [Pa] (dynamic pressure at every node of phase i, shape from the connection).
    Outputs: liftoff_mass, propellant_mass = initial_mass - dry_mass, final_altitude =
    final_radius - planet radius, final_speed, final_flight_path_angle, final_mass_margin =
    final_mass - dry_mass, and max_dynamic_pressure = KS over all q:
    q_ref (m + ln(sum exp(rho (x - m))) / rho), x = q / q_ref, m = max(x) (the shift keeps exp
    finite and cancels in value and derivative; taken on the real part, so complex step works).
    """

    def initialize(self):
        self.options.declare("planet_radius", types=float, desc="planet radius [m]")
        self.options.declare("num_q", types=int, default=0,
                             desc="number of dynamic-pressure inputs (one per phase)")
        self.options.declare("ks_rho", types=float, default=KS_RHO)
        self.options.declare("q_ref", types=float, default=KS_Q_REF)

    def setup(self):
        add = self.add_input
        add("initial_mass", val=4.7e5, units="kg", desc="mass at the start of the first phase")
        add("final_radius", val=6.58e6, units="m", desc="radius at the end of the last phase")
        add("final_speed_in", val=7.7e3, units="m/s", desc="speed at the end of the last phase")
        add("final_flight_path_angle_in", val=0.0, units="rad",
            desc="flight-path angle at the end of the last phase")
        add("final_mass", val=3.5e4, units="kg", desc="mass at the end of the last phase")
        add("dry_mass", val=3.5e4, units="kg", desc="dry mass: the final-mass target")
        for i in range(self.options["num_q"]):
            add(f"q_{i}", shape_by_conn=True, units="Pa", desc=f"dynamic pressure, phase {i}")
        out = self.add_output
        out("liftoff_mass", val=4.7e5, units="kg", desc="initial (lift-off) mass")
        out("propellant_mass", val=4.4e5, units="kg", desc="lift-off mass - dry mass")
        out("final_altitude", val=2.0e5, units="m", desc="final altitude above the sphere")
        out("final_speed", val=7.7e3, units="m/s", desc="final speed relative to the planet")
        out("final_flight_path_angle", val=0.0, units="rad", desc="final flight-path angle")
        out("final_mass_margin", val=0.0, units="kg", desc="final mass - dry mass")
        if self.options["num_q"]:
            out("max_dynamic_pressure", val=3.0e4, units="Pa",
                desc="KS aggregate of the dynamic pressure over all nodes")

    def setup_partials(self):
        dp = self.declare_partials
        dp("liftoff_mass", "initial_mass", val=1.0)
        dp("propellant_mass", "initial_mass", val=1.0)
        dp("propellant_mass", "dry_mass", val=-1.0)
        dp("final_altitude", "final_radius", val=1.0)
        dp("final_speed", "final_speed_in", val=1.0)
        dp("final_flight_path_angle", "final_flight_path_angle_in", val=1.0)
        dp("final_mass_margin", "final_mass", val=1.0)
        dp("final_mass_margin", "dry_mass", val=-1.0)
        for i in range(self.options["num_q"]):
            dp("max_dynamic_pressure", f"q_{i}")

    def _ks(self, inputs):
        rho, q_ref = self.options["ks_rho"], self.options["q_ref"]
        x = np.concatenate([np.ravel(inputs[f"q_{i}"]) for i in range(self.options["num_q"])])
        x = x / q_ref
        shift = np.max(x.real)
        w = np.exp(rho * (x - shift))
        total = np.sum(w)
        return q_ref * (shift + np.log(total) / rho), w / total

    def compute(self, inputs, outputs):
        outputs["liftoff_mass"] = inputs["initial_mass"]
        outputs["propellant_mass"] = inputs["initial_mass"] - inputs["dry_mass"]
        outputs["final_altitude"] = inputs["final_radius"] - self.options["planet_radius"]
        outputs["final_speed"] = inputs["final_speed_in"]
        outputs["final_flight_path_angle"] = inputs["final_flight_path_angle_in"]
        outputs["final_mass_margin"] = inputs["final_mass"] - inputs["dry_mass"]
        if self.options["num_q"]:
            outputs["max_dynamic_pressure"] = self._ks(inputs)[0]

    def compute_partials(self, inputs, partials):
        if not self.options["num_q"]:
            return
        _, weights = self._ks(inputs)
        start = 0
        for i in range(self.options["num_q"]):
            n = np.size(inputs[f"q_{i}"])
            partials["max_dynamic_pressure", f"q_{i}"] = weights[start:start + n][None, :]
            start += n


class AscentTrajectoryGroup(om.Group):
    """The ascent of an ``AscentCase`` as a group with promoted vehicle inputs (module doc).

    Options: ``case`` (``ascent.AscentCase``), ``transcription`` ('radau', 'gauss-lobatto' or
    an instance), ``num_segments`` (int, dict per phase, or None for the plan's default grid),
    ``order``, ``objective`` (add the objective ``liftoff_mass``; False when the caller's
    Problem has its own), ``max_q`` (the KS output ``max_dynamic_pressure``).

    After setup: ``traj`` (the ``dymos.Trajectory``, subsystem ``traj``), ``estimates`` (the
    rough phase estimates that set the scaling) and ``case``. The input defaults are the
    case's vehicle values (``dry_mass``: ``case.end_mass``).
    """

    def initialize(self):
        self.options.declare("case", default=None, allow_none=True,
                             desc="launchtraj.ascent.AscentCase (None: the seed SSTO)")
        self.options.declare("transcription", default="radau")
        self.options.declare("num_segments", default=None, allow_none=True,
                             types=(int, dict))
        self.options.declare("order", default=3, types=int)
        self.options.declare("objective", default=True, types=bool)
        self.options.declare("max_q", default=True, types=bool)

    def setup(self):
        from launchtraj import ascent

        case = self.options["case"] or ascent.AscentCase()
        self.case = case
        self.estimates = ascent.rough_estimate(case)
        traj = ascent.build_trajectory(case, self.estimates, self.options["transcription"],
                                       self.options["num_segments"], self.options["order"],
                                       final_mass_constraint=False, objective=False)
        self.traj = traj
        promotes = [(f"parameters:{name}", name) for name in VEHICLE_PARAMETERS]
        self.add_subsystem("traj", traj, promotes_inputs=promotes)
        names = case.phases
        num_q = len(names) if self.options["max_q"] else 0
        self.add_subsystem("outputs", AscentOutputsComp(planet_radius=float(case.planet.radius),
                                                        num_q=num_q),
                           promotes_inputs=["dry_mass"],
                           promotes_outputs=["liftoff_mass", "propellant_mass",
                                             "final_altitude", "final_speed",
                                             "final_flight_path_angle", "final_mass_margin",
                                             *(["max_dynamic_pressure"] if num_q else [])])
        first, last = f"traj.{names[0]}.timeseries", f"traj.{names[-1]}.timeseries"
        self.connect(f"{first}.mass", "outputs.initial_mass", src_indices=[0],
                     flat_src_indices=True)
        # The last timeseries row by its positive index: OpenMDAO 3.45 drops the chain rule
        # through a negative src_index when a DirectSolver assembles the jacobian.
        end = _timeseries_length(traj, names[-1]) - 1
        for src, tgt in (("radius", "final_radius"), ("speed", "final_speed_in"),
                         ("flight_path_angle", "final_flight_path_angle_in"),
                         ("mass", "final_mass")):
            self.connect(f"{last}.{src}", f"outputs.{tgt}", src_indices=[end],
                         flat_src_indices=True)
        for i, name in enumerate(names[:num_q]):
            self.connect(f"traj.{name}.timeseries.dynamic_pressure", f"outputs.q_{i}")
        for name, units in VEHICLE_INPUTS.items():
            val = case.end_mass if name == "dry_mass" else case.vehicle[name]
            self.set_input_defaults(name, val=val, units=units)
        self.add_constraint("final_mass_margin", equals=0.0, ref=1.0e3)
        if self.options["objective"]:
            self.add_objective("liftoff_mass", ref=1.0e5)


def _timeseries_length(traj, phase_name: str) -> int:
    """Rows of a phase's timeseries: the nodes of its transcription grid (known before setup)."""
    transcription = traj._phases[phase_name].options["transcription"]
    if transcription.grid_data is None:  # Dymos builds the grid in the transcription's __init__
        transcription.init_grid()
    return int(transcription.grid_data.num_nodes)
