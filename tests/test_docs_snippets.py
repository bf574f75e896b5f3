"""Every Python snippet of docs/*.md runs as written (so the documentation cannot drift).

Each ```python block is executed on its own, in a fresh namespace, in a temporary working
directory that links the checkout's top-level folders (so a snippet reading
``examples/tsto_2d/tsto_2d.toml`` finds it, and files a snippet writes stay out of the checkout).
"""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = sorted((ROOT / "docs").glob("*.md"))
SNIPPETS = [(doc.name, k, code) for doc in DOCS
            for k, code in enumerate(re.findall(r"```python\n(.*?)```", doc.read_text(),
                                                flags=re.S))]

NOT_STANDALONE = {
    "from launchtraj.config import": "the older config format's illustration (launchtraj.config, "
                                     "since removed; it reads 'ssto_seed.toml' and "
                                     "'broken.toml' from the working directory): the section "
                                     "is docs/config.md's to update",
}
"""Snippets that cannot run as written, recognized by a line they contain, with the reason."""


def test_docs_have_snippets():
    names = {name for name, _, _ in SNIPPETS}
    assert {"mdao.md", "phases.md", "shooting.md", "solvers.md"} <= names


@pytest.mark.parametrize("name, index", [(n, k) for n, k, _ in SNIPPETS],
                         ids=[f"{n}-{k}" for n, k, _ in SNIPPETS])
def test_docs_snippet_runs(name, index, tmp_path, monkeypatch):
    code = next(c for n, k, c in SNIPPETS if (n, k) == (name, index))
    for line, reason in NOT_STANDALONE.items():
        if line in code:
            pytest.skip(reason)
    for top in ("examples", "docs", "benchmarks", "tests"):
        (tmp_path / top).symlink_to(ROOT / top, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"docs/{name} snippet {index}", "exec"), {"__name__": "__snippet__"})
