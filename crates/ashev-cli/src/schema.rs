//! `ashev schema`: the JSON Schema of scenario files on standard output (generated from the core's
//! spec types, `ashev_core::scenario::schema`); `ashev schema > scenario.schema.json` for an editor.
use ashev_core::scenario::schema::scenario_schema;

/// The schema as pretty-printed JSON with a final newline.
pub fn render() -> String {
    let mut s = serde_json::to_string_pretty(&scenario_schema()).unwrap_or_else(|_| "{}".into());
    s.push('\n');
    s
}
