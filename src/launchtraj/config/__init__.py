"""Mission configuration: TOML mission files validated on load, with located error messages.

>>> from launchtraj.config import load, check
>>> config = load("mission.toml")          # MissionConfig, or raises ConfigError (all issues)
>>> check("mission.toml")                  # [] when valid, else the error messages

The file format (every section and key, units, defaults, constraints) is in docs/config.md.
"""

from launchtraj.config.checks import ideal_delta_v, required_delta_v
from launchtraj.config.errors import ConfigError, ConfigIssue
from launchtraj.config.load import check, from_dict, load, loads
from launchtraj.config.schema import (
    Aerodynamics,
    Atmosphere,
    DesignParameter,
    Engine,
    InitialState,
    LaunchSite,
    MissionConfig,
    MissionInfo,
    Output,
    Payload,
    Plan,
    Solver,
    Stage,
    Target,
)

__all__ = [
    "Aerodynamics", "Atmosphere", "ConfigError", "ConfigIssue", "DesignParameter", "Engine",
    "InitialState", "LaunchSite", "MissionConfig", "MissionInfo", "Output", "Payload", "Plan",
    "Solver", "Stage", "Target", "check", "from_dict", "ideal_delta_v", "load", "loads",
    "required_delta_v",
]
