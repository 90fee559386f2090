//! Loading: a scenario file read, its variants split off, each layered and checked ([`load`],
//! [`load_lenient`] and their `_str` forms).

use super::compare;
use super::layer;
use super::locate::{NotIndexed, Positions};
use super::path::FieldPath;
use super::source::{plain, short, strip_location, Document, Source};
use super::spec::{Scenario, SCENARIO_VERSION};
use super::sweep::{self, Sweep};
use crate::error::{Error, Result};
use serde_yaml::Value;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Load, layer and check a scenario file.
pub fn load(path: impl AsRef<Path>) -> Result<Scenario> {
    let path = path.as_ref();
    load_str(&read(path)?, path)
}

/// Load, layer and check scenario text that came from `path` (used for messages and relative paths).
pub fn load_str(text: &str, path: &Path) -> Result<Scenario> {
    first_failure(load_str_lenient(text, path)?)
}

/// The scenario if every variant is valid, else the first variant's error.
pub(super) fn first_failure(
    (scenario, mut failed): (Scenario, Vec<(String, Error)>),
) -> Result<Scenario> {
    match failed.is_empty() {
        true => Ok(scenario),
        false => Err(failed.remove(0).1),
    }
}

/// Load a scenario file keeping the variants that are valid: returns the scenario with those variants and
/// the (name, error) of each variant that is not. Fails as a whole when the file itself is unreadable or
/// malformed, or when no variant is valid.
pub fn load_lenient(path: impl AsRef<Path>) -> Result<(Scenario, Vec<(String, Error)>)> {
    let path = path.as_ref();
    load_str_lenient(&read(path)?, path)
}

fn read(path: &Path) -> Result<String> {
    crate::input::read_text(path, crate::input::FileKind::Scenario)
}

/// As [`load_lenient`], with the step budget of every variant set to `max_steps` (the command line's
/// `--max-steps`, over any `simulation.max_steps` of the file); None keeps the file's.
pub fn load_lenient_with(
    path: impl AsRef<Path>,
    max_steps: Option<u64>,
) -> Result<(Scenario, Vec<(String, Error)>)> {
    let path = path.as_ref();
    load_text(&read(path)?, path, max_steps)
}

/// As [`load_lenient`], for text that came from `path`.
pub fn load_str_lenient(text: &str, path: &Path) -> Result<(Scenario, Vec<(String, Error)>)> {
    load_text(text, path, None)
}

/// As [`load_str_lenient`], with the step budget of every variant set to `max_steps` (see
/// [`load_lenient_with`]).
pub fn load_str_lenient_with(
    text: &str,
    path: &Path,
    max_steps: Option<u64>,
) -> Result<(Scenario, Vec<(String, Error)>)> {
    load_text(text, path, max_steps)
}

fn load_text(
    text: &str,
    path: &Path,
    max_steps: Option<u64>,
) -> Result<(Scenario, Vec<(String, Error)>)> {
    // A byte-order mark is not content (serde_yaml would read a second, empty document before it).
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let at = |(line, column): (usize, usize), field: String, message: String| Error::Scenario {
        path: path.to_path_buf(),
        line: Some(line),
        column: Some(column),
        field,
        message,
    };
    // One pass first: the depth limit holds before serde_yaml builds anything, and every error
    // below is located from this one index.
    let positions = match Positions::of(text) {
        Ok(p) => p,
        Err(NotIndexed::Refused(r)) => {
            return Err(at(
                r.position(),
                String::new(),
                r.message("a scenario file"),
            ))
        }
        // serde_yaml says what is wrong below.
        Err(NotIndexed::NotOneDocument) => Positions::default(),
    };
    if let Some((field, pos)) = positions.duplicate() {
        return Err(at(
            *pos,
            field.to_string(),
            "duplicate key: this key is already set in the same mapping above".into(),
        ));
    }
    let mut root: Value = serde_yaml::from_str(text).map_err(|e| Error::Scenario {
        path: path.to_path_buf(),
        line: e.location().map(|l| l.line()),
        column: e.location().map(|l| l.column()),
        field: String::new(),
        message: plain(&strip_location(&e.to_string())),
    })?;
    if let Some(m) = max_steps {
        set_max_steps(&mut root, m);
    }
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    load_document(
        Arc::new(Document {
            path: path.to_path_buf(),
            positions,
            root,
        }),
        base_dir,
    )
}

/// Layer and check every variant of the document `kept.root`; relative paths resolve against
/// `base_dir`. The document is kept with the variants, to locate what their build refuses.
pub(super) fn load_document(
    kept: Arc<Document>,
    base_dir: PathBuf,
) -> Result<(Scenario, Vec<(String, Error)>)> {
    let src = &Source { kept: &kept };
    let Value::Mapping(map) = &src.root else {
        return Err(src.error(
            None,
            &FieldPath::root(),
            "a scenario must be a YAML mapping (key: value lines)".into(),
        ));
    };
    match map.get("version") {
        Some(Value::Number(n)) if n.as_u64() == Some(SCENARIO_VERSION as u64) => {}
        Some(v) => {
            return Err(src.error(
                None,
                &FieldPath::root().key("version"),
                format!("must be {SCENARIO_VERSION}, got {}", short(v)),
            ))
        }
        None => {
            return Err(src.error(
                None,
                &FieldPath::root(),
                format!("missing field `version` (must be {SCENARIO_VERSION})"),
            ))
        }
    }
    let (mut base, overlays) = layer::split_variants(src, map)?;
    let has_variants = map.contains_key("variants");
    // A sweep is read and expanded before any variant is built: bad axes are refused first.
    let expanded = match base.remove("sweep") {
        Some(raw) => Some(sweep::expand(src, &raw)?),
        None => None,
    };
    let declared: Vec<String> = overlays.iter().map(|(n, _)| n.clone()).collect();
    let compare = compare::read(src, base.remove("compare").as_ref(), &declared)?;
    let mut variants = Vec::with_capacity(overlays.len());
    let mut failed = Vec::new();
    for (i, (name, overlay)) in overlays.iter().enumerate() {
        let vi = has_variants.then_some(i);
        match layer::load_variant(src, &base, vi, name, overlay, &base_dir) {
            Ok(v) => variants.push(v),
            Err(e) => failed.push((name.clone(), e)),
        }
    }
    if variants.is_empty() {
        return Err(failed.remove(0).1);
    }
    let sweep = match expanded {
        // Every point of every variant: a variant that fails fails the sweep.
        Some(_) if !failed.is_empty() => return Err(failed.remove(0).1),
        Some(e) => {
            let picked = sweep::pick(src, variants, e.variants.as_deref())?;
            let (runs, which) =
                sweep::apply(src, &e.keys, &e.points, &picked, has_variants, &base_dir)?;
            variants = runs;
            Some(Sweep {
                keys: e.keys,
                points: e.points,
                metrics: e.metrics,
                runs: which,
            })
        }
        None => None,
    };
    let name = variants[0].spec.name.clone().unwrap_or_else(|| {
        src.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok((
        Scenario {
            path: src.path.to_path_buf(),
            base_dir,
            name,
            variants,
            sweep,
            compare,
        },
        failed,
    ))
}

/// `simulation.max_steps: m` in the base document and none in the variants' overrides.
fn set_max_steps(root: &mut Value, m: u64) {
    let Value::Mapping(map) = root else { return };
    let sim = map
        .entry("simulation".into())
        .or_insert_with(|| Value::Mapping(Default::default()));
    if let Value::Mapping(sim) = sim {
        sim.insert("max_steps".into(), m.into());
    }
    if let Some(Value::Sequence(vs)) = map.get_mut("variants") {
        for v in vs {
            if let Some(Value::Mapping(sim)) = v.get_mut("simulation") {
                sim.remove("max_steps");
            }
        }
    }
}
