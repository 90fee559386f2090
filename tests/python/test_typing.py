"""Typing: the stubs and py.typed are installed, mypy --strict passes on examples/ against them, the
stubs match the compiled module (mypy's stubtest), and the summary's TypedDicts match its real keys."""

from __future__ import annotations

import ast
import importlib.util
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import ashev
from conftest import REPO, SHIPPED

PACKAGE = Path(ashev.__file__).parent
HAVE_MYPY = importlib.util.find_spec("mypy") is not None
# mypy writes no cache into the work tree.
MYPY_ENV = {**os.environ, "MYPY_CACHE_DIR": os.devnull}


def test_stubs_and_py_typed_are_installed() -> None:
    assert (PACKAGE / "__init__.pyi").is_file()
    assert (PACKAGE / "py.typed").is_file()


@pytest.mark.skipif(not HAVE_MYPY, reason="mypy is not installed (pip install mypy)")
def test_examples_pass_mypy_strict() -> None:
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", str(REPO / "examples")],
        capture_output=True,
        text=True,
        cwd=REPO,
        env=MYPY_ENV,
    )
    assert p.returncode == 0, p.stdout + p.stderr


@pytest.mark.skipif(not HAVE_MYPY, reason="mypy is not installed (pip install mypy)")
def test_the_tests_type_check_against_the_stubs() -> None:
    # The test suite itself uses the API in every way; checking it (not strictly) catches stubs that
    # are too narrow.
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--check-untyped-defs", str(Path(__file__).parent)],
        capture_output=True,
        text=True,
        cwd=Path(__file__).parent,
        env=MYPY_ENV,
    )
    assert p.returncode == 0, p.stdout + p.stderr


@pytest.mark.skipif(not HAVE_MYPY, reason="mypy is not installed (pip install mypy)")
def test_stubs_match_the_module(tmp_path: Path) -> None:
    args = [sys.executable, "-m", "mypy.stubtest", "ashev"]
    help_text = subprocess.run([*args[:3], "--help"], capture_output=True, text=True, env=MYPY_ENV).stdout
    if "--ignore-disjoint-bases" in help_text:
        # Both classes are @final in the stubs, so PEP 800's @disjoint_base says nothing more.
        args.append("--ignore-disjoint-bases")
    # In a folder of its own: stubtest keeps a mypy cache in its working folder whatever it is told.
    p = subprocess.run(args, capture_output=True, text=True, cwd=tmp_path, env=MYPY_ENV)
    assert p.returncode == 0, p.stdout + p.stderr


def _declared(td: Any) -> dict[str, Any]:
    """A runtime TypedDict's keys: nested TypedDicts expanded, any other type as None."""
    return {k: _declared(t) if hasattr(t, "__required_keys__") else None for k, t in td.__annotations__.items()}


def _stub_declared(name: str) -> dict[str, Any]:
    """The same, read from the stub file's TypedDict classes (bases included)."""
    tree = ast.parse((PACKAGE / "__init__.pyi").read_text())
    classes = {
        c.name: c
        for c in tree.body
        if isinstance(c, ast.ClassDef) and c.bases and all(isinstance(b, ast.Name) for b in c.bases)
    }

    def is_td(n: str) -> bool:
        return n in classes and any(
            isinstance(b, ast.Name) and (b.id == "TypedDict" or is_td(b.id)) for b in classes[n].bases
        )

    def expand(n: str) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for b in classes[n].bases:
            if isinstance(b, ast.Name) and is_td(b.id):
                out.update(expand(b.id))
        for stmt in classes[n].body:
            if isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name):
                ann = stmt.annotation
                if isinstance(ann, ast.Name) and is_td(ann.id):
                    out[stmt.target.id] = expand(ann.id)
                else:
                    out[stmt.target.id] = None
        return out

    return expand(name)


def _check(real: dict[str, Any], td: Any, at: str) -> None:
    """`real` (a summary or one of its sections) holds only keys the TypedDict `td` declares and every
    key it requires (a nested TypedDict checked the same way, its own optional keys optional)."""
    hints = td.__annotations__
    extra = sorted(set(real) - set(hints))
    assert not extra, f"{at}: keys {extra} are not declared"
    missing = sorted(td.__required_keys__ - set(real))
    assert not missing, f"{at}: required keys {missing} are missing"
    for k, v in real.items():
        if hasattr(hints[k], "__required_keys__"):
            assert isinstance(v, dict), f"{at}.{k}"
            _check(v, hints[k], f"{at}.{k}")


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_summary_typeddicts_match_the_runtime_keys(path: Path) -> None:
    # If this fails after the core's summary gained (or lost) keys: update the TypedDicts RunInfo,
    # RideMetrics, ActiveSuspensionMetrics, PowertrainSummary, EnergyAudit, SocBalance and Summary in
    # crates/ashev-py/python/ashev/__init__.py and __init__.pyi to the keys named.
    runtime, stub = _declared(ashev.Summary), _stub_declared("Summary")
    assert runtime == stub
    results = ashev.run(path, decimate=1000)
    for r in results:
        _check(dict(r.summary), ashev.Summary, r.variant)


def test_no_key_of_the_summary_is_typed_any() -> None:
    # Issue 35: every value under Summary has a type mypy checks; none is Any (in the stubs' text, and
    # as mypy reveals the whole TypedDict).
    tree = ast.parse((PACKAGE / "__init__.pyi").read_text())
    declared = _stub_declared("Summary")

    def names(d: dict[str, Any]) -> set[str]:
        return set(d) | {k for v in d.values() if isinstance(v, dict) for k in names(v)}

    assert len(names(declared)) > 100, "the powertrain's keys and its audit are declared"
    for c in tree.body:
        if isinstance(c, ast.ClassDef) and c.name in {"Summary", "_SummaryRequired", "RunInfo", "RideMetrics",
                                                      "ActiveSuspensionMetrics", "PowertrainSummary",
                                                      "_PowertrainRequired", "EnergyAudit", "SocBalance",
                                                      "_SocBalanceRequired", "MassSummary", "MassParts"}:
            assert "Any" not in ast.unparse(c), c.name


@pytest.mark.skipif(not HAVE_MYPY, reason="mypy is not installed (pip install mypy)")
def test_mypy_reveals_no_any_in_the_summary(tmp_path: Path) -> None:
    probe = tmp_path / "probe.py"
    probe.write_text("import ashev\n\ndef f(s: ashev.Summary) -> None:\n    reveal_type(s)\n")
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", str(probe)], capture_output=True, text=True, cwd=tmp_path,
        env=MYPY_ENV,
    )
    revealed = p.stdout
    assert "Revealed type is" in revealed and "PowertrainSummary" in revealed, revealed
    assert "fuel_l_per_100km" in revealed and "residual_j" in revealed, revealed
    assert "Any" not in revealed, revealed


def test_the_namespace_holds_only_the_api() -> None:
    # Issue 35: dir(ashev) shows what __all__ documents (and `ashev.map`, documented but kept out of
    # __all__ so that `import *` does not hide the builtin); no typing helpers, no stray imports.
    public = {n for n in dir(ashev) if not n.startswith("_")}
    assert public == (set(ashev.__all__) - {"__version__"}) | {"map"}, sorted(public)
