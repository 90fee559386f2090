"""The command line's comparison table (issue 17, item 7): Table-3 layout that fits 100 columns for
the four variants of `bumpy_ece`, and a `--table csv` form that Python's csv module reads back with the
values of summary.json."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from conftest import SCENARIOS, run_cli


def test_the_default_table_fits_100_columns(tmp_path: Path) -> None:
    p = run_cli("run", str(SCENARIOS / "bumpy_ece.yaml"), "--out", str(tmp_path), "--formats", "none")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert any(line.startswith("bounce acc RMS [m/s²]") for line in lines), p.stdout
    widest = max(lines, key=len)
    assert len(widest) <= 100, widest


def test_the_csv_table_parses_and_holds_the_summaries(tmp_path: Path) -> None:
    p = run_cli(
        "run", str(SCENARIOS / "bumpy_ece.yaml"), "--out", str(tmp_path), "--formats", "none",
        "--table", "csv",
    )
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    assert rows and set(rows[0]) == {"scenario", "metric", "unit", "variant", "value", "delta_pct"}
    by = {(r["variant"], r["metric"]): r for r in rows}
    for variant in ("conventional_passive", "conventional_active", "hev_passive", "hev_active"):
        summary = json.loads((tmp_path / "bumpy_ece" / variant / "summary.json").read_text())
        fuel = by[(variant, "fuel")]
        assert fuel["unit"] == "L/100km"
        assert float(fuel["value"]) == summary["powertrain"]["fuel_l_per_100km"]
        bounce = by[(variant, "bounce acc RMS")]
        assert float(bounce["value"]) == summary["ride"]["bounce_acc_rms_m_per_s2"]
    # Δ % against the first variant, recomputed here from the summaries' own values.
    first = float(by[("conventional_passive", "bounce acc RMS")]["value"])
    active = float(by[("hev_active", "bounce acc RMS")]["value"])
    delta = float(by[("hev_active", "bounce acc RMS")]["delta_pct"])
    assert delta == pytest.approx(100 * (active - first) / abs(first), rel=1e-12)
    assert by[("conventional_passive", "bounce acc RMS")]["delta_pct"] == ""


def test_the_json_table_is_one_block_per_scenario(tmp_path: Path) -> None:
    p = run_cli(
        "run", str(SCENARIOS / "ride_bump.yaml"), str(SCENARIOS / "pt_udds_hot.yaml"),
        "--out", str(tmp_path), "--formats", "none", "--table", "json",
    )
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert [b["scenario"] for b in doc] == ["ride_bump", "pt_udds_hot"]
    assert doc[0]["variants"] == ["passive", "active"]
    metrics = {m["metric"] for m in doc[0]["metrics"]}
    assert "bounce acc RMS" in metrics and "fuel" not in metrics
