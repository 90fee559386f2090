//! Layering: the base scenario and its variants' overrides merged into one document per variant, the
//! vehicle resolved with the scenario's overrides, and the checks that span sections.

use super::locate::locate_path;
use super::origin::{locate, Origin, Place};
use super::path::FieldPath;
use super::refused::Refused;
use super::source::{
    abbreviated, invalid_path, read_serde_failure, serde_failure, short, strip_location,
    valid_name, Source, NAME_RULE,
};
use super::spec::{ScenarioSpec, Variant, VehicleSelection};
use crate::cycle::CYCLE_KINDS;
use crate::error::{Error, Invalid, Result};
use crate::resources::{self, ResourceKind};
use crate::ride::{CONTROL_KINDS, ELECTRICAL_KINDS};
use crate::road::ROAD_KINDS;
use crate::serde_message::{SerdeMessage, NAMES_WITHHELD};
use crate::vehicle::Vehicle;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// The base document (without `variants`) and each variant's (name, overrides); one variant `base`
/// without overrides when the file declares none.
pub(super) fn split_variants(
    src: &Source<'_>,
    map: &Mapping,
) -> Result<(Mapping, Vec<(String, Value)>)> {
    let mut base = map.clone();
    let overlays: Vec<(String, Value)> = match base.remove("variants") {
        None => vec![("base".to_string(), Value::Mapping(Mapping::new()))],
        Some(Value::Sequence(seq)) => {
            let mut out: Vec<(String, Value)> = Vec::new();
            let mut names = std::collections::HashSet::new();
            if seq.is_empty() {
                return Err(src.error(
                    None,
                    &FieldPath::root().key("variants"),
                    "must list at least one variant".into(),
                ));
            }
            for (i, v) in seq.iter().enumerate() {
                let at = FieldPath::root().key("variants").index(i);
                let Value::Mapping(m) = v else {
                    return Err(src.error(
                        None,
                        &at,
                        "each variant must be a mapping with a `name`".into(),
                    ));
                };
                let mut m = m.clone();
                let name = match m.remove("name") {
                    Some(Value::String(s)) if valid_name(&s) => s,
                    Some(other) => {
                        return Err(src.error(
                            None,
                            &at.clone().key("name"),
                            format!(
                                "must be a name of {NAME_RULE}, got {}",
                                abbreviated(&short(&other))
                            ),
                        ));
                    }
                    None => return Err(src.error(None, &at, "missing field `name`".into())),
                };
                if !names.insert(name.clone()) {
                    return Err(src.error(
                        None,
                        &at.clone().key("name"),
                        format!("variant name `{name}` is used twice"),
                    ));
                }
                if m.contains_key("variants") || m.contains_key("version") {
                    return Err(src.error(
                        None,
                        &at,
                        "a variant cannot set `variants` or `version`".into(),
                    ));
                }
                out.push((name, Value::Mapping(m)));
            }
            out
        }
        Some(_) => {
            return Err(src.error(
                None,
                &FieldPath::root().key("variants"),
                "must be a list of mappings".into(),
            ));
        }
    };
    Ok((base, overlays))
}

pub(super) fn load_variant(
    src: &Source<'_>,
    base: &Mapping,
    vi: Option<usize>,
    name: &str,
    overlay: &Value,
    base_dir: &Path,
) -> Result<Variant> {
    let mut doc = Value::Mapping(base.clone());
    deep_merge(&mut doc, overlay, "");
    build_variant(src, Place::Declared(vi), doc, name, base_dir)
}

/// Deserialise and check one layered document as the variant `name` at `place` of the document; its
/// refusal located there.
pub(super) fn build_variant(
    src: &Source<'_>,
    place: Place,
    doc: Value,
    name: &str,
    base_dir: &Path,
) -> Result<Variant> {
    let checked = (|| -> Result<(ScenarioSpec, Vehicle), Refused> {
        let spec: ScenarioSpec = serde_path_to_error::deserialize(doc.clone()).map_err(|e| {
            let (segs, msg, kind) = read_serde_failure(e);
            let msg = with_alternatives(&doc, &segs, msg, &kind);
            Refused::At(segs, msg)
        })?;
        let vehicle = resolve_vehicle(&spec.vehicle, base_dir, src, place.declared())
            .map_err(Refused::Located)?;
        check_spec(&spec).map_err(|inv| Refused::At(invalid_path(&inv), inv.message))?;
        super::named_files::check(&spec, base_dir)?;
        Ok((spec, vehicle))
    })();
    match checked {
        Ok((spec, vehicle)) => Ok(Variant {
            name: name.to_string(),
            spec,
            vehicle,
            origin: Origin::new(src.kept.clone(), place),
        }),
        Err(refused) => Err(locate(src, &place, refused)),
    }
}

/// A value of the wrong type where one of a list of names belongs (`suspension: {mode: 1}`): serde
/// names no alternatives then ([`SerdeMessage::names_withheld`]), so the document is read once more
/// with a name that is none of them at that field, and the list serde gives for it
/// ([`SerdeMessage::UnknownVariant`]) is added.
fn with_alternatives(doc: &Value, at: &FieldPath, msg: String, kind: &SerdeMessage) -> String {
    if !kind.names_withheld() {
        return msg;
    }
    let mut probe = doc.clone();
    if at.set(&mut probe, Value::String("\u{1}".into())).is_err() {
        return msg;
    }
    let Err(e) = serde_path_to_error::deserialize::<_, ScenarioSpec>(probe) else {
        return msg;
    };
    let SerdeMessage::UnknownVariant { names } = read_serde_failure(e).2 else {
        return msg;
    };
    // `invalid type: integer `1`, expected ` and `` `passive` or `skyhook` ``.
    match msg.strip_suffix(NAMES_WITHHELD) {
        Some(head) => format!("{head}{names}"),
        None => msg,
    }
}

/// The checks that span sections (the ones that need the model are the build's, `sim/build.rs`).
pub(super) fn check_spec(spec: &ScenarioSpec) -> Result<(), Invalid> {
    check_sections(spec, None)
}

/// As [`check_spec`], with the range checks of one section only (`only`, e.g. `suspension`: the one
/// an edit in place changed; the others passed when they were loaded); the checks across sections all.
pub(super) fn check_sections(spec: &ScenarioSpec, only: Option<&str>) -> Result<(), Invalid> {
    let this = |section: &str| only.is_none_or(|o| o == section);
    if let Some(n) = &spec.name {
        if !valid_name(n) {
            return Err(Invalid::new(
                "name",
                format!("must be {NAME_RULE}, got `{}`", abbreviated(n)),
            ));
        }
    }
    if this("suspension") {
        spec.suspension
            .validate()
            .map_err(|e| e.within("suspension"))?;
    }
    if spec.road.is_none() && spec.powertrain.is_none() {
        return Err(Invalid::new(
            "road",
            "a scenario needs a `road` (to simulate the ride), a `powertrain`, or both; it has neither",
        ));
    }
    if let Some(road) = spec.road.as_ref().filter(|_| this("road")) {
        road.validate().map_err(|e| e.within("road"))?;
    }
    if let Some(p) = spec.powertrain.as_ref().filter(|_| this("powertrain")) {
        p.validate().map_err(|e| e.within("powertrain"))?;
    }
    if this("cycle") {
        spec.cycle.validate().map_err(|e| e.within("cycle"))?;
    }
    if spec.simulation.soc_balance.is_some()
        && !spec.powertrain.as_ref().is_some_and(|p| p.is_hev())
    {
        return Err(Invalid::new(
            "simulation.soc_balance",
            "balances the SOC of a parallel HEV; this variant has no battery (a conventional car, or no powertrain): set it on the HEV variants only",
        ));
    }
    if this("simulation") {
        spec.simulation
            .validate()
            .map_err(|e| e.within("simulation"))?;
    }
    if spec.road.is_some() {
        if let Some(b) = spec.suspension.actuator.bandwidth_hz {
            // The lag must be resolved by the step (h ≤ τ): then each RK4 step of the lag is a convex
            // combination of the limited forces, so the delivered force never exceeds the limit.
            let b_max = 1.0 / (2.0 * std::f64::consts::PI * spec.simulation.dt_s);
            if b > b_max {
                return Err(Invalid::new(
                    "suspension.actuator.bandwidth_hz",
                    format!(
                        "must be in (0, {b_max:.3}] Hz (1 / (2 pi simulation.dt_s), so the step resolves the lag), got {b}"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A vehicle file's text as a YAML document, through the gate; `path` names it in errors.
fn vehicle_document(path: &Path, text: &str) -> Result<Value> {
    let err = |line: Option<usize>, column: Option<usize>, message: String| Error::Scenario {
        path: path.to_path_buf(),
        line,
        column,
        field: String::new(),
        message,
    };
    if let Err(r) = crate::yaml_gate::check(text) {
        let (l, c) = r.position();
        return Err(err(Some(l), Some(c), r.message("a vehicle file")));
    }
    serde_yaml::from_str(text).map_err(|e| {
        err(
            e.location().map(|l| l.line()),
            e.location().map(|l| l.column()),
            strip_location(&e.to_string()),
        )
    })
}

fn resolve_vehicle(
    sel: &VehicleSelection,
    base_dir: &Path,
    src: &Source<'_>,
    vi: Option<usize>,
) -> Result<Vehicle> {
    let (file_path, text, mut doc) = match resources::find(ResourceKind::Vehicle, &sel.base) {
        // A built-in vehicle's document is read once per process, not once per variant.
        Some(r) => {
            let p = PathBuf::from(format!("<built-in vehicle {}>", sel.base));
            let doc = resources::parsed(r, |r| vehicle_document(&p, r.text))?;
            (p, std::borrow::Cow::Borrowed(r.text), doc)
        }
        None => {
            let p = base_dir.join(&sel.base);
            if !p.is_file() {
                return Err(src.error(
                    vi,
                    &FieldPath::root().key("vehicle").key("base"),
                    format!(
                        "`{}` is neither a built-in vehicle ({}) nor a file ({} not found)",
                        sel.base,
                        resources::names(ResourceKind::Vehicle),
                        p.display()
                    ),
                ));
            }
            let t = crate::input::read_text(&p, crate::input::FileKind::Scenario)?;
            let doc = vehicle_document(&p, &t)?;
            (p, std::borrow::Cow::Owned(t), doc)
        }
    };
    let file_err = |line: Option<usize>, column: Option<usize>, field: String, message: String| {
        Error::Scenario {
            path: file_path.clone(),
            line,
            column,
            field,
            message,
        }
    };
    let mut over = Mapping::new();
    if let Some(r) = &sel.ride {
        over.insert("ride".into(), r.clone());
    }
    if let Some(r) = &sel.road_load {
        over.insert("road_load".into(), r.clone());
    }
    if let Some(m) = &sel.mass {
        over.insert("mass".into(), m.clone());
    }
    deep_merge(&mut doc, &Value::Mapping(over.clone()), "");
    let over = Value::Mapping(over);
    // A value the scenario overrides is reported in the scenario; any other in the vehicle file.
    let report = |segs: FieldPath, msg: String| {
        if !segs.is_empty() && segs.depth_in(&over) == segs.len() {
            src.error(vi, &FieldPath::root().key("vehicle").join(&segs), msg)
        } else {
            let loc = locate_path(&text, &segs);
            file_err(loc.map(|l| l.0), loc.map(|l| l.1), segs.to_string(), msg)
        }
    };
    let vehicle = serde_path_to_error::deserialize::<_, Vehicle>(doc).map_err(|e| {
        let (segs, msg) = serde_failure(e);
        report(segs, msg)
    })?;
    vehicle
        .validate()
        .map_err(|inv| report(invalid_path(&inv), inv.message))?;
    Ok(vehicle)
}

/// Keys of mappings where exactly one kind may be present: an override naming another kind replaces.
const ONE_OF: &[(&str, &[&str])] = &[
    ("road", &ROAD_KINDS),
    ("cycle", &CYCLE_KINDS),
    ("powertrain", &["conventional", "parallel_hev"]),
    ("suspension.control", &CONTROL_KINDS),
    ("suspension.actuator", &ELECTRICAL_KINDS),
];

/// Merge `over` into `base`, key by key for mappings; anything else replaces.
pub(super) fn deep_merge(base: &mut Value, over: &Value, at: &str) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            if let Some((_, kinds)) = ONE_OF.iter().find(|(k, _)| *k == at) {
                let new_kind = o
                    .keys()
                    .filter_map(Value::as_str)
                    .find(|k| kinds.contains(k));
                if let Some(nk) = new_kind {
                    for k in kinds.iter().filter(|k| **k != nk) {
                        b.remove(*k);
                    }
                }
            }
            for (k, v) in o {
                let key = k.as_str().unwrap_or_default().to_string();
                let child = if at.is_empty() {
                    key
                } else {
                    format!("{at}.{key}")
                };
                match b.get_mut(k) {
                    Some(existing) => deep_merge(existing, v, &child),
                    None => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, o) => *b = o.clone(),
    }
}
