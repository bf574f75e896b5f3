"""The single-stage vehicle of the shooting method (seed table 4)."""

from __future__ import annotations

from dataclasses import dataclass

from launchtraj.physics.aero_tables import DragCoefficientTable, resolve_drag_table


@dataclass(frozen=True)
class SingleStageVehicle:
    """Single-stage launcher flown at constant throttle (seed sections 6.4-6.6).

    Attributes
    ----------
    dry_mass : float
        Empty mass m_e [kg] (structure + payload), the mass left at burnout.
    propellant_mass : float
        Propellant mass m_p [kg]; a design parameter of the shooting method (seed eq 6.32), so
        ``propagate`` takes it from the design vector and this value is only the default.
    isp : float
        Vacuum specific impulse [s].
    mass_flow_max : float
        Full-throttle mass flow per engine [kg/s] (the seed's mu).
    nozzle_exit_area : float
        Exit area per engine [m^2] (ambient-pressure thrust loss, seed eq 6.22).
    engine_count : float
        Number of identical engines [-].
    reference_area : float
        Aerodynamic reference area S [m^2].
    drag_table : DragCoefficientTable, path or None
        Cd(Mach) table; None is the shipped M-V launcher table (the ODE group's default).
    drag_coefficient_scale : float
        Multiplier on the tabulated Cd [-]; 0 gives flight in vacuum.
    throttle : float
        Constant throttle [-] (the seed flies at full throttle).
    """

    dry_mass: float = 35.0e3
    propellant_mass: float = 438.4e3
    isp: float = 400.0
    mass_flow_max: float = 1990.0
    nozzle_exit_area: float = 10.0
    engine_count: float = 1.0
    reference_area: float = 37.5
    drag_table: DragCoefficientTable | str | None = None
    drag_coefficient_scale: float = 1.0
    throttle: float = 1.0

    @property
    def mass_flow(self) -> float:
        """Total mass flow [kg/s] = throttle * engine_count * mass_flow_max (seed eq 6.24)."""
        return self.throttle * self.engine_count * self.mass_flow_max

    def resolved_drag_table(self) -> DragCoefficientTable:
        return resolve_drag_table(self.drag_table)


SEED_SSTO = SingleStageVehicle()
"""Seed table 4: m_e 35 t, mu 1990 kg/s, Isp 400 s, S 37.5 m^2, A_e 10 m^2; m_p of table 7."""
