"""The examples run as tests (a demo that no longer runs is a bug)."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import REPO, RIDE_BUMP

SWEEP = REPO / "examples" / "csky_sweep.py"


def test_csky_sweep_prints_a_table_and_plots_when_it_can(tmp_path: Path) -> None:
    png = tmp_path / "sweep.png"
    p = subprocess.run(
        [sys.executable, str(SWEEP), str(RIDE_BUMP), "--values", "0", "2500", "5000", "--plot", str(png)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    rows = [line.split() for line in p.stdout.splitlines() if line.startswith("ride_bump ")]
    assert [float(r[1]) for r in rows] == [0.0, 2500.0, 5000.0]
    energy = [float(r[2]) for r in rows]
    bounce = [float(r[5]) for r in rows]
    assert energy[0] == 0.0 and energy[0] < energy[1] < energy[2]
    assert bounce[0] > bounce[1] > bounce[2]
    if importlib.util.find_spec("matplotlib") is not None:
        assert png.stat().st_size > 1000
    else:
        assert "matplotlib is not installed" in p.stdout
        assert not png.exists()


def test_csky_sweep_reports_bad_input_with_exit_code_2(tmp_path: Path) -> None:
    p = subprocess.run(
        [sys.executable, str(SWEEP), str(RIDE_BUMP), "--variant", "nope", "--no-plot"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2
    assert "no variant named `nope`" in p.stderr


def test_the_guide_python_example_runs(tmp_path: Path) -> None:
    guide = (REPO / "docs" / "GUIDE.md").read_text()
    block = guide.split("\n## Python\n", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    shutil.copytree(REPO / "scenarios", tmp_path / "scenarios")
    p = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert sorted(x.name for x in (tmp_path / "results" / "ride_bump" / "active").iterdir()) == [
        "channels.csv",
        "provenance.json",
        "scenario.yaml",
        "summary.json",
    ]


def test_dask_sweep_example_runs_on_a_local_cluster() -> None:
    import pytest

    pytest.importorskip("distributed")
    p = subprocess.run(
        [sys.executable, str(REPO / "examples" / "dask_sweep.py"), str(RIDE_BUMP), "--gains", "1000", "3000",
         "--scales", "0.75"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    rows = [line.split() for line in p.stdout.splitlines() if line.strip().startswith("active ")]
    # One row per gain for the skyhook variant; the higher gain draws more actuator energy.
    assert [float(r[1]) for r in rows] == [1000.0, 3000.0]
    assert float(rows[0][4]) < float(rows[1][4])
