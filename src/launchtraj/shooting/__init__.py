"""Single-shooting method of the seed report (section 6.8): propagation and COBYLA optimization.

- ``vehicle``: the single-stage vehicle (seed table 4) as a small dataclass.
- ``rhs``: right-hand sides built only from the physics kernels (no OpenMDAO).
- ``propagate``: the seed's phase sequence integrated with ``solve_ivp`` (RK45, events).
- ``optimize``: the design vector of seed eq 6.32 optimized with COBYLA.
"""

from launchtraj.shooting.optimize import (
    DESIGN_BOUNDS,
    FinalConditions,
    ShootingResult,
    optimize,
)
from launchtraj.shooting.propagate import (
    SEED_TABLE5_GUESS,
    SEED_TABLE7_OPTIMUM,
    DesignParameters,
    PhaseHistory,
    ShootingFailure,
    ShootingHistory,
    propagate,
)
from launchtraj.shooting.rhs import AscentRHS, PitchLaw
from launchtraj.shooting.vehicle import SEED_SSTO, SingleStageVehicle

__all__ = [
    "DESIGN_BOUNDS",
    "SEED_SSTO",
    "SEED_TABLE5_GUESS",
    "SEED_TABLE7_OPTIMUM",
    "AscentRHS",
    "DesignParameters",
    "FinalConditions",
    "PhaseHistory",
    "PitchLaw",
    "ShootingFailure",
    "ShootingHistory",
    "ShootingResult",
    "SingleStageVehicle",
    "optimize",
    "propagate",
]
