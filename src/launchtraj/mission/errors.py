"""Mission-file errors: every issue names the file, the key path, the value and the reason."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

MISSING = object()
"""Marker for 'no value' (a missing key), distinct from any TOML value."""


def toml_repr(value: Any) -> str:
    """A value as it would be written in TOML (true, "text", 1.5, [1, 2]), for messages."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_repr(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {toml_repr(v)}" for k, v in value.items()) + "}"
    return repr(value)


@dataclass(frozen=True)
class ConfigIssue:
    """One problem found in a mission file.

    Attributes
    ----------
    source : str
        The file (or ``<string>`` / ``<dict>``) the value came from.
    key : str
        Key path, e.g. ``vehicle.stages[0].engine.isp_vacuum_s``; empty for a problem of the
        file itself (not readable, not UTF-8, not TOML) or of no one key.
    reason : str
        Why the value is wrong, with the valid range or choices.
    value : Any
        The offending value, or ``MISSING`` when the key is absent or the issue has no value.
    """

    source: str
    key: str
    reason: str
    value: Any = MISSING

    @property
    def message(self) -> str:
        """``file: key = value: reason`` (``file: key: reason`` when there is no value,
        ``file: reason`` when there is no key)."""
        if not self.key:
            return f"{self.source}: {self.reason}"
        if self.value is MISSING:
            return f"{self.source}: {self.key}: {self.reason}"
        return f"{self.source}: {self.key} = {toml_repr(self.value)}: {self.reason}"

    def __str__(self) -> str:
        return self.message


class ConfigError(ValueError):
    """A mission file failed validation; ``issues`` lists every problem found (not the first).

    ``str(error)`` is a header line followed by one line per issue.
    """

    def __init__(self, issues: list[ConfigIssue]):
        self.issues = list(issues)
        source = self.issues[0].source if self.issues else "<config>"
        n = len(self.issues)
        lines = [f"{source}: {n} error{'s' if n != 1 else ''} in mission file"]
        lines += [f"  {issue.message}" for issue in self.issues]
        super().__init__("\n".join(lines))

    @property
    def messages(self) -> list[str]:
        """One message per issue."""
        return [issue.message for issue in self.issues]
