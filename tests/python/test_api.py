"""The Python API: loading, inspecting and changing scenarios, running them, and what a Result holds.

Summaries and channels are compared with the command-line tool's own files for the same scenarios,
exactly: the Python module is a second front end on one core, not a second implementation.
"""

from __future__ import annotations

import copy
import csv
import inspect
import json
import os
import pickle
import sys
from pathlib import Path

import numpy as np
import pytest

import ashev
from conftest import RIDE_BUMP, SHIPPED, cli_summary


def all_variants(scenario: ashev.Scenario | Path) -> list[ashev.Result]:
    """run() of a scenario that declares variants: a list."""
    results = ashev.run(scenario)
    assert isinstance(results, list)
    return results


# ---------------------------------------------------------------------------------------------------
# Scenario: load, inspect, change, YAML round trip


def test_load_scenario_reads_name_path_and_variants() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    assert sc.name == "ride_bump"
    assert sc.path == str(RIDE_BUMP)
    assert sc.variants == ["passive", "active"]
    assert "ride_bump" in repr(sc)


def test_get_reads_written_values_defaults_and_vehicle_values() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    # Written in the file.
    assert sc.get("road.bumps.height_m") == 0.05
    assert sc["simulation.output_decimation"] == 10
    assert sc["variants[1].suspension.c_sky_n_s_per_m"] == 2500.0
    # Not written in the base: a value every variant shares (a default, or the vehicle's).
    assert sc.get("suspension.c_sky_n_s_per_m") == 2500.0
    assert sc["vehicle.ride.sprung_mass_kg"] == pytest.approx(1375.9)
    assert isinstance(sc["vehicle.ride"], dict)
    assert "road.bumps" in sc
    assert "road.sine" not in sc


def test_get_with_a_variant_sees_the_layered_values() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    assert sc.get("suspension.mode", variant="passive") == "passive"
    assert sc.get("suspension.mode", variant="active") == "skyhook"
    assert sc.get("suspension.active_spring_scale", variant="active") == 0.75
    assert sc.get("road.bumps.spacing_m", variant="active") == 25.0
    assert sc.get("name", variant="active") == "ride_bump"


def test_get_raises_keyerror_for_a_missing_or_ambiguous_setting() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    with pytest.raises(KeyError, match="road.nothing"):
        sc.get("road.nothing")
    with pytest.raises(KeyError, match="no_such"):
        sc["vehicle.ride.no_such"]
    with pytest.raises(KeyError, match="differs between its variants"):
        sc.get("suspension.mode")
    with pytest.raises(KeyError, match="malformed"):
        sc.get("road..bumps")
    with pytest.raises(KeyError, match="malformed"):
        sc.get("variants[x]")


def test_set_changes_the_setting_and_the_run() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    before = ashev.run(sc, "active").summary
    sc.set("suspension.c_sky_n_s_per_m", 4000.0, variant="active")
    assert sc.get("suspension.c_sky_n_s_per_m", variant="active") == 4000.0
    assert sc["variants[1].suspension.c_sky_n_s_per_m"] == 4000.0
    after = ashev.run(sc, "active").summary
    assert "4000" in after["run"]["suspension"]
    assert after["active_suspension"]["energy_j"] > before["active_suspension"]["energy_j"]
    assert after["ride"]["bounce_acc_rms_m_per_s2"] < before["ride"]["bounce_acc_rms_m_per_s2"]


def test_the_actuator_and_regeneration_are_set_by_path_and_reported_by_name() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    before = ashev.run(sc, "active").summary["active_suspension"]
    sc.set(
        "suspension.actuator",
        {"electromagnetic": {"force_constant_n_per_a": 100.0, "resistance_ohm": 1.0}},
        variant="active",
    )
    sc.set("suspension.regeneration", {"efficiency": 0.7}, variant="active")
    after = ashev.run(sc, "active").summary["active_suspension"]
    assert before["regenerated_energy_j"] == 0.0 and before["copper_loss_j"] == 0.0
    assert after["regenerated_energy_j"] > 0.0 and after["copper_loss_j"] > 0.0
    assert after["net_energy_j"] == pytest.approx(after["energy_j"] - after["regenerated_energy_j"], rel=1e-12)
    with pytest.raises(ashev.ScenarioError, match="exactly one law"):
        sc.set("suspension.control", {"skyhook": {"c_sky_n_s_per_m": 1.0}, "lqr": {}}, variant="passive")


def test_setting_the_base_reaches_the_variants_that_do_not_override_it() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    # No run reads it (passive ignores a gain, active sets its own): written, with a warning.
    with pytest.warns(ashev.ShadowedSettingWarning, match="no variant runs with it"):
        sc["suspension.c_sky_n_s_per_m"] = 3000.0
    assert sc["suspension.c_sky_n_s_per_m"] == 3000.0  # as written in the base now
    assert sc.get("suspension.c_sky_n_s_per_m", variant="passive") == 3000.0
    # The active variant writes its own gain, which wins.
    assert sc.get("suspension.c_sky_n_s_per_m", variant="active") == 2500.0


def test_set_creates_missing_mappings_and_vehicle_overrides() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    sc.set("vehicle.ride.sprung_mass_kg", 1500.0)
    # ride_bump keeps the study's unified mass (`mass: {mode: fixed}`), which the set leaves as it was.
    assert sc.to_dict()["vehicle"] == {"base": "small_car", "mass": {"mode": "fixed"}, "ride": {"sprung_mass_kg": 1500.0}}
    for v in sc.variants:
        assert sc.get("vehicle.ride.sprung_mass_kg", variant=v) == 1500.0
    # Other vehicle values are still the base vehicle's.
    assert sc["vehicle.ride.track_width_m"] == ashev.load_scenario(RIDE_BUMP)["vehicle.ride.track_width_m"]


def test_set_accepts_numpy_scalars_and_plain_containers() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    sc.set("suspension.c_sky_n_s_per_m", np.float64(1234.5), variant="active")
    assert sc.get("suspension.c_sky_n_s_per_m", variant="active") == 1234.5
    sc.set("simulation.output_decimation", np.int64(20))
    assert sc["simulation.output_decimation"] == 20
    sc.set("road", {"sine": {"amplitude_m": 0.01, "wavelength_m": 10.0}})
    assert sc.get("road.sine.wavelength_m", variant="passive") == 10.0
    assert "road.bumps" not in sc


def test_copy_is_independent() -> None:
    a = ashev.load_scenario(RIDE_BUMP)
    for b in (a.copy(), copy.copy(a), copy.deepcopy(a)):
        b.set("suspension.c_sky_n_s_per_m", 100.0, variant="active")
        assert b.get("suspension.c_sky_n_s_per_m", variant="active") == 100.0
        assert a.get("suspension.c_sky_n_s_per_m", variant="active") == 2500.0


def test_to_yaml_round_trips(tmp_path: Path) -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    sc.set("suspension.c_sky_n_s_per_m", 3500.0, variant="active")
    sc.set("vehicle.ride.sprung_mass_kg", 1450.0)
    text = sc.to_yaml()
    # Through text...
    again = ashev.Scenario.from_yaml(text, RIDE_BUMP)
    assert again.to_dict() == sc.to_dict()
    assert again.to_yaml() == text
    # ...and through a file.
    f = tmp_path / "ride_bump.yaml"
    f.write_text(text)
    from_file = ashev.load_scenario(f)
    assert from_file.to_dict() == sc.to_dict()
    assert from_file.variants == sc.variants
    for a, b in zip(all_variants(sc), all_variants(from_file)):
        assert a.summary == b.summary


# An untouched scenario dumped and loaded again is the same scenario, and runs the same.
def test_to_yaml_of_an_unchanged_file_is_the_same_scenario() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    again = ashev.Scenario.from_yaml(sc.to_yaml(), RIDE_BUMP)
    assert again.to_dict() == sc.to_dict()
    assert again.to_dict()["variants"][1]["suspension"]["mode"] == "skyhook"
    assert [r.summary for r in all_variants(again)] == [r.summary for r in all_variants(RIDE_BUMP)]


def test_from_yaml_names_and_resolves_against_its_path(tmp_path: Path) -> None:
    text = RIDE_BUMP.read_text().replace("name: ride_bump\n", "")
    sc = ashev.Scenario.from_yaml(text, tmp_path / "my_bumps.yaml")
    assert sc.name == "my_bumps"
    assert ashev.Scenario.from_yaml(text).name == "scenario"


# ---------------------------------------------------------------------------------------------------
# run: what comes back


def test_run_returns_every_variant_in_file_order() -> None:
    results = ashev.run(RIDE_BUMP)
    assert isinstance(results, list)
    assert [r.variant for r in results] == ["passive", "active"]
    assert {r.scenario for r in results} == {"ride_bump"}
    assert all(isinstance(r, ashev.Result) for r in results)


def test_run_with_a_variant_returns_one_result() -> None:
    r = ashev.run(RIDE_BUMP, variant="active")
    assert isinstance(r, ashev.Result)
    assert r.variant == "active"
    assert r.summary["run"]["suspension"].startswith("skyhook")


def test_a_file_without_variants_gives_a_list_of_one_result(tmp_path: Path) -> None:
    f = tmp_path / "plain.yaml"
    f.write_text(
        "version: 1\nvehicle: {base: small_car}\nroad: {sine: {amplitude_m: 0.01, wavelength_m: 8}}\n"
        "cycle: {constant: {speed_kmh: 30, duration_s: 2}}\n"
    )
    results = ashev.run(f)
    # Always a list without a variant (issue 17): the type does not depend on the file.
    assert isinstance(results, list) and len(results) == 1
    r = results[0]
    assert (r.scenario, r.variant) == ("plain", "base")
    assert ashev.load_scenario(f).variants == ["base"]
    sc = ashev.load_scenario(f)
    sc.set("suspension.mode", "skyhook", variant="base")
    assert sc["suspension.mode"] == "skyhook"


def test_run_accepts_str_pathlike_and_scenario_alike() -> None:
    by_path = ashev.run(RIDE_BUMP, "active")
    by_str = ashev.run(str(RIDE_BUMP), "active")
    by_obj = ashev.run(ashev.load_scenario(RIDE_BUMP), "active")
    assert by_path.summary == by_str.summary == by_obj.summary


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_summary_equals_the_cli_summary_json_exactly(path: Path, cli_out: Path) -> None:
    results = ashev.run(path)
    assert results, path
    for r in results:
        assert r.summary == cli_summary(cli_out, r.scenario, r.variant), (r.scenario, r.variant)


def test_channels_equal_the_cli_channels_csv_exactly(cli_out: Path) -> None:
    for r in all_variants(RIDE_BUMP):
        with open(cli_out / r.scenario / r.variant / "channels.csv", newline="") as f:
            rows = list(csv.reader(f))
        header, data = rows[0], np.array(rows[1:], dtype=np.float64)
        assert header == list(r.channels)
        for i, name in enumerate(header):
            np.testing.assert_array_equal(r.channels[name], data[:, i], err_msg=name)


def test_channels_are_float64_arrays_of_the_right_length() -> None:
    for decimate in (None, 1, 7):
        r = ashev.run(RIDE_BUMP, "active", decimate=decimate)
        steps = r.summary["run"]["steps"]
        d = decimate or 10
        # Every d-th step from step 0, and the last step whatever d.
        n = steps // d + 1 + (1 if steps % d else 0)
        assert len(r) == n
        assert r.channels["time_s"][-1] == r.summary["run"]["duration_s"]
        ch = r.channels
        assert isinstance(ch, dict)
        assert "time_s" in ch and "as_supply_power_w" in ch
        for name, a in ch.items():
            assert isinstance(a, np.ndarray), name
            assert a.dtype == np.float64 and a.ndim == 1 and a.shape == (n,), name
        regular = np.diff(ch["time_s"])[: steps // d]
        np.testing.assert_allclose(regular, d * r.summary["run"]["dt_s"])


def test_channels_are_read_only_views_without_a_copy() -> None:
    r = ashev.run(RIDE_BUMP, "active")
    a = r.channels["bounce_acc_m_per_s2"]
    # Every access sees the same memory (nothing copied), and nobody can change it through one.
    assert np.shares_memory(a, r.channels["bounce_acc_m_per_s2"])
    assert np.shares_memory(a, r.channel("bounce_acc_m_per_s2"))
    with pytest.raises(ValueError, match="read-only"):
        a[:] = 0.0
    mine = np.array(a)
    mine[:] = 0.0
    assert r.channel("bounce_acc_m_per_s2").any()
    # The array keeps its Result alive.
    del r
    assert a.any() and a.dtype == np.float64
    r = ashev.run(RIDE_BUMP, "active")
    np.testing.assert_array_equal(r.channel("time_s"), r.channels["time_s"])
    with pytest.raises(KeyError, match="no channel `nope`"):
        r.channel("nope")


def test_units_name_every_channel() -> None:
    r = ashev.run(RIDE_BUMP, "active")
    units = r.units
    assert list(units) == list(r.channels)
    assert units["time_s"] == "s"
    assert units["bounce_acc_m_per_s2"] == "m/s^2"
    assert units["pitch_acc_rad_per_s2"] == "rad/s^2"
    assert units["tyre_force_fl_n"] == "N"
    assert units["as_supply_power_w"] == "W"


def test_summary_is_a_fresh_dict_each_time() -> None:
    r = ashev.run(RIDE_BUMP, "active")
    s = r.summary
    s["ride"]["bounce_acc_rms_m_per_s2"] = -1.0
    assert r.summary["ride"]["bounce_acc_rms_m_per_s2"] > 0.0
    assert json.loads(json.dumps(r.summary)) == r.summary


# ---------------------------------------------------------------------------------------------------
# write, to_pandas


def test_write_gives_the_cli_files_byte_for_byte(tmp_path: Path, cli_out: Path) -> None:
    r = ashev.run(RIDE_BUMP, "active")
    d = r.write(tmp_path)
    assert d == tmp_path / "ride_bump" / "active"
    written = ["channels.csv", "provenance.json", "scenario.yaml", "summary.json"]
    assert sorted(p.name for p in d.iterdir()) == written
    for name in written:
        assert (d / name).read_bytes() == (cli_out / "ride_bump" / "active" / name).read_bytes(), name
    # A second write replaces the folder whole.
    d2 = r.write(str(tmp_path), formats=["summary"])
    assert d2 == d
    assert sorted(p.name for p in d.iterdir()) == ["provenance.json", "scenario.yaml", "summary.json"]
    assert sorted(os.listdir(tmp_path / "ride_bump")) == ["active"]


def test_write_mcap_gives_the_cli_file(tmp_path: Path, cli_out: Path) -> None:
    r = ashev.run(RIDE_BUMP, "passive")
    d = r.write(tmp_path, formats=("mcap",))
    assert sorted(p.name for p in d.iterdir()) == ["channels.mcap", "provenance.json", "scenario.yaml"]
    data = (d / "channels.mcap").read_bytes()
    assert data.startswith(b"\x89MCAP0\r\n")
    assert data == (cli_out / "ride_bump" / "passive" / "channels.mcap").read_bytes()
    # The scenario record's text is the variant as it ran, also on the Result.
    assert "mode: passive" in r.spec_yaml and pickle.loads(pickle.dumps(r)).spec_yaml == r.spec_yaml


def test_write_rejects_unknown_or_no_formats(tmp_path: Path) -> None:
    r = ashev.run(RIDE_BUMP, "active")
    with pytest.raises(ValueError, match="unknown output format `parquet`"):
        r.write(tmp_path, formats=("summary", "parquet"))
    with pytest.raises(ValueError, match="formats is empty"):
        r.write(tmp_path, formats=())
    with pytest.raises(TypeError):
        r.write(tmp_path, formats="csv")
    assert not (tmp_path / "ride_bump").exists()


def test_to_pandas_has_every_channel_and_the_units() -> None:
    pd = pytest.importorskip("pandas")
    r = ashev.run(RIDE_BUMP, "active")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(r.channels)
    assert len(df) == len(r)
    np.testing.assert_array_equal(df["bounce_acc_m_per_s2"].to_numpy(), r.channels["bounce_acc_m_per_s2"])
    assert df.attrs["units"]["bounce_acc_m_per_s2"] == "m/s^2"
    assert (df.attrs["scenario"], df.attrs["variant"]) == ("ride_bump", "active")


def test_to_pandas_without_pandas_raises_a_clear_importerror(monkeypatch: pytest.MonkeyPatch) -> None:
    r = ashev.run(RIDE_BUMP, "active")
    monkeypatch.setitem(sys.modules, "pandas", None)  # makes `import pandas` fail
    with pytest.raises(ImportError, match=r"to_pandas\(\) needs pandas.*pip install pandas"):
        r.to_pandas()


# ---------------------------------------------------------------------------------------------------
# Listings, version, documentation


def test_builtin_listings() -> None:
    cycles = ashev.cycles()
    assert {"ece15", "eudc", "nedc", "udds", "hwfet"} <= set(cycles)
    assert all(isinstance(d, str) and d for d in cycles.values())
    assert "small_car" in ashev.vehicles()
    maps = ashev.maps()
    assert {"engine", "motor", "battery", "catalyst", "gearbox"} <= set(maps)
    assert all(isinstance(m, dict) for m in maps.values())
    assert sum(len(m) for m in maps.values()) >= 1


def test_version() -> None:
    assert ashev.version() == ashev.__version__
    assert ashev.__version__.count(".") == 2


def _public_callables() -> list[tuple[str, object]]:
    out: list[tuple[str, object]] = []
    for name in ashev.__all__:
        obj = getattr(ashev, name)
        out.append((name, obj))
        if name in ("Scenario", "Result"):
            for attr in vars(obj):
                if not attr.startswith("_"):
                    out.append((f"{name}.{attr}", getattr(obj, attr)))
    return out


@pytest.mark.parametrize("name,obj", _public_callables(), ids=[n for n, _ in _public_callables()])
def test_every_public_name_has_a_docstring(name: str, obj: object) -> None:
    if name == "__version__":
        return
    doc = inspect.getdoc(obj)
    assert doc and len(doc) > 20, f"{name} has no docstring"
    fn = getattr(obj, "__func__", obj)
    sig = getattr(fn, "__text_signature__", None)
    if callable(obj) and not isinstance(obj, type) and sig:
        params = [p for p in sig.strip("()").split(",") if p.strip() and p.strip() not in ("$self", "/", "*")]
        if params:
            assert "Args:" in doc, f"{name}: document the arguments in an Args: section"
        assert "Returns:" in doc or "Raises:" in doc or name.endswith(".set"), name
