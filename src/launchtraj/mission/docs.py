"""The mission-file tables of docs/config.md, generated from the model's own declaration.

``config_tables()`` walks the pydantic models from ``MissionFile`` down and renders one markdown
table per section (key, type, default, bounds, description: the ``Field`` declarations), then
the guidance design parameters (``DESIGN_PARAMETERS``), the end events (``END_EVENTS``) and the
objectives (``OBJECTIVES``). ``tests/test_mission_docs.py`` checks that docs/config.md holds
exactly this text, so the docs cannot drift from the declaration.

    python -m launchtraj.mission.docs      # prints the tables
"""

from __future__ import annotations

import types
import typing

import annotated_types as at
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined

from launchtraj.mission.base import Section
from launchtraj.mission.design import DESIGN_PARAMETERS, LAW_PARAMETERS
from launchtraj.mission.files import MissionFile
from launchtraj.mission.plan import END_EVENTS
from launchtraj.mission.target import OBJECTIVES

_SCALARS = {float: "float", int: "integer", str: "string", bool: "boolean"}
_FILE_ONLY = {"path"}
"""``MissionFile`` fields set by the loader, not keys of the file."""


def _args(tp):
    """``tp`` without ``None`` (an optional value) and whether it was optional."""
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        optional = len(args) < len(typing.get_args(tp))
        return (args[0] if len(args) == 1 else typing.Union[tuple(args)]), optional
    return tp, False


def _children(tp, path: str):
    """(path, Section class) of the tables nested in a field of type ``tp`` at ``path``."""
    tp, _ = _args(tp)
    origin = typing.get_origin(tp)
    if origin is list:
        return _children(typing.get_args(tp)[0], path + "[]")
    if origin is dict:
        return _children(typing.get_args(tp)[1], path + ".<key>")
    if isinstance(tp, type) and issubclass(tp, Section):
        return [(path, tp)]
    return []


def sections() -> list[tuple[str, type[Section]]]:
    """(key path, model) of every table of a mission file, depth first; the file's top level
    (the ``Mission`` fields) has the path ``""``. A model met again is not listed twice."""
    out, seen = [], set()

    def walk(path, model):
        if model in seen:
            return
        seen.add(model)
        out.append((path, model))
        for name, f in model.model_fields.items():
            for sub_path, sub in _children(f.annotation, f"{path}.{name}".lstrip(".")):
                walk(sub_path, sub)

    walk("", MissionFile.model_fields["mission"].annotation)
    for name in ("solver", "output"):
        walk(name, MissionFile.model_fields[name].annotation)
    return out


def _type(tp, where: dict) -> str:
    tp, optional = _args(tp)
    origin = typing.get_origin(tp)
    if origin is typing.Literal:
        text = " or ".join(sorted({_SCALARS[type(v)] for v in typing.get_args(tp)}))
    elif origin in (list, dict):
        text = ("list of " if origin is list else "table of ") + \
            _type(typing.get_args(tp)[-1], where).replace("table", "tables", 1)
    elif isinstance(tp, type) and issubclass(tp, Section):
        text = f"table (`{where[tp]}`)"
    elif origin in (typing.Union, types.UnionType):
        names = [_type(a, where) for a in typing.get_args(tp)]
        text = ", ".join(names[:-1]) + " or " + names[-1]
    else:
        text = _SCALARS.get(tp, getattr(tp, "__name__", str(tp)))
    return text + (" (optional)" if optional else "")


def _value(v) -> str:
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    return f"{v:.10g}" if isinstance(v, float) and abs(v) >= 1e7 else repr(v)


def _default(f: FieldInfo) -> str:
    made = f.default_factory() if f.default_factory is not None else f.default
    if made is PydanticUndefined:
        return "**required**"
    return "(its defaults)" if isinstance(made, Section) else f"`{_value(made)}`"


def _bounds(f: FieldInfo) -> str:
    parts = []
    for m in f.metadata:
        for cls, op, attr in ((at.Gt, ">", "gt"), (at.Ge, ">=", "ge"), (at.Lt, "<", "lt"),
                              (at.Le, "<=", "le"), (at.MinLen, "length >=", "min_length")):
            if isinstance(m, cls):
                parts.append(f"{op} {_value(getattr(m, attr))}")
    tp, _ = _args(f.annotation)
    if typing.get_origin(tp) is typing.Literal:
        parts.append("one of " + ", ".join(f"`{_value(v)}`" for v in typing.get_args(tp)))
    return ", ".join(parts)


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]


def config_tables() -> str:
    """The markdown tables of every mission-file section, design parameter, end event and
    objective (docs/config.md, between the ``mission-tables`` markers)."""
    found = sections()
    where = {model: path or "top level" for path, model in found}
    lines = []
    for path, model in found:
        rows = [[f"`{name}`", _type(f.annotation, where), _default(f), _bounds(f),
                 f.description or ""]
                for name, f in model.model_fields.items() if name not in _FILE_ONLY]
        doc = " ".join((model.__doc__ or "").split()) if path else "The file's top level."
        lines += [f"### {f'`{path}`' if path else 'top level'} ({model.__name__})", "", doc,
                  ""] + _table(
            ["key", "type", "default", "bounds", "description"], rows) + [""]
    kinds = {key: [k for k, keys in LAW_PARAMETERS.items() if key in keys]
             for key in DESIGN_PARAMETERS}
    lines += ["### Guidance design parameters (keys of `plan.phases[].design`)", "",
              "Values in the key's unit; `default` is the starting value, `lower`/`upper` the "
              "bounds, each overridden by the phase's `design.<key>` table.", ""]
    lines += _table(["key", "phase kinds", "seed symbol", "default", "lower", "upper", "doc"],
                    [[f"`{p.key}`", ", ".join(f"`{k}`" for k in kinds[p.key]),
                      p.symbol, _value(p.default), _value(p.lower), _value(p.upper), p.doc]
                     for p in DESIGN_PARAMETERS.values()]) + [""]
    lines += ["### End events (`plan.phases[].end`)", ""]
    lines += _table(["end", "meaning"], [[f"`{k}`", v] for k, v in END_EVENTS.items()]) + [""]
    lines += ["### Objectives (`objective`)", ""]
    lines += _table(["objective", "meaning"], [[f"`{k}`", v] for k, v in OBJECTIVES.items()])
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(config_tables(), end="")
