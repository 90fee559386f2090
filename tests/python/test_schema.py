"""The JSON Schema of scenario files (issue 17, item 9): `ashev schema` is a valid draft 2020-12
schema, every shipped scenario validates against it (read by PyYAML, independently of ashev's own YAML
reader), it refuses an unknown key at the top, inside a section and inside a variant, and every shipped
scenario names the schema file in its `yaml-language-server` comment."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

from conftest import SCENARIOS, SHIPPED, run_cli

jsonschema = pytest.importorskip("jsonschema")
yaml = pytest.importorskip("yaml")


@pytest.fixture(scope="module")
def validator() -> Any:
    p = run_cli("schema")
    assert p.returncode == 0, p.stderr
    schema = json.loads(p.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def errors(validator: Any, doc: Any) -> list[str]:
    return [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(doc)]


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_scenario_validates(validator: Any, path: Path) -> None:
    assert errors(validator, yaml.safe_load(path.read_text())) == []


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_scenario_names_the_schema(path: Path) -> None:
    first = path.read_text().splitlines()[0]
    assert first == "# yaml-language-server: $schema=./scenario.schema.json"


def test_the_schema_file_is_what_ashev_schema_writes() -> None:
    p = run_cli("schema")
    assert p.returncode == 0
    assert json.loads((SCENARIOS / "scenario.schema.json").read_text()) == json.loads(p.stdout)


def test_unknown_keys_are_refused(validator: Any) -> None:
    base = yaml.safe_load((SCENARIOS / "bumpy_ece.yaml").read_text())
    top = copy.deepcopy(base)
    top["colour"] = "red"
    assert any("'colour' was unexpected" in e for e in errors(validator, top))
    nested = copy.deepcopy(base)
    nested["simulation"]["dt"] = 0.001
    assert any("'dt' was unexpected" in e for e in errors(validator, nested))
    in_variant = copy.deepcopy(base)
    in_variant["variants"][1]["suspension"]["c_sky"] = 1000
    assert any("'c_sky' was unexpected" in e for e in errors(validator, in_variant))


def test_a_variant_may_override_part_of_a_section_but_must_be_named(validator: Any) -> None:
    base = yaml.safe_load((SCENARIOS / "ride_bump.yaml").read_text())
    partial = copy.deepcopy(base)
    partial["variants"][1]["vehicle"] = {"ride": {"sprung_mass_kg": 1500.0}}  # no `base`: fine here
    assert errors(validator, partial) == []
    unnamed = copy.deepcopy(base)
    del unnamed["variants"][1]["name"]
    assert any("'name' is a required property" in e for e in errors(validator, unnamed))
    no_cycle = copy.deepcopy(base)
    del no_cycle["cycle"]
    assert any("'cycle' is a required property" in e for e in errors(validator, no_cycle))
