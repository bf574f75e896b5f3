"""docs/config.md's mission-file section is the mission model's declaration, not a copy of it."""

from __future__ import annotations

import re
from pathlib import Path

from launchtraj.mission.base import Section
from launchtraj.mission.docs import config_tables, sections
from launchtraj.mission.files import MissionFile, loads

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "config.md"
START, END = "<!-- mission-tables:start -->\n", "<!-- mission-tables:end -->"


def _section() -> str:
    text = DOC.read_text(encoding="utf-8")
    start = text.index("## Mission files (the mission model)")
    return text[start:text.index("\n## ", start + 1)]


def _tables() -> str:
    text = _section()
    return text[text.index(START) + len(START):text.index(END)]


def _all_sections() -> set[type[Section]]:
    """Every Section reachable from MissionFile (by subclassing, not by the docs' own walk)."""
    out, todo = set(), list(Section.__subclasses__())
    while todo:
        cls = todo.pop()
        if cls.__module__.startswith("launchtraj.mission") and cls not in out:
            out.add(cls)
            todo.extend(cls.__subclasses__())
    return out - {MissionFile}


def test_tables_in_docs_are_generated_from_the_model():
    assert _tables() == config_tables(), (
        "docs/config.md is out of date: paste `python -m launchtraj.mission.docs` between the "
        "mission-tables markers")


EXAMPLES_IN_DOCS = {"tsto_2d/tsto_2d.toml": ["first", "second"],
                    "delta3_gto/delta3_gto.toml": ["core", "upper"],
                    "delta3_gto/delta3_gto_cartesian.toml": ["core", "upper"]}
"""The complete example files docs/config.md shows, in order, and their stages."""


def test_examples_in_docs_are_the_example_files_and_load():
    blocks = re.findall(r"```toml\n(.*?)```", _section(), flags=re.S)
    assert len(blocks) == len(EXAMPLES_IN_DOCS)
    for block, (path, stages) in zip(blocks, EXAMPLES_IN_DOCS.items()):
        example = ROOT / "examples" / path
        assert block == example.read_text(encoding="utf-8")
        mf = loads(block, "docs/config.md", base_dir=example.parent)
        assert [s.name for s in mf.mission.vehicle.stages] == stages


def test_every_field_of_every_section_is_documented():
    tables = _tables()
    headings = {m.group(2): m.start() for m in re.finditer(r"^### (.*) \((\w+)\)$", tables,
                                                           flags=re.M)}
    documented = {model.__name__ for _, model in sections()}
    assert documented == {cls.__name__ for cls in _all_sections()}
    for cls in _all_sections():
        assert cls.__name__ in headings, f"no table for {cls.__name__}"
        start = headings[cls.__name__]
        nxt = tables.find("\n### ", start + 1)
        table = tables[start:nxt if nxt >= 0 else None]
        for name in cls.model_fields:
            assert f"| `{name}` |" in table, f"{cls.__name__}.{name} is not in its table"
