//! One setting of a loaded scenario changed in place (the Python module's `Scenario.set`): only the
//! variants the setting reaches are layered and checked again, and only in the one section it is in
//! (`suspension`, `road`, `cycle`, `powertrain` or `simulation`); the rest of each variant is kept as
//! it was checked, nothing is deserialised again and no file is read. An edit this does not make in
//! place (a sweep, the vehicle, the variant list, a name), or one that the checks refuse, is the
//! caller's to make by loading the whole edited document, which also words the refusal.

use super::layer::{check_sections, deep_merge};
use super::path::{FieldPath, Segment};
use super::spec::{Scenario, ScenarioSpec, Variant};
use serde::de::DeserializeOwned;
use serde_yaml::Value;

/// The sections of a variant an edit can be made in, in place.
const SECTIONS: [&str; 5] = ["suspension", "road", "cycle", "powertrain", "simulation"];

/// An edit made in place: the variants it reached (indices into [`Scenario::variants`]) and its section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edited {
    /// The variants whose section was layered and checked again.
    pub variants: Vec<usize>,
    /// The section the setting is in (one of `suspension`, `road`, `cycle`, `powertrain`, `simulation`).
    pub section: &'static str,
}

impl Scenario {
    /// Take `doc`, this scenario's document with the setting at `path` changed (a path into the
    /// document: the base's, or `variants[i].…`), re-layering and checking that setting's section of
    /// each variant it reaches, then `built(variant, section)`: the checks of the build that the change
    /// reaches (`sim::Prepared::check_section`). `None` when the edit is not one to make in place or a
    /// check refuses it; then nothing has changed and the caller loads `doc` as a whole.
    pub fn edit_in_place(
        &mut self,
        doc: &Value,
        path: &FieldPath,
        built: impl Fn(&Variant, &str) -> bool,
    ) -> Option<Edited> {
        if self.sweep.is_some() {
            return None;
        }
        let declared = match doc.get("variants") {
            Some(Value::Sequence(vs)) => Some(vs),
            Some(_) => return None,
            None => None,
        };
        let (section, only) = match (path.segments(), declared) {
            ([Segment::Key(v), Segment::Index(i), Segment::Key(s), ..], Some(_))
                if v == "variants" =>
            {
                (s, Some(*i))
            }
            ([Segment::Key(s), ..], _) if s != "variants" => (s, None),
            _ => return None,
        };
        let section = *SECTIONS.iter().find(|k| **k == section.as_str())?;
        // A strict load keeps every declared variant, in order: then index i is variants[i].
        if declared.map_or(1, Vec::len) != self.variants.len() {
            return None;
        }
        let mut changed = Vec::new();
        for (j, v) in self.variants.iter().enumerate() {
            if only.is_some_and(|i| i != j) {
                continue;
            }
            let base = doc.get(section);
            let over = declared
                .and_then(|vs| vs.get(j))
                .and_then(|o| o.get(section));
            let layered = match (base, over) {
                (None, None) => None,
                (Some(b), None) => Some(b.clone()),
                (None, Some(o)) => Some(o.clone()),
                (Some(b), Some(o)) => {
                    let mut l = b.clone();
                    deep_merge(&mut l, o, section);
                    Some(l)
                }
            };
            let mut spec = v.spec.clone();
            set_section(&mut spec, section, layered)?;
            check_sections(&spec, Some(section)).ok()?;
            if section == "powertrain" {
                super::named_files::check(&spec, &self.base_dir).ok()?;
            }
            changed.push((j, spec));
        }
        let mut before = Vec::with_capacity(changed.len());
        for (j, spec) in changed {
            before.push((j, std::mem::replace(&mut self.variants[j].spec, spec)));
        }
        if before
            .iter()
            .all(|(j, _)| built(&self.variants[*j], section))
        {
            let variants = before.iter().map(|(j, _)| *j).collect();
            return Some(Edited { variants, section });
        }
        for (j, spec) in before {
            self.variants[j].spec = spec;
        }
        None
    }
}

/// `spec`'s `section` read from its layered value (None: the section is not written).
fn set_section(spec: &mut ScenarioSpec, section: &str, value: Option<Value>) -> Option<()> {
    match section {
        "suspension" => spec.suspension = read_or_default(value)?,
        "road" => spec.road = read_optional(value)?,
        "cycle" => spec.cycle = read(value?)?,
        "powertrain" => spec.powertrain = read_optional(value)?,
        "simulation" => spec.simulation = read_or_default(value)?,
        _ => return None,
    }
    Some(())
}

fn read<T: DeserializeOwned>(value: Value) -> Option<T> {
    serde_yaml::from_value(value).ok()
}

/// A section the spec may lack: None when it is not written, else what it reads as (None: refused).
fn read_optional<T: DeserializeOwned>(value: Option<Value>) -> Option<Option<T>> {
    match value {
        Some(v) => read(v).map(Some),
        None => Some(None),
    }
}

fn read_or_default<T: DeserializeOwned + Default>(value: Option<Value>) -> Option<T> {
    match value {
        Some(v) => read(v),
        None => Some(T::default()),
    }
}
