"""Mission files: TOML read with ``tomllib`` into the one mission model, with located errors.

A mission file is the ``Mission`` model written out (its sections and keys, docs/config.md),
plus ``[solver]`` and ``[output]``. Validation is the model's own (pydantic), so the Python
API and the file cannot disagree; each error is reported as ``file: key.path: reason`` (the
key path from pydantic's location, list items by index). A file that is not UTF-8 or not TOML
is a located error too, never a traceback.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Literal

from pydantic import Field, ValidationError

from launchtraj.config.errors import MISSING, ConfigError, ConfigIssue
from launchtraj.mission.base import Section
from launchtraj.mission.mission import Mission


class SolverSettings(Section):
    """How to solve: transcription, grid, optimizer."""

    transcription: Literal["radau", "gauss-lobatto"] = Field("radau", description=(
        "Dymos transcription"))
    order: int = Field(3, ge=3, description="transcription order (odd for Gauss-Lobatto)")
    segments_factor: float = Field(1.0, gt=0.0, description=(
        "multiplier on every phase's segment count"))
    optimizer: Literal["ipopt", "slsqp", "pyoptsparse-ipopt"] = Field("ipopt", description=(
        "driver"))
    max_iter: int = Field(500, ge=1, description="optimizer iteration limit")
    tol: float = Field(1.0e-6, gt=0.0, description="optimizer tolerance")
    verify: bool = Field(True, description="re-integrate the optimum phase by phase")


class OutputSettings(Section):
    """What to write."""

    directory: str = Field("out", description="results folder (relative to the file)")
    plots: bool = Field(True, description="write histories.png")
    record: bool = Field(True, description="write cases.sql (OpenMDAO recorder)")


class MissionFile(Section):
    """A mission file: the mission's fields, ``solver`` and ``output``."""

    mission: Mission
    solver: SolverSettings = Field(default_factory=SolverSettings)
    output: OutputSettings = Field(default_factory=OutputSettings)
    path: str = ""


def _key(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<file>"


def _issues(source: str, exc: ValidationError, data: dict) -> list[ConfigIssue]:
    issues = []
    for err in exc.errors():
        loc = [p for p in err["loc"] if p not in ("mission",)]
        msg = err["msg"]
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        value = err.get("input", MISSING)
        if isinstance(value, dict) or err["type"] == "missing":
            value = MISSING
        issues.append(ConfigIssue(source, _key(loc), msg, value))
    return issues


def _mission_data(data: dict, base: Path) -> dict:
    """The file's mission fields, with a drag table path made relative to the file."""
    out = {k: v for k, v in data.items() if k not in ("solver", "output")}
    aero = out.get("environment", {}).get("aerodynamics", {})
    if isinstance(aero, dict) and isinstance(aero.get("drag_table"), str):
        table = Path(aero["drag_table"])
        aero["drag_table"] = str(table if table.is_absolute() else base / table)
    return out


def loads(text: str, source: str = "<string>", base_dir=None) -> MissionFile:
    """Parse and validate a mission file's text (``base_dir``: where relative paths start)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([ConfigIssue(source, "<file>", f"not valid TOML: {exc}")]) from None
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    mission = _mission_data(data, base)
    try:
        return MissionFile.model_validate({"mission": mission, "solver": data.get("solver", {}),
                                           "output": data.get("output", {}), "path": source})
    except ValidationError as exc:
        raise ConfigError(_issues(source, exc, data)) from None


def load(path) -> MissionFile:
    """Read and validate a mission file; ``ConfigError`` lists every located problem."""
    path = Path(path)
    source = str(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ConfigError([ConfigIssue(source, "<file>", f"cannot read: {exc.strerror}")]) \
            from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError([ConfigIssue(source, "<file>", f"not UTF-8 text (byte "
                                       f"{exc.start}: {raw[exc.start:exc.start + 1]!r}); "
                                       "save the file as UTF-8")]) from None
    return loads(text, source, path.parent)


def is_mission_file(path) -> bool:
    """True when ``path`` is in the mission-model format (it has a ``[vehicle]`` table)."""
    try:
        return "vehicle" in tomllib.loads(Path(path).read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False
