"""The command line's comparison table (issue 17, item 7): Table-3 layout that fits 100 columns for
the four variants of `bumpy_ece`, and a `--table csv` form that Python's csv module reads back with the
values of summary.json (metrics named by their summary paths, the table's label beside them, and the
reference of each Δ % as the scenario's `compare:` declares it)."""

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
    assert rows and set(rows[0]) == {
        "scenario", "metric", "label", "variant", "value", "reference", "delta_pct",
    }
    by = {(r["variant"], r["metric"]): r for r in rows}
    for variant in ("conventional_passive", "conventional_active", "hev_passive", "hev_active"):
        summary = json.loads((tmp_path / "bumpy_ece" / variant / "summary.json").read_text())
        fuel = by[(variant, "powertrain.fuel_l_per_100km")]
        assert fuel["label"] == "fuel"
        assert float(fuel["value"]) == summary["powertrain"]["fuel_l_per_100km"]
        bounce = by[(variant, "ride.bounce_acc_rms_m_per_s2")]
        assert float(bounce["value"]) == summary["ride"]["bounce_acc_rms_m_per_s2"]
    # Δ % against the reference bumpy_ece's `compare:` pairs hev_active with, recomputed here from
    # the summaries' own values; the baseline has none.
    key = "ride.bounce_acc_rms_m_per_s2"
    assert by[("hev_active", key)]["reference"] == "hev_passive"
    passive = float(by[("hev_passive", key)]["value"])
    active = float(by[("hev_active", key)]["value"])
    delta = float(by[("hev_active", key)]["delta_pct"])
    assert delta == pytest.approx(100 * (active - passive) / abs(passive), rel=1e-12)
    assert by[("conventional_passive", key)]["delta_pct"] == ""
    assert by[("conventional_passive", key)]["reference"] == ""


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
    assert "ride.bounce_acc_rms_m_per_s2" in metrics
    assert "powertrain.fuel_l_per_100km" not in metrics
