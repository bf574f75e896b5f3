"""Every Python snippet of README.md runs as written (so the quick start cannot drift)."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
SNIPPETS = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_readme_has_snippets():
    assert len(SNIPPETS) >= 2


@pytest.mark.parametrize("index", range(len(SNIPPETS)))
def test_readme_snippet_runs(index, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(SNIPPETS[index], f"README.md snippet {index}", "exec"), namespace)
    last = capsys.readouterr().out.strip().splitlines()[-1].split()
    # every snippet ends by printing whether the solve converged: it must have
    assert last[0] == "True", last
