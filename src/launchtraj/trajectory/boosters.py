"""Booster groups in a mission's group: the engine quantities of the phases they burn in, and
their burnout.

Before the trajectory, one ``PropulsionClusterComp`` per phase with boosters burning turns the
core stage's and the groups' promoted inputs (``<stage>:isp``, ``<group>:mass_flow_max``, ...)
into the phase's equivalent engine (``physics.propulsion.cluster``), connected to the phase's
``cluster_<phase>_<quantity>`` trajectory parameters (``builder.phase_parameter``). After it,
one ``BoosterBurnoutComp`` per group holds the time from the group's ignition (the start of its
first phase) to its drop (the end of its last) to its burn time, load / full-thrust mass flow:
the boosters are dropped empty, so the mass budget counts their whole load as burned.
"""

from __future__ import annotations

from launchtraj.components.propulsion.cluster import BoosterBurnoutComp, PropulsionClusterComp
from launchtraj.mission.mission import CLUSTER_QUANTITIES
from launchtraj.trajectory.builder import phase_parameter
from launchtraj.trajectory.mass_budget import stage_input
from launchtraj.trajectory.outputs import timeseries_length


def add_booster_propulsion(group, mission) -> None:
    """The equivalent-engine components of every phase with boosters (module docstring); add
    them before the trajectory, so they run first."""
    for i, spec in enumerate(mission.plan.phases):
        if not spec.boosters:
            continue
        counts = {g: mission.vehicle.booster(g).count for g in spec.boosters}
        promotes = [(q, stage_input(spec.stage, q)) for q in CLUSTER_QUANTITIES]
        promotes += [f"{g}:{q}" for g in spec.boosters for q in CLUSTER_QUANTITIES]
        group.add_subsystem(f"propulsion_{spec.name}", PropulsionClusterComp(boosters=counts),
                            promotes_inputs=promotes)
        for q in ("isp", "mass_flow_max", "nozzle_exit_area", "reference_area"):
            group.connect(f"propulsion_{spec.name}.out:{q}",
                          f"traj.parameters:{phase_parameter(mission, i, q)}")


def add_booster_burnout(group, mission, traj) -> None:
    """Each group's burnout constraint (module docstring); after the trajectory."""
    for booster in mission.vehicle.boosters:
        g = booster.name
        burns = mission.plan.booster_phases(g)
        first, last = (mission.plan.phases[k].name for k in (burns[0], burns[-1]))
        name = f"burnout_{g}"
        group.add_subsystem(name, BoosterBurnoutComp(), promotes_inputs=[
            (q, stage_input(g, q)) for q in ("propellant_mass", "mass_flow_max",
                                             "engine_count")],
            promotes_outputs=[("burnout_error", f"{g}:burnout_error")])
        group.connect(f"traj.{first}.timeseries.time", f"{name}.ignition_time", src_indices=[0],
                      flat_src_indices=True)
        end = timeseries_length(traj, last) - 1
        group.connect(f"traj.{last}.timeseries.time", f"{name}.burnout_time", src_indices=[end],
                      flat_src_indices=True)
        group.add_constraint(f"{g}:burnout_error", equals=0.0, ref=1.0)
