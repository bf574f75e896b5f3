"""Typed, located access to one TOML table, collecting every problem instead of stopping.

A ``Section`` wraps a table with its key path (``stages[0].engine``). Each accessor reads one
key, checks its type and range, records an issue when it is wrong and returns ``None`` then,
so the caller carries on and the later cross-checks skip what they cannot judge. ``finish``
reports the keys nobody read: unknown keys (with the closest valid key, difflib) and keys that
exist in the schema but do not apply here (e.g. ``eccentricity`` with ``kind = "circular"``).
"""

from __future__ import annotations

import difflib
import math
from typing import Any

from launchtraj.config.errors import MISSING, ConfigIssue

REQUIRED = object()
"""Default marker: the key must be present."""

_TYPE_NAMES = {bool: "a boolean", int: "an integer", float: "a float", str: "a string",
               dict: "a table", list: "an array"}


def type_name(value: Any) -> str:
    """'a string', 'an integer', ... for messages (datetimes and others by class name)."""
    return _TYPE_NAMES.get(type(value), type(value).__name__)


def closest(word: str, choices, hint: str = "valid") -> str:
    """' (did you mean "x"?)' with the closest choice, or a list of the choices."""
    choices = sorted(choices)
    match = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    if match:
        return f'did you mean "{match[0]}"? ({hint}: {", ".join(choices)})'
    return f"{hint}: {', '.join(choices)}"


class Collector:
    """Issues of one load: errors (the config is rejected) and warnings (it is accepted)."""

    def __init__(self, source: str):
        self.source = source
        self.errors: list[ConfigIssue] = []
        self.warnings: list[ConfigIssue] = []

    def error(self, key: str, reason: str, value: Any = MISSING) -> None:
        self.errors.append(ConfigIssue(self.source, key, reason, value))

    def warn(self, key: str, reason: str, value: Any = MISSING) -> None:
        self.warnings.append(ConfigIssue(self.source, key, reason, value))


class Section:
    """One TOML table at key path ``path``; ``allowed`` are all the keys the schema knows there."""

    def __init__(self, col: Collector, data: dict, path: str, allowed):
        self.col = col
        self.data = data
        self.path = path
        self.allowed = tuple(allowed)
        self.used: set[str] = set()
        self.context = ""
        # Schema keys of another variant (e.g. collocation settings with method = "shooting"):
        # kept in the file so that switching variant is a one-key edit; warned, not rejected.
        self.other_variant: set[str] = set()

    # ------------------------------------------------------------------------------ helpers
    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def has(self, name: str) -> bool:
        return name in self.data

    def error(self, name: str, reason: str, value: Any = MISSING) -> None:
        self.col.error(self.key(name), reason, value)

    def _raw(self, name: str, default):
        self.used.add(name)
        if name in self.data:
            return self.data[name]
        if default is REQUIRED:
            self.error(name, "missing required key")
        return MISSING

    # ------------------------------------------------------------------------------ scalars
    def number(self, name: str, default=REQUIRED, *, gt=None, ge=None, lt=None, le=None,
               why: str = "") -> float | None:
        """A finite float (TOML integers accepted, booleans not), optionally range-checked."""
        raw = self._raw(name, default)
        if raw is MISSING:
            return None if default is REQUIRED else default
        if isinstance(raw, bool) or not isinstance(raw, (int, float)):
            self.error(name, f"expected a number, got {type_name(raw)}", raw)
            return None
        value = float(raw)
        if not math.isfinite(value):
            self.error(name, "must be a finite number", raw)
            return None
        for bound, ok, text in ((gt, lambda b: value > b, ">"), (ge, lambda b: value >= b, ">="),
                                (lt, lambda b: value < b, "<"), (le, lambda b: value <= b, "<=")):
            if bound is not None and not ok(bound):
                self.error(name, f"must be {text} {bound:g}" + (f" ({why})" if why else ""), raw)
                return None
        return value

    def integer(self, name: str, default=REQUIRED, *, ge=None, le=None,
                why: str = "") -> int | None:
        """A TOML integer; a float (even 1.0) or a boolean is a type error."""
        raw = self._raw(name, default)
        if raw is MISSING:
            return None if default is REQUIRED else default
        if isinstance(raw, bool) or not isinstance(raw, int):
            self.error(name, f"expected an integer, got {type_name(raw)}", raw)
            return None
        if ge is not None and raw < ge:
            self.error(name, f"must be >= {ge}" + (f" ({why})" if why else ""), raw)
            return None
        if le is not None and raw > le:
            self.error(name, f"must be <= {le}" + (f" ({why})" if why else ""), raw)
            return None
        return raw

    def boolean(self, name: str, default=REQUIRED) -> bool | None:
        raw = self._raw(name, default)
        if raw is MISSING:
            return None if default is REQUIRED else default
        if not isinstance(raw, bool):
            self.error(name, f"expected a boolean (true or false), got {type_name(raw)}", raw)
            return None
        return raw

    def string(self, name: str, default=REQUIRED, *, choices=None) -> str | None:
        """A string, optionally one of ``choices`` (an unknown one gets the closest suggested)."""
        raw = self._raw(name, default)
        if raw is MISSING:
            return None if default is REQUIRED else default
        if not isinstance(raw, str):
            self.error(name, f"expected a string, got {type_name(raw)}", raw)
            return None
        if choices is not None and raw not in choices:
            self.error(name, "unknown value; " + closest(raw, choices, "choices"), raw)
            return None
        return raw

    def string_list(self, name: str, default=REQUIRED) -> list[str] | None:
        raw = self._raw(name, default)
        if raw is MISSING:
            return None if default is REQUIRED else default
        if not isinstance(raw, list) or not all(isinstance(v, str) for v in raw):
            self.error(name, f"expected an array of strings, got {type_name(raw)}", raw)
            return None
        return list(raw)

    # ------------------------------------------------------------------------------ tables
    def table(self, name: str, allowed, required: bool = False) -> Section | None:
        """Sub-table ``name`` as a Section, or None when absent (an error if required)."""
        raw = self._raw(name, REQUIRED if required else None)
        if raw is MISSING or raw is None:
            return None
        if not isinstance(raw, dict):
            self.error(name, f"expected a table ([{self.key(name)}]), got {type_name(raw)}", raw)
            return None
        return Section(self.col, raw, self.key(name), allowed)

    def tables(self, name: str, allowed, required: bool = False) -> list[Section] | None:
        """Array of tables ``[[name]]`` as Sections, or None when absent."""
        raw = self._raw(name, REQUIRED if required else None)
        if raw is MISSING or raw is None:
            return None
        if not isinstance(raw, list) or not all(isinstance(v, dict) for v in raw):
            self.error(name, f"expected an array of tables ([[{self.key(name)}]]), got "
                             f"{type_name(raw)}", raw)
            return None
        return [Section(self.col, v, f"{self.key(name)}[{i}]", allowed)
                for i, v in enumerate(raw)]

    def finish(self) -> None:
        """Report every key not read: inapplicable here (schema key) or unknown (with a hint)."""
        for name in self.data:
            if name in self.used:
                continue
            if name in self.allowed:
                where = f" with {self.context}" if self.context else " here"
                if name in self.other_variant:
                    self.col.warn(self.key(name), f"ignored{where}", self.data[name])
                else:
                    self.error(name, f"key not used{where}", self.data[name])
            else:
                self.error(name, "unknown key; " + closest(name, self.allowed, "valid keys"))
