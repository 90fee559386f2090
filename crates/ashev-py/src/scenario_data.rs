//! `ashev.Scenario`'s data: the scenario file held as its YAML document, the core's checked view of it
//! and its variants as built at load; reloaded as a whole where an edit cannot be made in place.

use crate::errors::Failure;
use ashev_core::scenario::path::{FieldPath, Segment};
use ashev_core::scenario::{self, Scenario as CoreScenario};
use ashev_core::sim::Prepared;
use serde_yaml::Value;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Every variant of a scenario as it was built when the scenario was loaded (or last reloaded), in
/// variant order: a run builds its variant again from these ([`Prepared::rebuilt`]), so a road the
/// edits since did not reach is not read or made again.
#[derive(Clone)]
pub struct BuiltVariants(pub Vec<Arc<Prepared>>);

impl std::fmt::Debug for BuiltVariants {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "BuiltVariants({} built)", self.0.len())
    }
}

/// A scenario as text and document, with the core's checked view of it.
#[derive(Debug, Clone)]
pub struct ScenarioData {
    /// The file it came from (or is taken to come from): messages and relative paths.
    pub path: PathBuf,
    /// The document as written (or as edited).
    pub doc: Value,
    /// The text as read, until the first edit; then the document is the only source.
    pub original: Option<String>,
    /// The core's layered, checked scenario.
    pub core: CoreScenario,
    /// Its variants as built at load (or at the last reload of the document).
    pub built: BuiltVariants,
}

impl ScenarioData {
    /// Read and check a scenario file, or the shipped scenario `builtin:NAME`.
    pub fn load(path: &Path) -> Result<Self, Failure> {
        let text = scenario::read_text(path).map_err(Failure::core)?;
        Self::from_text(text, path.to_path_buf())
    }

    /// Check scenario text that is taken to come from `path`.
    pub fn from_text(text: String, path: PathBuf) -> Result<Self, Failure> {
        let (core, built) = crate::errors::guarded(None, || load_checked(&text, &path))?;
        // The loader parsed the same text, so this cannot fail; say so plainly if it ever does.
        let doc: Value = serde_yaml::from_str(&text).map_err(|e| {
            Failure::scenario(&path, "", format!("the YAML could not be read again: {e}"))
        })?;
        Ok(Self {
            path,
            doc,
            original: Some(text),
            core,
            built,
        })
    }

    /// The document as YAML text.
    pub fn to_yaml(&self) -> Result<String, Failure> {
        serde_yaml::to_string(&self.doc).map_err(|e| {
            Failure::scenario(&self.path, "", format!("cannot be written as YAML: {e}"))
        })
    }

    /// Check `doc` as this scenario's new document; the checked scenario on success.
    pub(crate) fn with_doc(&self, doc: Value) -> Result<Self, Failure> {
        let text = serde_yaml::to_string(&doc).map_err(|e| {
            Failure::scenario(&self.path, "", format!("cannot be written as YAML: {e}"))
        })?;
        let (core, built) = crate::errors::guarded(None, || load_checked(&text, &self.path))
            .map_err(|f| f.edited(&self.path))?;
        Ok(Self {
            path: self.path.clone(),
            doc,
            original: None,
            core,
            built,
        })
    }

    /// Load again, now (files the scenario names may have changed on disk since it was loaded), without
    /// building: the caller builds the variants it runs (`sim::Prepared::new`), once.
    pub fn recheck(&self) -> Result<CoreScenario, Failure> {
        match &self.original {
            Some(text) => crate::errors::guarded(None, || scenario::load_str(text, &self.path)),
            None => {
                let text = self.to_yaml()?;
                crate::errors::guarded(None, || scenario::load_str(&text, &self.path))
                    .map_err(|f| f.edited(&self.path))
            }
        }
    }

    /// Load a scenario file, or the shipped scenario `builtin:NAME`, without building its variants (for
    /// a caller that builds the ones it runs, once).
    pub fn load_unbuilt(path: &Path) -> Result<CoreScenario, Failure> {
        let text = scenario::read_text(path).map_err(Failure::core)?;
        crate::errors::guarded(None, || scenario::load_str(&text, path))
    }

    /// Whether the file declares `variants:` (else it has the one variant `base`).
    pub fn declares_variants(&self) -> bool {
        matches!(&self.doc, Value::Mapping(m) if m.contains_key("variants"))
    }

    /// The index of variant `name`, or a scenario error listing the names.
    pub fn variant_index(&self, name: &str) -> Result<usize, Failure> {
        variant_index(&self.core, name)
    }

    /// Variant `i` as one document with every value filled in: the scenario's settings after layering
    /// (defaults included) and the vehicle's resolved `ride` and `road_load` values.
    pub(crate) fn effective(&self, i: usize) -> Value {
        let v = &self.core.variants[i];
        let mut doc = serde_yaml::to_value(&v.spec).unwrap_or(Value::Null);
        if let Value::Mapping(m) = &mut doc {
            if !m.contains_key("name") {
                m.insert("name".into(), Value::String(self.core.name.clone()));
            }
            if let Some(Value::Mapping(veh)) = m.get_mut("vehicle") {
                if let Ok(r) = serde_yaml::to_value(&v.vehicle.ride) {
                    veh.insert("ride".into(), r);
                }
                if let Ok(r) = serde_yaml::to_value(&v.vehicle.road_load) {
                    veh.insert("road_load".into(), r);
                }
            }
        }
        doc
    }
}

/// The value holding the last segment of `at` in `doc` (the mapping or list it is in).
pub(crate) fn parent_mut<'a>(doc: &'a mut Value, at: &FieldPath) -> Option<&'a mut Value> {
    let segs = at.segments();
    let mut cur = doc;
    for seg in &segs[..segs.len().saturating_sub(1)] {
        cur = match seg {
            Segment::Key(k) => cur.get_mut(k.as_str())?,
            Segment::Index(i) => cur.get_mut(*i)?,
        };
    }
    Some(cur)
}

/// Load scenario text taken to come from `path` and build every variant (nothing is run): the loaded
/// scenario and its built variants if it can run, else the first refusal, located in the text.
pub fn load_checked(
    text: &str,
    path: &Path,
) -> Result<(CoreScenario, BuiltVariants), ashev_core::Error> {
    let core = scenario::load_str(text, path)?;
    let built = Prepared::all(&core)?.into_iter().map(Arc::new).collect();
    Ok((core, BuiltVariants(built)))
}

/// The index of variant `name` in `core`, or a scenario error listing the names.
pub fn variant_index(core: &CoreScenario, name: &str) -> Result<usize, Failure> {
    core.variants
        .iter()
        .position(|v| v.name == name)
        .ok_or_else(|| {
            let names: Vec<_> = core.variants.iter().map(|v| v.name.as_str()).collect();
            Failure::scenario(
                &core.path,
                "variants",
                format!("no variant named `{name}` (variants: {})", names.join(", ")),
            )
        })
}
