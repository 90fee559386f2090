//! The JSON Schema of scenario files (`ashev schema`), generated with `schemars` from the same spec
//! types serde reads ([`ScenarioSpec`] and everything under it, the `sweep:` section's raw form), so it
//! cannot drift from what the loader accepts. Editors use it through the `yaml-language-server` comment
//! at the top of the shipped scenarios, for completion and for unknown keys.
//!
//! The loader splits `variants:` and `sweep:` off before it reads a [`ScenarioSpec`]; here they are put
//! back: a variant is a `name` plus any part of the base (every definition copied with nothing required,
//! as `<Name>Override`, since a variant overrides key by key). Ranges are checked by the loader, not by
//! the schema (it says which keys and kinds exist and what type each value is).

use super::compare::CompareSpec;
use super::spec::ScenarioSpec;
use super::sweep::RawSweep;
use serde_json::{json, Map, Value};

/// The `$id`-less draft 2020-12 schema of a scenario file.
pub fn scenario_schema() -> Value {
    let mut root = schemars::schema_for!(ScenarioSpec).to_value();
    let sweep = schemars::schema_for!(RawSweep).to_value();
    let defs = root
        .get("$defs")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let mut all_defs = defs.clone();
    for (name, def) in &defs {
        all_defs.insert(format!("{name}{OVERRIDE}"), partial(def));
    }
    if let Some(Value::Object(sweep_defs)) = sweep.get("$defs") {
        for (k, v) in sweep_defs {
            all_defs.insert(k.clone(), v.clone());
        }
    }
    let mut sweep_schema = sweep;
    if let Value::Object(m) = &mut sweep_schema {
        m.remove("$defs");
        m.remove("$schema");
        m.remove("title");
    }
    let mut compare_schema = schemars::schema_for!(CompareSpec).to_value();
    if let Value::Object(m) = &mut compare_schema {
        m.remove("$schema");
        m.remove("title");
    }
    let mut variant_props = Map::new();
    variant_props.insert(
        "name".into(),
        json!({"type": "string", "description": "The variant's name: its output folder."}),
    );
    if let Some(Value::Object(props)) = root.get("properties") {
        for (k, v) in props {
            if k != "version" {
                variant_props.insert(k.clone(), partial(v));
            }
        }
    }
    let variant = json!({
        "type": "object",
        "description": "A variant: a name and any overrides of the base scenario, merged key by key.",
        "properties": variant_props,
        "required": ["name"],
        "additionalProperties": false,
    });
    if let Value::Object(m) = &mut root {
        m.insert("$defs".into(), Value::Object(all_defs));
        m.insert("title".into(), json!("ashev scenario"));
        if let Some(Value::Object(props)) = m.get_mut("properties") {
            props.insert(
                "variants".into(),
                json!({"type": "array", "items": variant, "description": "Variants of the base scenario, run side by side."}),
            );
            props.insert("sweep".into(), sweep_schema);
            props.insert("compare".into(), compare_schema);
        }
    }
    root
}

/// The suffix of a definition's copy that requires nothing (what a variant may write).
const OVERRIDE: &str = "Override";

/// `schema` with every `required` list dropped and every `$ref` pointed at the `Override` copy.
fn partial(schema: &Value) -> Value {
    match schema {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| k.as_str() != "required")
                .map(|(k, v)| match (k.as_str(), v) {
                    ("$ref", Value::String(r)) => {
                        (k.clone(), Value::String(format!("{r}{OVERRIDE}")))
                    }
                    _ => (k.clone(), partial(v)),
                })
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(partial).collect()),
        other => other.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `$ref` in the schema names a definition it holds.
    #[test]
    fn every_reference_resolves() {
        let s = scenario_schema();
        let defs = s["$defs"].as_object().unwrap();
        fn refs(v: &Value, out: &mut Vec<String>) {
            match v {
                Value::Object(m) => {
                    if let Some(Value::String(r)) = m.get("$ref") {
                        out.push(r.clone());
                    }
                    m.values().for_each(|c| refs(c, out));
                }
                Value::Array(a) => a.iter().for_each(|c| refs(c, out)),
                _ => {}
            }
        }
        let mut found = Vec::new();
        refs(&s, &mut found);
        assert!(!found.is_empty());
        for r in found {
            let name = r.strip_prefix("#/$defs/").unwrap_or_else(|| panic!("{r}"));
            assert!(defs.contains_key(name), "{r} is not defined");
        }
    }

    /// `scenarios/scenario.schema.json` (what the shipped scenarios' `yaml-language-server` comment
    /// names) is the generated schema; after a spec change: `ashev schema > scenarios/scenario.schema.json`.
    #[test]
    fn the_shipped_schema_file_is_current() {
        let shipped = include_str!("../../../../scenarios/scenario.schema.json");
        let now = serde_json::to_string_pretty(&scenario_schema()).unwrap() + "\n";
        assert!(
            shipped == now,
            "scenarios/scenario.schema.json is stale: run `ashev schema > scenarios/scenario.schema.json`"
        );
    }

    #[test]
    fn the_top_level_keys_are_the_loaders() {
        let s = scenario_schema();
        let mut keys: Vec<&str> = s["properties"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "compare",
                "cycle",
                "description",
                "name",
                "powertrain",
                "road",
                "simulation",
                "suspension",
                "sweep",
                "variants",
                "vehicle",
                "version"
            ]
        );
        assert_eq!(s["additionalProperties"], json!(false));
    }
}
