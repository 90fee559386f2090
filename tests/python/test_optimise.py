"""examples/optimise.py (issue 14, acceptance 2): the CI budget writes a non-empty Pareto front whose
points all meet the constraints it claims, checked here from the PNGV targets and fresh runs."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from csv import DictReader
from pathlib import Path

import pytest

import ashev
from conftest import REPO

OPTIMISE = REPO / "examples" / "optimise.py"
BUMPY = REPO / "scenarios" / "bumpy_ece.yaml"

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("pymoo") is None or importlib.util.find_spec("pandas") is None,
    reason="the optimiser needs pymoo and pandas (tests/all.sh installs them)",
)

#: docs/MODEL.md §12: 0-60 mph <= 12 s, 40-60 mph <= 5.3 s, 0-85 mph <= 23.4 s, max speed >= 85 mph.
PNGV_AT_MOST = {"accel_0_60mph_s": 12.0, "accel_40_60mph_s": 5.3, "accel_0_85mph_s": 23.4}
PNGV_MAX_SPEED_KMH = 85 * 1.609344


def base() -> ashev.Scenario:
    """The study's scenario with the test mass built from the parts, as examples/optimise.py runs it."""
    sc = ashev.load_scenario(BUMPY)
    sc.set("vehicle.mass.mode", "built_up")
    return sc


def design(row: dict[str, float]) -> ashev.Scenario:
    sc = base()
    sc.set("suspension.c_sky_n_s_per_m", row["c_sky_n_s_per_m"], variant="hev_active")
    sc.set("suspension.active_spring_scale", row["spring_scale"], variant="hev_active")
    sc.set("powertrain.parallel_hev.strategy.fuzzy.soc_low", row["soc_low"], variant="hev_active")
    sc.set(
        "powertrain.parallel_hev.strategy.fuzzy.soc_high",
        row["soc_low"] + row["soc_width"],
        variant="hev_active",
    )
    sc.set("powertrain.parallel_hev.motor_power_kw", row["motor_power_kw"], variant="hev_active")
    return sc


def test_small_budget_front_meets_its_constraints(tmp_path: Path) -> None:
    p = subprocess.run(
        [sys.executable, str(OPTIMISE), "--small", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    csv = tmp_path / "pareto_front.csv"
    header = csv.read_text().splitlines()[0]
    assert header.startswith("# constraints met by every row:")
    lines = [line for line in csv.read_text().splitlines() if not line.startswith("#")]
    front = [{k: float(v) if v else float("nan") for k, v in r.items()} for r in DictReader(lines)]
    assert len(front) > 0
    assert (tmp_path / "pareto_front.png").stat().st_size > 1000
    # The limits it claims: PNGV, or the study HEV's own figure where the study HEV misses PNGV.
    study = ashev.performance(base(), "hev_active")
    for key, target in PNGV_AT_MOST.items():
        assert f"{key} <= {max(target, study[key]):.6g}" in header
    for row in front:
        perf = ashev.performance(design(row), "hev_active")
        for key, target in PNGV_AT_MOST.items():
            assert perf[key] is not None and perf[key] <= max(target, study[key]) * (1 + 1e-12), (key, row)
            assert perf[key] == pytest.approx(row[key], rel=1e-12)
        assert perf["max_speed_kmh"] >= PNGV_MAX_SPEED_KMH
    # The objectives are those of the design's own run (one row, re-run here; zero-ΔSOC on).
    row = front[0]
    s = ashev.run(design(row), "hev_active").summary
    assert s["ride"]["iso2631_wk_rms_m_per_s2"] == pytest.approx(row["wk_rms_m_per_s2"], rel=1e-9)
    assert s["powertrain"]["fuel_l_per_100km"] == pytest.approx(row["fuel_l_per_100km"], rel=1e-9)
    assert s["active_suspension"]["energy_j"] == pytest.approx(row["as_energy_j"], rel=1e-9)
    assert s["powertrain"]["soc_balance"] is not None


def test_performance_from_python_matches_the_cli_json(tmp_path: Path) -> None:
    from conftest import run_cli
    import json

    p = run_cli("perf", "scenarios/pt_udds_hot.yaml", "--out", str(tmp_path), "--quiet")
    assert p.returncode == 0, p.stderr
    for variant in ["conventional", "hev"]:
        cli = json.loads((tmp_path / "pt_udds_hot" / f"{variant}.performance.json").read_text())
        assert ashev.performance(REPO / "scenarios" / "pt_udds_hot.yaml", variant) == cli


def test_performance_errors_are_scenario_errors() -> None:
    with pytest.raises(ashev.ScenarioError, match="need a powertrain"):
        ashev.performance(REPO / "scenarios" / "ride_bump.yaml", "passive")
    with pytest.raises(ashev.ScenarioError, match="no variant named"):
        ashev.performance(BUMPY, "nope")
