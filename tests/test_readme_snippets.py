"""Every Python snippet of README.md runs as written (so the quick start cannot drift)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SNIPPETS = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_readme_has_snippets():
    assert len(SNIPPETS) >= 1


@pytest.mark.parametrize("index", range(len(SNIPPETS)))
def test_readme_snippet_runs(index, capsys, tmp_path, monkeypatch):
    for top in ("examples",):  # snippets read the example files by their README paths
        (tmp_path / top).symlink_to(ROOT / top, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(SNIPPETS[index], f"README.md snippet {index}", "exec"), namespace)
    # every solve in a snippet prints whether it converged first on its line: each must have
    flags = [line.split()[0] for line in capsys.readouterr().out.splitlines()
             if line.split() and line.split()[0] in ("True", "False")]
    assert flags and all(f == "True" for f in flags), flags
