"""The mission model: one data model from the config file to the trajectory.

``Mission`` (vehicle, launch site, start, target, environment, plan, objective, path
constraints) is built from Python or loaded from a config file; ``presets`` holds the seed's
missions and the benchmarks'.
"""

from launchtraj.mission.mission import Drop, Mission
from launchtraj.mission.plan import Branch, Plan, PhaseSpec
from launchtraj.mission.vehicle import Engine, Fairing, Stage, Vehicle

__all__ = ["Branch", "Drop", "Engine", "Fairing", "Mission", "PhaseSpec", "Plan", "Stage",
           "Vehicle"]
