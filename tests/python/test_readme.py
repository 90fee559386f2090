"""Every Python block of README.md and docs/GUIDE.md runs (issue 31), as a user would paste it: each block
executed on its own, in a fresh namespace, in a scratch working folder (it writes `results/` and
`bump.html` there). The shell and YAML blocks are run by tests/readme.rs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DOCUMENTS = ["README.md", "docs/GUIDE.md"]


def python_blocks() -> list[tuple[str, str]]:
    found = []
    for doc in DOCUMENTS:
        text = (REPO / doc).read_text()
        for m in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
            line = text[: m.start()].count("\n") + 1
            found.append((f"{doc}:{line}", m.group(1)))
    return found


BLOCKS = python_blocks()


def test_the_documents_have_python_blocks() -> None:
    assert len(BLOCKS) >= 2, BLOCKS


@pytest.mark.parametrize("where, code", BLOCKS, ids=[w for w, _ in BLOCKS])
def test_python_block_runs(where: str, code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, where, "exec"), {"__name__": "__readme__"})
