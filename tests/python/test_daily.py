"""Issue 17 (Python for daily use): `run` always returns a list, shipped scenarios by name from any
folder, the README's Python block type-checked (mypy --strict) and run outside the repository,
settings that take no effect reported, and the ride modes."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import ashev
from conftest import REPO, RIDE_BUMP, SCENARIOS, run_cli

HAVE_MYPY = importlib.util.find_spec("mypy") is not None
MYPY_ENV = {**os.environ, "MYPY_CACHE_DIR": os.devnull}


def readme_python_block() -> str:
    """The guide's Python example (it was the README's): the first ```python block of its "## Python"
    section."""
    text = (REPO / "docs" / "GUIDE.md").read_text()
    section = text[text.index("## Python") :]
    m = re.search(r"```python\n(.*?)```", section, re.S)
    assert m, "the guide has no python block in its Python section"
    return m.group(1)


# ---------------------------------------------------------------------------------------------------
# run: the return type does not depend on the file


def test_run_without_a_variant_is_a_list_even_for_a_file_without_variants(tmp_path: Path) -> None:
    f = tmp_path / "plain.yaml"
    f.write_text(
        "version: 1\nvehicle: {base: small_car}\nroad: {sine: {amplitude_m: 0.01, wavelength_m: 8}}\n"
        "cycle: {constant: {speed_kmh: 30, duration_s: 1}}\n"
    )
    results = ashev.run(f)
    assert isinstance(results, list) and [r.variant for r in results] == ["base"]
    one = ashev.run(f, "base")
    assert isinstance(one, ashev.Result)
    assert one.summary == results[0].summary


# ---------------------------------------------------------------------------------------------------
# builtin:NAME


def test_scenarios_lists_every_shipped_file() -> None:
    assert set(ashev.scenarios()) == {p.stem for p in SCENARIOS.glob("*.yaml")}
    assert all(isinstance(d, str) and d for d in ashev.scenarios().values())


def test_a_builtin_scenario_loads_from_any_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    sc = ashev.load_scenario("builtin:ride_bump")
    assert sc.name == "ride_bump" and sc.path == "builtin:ride_bump"
    assert sc.to_dict() == ashev.load_scenario(RIDE_BUMP).to_dict()
    by_name = ashev.run("builtin:ride_bump", "active", decimate=100)
    by_file = ashev.run(RIDE_BUMP, "active", decimate=100)
    assert by_name.summary == by_file.summary


def test_an_unknown_builtin_is_a_scenario_error_naming_the_builtins() -> None:
    with pytest.raises(ashev.ScenarioError, match=r"no built-in scenario `nope`.*bumpy_ece") as e:
        ashev.load_scenario("builtin:nope")
    assert e.value.file == "builtin:nope"


def test_the_cli_runs_a_builtin_scenario_from_any_folder(tmp_path: Path) -> None:
    p = run_cli("validate", "builtin:ride_bump")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("builtin:ride_bump: ok (2 variant(s): passive, active)")


# ---------------------------------------------------------------------------------------------------
# The README's Python block


@pytest.mark.skipif(not HAVE_MYPY, reason="mypy is not installed (pip install mypy)")
def test_the_readme_python_block_passes_mypy_strict(tmp_path: Path) -> None:
    f = tmp_path / "readme_block.py"
    f.write_text(readme_python_block())
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", str(f)],
        capture_output=True, text=True, cwd=tmp_path, env=MYPY_ENV,
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_the_readme_python_block_runs_outside_the_repository(tmp_path: Path) -> None:
    pytest.importorskip("pandas")
    pytest.importorskip("matplotlib")
    f = tmp_path / "readme_block.py"
    f.write_text("import matplotlib\nmatplotlib.use('Agg')\n" + readme_python_block())
    p = subprocess.run([sys.executable, str(f)], capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert (tmp_path / "results" / "ride_bump" / "active" / "summary.json").is_file()
    assert (tmp_path / "bump.html").is_file()


# ---------------------------------------------------------------------------------------------------
# Settings that take no effect


def test_the_shadowed_bumpy_ece_gain_warns_and_names_the_variants() -> None:
    sc = ashev.load_scenario("builtin:bumpy_ece")
    with pytest.warns(ashev.ShadowedSettingWarning, match=r"suspension\.c_sky_n_s_per_m") as w:
        sc["suspension.c_sky_n_s_per_m"] = 4000
    msg = str(w[0].message)
    assert "`conventional_active` sets its own" in msg and "`hev_active` sets its own" in msg
    assert "`conventional_passive` ignores it" in msg
    # The warning tells the truth: every variant still runs with 2500 or with no gain at all.
    assert sc.get("suspension.c_sky_n_s_per_m", variant="hev_active") == 2500.0


def test_a_gain_on_a_passive_variant_warns_and_one_on_an_active_variant_does_not() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    with pytest.warns(ashev.ShadowedSettingWarning, match=r"variant `passive` ignores it"):
        sc.set("suspension.c_sky_n_s_per_m", 3000.0, variant="passive")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ashev.ShadowedSettingWarning)
        sc.set("suspension.c_sky_n_s_per_m", 3000.0, variant="active")
    assert sc.get("suspension.c_sky_n_s_per_m", variant="active") == 3000.0


def test_a_mode_every_variant_overrides_warns() -> None:
    sc = ashev.load_scenario("builtin:bumpy_ece")
    with pytest.warns(ashev.ShadowedSettingWarning, match=r"`suspension\.mode`.*no variant runs with it"):
        sc.set("suspension.mode", "skyhook")


def test_the_warning_can_be_made_an_error() -> None:
    assert issubclass(ashev.ShadowedSettingWarning, UserWarning)
    sc = ashev.load_scenario(RIDE_BUMP)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ashev.ShadowedSettingWarning)
        with pytest.raises(ashev.ShadowedSettingWarning):
            sc.set("suspension.c_sky_n_s_per_m", 3000.0, variant="passive")


def test_validate_lists_a_shadowed_setting(tmp_path: Path) -> None:
    text = (SCENARIOS / "bumpy_ece.yaml").read_text()
    f = tmp_path / "shadowed.yaml"
    f.write_text(text.replace("\nsimulation:\n", "\nsuspension:\n  c_sky_n_s_per_m: 4000\nsimulation:\n", 1))
    p = run_cli("validate", str(f), str(SCENARIOS / "ride_bump.yaml"))
    assert p.returncode == 0, p.stderr
    assert "warning: `suspension.c_sky_n_s_per_m` takes no effect: no variant runs with it" in p.stdout
    assert f"{SCENARIOS / 'ride_bump.yaml'}: ok" in p.stdout


def test_validate_reports_the_good_files_of_a_mixed_list(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\nvehicle: {base: small_car}\nnot_a_key: 1\n")
    p = run_cli("validate", str(bad), str(RIDE_BUMP))
    assert p.returncode == 2
    assert f"{RIDE_BUMP}: ok" in p.stdout
    assert "not_a_key" in p.stderr


# ---------------------------------------------------------------------------------------------------
# Modes


def test_modes_of_the_passive_car_match_the_cli_and_a_hand_estimate() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    modes = sc.modes("passive")
    labels = [m["label"] for m in modes]
    assert {"bounce", "pitch", "roll"} <= set(labels)
    assert sum(label.startswith("wheel hop") for label in labels) == 4
    for m in modes:
        # ω_d = ω_n √(1 - ζ²) for every mode.
        assert m["damped_hz"] == pytest.approx(m["natural_hz"] * (1 - m["damping_ratio"] ** 2) ** 0.5)
        assert len(m["shape"]) == 7
    # The body bounces near 1 Hz (a passenger car); a hand estimate: the sprung mass on the four
    # springs in series with the tyres.
    r = sc.get("vehicle.ride", variant="passive")
    k = lambda s, t: 1 / (1 / s + 1 / t)  # noqa: E731
    k_total = 2 * k(r["spring_stiffness_front_n_per_m"], r["tyre_stiffness_front_n_per_m"]) + 2 * k(
        r["spring_stiffness_rear_n_per_m"], r["tyre_stiffness_rear_n_per_m"]
    )
    hand = (k_total / r["sprung_mass_kg"]) ** 0.5 / (2 * 3.141592653589793)
    bounce = next(m for m in modes if m["label"] == "bounce")
    assert bounce["natural_hz"] == pytest.approx(hand, rel=0.15)
    p = run_cli("modes", str(RIDE_BUMP))
    assert p.returncode == 0, p.stderr
    assert f"{bounce['natural_hz']:.3f}" in p.stdout
    for word in ("bounce", "pitch", "roll", "wheel hop"):
        assert word in p.stdout


def test_modes_of_a_powertrain_only_scenario_is_a_scenario_error() -> None:
    with pytest.raises(ashev.ScenarioError, match="no road"):
        ashev.load_scenario("builtin:pt_udds_hot").modes("hev")


# ---------------------------------------------------------------------------------------------------
# load_result


def test_a_written_result_loads_back_equal(tmp_path: Path) -> None:
    r = ashev.run(RIDE_BUMP, "active")
    folder = r.write(tmp_path)
    back = ashev.load_result(folder)
    assert (back.scenario, back.variant) == ("ride_bump", "active")
    assert back.summary == r.summary
    assert list(back.channels) == list(r.channels)
    for name, a in r.channels.items():
        np.testing.assert_array_equal(back.channels[name], a, err_msg=name)
    again = back.write(tmp_path / "again")
    assert (again / "summary.json").read_text() == (folder / "summary.json").read_text()
    assert (again / "channels.csv").read_text() == (folder / "channels.csv").read_text()
    with pytest.raises(ValueError, match="MCAP topics"):
        back.write(tmp_path / "mcap", formats=["summary", "mcap"])


def test_loading_a_folder_without_a_result_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(ashev.ScenarioError, match="summary.json"):
        ashev.load_result(tmp_path)


# ---------------------------------------------------------------------------------------------------
# Built-in data as arrays


def test_a_builtin_cycle_as_arrays_matches_its_csv_and_its_distance() -> None:
    c = ashev.cycle("ece15")
    lines = [ln for ln in (REPO / "maps" / "cycles" / "ece15.csv").read_text().splitlines() if ln and not ln.startswith("#")]
    header, rows = lines[0].split(","), np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    assert header == ["time_s", "speed_kmh"]
    np.testing.assert_array_equal(c["time_s"], rows[:, 0])
    np.testing.assert_allclose(c["speed_kmh"], rows[:, 1], rtol=1e-12)
    # Distance of a piecewise-linear speed is the trapezoid rule, exactly (docs/MODEL.md §6.1: x(t) = ∫ v dt).
    trapz = np.concatenate([[0.0], np.cumsum(np.diff(c["time_s"]) * (c["speed_m_per_s"][1:] + c["speed_m_per_s"][:-1]) / 2)])
    np.testing.assert_allclose(c["distance_m"], trapz, rtol=1e-12, atol=1e-9)
    assert c["distance_m"][-1] == pytest.approx(1018, abs=1)  # "1.018 km" (the registry's line)
    with pytest.raises(KeyError, match="no built-in cycle `nope`.*udds"):
        ashev.cycle("nope")


def test_a_builtin_map_comes_as_arrays_equal_to_its_file() -> None:
    """`ashev.map` (issue 17, item 5): every numeric list of the shipped map file as a numpy array, a
    table as a 2-D array, checked against the same file read with PyYAML (an independent reader)."""
    yaml = pytest.importorskip("yaml", reason="PyYAML is installed by tests/all.sh")
    m = ashev.map("fc_si41_emis")
    raw = yaml.safe_load((REPO / "maps" / "engines" / "fc_si41_emis.yaml").read_text())
    assert m["name"] == raw["name"] == "fc_si41_emis"
    speed, torque, fuel = m["speed_rad_per_s"], m["torque_n_m"], m["fuel_g_per_s"]
    assert isinstance(speed, np.ndarray) and speed.dtype == np.float64
    assert fuel.shape == (len(speed), len(torque)) == (len(raw["fuel_g_per_s"]), len(raw["fuel_g_per_s"][0]))
    assert fuel.tolist() == [[float(x) for x in row] for row in raw["fuel_g_per_s"]]
    assert m["torque_max_n_m"].tolist() == [float(x) for x in raw["torque_max_n_m"]]
    # A rule base too; an unknown name lists the built-ins.
    assert ashev.map("fuzzy_efficiency")
    with pytest.raises(KeyError, match="no built-in map `nope`.*fc_si41_emis"):
        ashev.map("nope")


# ---------------------------------------------------------------------------------------------------
# Cycles and roads from arrays (issue 17, item 5)


def _conventional_on(cycle: dict[str, object]) -> ashev.Scenario:
    sc = ashev.Scenario.from_yaml("version: 1\nvehicle: {base: small_car}\ncycle: {builtin: ece15}\npowertrain: {conventional: {}}\nsimulation: {dt_s: 1.0}\n")
    sc["cycle"] = cycle
    return sc


def test_a_cycle_set_from_numpy_arrays_runs_as_the_builtin() -> None:
    """The built-in UDDS as arrays (`ashev.cycle`), set back as `samples`, runs to the same numbers as
    `{builtin: udds}`: the arrays reach the core unchanged (m/s is the core's own unit, no conversion)."""
    c = ashev.cycle("udds")
    arrays = _conventional_on({"samples": {"time_s": c["time_s"], "speed_m_per_s": c["speed_m_per_s"]}})
    builtin = _conventional_on({"builtin": "udds"})
    a, b = ashev.run(arrays, "base", record=False), ashev.run(builtin, "base", record=False)
    assert a.summary["powertrain"] == b.summary["powertrain"]
    assert a.summary["powertrain"]["fuel_l_per_100km"] > 0


def test_a_road_set_from_numpy_arrays_runs_as_the_same_csv(tmp_path: Path) -> None:
    x = np.arange(0.0, 100.0, 0.5)
    z = 0.02 * np.sin(0.7 * x) ** 2
    (tmp_path / "road.csv").write_text("distance_m,height_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, z)))
    text = "version: 1\nvehicle: {base: small_car}\ncycle: {constant: {speed_kmh: 40, duration_s: 8}}\nroad: {flat: {}}\n"
    from_csv = ashev.Scenario.from_yaml(text, tmp_path / "s.yaml")
    from_csv["road"] = {"csv": {"path": "road.csv"}}
    arrays = ashev.Scenario.from_yaml(text, tmp_path / "s.yaml")
    arrays["road"] = {"samples": {"distance_m": x, "height_m": z}}
    a, b = ashev.run(arrays, "base", record=False), ashev.run(from_csv, "base", record=False)
    assert a.summary["ride"] == b.summary["ride"]
    assert a.summary["ride"]["bounce_acc_rms_m_per_s2"] > 0


def test_a_bad_array_sample_names_the_sample_and_the_range() -> None:
    with pytest.raises(ashev.ScenarioError, match=r"cycle\.samples\.speed_kmh\[1\].*at most 300 km/h"):
        _conventional_on({"samples": {"time_s": np.array([0.0, 10.0, 20.0]), "speed_kmh": np.array([0, 400, 0])}})
