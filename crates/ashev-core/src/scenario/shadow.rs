//! Settings that take no effect ("shadowed"): written in a scenario, yet no run reads the value.
//!
//! Two causes:
//! - **overridden**: a setting of the base that a variant writes too; the variant runs with its own
//!   value. Reported for the base setting only when *no* variant runs with it, i.e. each variant
//!   overrides it or ignores it.
//! - **ignored**: a `suspension:` field the variant's suspension does not read
//!   ([`SuspensionSpec::unused_fields`](crate::ride::SuspensionSpec::unused_fields): a skyhook gain on a
//!   passive car, `mode` beside a `control` law, ...). A variant setting is reported when its own
//!   variant ignores it.
//!
//! In `bumpy_ece`, `suspension.c_sky_n_s_per_m` written in the base is shadowed: the two active variants
//! set their own gain and the two passive ones have no actuator. The CLI's `validate` lists these; the
//! Python module warns (`ashev.ShadowedSettingWarning`) when `Scenario.set` writes one.

use super::builtin::read_text;
use super::path::{FieldPath, Segment};
use super::spec::{Scenario, Variant};
use crate::error::{Error, Result};
use serde_yaml::{Mapping, Value};
use std::collections::HashMap;

/// A setting that takes no effect.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Shadowed {
    /// Its dotted path in the document (`suspension.c_sky_n_s_per_m`, `variants[1].suspension.mode`).
    pub path: String,
    /// Why, for a message: which variants override or ignore it.
    pub reason: String,
}

/// Top-level keys that are not settings of a run (nor keys a sweep may vary).
pub(super) const NOT_SETTINGS: [&str; 6] = [
    "version",
    "name",
    "description",
    "variants",
    "sweep",
    "compare",
];

/// Sections that hold exactly one kind: a variant that writes another kind replaces the base's.
const KIND_CHOICE: [&str; 3] = ["road", "cycle", "powertrain"];

/// Every shadowed setting of `doc` (the scenario as written) against `scenario` (the same document,
/// loaded): the base's first, then each variant's, in document order.
pub fn shadowed(doc: &Value, scenario: &Scenario) -> Vec<Shadowed> {
    let mut out = Vec::new();
    let Value::Mapping(root) = doc else {
        return out;
    };
    let mut leaves = Vec::new();
    for (k, v) in root {
        if let Some(k) = k.as_str().filter(|k| !NOT_SETTINGS.contains(k)) {
            collect_leaves(v, FieldPath::root().key(k), &mut leaves);
        }
    }
    let index = Index::of(doc, scenario);
    out.extend(
        leaves
            .iter()
            .filter_map(|p| index.shadowed_at(doc, p, None)),
    );
    for (i, vdoc) in declared(doc).iter().enumerate() {
        let mut leaves = Vec::new();
        if let Value::Mapping(m) = vdoc {
            for (k, v) in m {
                if let Some(k) = k.as_str().filter(|k| *k != "name") {
                    collect_leaves(v, FieldPath::root().key(k), &mut leaves);
                }
            }
        }
        let name = variant_name(vdoc, i);
        out.extend(
            leaves
                .iter()
                .filter_map(|p| index.shadowed_at(doc, p, Some(&name))),
        );
    }
    out
}

/// [`shadowed`] of the scenario's file as it is written now (`builtin:NAME` too).
pub fn shadowed_in_file(scenario: &Scenario) -> Result<Vec<Shadowed>> {
    let text = read_text(&scenario.path)?;
    // A byte-order mark is not content (serde_yaml would read a second, empty document before it).
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let doc: Value = serde_yaml::from_str(text).map_err(|e| Error::Scenario {
        path: scenario.path.clone(),
        line: e.location().map(|l| l.line()),
        column: e.location().map(|l| l.column()),
        field: String::new(),
        message: e.to_string(),
    })?;
    Ok(shadowed(&doc, scenario))
}

/// Whether the setting `path` (relative to the base, or to the declared variant `variant`) takes no
/// effect; `None` when some run reads it, or when `path` is not a setting of a run.
pub fn shadowed_at(
    doc: &Value,
    scenario: &Scenario,
    path: &FieldPath,
    variant: Option<&str>,
) -> Option<Shadowed> {
    Index::of(doc, scenario).shadowed_at(doc, path, variant)
}

/// The declared variants by name, made once per check so that each setting costs one look-up per
/// variant, not a scan of every variant and run.
struct Index<'a> {
    /// The declared variants' names in document order (`variants[i]` for one without a name).
    names: Vec<String>,
    /// A declared variant's index in the document, by name.
    position: HashMap<String, usize>,
    /// The loaded runs of each declared variant (one, or one per point of a sweep), by name.
    runs: HashMap<&'a str, Vec<&'a Variant>>,
}

impl<'a> Index<'a> {
    fn of(doc: &Value, scenario: &'a Scenario) -> Index<'a> {
        let names: Vec<String> = declared(doc)
            .iter()
            .enumerate()
            .map(|(i, v)| variant_name(v, i))
            .collect();
        let mut position = HashMap::new();
        for (i, n) in names.iter().enumerate() {
            position.entry(n.clone()).or_insert(i);
        }
        let mut runs: HashMap<&str, Vec<&Variant>> = HashMap::new();
        match &scenario.sweep {
            Some(sweep) => {
                for (r, v) in sweep.runs.iter().zip(&scenario.variants) {
                    runs.entry(r.variant.as_str()).or_default().push(v);
                }
            }
            None => {
                for v in &scenario.variants {
                    runs.entry(v.name.as_str()).or_default().push(v);
                }
            }
        }
        Index {
            names,
            position,
            runs,
        }
    }

    fn runs_of(&self, name: &str) -> &[&'a Variant] {
        self.runs.get(name).map_or(&[], Vec::as_slice)
    }

    fn shadowed_at(
        &self,
        doc: &Value,
        path: &FieldPath,
        variant: Option<&str>,
    ) -> Option<Shadowed> {
        let Some(Segment::Key(top)) = path.segments().first() else {
            return None;
        };
        if NOT_SETTINGS.contains(&top.as_str()) {
            return None;
        }
        let variants = declared(doc);
        match variant {
            Some(name) => {
                let why = ignored_by(path, self.runs_of(name))?;
                let at = match self.position.get(name) {
                    Some(i) => FieldPath::root().key("variants").index(*i).join(path),
                    None => path.clone(),
                };
                Some(Shadowed {
                    path: at.to_string(),
                    reason: format!("variant `{name}` {why}"),
                })
            }
            None => {
                if variants.is_empty() {
                    let why = ignored_by(path, self.runs_of("base"))?;
                    return Some(Shadowed {
                        path: path.to_string(),
                        reason: format!("the scenario {why}"),
                    });
                }
                let mut reasons = Vec::new();
                for (vdoc, name) in variants.iter().zip(&self.names) {
                    if overrides(vdoc, path) {
                        reasons.push(format!("`{name}` sets its own"));
                    } else if let Some(why) = ignored_by(path, self.runs_of(name)) {
                        reasons.push(format!("`{name}` {why}"));
                    } else {
                        return None;
                    }
                }
                Some(Shadowed {
                    path: path.to_string(),
                    reason: format!("no variant runs with it: {}", reasons.join("; ")),
                })
            }
        }
    }
}

/// The declared variants' documents (empty when the file declares none).
fn declared(doc: &Value) -> &[Value] {
    match doc.get("variants") {
        Some(Value::Sequence(s)) => s,
        _ => &[],
    }
}

fn variant_name(vdoc: &Value, i: usize) -> String {
    vdoc.get("name")
        .and_then(Value::as_str)
        .map_or_else(|| format!("variants[{i}]"), str::to_string)
}

/// Why every run in `runs` ignores the setting `path` (`None` if one reads it, or there are none).
fn ignored_by(path: &FieldPath, runs: &[&Variant]) -> Option<String> {
    let [Segment::Key(section), Segment::Key(field), ..] = path.segments() else {
        return None;
    };
    if section != "suspension" || runs.is_empty() {
        return None;
    }
    let unused = |v: &Variant| v.spec.suspension.unused_fields().contains(&field.as_str());
    runs.iter().all(|v| unused(v)).then(|| {
        let s = &runs[0].spec.suspension;
        format!("ignores it (its suspension: {})", s.describe())
    })
}

/// Whether a variant's overrides replace the base setting `path`: it writes the same path, or it
/// writes another kind of a one-kind section (`road: {sine: ...}` over the base's `bumps`).
fn overrides(vdoc: &Value, path: &FieldPath) -> bool {
    if path.get(vdoc).is_some() {
        return true;
    }
    let segs = path.segments();
    if let (Some(Segment::Key(section)), Some(Segment::Key(kind))) = (segs.first(), segs.get(1)) {
        if KIND_CHOICE.contains(&section.as_str()) && kind != "repeat" {
            if let Some(Value::Mapping(m)) = vdoc.get(section.as_str()) {
                return !m.contains_key(kind.as_str()) && has_kind(m);
            }
        }
    }
    false
}

/// Whether a one-kind section's mapping names a kind (any key but `repeat`).
fn has_kind(m: &Mapping) -> bool {
    m.keys().any(|k| k.as_str() != Some("repeat"))
}

/// The paths of every leaf value under `v` (mappings walked; a sequence or scalar is a leaf).
fn collect_leaves(v: &Value, at: FieldPath, out: &mut Vec<FieldPath>) {
    match v {
        Value::Mapping(m) if !m.is_empty() => {
            for (k, child) in m {
                if let Some(k) = k.as_str() {
                    collect_leaves(child, at.clone().key(k), out);
                }
            }
        }
        _ => out.push(at),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{load_str, read_text};
    use std::path::Path;

    fn check(text: &str) -> Vec<Shadowed> {
        let sc = load_str(text, Path::new("t.yaml")).unwrap();
        shadowed(&serde_yaml::from_str(text).unwrap(), &sc)
    }

    const BASE: &str = "version: 1\nvehicle: {base: small_car}\nroad: {bumps: {height_m: 0.05}}\n\
                        cycle: {constant: {speed_kmh: 40, duration_s: 2}}\n";

    #[test]
    fn the_shipped_bumpy_ece_gain_is_shadowed() {
        let text = read_text(Path::new("builtin:bumpy_ece")).unwrap();
        let mut doc: Value = serde_yaml::from_str(&text).unwrap();
        // What `sc["suspension.c_sky_n_s_per_m"] = 4000` writes.
        let p = FieldPath::parse("suspension.c_sky_n_s_per_m").unwrap();
        p.set(&mut doc, Value::from(4000.0)).unwrap();
        let edited = serde_yaml::to_string(&doc).unwrap();
        let sc = load_str(&edited, Path::new("bumpy_ece.yaml")).unwrap();
        let s = shadowed_at(&doc, &sc, &p, None).expect("the base gain is read by no variant");
        assert!(
            s.reason.contains("`conventional_active` sets its own"),
            "{s:?}"
        );
        assert!(s.reason.contains("`hev_passive` ignores it"), "{s:?}");
        assert!(shadowed(&doc, &sc).contains(&s));
    }

    #[test]
    fn a_gain_on_a_passive_car_is_ignored_and_one_on_an_active_car_is_not() {
        let passive = check(&format!("{BASE}suspension: {{c_sky_n_s_per_m: 3000}}\n"));
        assert_eq!(passive.len(), 1, "{passive:?}");
        assert_eq!(passive[0].path, "suspension.c_sky_n_s_per_m");
        assert!(passive[0]
            .reason
            .contains("ignores it (its suspension: passive)"));
        let active = check(&format!(
            "{BASE}suspension: {{mode: skyhook, c_sky_n_s_per_m: 3000}}\n"
        ));
        assert!(active.is_empty(), "{active:?}");
    }

    #[test]
    fn a_base_setting_one_variant_reads_is_not_shadowed() {
        let text = format!(
            "{BASE}suspension: {{c_sky_n_s_per_m: 3000}}\nvariants:\n  - name: passive\n  \
             - name: active\n    suspension: {{mode: skyhook}}\n"
        );
        assert!(check(&text).is_empty());
    }

    #[test]
    fn a_mode_every_variant_overrides_and_a_replaced_road_are_shadowed() {
        let text = format!(
            "{BASE}suspension: {{mode: skyhook}}\nvariants:\n  - name: a\n    suspension: {{mode: passive}}\n    \
             road: {{sine: {{amplitude_m: 0.01, wavelength_m: 10}}}}\n  - name: b\n    suspension: {{mode: passive}}\n    \
             road: {{flat: {{}}}}\n"
        );
        let paths: Vec<String> = check(&text).into_iter().map(|s| s.path).collect();
        assert!(paths.contains(&"suspension.mode".to_string()), "{paths:?}");
        assert!(
            paths.contains(&"road.bumps.height_m".to_string()),
            "{paths:?}"
        );
    }

    #[test]
    fn a_variant_setting_its_own_suspension_ignores_is_shadowed() {
        let text = format!(
            "{BASE}variants:\n  - name: passive\n    suspension: {{c_sky_n_s_per_m: 100}}\n  - name: active\n    \
             suspension: {{mode: skyhook, c_sky_n_s_per_m: 100}}\n"
        );
        let s = check(&text);
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].path, "variants[0].suspension.c_sky_n_s_per_m");
        assert!(s[0].reason.starts_with("variant `passive` ignores it"));
    }
}
