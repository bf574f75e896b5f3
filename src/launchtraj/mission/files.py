"""Mission files: TOML read with ``tomllib`` into the one mission model, with located errors.

A mission file is the ``Mission`` model written out (its sections and keys, docs/config.md),
plus ``[solver]`` and ``[output]``. Validation is the model's own (pydantic), so the Python
API and the file cannot disagree; each error is reported as ``file: key.path = value: reason``
(the key path from pydantic's location, list items by index; an unknown key or choice with
the closest valid one). A file that is not UTF-8 or not TOML is a located error too, never a
traceback. After the model, what only a file can get wrong is checked: that its drag table
reads, and that ``solver.method = "shooting"`` is asked of a mission single shooting flies.

>>> from launchtraj.mission.files import load, check
>>> mf = load("mission.toml")        # MissionFile (.mission, .solver, .output) or ConfigError
>>> check("mission.toml")            # [] when valid, else the messages ``launchtraj check`` prints
"""

from __future__ import annotations

import difflib
import re
import tomllib
import types
import typing
from pathlib import Path
from typing import Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from launchtraj.mission.base import Section
from launchtraj.mission.errors import MISSING, ConfigError, ConfigIssue
from launchtraj.mission.mission import Mission

COLLOCATION_ONLY = ("transcription", "order", "segments_factor", "optimizer", "ipopt", "verify")
"""``[solver]`` keys single shooting has no use for (it has no grid and no OpenMDAO driver)."""


class SolverSettings(Section):
    """How to solve: the method, and for collocation the transcription, grid and optimizer."""

    method: Literal["collocation", "shooting"] = Field("collocation", description=(
        "'collocation' (Dymos, any plan) or 'shooting' (single shooting with COBYLA, seed "
        "section 6.8: one stage, the seed's five guidance laws from the pad)"))
    transcription: Literal["radau", "gauss-lobatto"] = Field("radau", description=(
        "Dymos transcription"))
    order: int = Field(3, ge=3, description="transcription order (odd for Gauss-Lobatto)")
    segments_factor: float = Field(1.0, gt=0.0, description=(
        "multiplier on every phase's segment count"))
    optimizer: Literal["ipopt", "slsqp", "pyoptsparse-ipopt"] = Field("ipopt", description=(
        "collocation driver (shooting: always COBYLA)"))
    max_iter: int = Field(500, ge=1, description=(
        "optimizer iteration limit (shooting: COBYLA's budget of trajectory evaluations)"))
    tol: float = Field(1.0e-6, gt=0.0, description=(
        "optimizer tolerance (shooting: COBYLA's final trust-region radius, normalized units)"))
    ipopt: dict[str, str | int | float] = Field(default_factory=dict, description=(
        "IPOPT options merged over the library's (optimizer 'ipopt' or 'pyoptsparse-ipopt'); "
        "IPOPT is asked on load whether it takes each"))
    verify: bool = Field(True, description="re-integrate the optimum phase by phase")

    @field_validator("ipopt", mode="before")
    @classmethod
    def _scalars(cls, value):
        if isinstance(value, dict):
            bad = [k for k, v in value.items() if isinstance(v, bool)
                   or not isinstance(v, (str, int, float))]
            if bad:
                raise ValueError(f"IPOPT options are strings or numbers: {bad}")
        return value

    @model_validator(mode="after")
    def _consistent(self):
        if self.method == "shooting":
            given = [k for k in COLLOCATION_ONLY if k in self.model_fields_set]
            if given:
                raise ValueError(f"{', '.join(given)} {'does' if len(given) == 1 else 'do'} "
                                 "not apply to method = 'shooting' (COBYLA over the design "
                                 "vector, no grid, no OpenMDAO driver): remove "
                                 f"{'it' if len(given) == 1 else 'them'}")
            return self
        if self.transcription == "gauss-lobatto" and self.order % 2 == 0:
            raise ValueError(f"order: transcription = 'gauss-lobatto' needs an odd order (3, 5, "
                             f"...), not {self.order}")
        if self.optimizer == "pyoptsparse-ipopt":
            try:
                import pyoptsparse  # noqa: F401
            except ImportError:
                raise ValueError("optimizer: 'pyoptsparse-ipopt' but pyOptSparse is not "
                                 "installed (it is not on PyPI: conda-forge or a source "
                                 "build); use optimizer = 'ipopt'") from None
        if self.ipopt:
            if self.optimizer == "slsqp":
                raise ValueError("ipopt: IPOPT options given but optimizer = 'slsqp'")
            moved = sorted(set(self.ipopt) & {"max_iter", "tol"})
            if moved:
                raise ValueError(f"ipopt: give {' and '.join(moved)} as solver."
                                 f"{' / solver.'.join(moved)} (one value for every optimizer)")
            from launchtraj.solvers.ipopt_options import rejected_ipopt_options

            rejected = rejected_ipopt_options(self.ipopt)
            if rejected:
                raise ValueError("ipopt: IPOPT rejects " + ", ".join(
                    f"{k} = {v!r}" for k, v in rejected.items()) + " (unknown name or wrong "
                    "type; IPOPT's own message is printed above)")
        return self

    def driver_options(self) -> dict:
        """The chosen driver's options (``trajectory.solve.solve``'s ``driver_options``)."""
        if self.optimizer == "ipopt":
            out = {"max_iter": self.max_iter, "tol": self.tol}
            if self.ipopt:
                out["ipopt_options"] = dict(self.ipopt)
            return out
        if self.optimizer == "slsqp":
            return {"maxiter": self.max_iter, "tol": self.tol}
        return {"opt_settings": {"max_iter": self.max_iter, "tol": self.tol, **self.ipopt}}


class OutputSettings(Section):
    """What to write."""

    directory: str = Field("out", description="results folder (relative to the file)")
    plots: bool = Field(True, description="write histories.png")
    record: bool = Field(True, description=(
        "write cases.sql (OpenMDAO recorder; collocation only: shooting has no driver)"))


class MissionFile(Section):
    """A mission file: the mission's fields, ``solver`` and ``output``."""

    mission: Mission
    solver: SolverSettings = Field(default_factory=SolverSettings)
    output: OutputSettings = Field(default_factory=OutputSettings)
    path: str = ""


# --- located messages -----------------------------------------------------------------------

_ROOT = object()
_TYPE_ERRORS_WITH_DOC = ("greater_than", "greater_than_equal", "less_than", "less_than_equal",
                         "float_type", "int_type", "bool_type", "string_type", "too_short",
                         "float_parsing", "int_parsing", "finite_number")
_PREFIX = re.compile(r"^([A-Za-z_]\w*(?:\.\w+)*): (.+)$", re.S)


def _root_fields() -> dict:
    """The fields of a file's top level: the mission's, ``solver`` and ``output``."""
    return {**Mission.model_fields, "solver": MissionFile.model_fields["solver"],
            "output": MissionFile.model_fields["output"]}


def _unwrap(tp):
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return tp


def _fields(tp) -> dict:
    """The fields of the table of type ``tp`` ({} when it is not a table)."""
    if tp is _ROOT:
        return _root_fields()
    tp = _unwrap(tp)
    if isinstance(tp, type) and issubclass(tp, Section):
        return tp.model_fields
    return {}


def _at(parts) -> tuple:
    """(type, FieldInfo) at the key path ``parts`` of a file ((None, None) if it leads nowhere;
    the top level is ``_ROOT``)."""
    tp, info = _ROOT, None
    for part in parts:
        inner = _unwrap(tp) if tp is not _ROOT else tp
        origin = typing.get_origin(inner)
        if origin is list:
            if not isinstance(part, int):
                return None, None
            tp = typing.get_args(inner)[0]
            continue
        if origin is dict:
            tp = typing.get_args(inner)[1]
            continue
        fields = _fields(tp)
        if part not in fields:
            return None, None
        info = fields[part]
        tp = info.annotation
    return tp, info


def _key(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _did_you_mean(word: str, choices) -> str:
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.7)
    return f'; did you mean "{close[0]}"?' if close else ""


def _unknown_key_hint(loc) -> str:
    """Where an unknown key belongs: the same key in another table (given in the wrong one),
    else the closest valid key beside it, else the closest key anywhere."""
    from launchtraj.mission.docs import sections

    paths = {}
    for path, model in sections():
        for name in model.model_fields:
            paths.setdefault(name, f"{path}.{name}".lstrip("."))
    word = str(loc[-1])
    if word in paths:
        return f'; it belongs in another table: "{paths[word]}"'
    tp, _ = _at(loc[:-1])
    here = _did_you_mean(word, _fields(tp)) if tp is not None else ""
    if here:
        return here
    close = difflib.get_close_matches(word, list(paths), n=1, cutoff=0.7)
    return f'; did you mean "{paths[close[0]]}"?' if close else ""


def _split(loc: list, msg: str) -> tuple[list, str]:
    """A validator's message that starts with a key path below ``loc`` (``phases.2: ...``,
    ``vehicle.stages.0: ...``): that key joins the location, the rest is the reason."""
    m = _PREFIX.match(msg)
    if not m:
        return loc, msg
    parts = [int(p) if p.isdigit() else p for p in m.group(1).split(".")]
    tp, _ = _at(loc)
    if tp is None or parts[0] not in _fields(tp):
        return loc, msg
    return loc + parts, m.group(2)


def _issue(source: str, err: dict) -> ConfigIssue:
    loc = [p for p in err["loc"]]
    if loc[:1] == ["mission"]:
        loc = loc[1:]
    kind, msg = err["type"], err["msg"]
    value = err.get("input", MISSING)
    if kind == "missing" or isinstance(value, dict) or (
            isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value)):
        value = MISSING  # a table (or tables): the key says which
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if kind == "value_error":
        loc, msg = _split(loc, msg)
    elif kind == "extra_forbidden":
        msg = "unknown key" + _unknown_key_hint(loc)
    elif kind == "missing":
        _, info = _at(loc)
        msg = "missing required key" + (f" ({info.description})" if info and
                                         info.description else "")
    elif kind == "literal_error":
        tp, _ = _at(loc)
        choices = typing.get_args(_unwrap(tp)) if tp is not None else ()
        msg += _did_you_mean(value, choices) if value is not MISSING else ""
    elif kind in _TYPE_ERRORS_WITH_DOC:
        _, info = _at(loc)
        if info is not None and info.description:
            msg += f" ({info.description})"
    return ConfigIssue(source, _key(loc), msg, value)


def _issues(source: str, exc: ValidationError) -> list[ConfigIssue]:
    return [_issue(source, err) for err in exc.errors()]


# --- what only a file can get wrong ---------------------------------------------------------


def _file_issues(source: str, mf: MissionFile, written: dict) -> list[ConfigIssue]:
    """The drag table reads; a shooting file is a mission single shooting flies."""
    from launchtraj.physics.aero_tables import AeroTableError, load_drag_table

    issues = []
    table = mf.mission.environment.aerodynamics.drag_table
    if table is not None:
        try:
            load_drag_table(table)
        except AeroTableError as exc:
            issues.append(ConfigIssue(source, "environment.aerodynamics.drag_table", str(exc),
                                      written.get("drag_table", table)))
    if mf.solver.method == "shooting":
        from launchtraj.shooting.solve import problems

        issues += [ConfigIssue(source, key, reason) for key, reason in problems(mf.mission)]
    return issues


def _mission_data(data: dict, base: Path) -> tuple[dict, dict]:
    """The file's mission fields, with a drag table path made relative to the file; and the
    values as written ({'drag_table': ...}) for the messages."""
    out = {k: v for k, v in data.items() if k not in ("solver", "output")}
    written = {}
    env = out.get("environment")
    aero = env.get("aerodynamics") if isinstance(env, dict) else None
    if isinstance(aero, dict) and isinstance(aero.get("drag_table"), str):
        written["drag_table"] = aero["drag_table"]
        table = Path(aero["drag_table"])
        out["environment"] = {**env, "aerodynamics": {
            **aero, "drag_table": str(table if table.is_absolute() else base / table)}}
    return out, written


def loads(text: str, source: str = "<string>", base_dir=None) -> MissionFile:
    """Parse and validate a mission file's text (``base_dir``: where relative paths start)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([ConfigIssue(source, "", f"not valid TOML: {exc}")]) from None
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    mission, written = _mission_data(data, base)
    try:
        mf = MissionFile.model_validate({"mission": mission, "solver": data.get("solver", {}),
                                         "output": data.get("output", {}), "path": source})
    except ValidationError as exc:
        raise ConfigError(_issues(source, exc)) from None
    issues = _file_issues(source, mf, written)
    if issues:
        raise ConfigError(issues)
    return mf


def load(path) -> MissionFile:
    """Read and validate a mission file; ``ConfigError`` lists every located problem."""
    path = Path(path)
    source = str(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ConfigError([ConfigIssue(source, "", f"cannot read: {exc.strerror}")]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError([ConfigIssue(source, "", f"not UTF-8 text (byte {exc.start}: "
                                       f"{raw[exc.start:exc.start + 1]!r}); save the file as "
                                       "UTF-8")]) from None
    return loads(text, source, path.parent)


def check(path) -> list[str]:
    """The errors of a mission file, as ``launchtraj check`` prints them ([] when valid).

    Warnings (legal, but likely to fail) are ``launchtraj.mission.checks.warnings(mission)``.
    """
    try:
        load(path)
    except ConfigError as exc:
        return exc.messages
    return []
