"""Issue 31: a result folder says what made it. `Result.spec_yaml` is the variant as a scenario file of
its own, the folder's `scenario.yaml` (from the CLI and from `Result.write`), which `load_result` reads
back, and running it gives the same summary."""

from __future__ import annotations

import json
from pathlib import Path

import ashev
from conftest import RIDE_BUMP, run_cli


def test_load_result_reads_the_cli_scenario_yaml(tmp_path: Path) -> None:
    p = run_cli("run", str(RIDE_BUMP), "--out", str(tmp_path), "--formats", "csv", "--quiet")
    assert p.returncode == 0, p.stderr
    for variant in ["passive", "active"]:
        folder = tmp_path / "ride_bump" / variant
        text = (folder / "scenario.yaml").read_text()
        loaded = ashev.load_result(folder)
        assert loaded.spec_yaml == text
        # The same text as a run from Python gives, and that text runs to the CLI's summary.
        live = ashev.run(RIDE_BUMP, variant, record=False)
        assert live.spec_yaml == text
        again = ashev.run(ashev.Scenario.from_yaml(text, str(tmp_path / "again.yaml")), variant, record=False)
        assert again.summary == json.loads((folder / "summary.json").read_text())
        prov = json.loads((folder / "provenance.json").read_text())
        assert prov["ashev_version"] == ashev.__version__


def test_result_write_records_scenario_and_provenance(tmp_path: Path) -> None:
    r = ashev.run(RIDE_BUMP, "active")
    folder = r.write(tmp_path)
    assert (folder / "scenario.yaml").read_text() == r.spec_yaml
    assert json.loads((folder / "provenance.json").read_text())["ashev_version"] == ashev.__version__
    back = ashev.load_result(folder)
    assert back.spec_yaml == r.spec_yaml and back.summary == r.summary
    # Written again from the loaded result, the folder keeps its scenario.yaml.
    again = back.write(tmp_path / "second")
    assert (again / "scenario.yaml").read_text() == r.spec_yaml


def test_a_folder_without_scenario_yaml_loads_with_an_empty_spec(tmp_path: Path) -> None:
    folder = ashev.run(RIDE_BUMP, "passive").write(tmp_path)
    (folder / "scenario.yaml").unlink()
    assert ashev.load_result(folder).spec_yaml == ""
