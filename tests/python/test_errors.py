"""Every error class, provoked: bad input is ScenarioError (naming file, field, line and column), a
failed run is SimulationError, both are AshevError, and no Rust panic reaches Python."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import ashev
from conftest import REPO, RIDE_BUMP


def write(tmp_path: Path, name: str, text: str) -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


def bad_mass(tmp_path: Path) -> Path:
    text = RIDE_BUMP.read_text().replace(
        "  base: small_car\n", "  base: small_car\n  ride:\n    sprung_mass_kg: -5.0\n"
    )
    return write(tmp_path, "bad_mass.yaml", text)


def line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def test_the_exception_tree() -> None:
    assert issubclass(ashev.AshevError, Exception)
    assert issubclass(ashev.ScenarioError, ashev.AshevError)
    assert issubclass(ashev.SimulationError, ashev.AshevError)
    assert not issubclass(ashev.ScenarioError, ashev.SimulationError)
    assert ashev.ScenarioError.__module__ == "ashev"
    # Every documented attribute exists, None unless known.
    e = ashev.ScenarioError("raised by hand")
    assert (e.file, e.field, e.line, e.column) == (None, None, None, None)
    s = ashev.SimulationError("raised by hand")
    assert (s.scenario, s.variant, s.t_s, s.channel) == (None, None, None, None)


def test_a_bad_value_in_a_file_names_the_file_field_line_and_column(tmp_path: Path) -> None:
    f = bad_mass(tmp_path)
    with pytest.raises(ashev.ScenarioError, match="vehicle.ride.sprung_mass_kg") as ei:
        ashev.load_scenario(f)
    e = ei.value
    assert e.file == str(f)
    assert e.field == "vehicle.ride.sprung_mass_kg"
    assert e.line == line_of(f, "sprung_mass_kg")
    assert e.column == 5
    assert f"{f}:{e.line}:5: vehicle.ride.sprung_mass_kg: must be" in str(e)
    # run() of the path raises the same.
    with pytest.raises(ashev.ScenarioError, match="sprung_mass_kg"):
        ashev.run(f)


def test_a_bad_value_set_raises_at_once_and_changes_nothing() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    before = sc.to_yaml()
    with pytest.raises(ashev.ScenarioError, match="vehicle.ride.sprung_mass_kg") as ei:
        sc.set("vehicle.ride.sprung_mass_kg", -1.0)
    assert ei.value.field == "vehicle.ride.sprung_mass_kg"
    assert ei.value.file == str(RIDE_BUMP)
    assert ei.value.line is None  # the edited scenario has no file lines
    assert "(as edited)" in str(ei.value)
    with pytest.raises(ashev.ScenarioError, match=r"variants\[1\].suspension.c_sky_n_s_per_m"):
        sc.set("suspension.c_sky_n_s_per_m", -3.0, variant="active")
    with pytest.raises(ashev.ScenarioError, match="simulation.dt_s"):
        sc["simulation.dt_s"] = 0.5
    with pytest.raises(ashev.ScenarioError, match="suspension.mode"):
        sc.set("suspension.mode", "magic", variant="active")
    assert sc.to_yaml() == before
    assert ashev.run(sc, "active").summary == ashev.run(RIDE_BUMP, "active").summary
    # Both variants of ride_bump write their own mode, so the base's is never used: checking the
    # scenario finds nothing wrong with it (the check is of what runs), and the setting is reported as
    # taking no effect (issue 17).
    with pytest.warns(ashev.ShadowedSettingWarning, match=r"`suspension\.mode`.*`active` sets its own"):
        sc.set("suspension.mode", "magic")
    assert sc["suspension.mode"] == "magic"


def test_an_error_in_a_vehicle_file_keeps_its_line_after_a_set(tmp_path: Path) -> None:
    # An unknown key in a vehicle file is reported in that file (the core reports a bad *value* from a
    # vehicle file against the scenario's `vehicle:` today).
    car = (REPO / "maps" / "vehicles" / "small_car.yaml").read_text()
    bad = write(tmp_path, "bad_car.yaml", re.sub(r"(\n *)sprung_mass_kg:", r"\1colour: red\1sprung_mass_kg:", car))
    f = write(tmp_path, "s.yaml", RIDE_BUMP.read_text())
    sc = ashev.load_scenario(f)
    with pytest.raises(ashev.ScenarioError, match="bad_car.yaml:[0-9]+:[0-9]+: ride.colour") as ei:
        sc.set("vehicle.base", "bad_car.yaml")
    assert ei.value.file == str(bad)
    assert ei.value.line == line_of(bad, "colour")
    assert "(as edited)" not in str(ei.value)


def test_a_missing_file_is_a_scenario_error(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ashev.ScenarioError, match="nope.yaml") as ei:
        ashev.load_scenario(missing)
    assert ei.value.file == str(missing)
    with pytest.raises(ashev.ScenarioError, match="nope.yaml"):
        ashev.run(missing)
    with pytest.raises(ashev.ScenarioError, match="nope.yaml"):
        ashev.run_many([RIDE_BUMP, missing])


def test_an_unknown_key_is_a_scenario_error(tmp_path: Path) -> None:
    text = RIDE_BUMP.read_text().replace("    tracks: both\n", "    tracks: both\n    heigth_m: 0.1\n")
    f = write(tmp_path, "typo.yaml", text)
    with pytest.raises(ashev.ScenarioError, match="unknown field `heigth_m`") as ei:
        ashev.load_scenario(f)
    # The core names this field `road.bumps.heigth_m.heigth_m` today (the key repeated; reported), so
    # only the start is pinned here.
    assert ei.value.field is not None and ei.value.field.startswith("road.bumps.heigth_m")
    assert ei.value.line == line_of(f, "heigth_m")
    sc = ashev.load_scenario(RIDE_BUMP)
    with pytest.raises(ashev.ScenarioError, match="unknown field `c_sky`"):
        sc.set("suspension.c_sky", 1.0)
    with pytest.raises(ashev.ScenarioError, match="unknown field `colour`"):
        sc["colour"] = "red"


def test_malformed_yaml_and_missing_fields(tmp_path: Path) -> None:
    bad = write(tmp_path, "bad.yaml", "version: 1\nvehicle: [unclosed\n")
    with pytest.raises(ashev.ScenarioError, match="bad.yaml:[23]:") as ei:
        ashev.load_scenario(bad)
    assert ei.value.line in (2, 3)  # where the YAML parser noticed (the end of the unclosed list)
    assert ei.value.file == str(bad)
    with pytest.raises(ashev.ScenarioError, match="version"):
        ashev.Scenario.from_yaml("vehicle: {base: small_car}\n")
    with pytest.raises(ashev.ScenarioError, match="missing field `cycle`") as ei:
        ashev.Scenario.from_yaml("version: 1\nvehicle: {base: small_car}\nroad: {flat: {}}\n")
    assert ei.value.file == "scenario.yaml"


def test_an_unknown_variant_or_an_unreachable_path_is_a_scenario_error() -> None:
    sc = ashev.load_scenario(RIDE_BUMP)
    with pytest.raises(ashev.ScenarioError, match="no variant named `sporty`.*passive, active"):
        ashev.run(sc, "sporty")
    with pytest.raises(ashev.ScenarioError, match="no variant named `sporty`"):
        sc.get("suspension.mode", variant="sporty")
    with pytest.raises(ashev.ScenarioError, match="no variant named `sporty`"):
        sc.set("suspension.mode", "skyhook", variant="sporty")
    with pytest.raises(ashev.ScenarioError, match="not a mapping"):
        sc.set("road.bumps.height_m.x", 1.0)
    with pytest.raises(ashev.ScenarioError, match="no \\[5\\]"):
        sc.set("variants[5].suspension.mode", "skyhook")


def test_a_bad_data_file_is_a_scenario_error_when_the_run_is_built(tmp_path: Path) -> None:
    write(tmp_path, "cycle.csv", "time_s,speed_kmh\n0,0\n2,10\n1,20\n")
    f = write(
        tmp_path,
        "csv_cycle.yaml",
        "version: 1\nvehicle: {base: small_car}\nroad: {flat: {}}\ncycle: {csv: {path: cycle.csv}}\n",
    )
    with pytest.raises(ashev.ScenarioError, match="cycle.csv") as ei:
        ashev.run(f)
    assert ei.value.file and ei.value.file.endswith("cycle.csv")
    write(tmp_path, "gone.yaml", f.read_text().replace("cycle.csv", "gone.csv"))
    with pytest.raises(ashev.ScenarioError, match="gone.csv"):
        ashev.run(tmp_path / "gone.yaml")


def test_wrong_argument_types_and_values() -> None:
    with pytest.raises(TypeError, match="ashev.Scenario or a scenario file path"):
        ashev.run(42)  # type: ignore[call-overload]
    with pytest.raises(TypeError, match="scenario value"):
        ashev.load_scenario(RIDE_BUMP).set("suspension.c_sky_n_s_per_m", object())
    with pytest.raises(ValueError, match="threads must be an integer >= 1"):
        ashev.run_many([RIDE_BUMP], threads=0)
    with pytest.raises(ValueError, match="decimate must be an integer >= 1"):
        ashev.run(RIDE_BUMP, decimate=0)
    with pytest.raises(TypeError, match=r"\(scenario_or_path, variant\)"):
        ashev.run_many([(RIDE_BUMP, "active", "extra")])  # type: ignore[list-item]


# The loader refuses any step that could make the shipped model diverge (simulation.dt_s is checked
# against the fastest mode), so no valid scenario diverges; the documented test hook raises through
# the same mapping and the same panic guard that real runs use.
def test_a_diverged_run_is_a_simulation_error() -> None:
    with pytest.raises(ashev.SimulationError, match="test_scenario / test_variant: simulation diverged at t = 1.5 s") as ei:
        ashev._raise_for_test("diverged")
    e = ei.value
    assert (e.scenario, e.variant, e.t_s, e.channel) == ("test_scenario", "test_variant", 1.5, "ride state 0")


def test_a_rust_panic_becomes_a_simulation_error_not_a_crash() -> None:
    with pytest.raises(ashev.SimulationError, match="internal error .*deliberate panic") as ei:
        ashev._raise_for_test("panic")
    assert ei.value.variant == "test_variant"
    # The module still works afterwards.
    assert ashev.run(RIDE_BUMP, "passive").summary["run"]["variant"] == "passive"


@pytest.mark.parametrize(
    "kind,attrs",
    [
        ("scenario", {"file": "test.yaml", "field": "vehicle.ride.sprung_mass_kg", "line": 3, "column": 5}),
        ("data", {"file": "cycle.csv", "field": "speed_kmh", "line": None, "column": None}),
        ("io", {"file": "missing.yaml", "field": None, "line": None, "column": None}),
    ],
)
def test_core_input_errors_map_to_scenario_error(kind: str, attrs: dict[str, object]) -> None:
    with pytest.raises(ashev.ScenarioError) as ei:
        ashev._raise_for_test(kind)
    assert {k: getattr(ei.value, k) for k in attrs} == attrs
    assert str(attrs["file"]) in str(ei.value)


def test_the_test_hook_refuses_unknown_kinds() -> None:
    with pytest.raises(ValueError, match="unknown kind"):
        ashev._raise_for_test("nothing")
