//! `ashev.Scenario`: a scenario file held as its YAML document, inspected and edited by dotted field
//! path, and re-checked by the core's loader and every variant built after every edit (so an edited
//! scenario is always runnable).

use crate::errors::{Failure, ShadowedSettingWarning};
use crate::yaml;
use ashev_core::scenario::path::{FieldPath, Segment};
use ashev_core::scenario::shadow::{self, Shadowed};
use ashev_core::sim::{modes, Prepared};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_yaml::Value;
use std::path::PathBuf;

use crate::scenario_data::parent_mut;
pub use crate::scenario_data::{load_checked, variant_index, ScenarioData};

fn short(v: &Value) -> String {
    serde_yaml::to_string(v)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// A scenario file, loaded and checked, that can be inspected, changed and run.
///
/// Settings are named by dotted field paths as in the scenario file, with `[i]` for list items:
/// `suspension.c_sky_n_s_per_m`, `vehicle.ride.sprung_mass_kg`, `variants[1].suspension.mode`.
/// Every change is checked at once by the same loader the command line uses, so a `Scenario` is
/// always one that can run. Get one with `ashev.load_scenario(path)` or `Scenario.from_yaml(text)`.
///
/// Item access is `get`/`set` without a variant: `sc["vehicle.ride.sprung_mass_kg"]`,
/// `sc["suspension.c_sky_n_s_per_m"] = 3000.0`, `"road.bumps" in sc`.
#[pyclass(module = "ashev", name = "Scenario")]
#[derive(Clone)]
pub struct PyScenario {
    pub data: ScenarioData,
}

impl PyScenario {
    /// A copy of the data, for work away from the GIL.
    pub fn snapshot(&self) -> ScenarioData {
        self.data.clone()
    }

    fn get_value(&self, path: &str, variant: Option<&str>) -> Result<Value, GetError> {
        let segs = FieldPath::parse(path).map_err(|e| GetError::Path(e.to_string()))?;
        let d = &self.data;
        if let Some(name) = variant {
            let i = d.variant_index(name).map_err(GetError::Failure)?;
            return segs.get(&d.effective(i)).cloned().ok_or_else(|| {
                GetError::Missing(format!("variant `{name}` has no setting `{path}`"))
            });
        }
        if let Some(v) = segs.get(&d.doc) {
            return Ok(v.clone());
        }
        let missing = || {
            GetError::Missing(format!(
                "`{path}` is neither written in {} nor a setting of its variants",
                d.path.display()
            ))
        };
        if segs.starts_with_key("variants") {
            return Err(missing());
        }
        let values: Vec<(String, Option<Value>)> = (0..d.core.variants.len())
            .map(|i| {
                (
                    d.core.variants[i].name.clone(),
                    segs.get(&d.effective(i)).cloned(),
                )
            })
            .collect();
        match values.first() {
            Some((_, Some(first))) if values.iter().all(|(_, v)| v.as_ref() == Some(first)) => {
                Ok(first.clone())
            }
            _ if values.iter().all(|(_, v)| v.is_none()) => Err(missing()),
            _ => {
                let each: Vec<String> = values
                    .iter()
                    .map(|(n, v)| {
                        format!("{n}: {}", v.as_ref().map_or("(not set)".to_string(), short))
                    })
                    .collect();
                Err(GetError::Missing(format!(
                    "`{path}` is not written in the file and differs between its variants ({}); pass variant=",
                    each.join(", ")
                )))
            }
        }
    }

    fn set_value(
        &mut self,
        path: &str,
        value: Value,
        variant: Option<&str>,
    ) -> Result<Option<Shadowed>, Failure> {
        let d = &self.data;
        let mut segs =
            FieldPath::parse(path).map_err(|e| Failure::scenario(&d.path, path, e.to_string()))?;
        if let Some(name) = variant {
            let i = d.variant_index(name)?;
            if d.declares_variants() {
                segs = FieldPath::root().key("variants").index(i).join(&segs);
            }
        }
        if !self.set_in_place(&segs, &value) {
            let d = &self.data;
            let mut doc = d.doc.clone();
            segs.set(&mut doc, value)
                .map_err(|m| Failure::scenario(&d.path, &segs.to_string(), m))?;
            self.data = d.with_doc(doc)?;
        }
        Ok(self.shadowed(&segs))
    }

    /// `value` set at `at` in place: the document edited where it is and the core's scenario changed in
    /// the one section of the variants the setting reaches, the parts of their build it reaches
    /// checked (`Scenario::edit_in_place`); nothing is reloaded or written out. False, with nothing
    /// changed, where that cannot be done (a setting that is a whole mapping or list, or under one not
    /// yet written; a sweep; the vehicle) or a check refuses the value: the caller then loads the edited
    /// document as a whole, which also words the refusal.
    fn set_in_place(&mut self, at: &FieldPath, value: &Value) -> bool {
        let d = &mut self.data;
        let old = at.get(&d.doc).cloned();
        let fits = match &old {
            Some(v) => !matches!(v, Value::Mapping(_) | Value::Sequence(_)),
            None => {
                !at.is_empty()
                    && matches!(at.prefix(at.len() - 1).get(&d.doc), Some(Value::Mapping(_)))
            }
        };
        if !fits || at.set(&mut d.doc, value.clone()).is_err() {
            return false;
        }
        let base_dir = d.core.base_dir.clone();
        let (doc, core) = (&d.doc, &mut d.core);
        let done = crate::errors::guarded(None, || {
            Ok(core.edit_in_place(doc, at, |v, section| {
                Prepared::check_section(v, &base_dir, section).is_ok()
            }))
        });
        if matches!(done, Ok(Some(_))) {
            d.original = None;
            return true;
        }
        // Undo the document's edit.
        match old {
            Some(v) => {
                let _ = at.set(&mut d.doc, v);
            }
            None => {
                if let (Some(Value::Mapping(m)), Some(Segment::Key(k))) =
                    (parent_mut(&mut d.doc, at), at.segments().last())
                {
                    m.remove(k.as_str());
                }
            }
        }
        false
    }

    /// Whether the setting at `at` (a path into the document) takes no effect.
    fn shadowed(&self, at: &FieldPath) -> Option<Shadowed> {
        let d = &self.data;
        let segs = at.segments();
        match segs {
            [Segment::Key(k), Segment::Index(i), rest @ ..] if k == "variants" => {
                let name = d.doc.get("variants")?.get(*i)?.get("name")?.as_str()?;
                let tail = rest.iter().fold(FieldPath::root(), |p, s| match s {
                    Segment::Key(k) => p.key(k.clone()),
                    Segment::Index(j) => p.index(*j),
                });
                shadow::shadowed_at(&d.doc, &d.core, &tail, Some(name))
            }
            _ if d.declares_variants() => shadow::shadowed_at(&d.doc, &d.core, at, None),
            _ => shadow::shadowed_at(&d.doc, &d.core, at, Some("base")),
        }
    }
}

enum GetError {
    Path(String),
    Missing(String),
    Failure(Failure),
}

impl GetError {
    fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            GetError::Path(m) | GetError::Missing(m) => PyKeyError::new_err(m),
            GetError::Failure(f) => f.into_py(py),
        }
    }
}

#[pymethods]
impl PyScenario {
    /// Check scenario YAML text, as if it were read from the file `path`.
    ///
    /// Args:
    ///     text: The scenario, as YAML.
    ///     path: The file the text is taken to come from: named in error messages, the folder that
    ///         relative paths in the scenario are resolved against, and the default scenario name
    ///         (its stem). Default `scenario.yaml` in the current folder.
    ///
    /// Returns:
    ///     Scenario: the checked scenario.
    ///
    /// Raises:
    ///     ScenarioError: the text is not a valid scenario.
    #[staticmethod]
    #[pyo3(signature = (text, path = None))]
    fn from_yaml(py: Python<'_>, text: String, path: Option<PathBuf>) -> PyResult<Self> {
        let path = path.unwrap_or_else(|| PathBuf::from("scenario.yaml"));
        py.detach(|| ScenarioData::from_text(text, path))
            .map(|data| Self { data })
            .map_err(|f| f.into_py(py))
    }

    /// The scenario's name (its `name` key, else the file's stem), the first level of output folders.
    #[getter]
    fn name(&self) -> String {
        self.data.core.name.clone()
    }

    /// The file the scenario came from (relative paths inside it are resolved against its folder).
    #[getter]
    fn path(&self) -> String {
        self.data.path.display().to_string()
    }

    /// Names of the variants in file order (`["base"]` when the file declares none).
    #[getter]
    fn variants(&self) -> Vec<String> {
        self.data
            .core
            .variants
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// Read a setting by its dotted field path.
    ///
    /// Without `variant`, the value written in the file at that path (the base scenario, or a path
    /// into `variants[i]`); a setting that is not written there (a default, or a vehicle value such as
    /// `vehicle.ride.sprung_mass_kg`) is the value all variants share. With `variant`, the value that
    /// variant runs with, after layering, with defaults and the vehicle's values filled in.
    ///
    /// Args:
    ///     path: Dotted field path, e.g. `suspension.c_sky_n_s_per_m` or `variants[1].suspension.mode`.
    ///     variant: A variant name (see `variants`), or None.
    ///
    /// Returns:
    ///     The value as plain Python data (None, bool, int, float, str, list or dict); a copy, so
    ///     changing it does not change the scenario.
    ///
    /// Raises:
    ///     KeyError: there is no such setting, or the variants differ in it and no variant was named.
    ///     ScenarioError: there is no variant of that name.
    #[pyo3(signature = (path, variant = None))]
    fn get<'py>(
        &self,
        py: Python<'py>,
        path: &str,
        variant: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let v = self.get_value(path, variant).map_err(|e| e.into_py(py))?;
        yaml::to_py(py, &v)
    }

    /// Change a setting and check the scenario at once.
    ///
    /// Without `variant` the value is written into the base scenario at `path` (missing mappings on
    /// the way are created); note that a variant which sets the same key keeps its own value. With
    /// `variant` it is written into that variant's overrides (`variants[i].<path>`). The changed
    /// scenario is checked by the core (a scalar setting in place: the section of the variants it
    /// reaches and the parts of their build it reaches; else the whole document is loaded and every
    /// variant built); if it is not valid nothing changes and
    /// `ScenarioError` is raised (its line and column are None: the edited scenario has no file).
    ///
    /// Args:
    ///     path: Dotted field path, e.g. `suspension.c_sky_n_s_per_m`.
    ///     value: None, bool, int, float, str, or a list or dict of these.
    ///     variant: A variant name (see `variants`), or None for the base scenario.
    ///
    /// Warns:
    ///     ShadowedSettingWarning: the change was made, but no run reads the setting: every variant
    ///         overrides it with its own value, or the suspension of every variant it reaches ignores it
    ///         (a skyhook gain on a passive car, a `mode` beside a `control` law).
    ///
    /// Raises:
    ///     ScenarioError: the value is not allowed, the key is unknown, the path cannot be reached,
    ///         or there is no variant of that name.
    ///     TypeError: the value cannot be written as YAML.
    #[pyo3(signature = (path, value, variant = None))]
    fn set(
        &mut self,
        py: Python<'_>,
        path: &str,
        value: &Bound<'_, PyAny>,
        variant: Option<&str>,
    ) -> PyResult<()> {
        let v = yaml::from_py(value)?;
        let shadowed = self
            .set_value(path, v, variant)
            .map_err(|f| f.into_py(py))?;
        if let Some(s) = shadowed {
            let msg = std::ffi::CString::new(format!(
                "`{}` of scenario `{}` takes no effect: {}",
                s.path, self.data.core.name, s.reason
            ))
            .unwrap_or_default();
            PyErr::warn(
                py,
                py.get_type::<ShadowedSettingWarning>().as_any(),
                &msg,
                1,
            )?;
        }
        Ok(())
    }

    /// The ride modes of a variant: the eigen-analysis of its linearised ride model with its control
    /// law's linear gain closed around it (passive and semi-active: the passive car), as `ashev modes`
    /// prints them.
    ///
    /// Args:
    ///     variant: A variant name (see `variants`; `base` when the file declares none).
    ///
    /// Returns:
    ///     list[dict]: one dict per mode, lowest natural frequency first: `label` (`bounce`, `pitch`,
    ///     `roll`, `wheel hop fl` ...), `natural_hz` (abs(λ)/2π, Hz), `damped_hz` (Im λ/2π, Hz),
    ///     `damping_ratio` (-Re λ/abs(λ)) and `shape` (the position part of the mode shape over bounce
    ///     (m), pitch (rad), roll (rad) and the four wheels (m), dominant entry +1). Empty if the
    ///     eigenvalue iteration did not converge.
    ///
    /// Raises:
    ///     ScenarioError: there is no variant of that name, or the scenario has no road (no ride model).
    fn modes<'py>(&self, py: Python<'py>, variant: &str) -> PyResult<Bound<'py, PyList>> {
        let d = &self.data;
        let i = d.variant_index(variant).map_err(|f| f.into_py(py))?;
        let found = modes::modes(&d.core.variants[i], &d.core.base_dir).map_err(|e| {
            let f = Failure::core(e);
            // An edited scenario's lines are not the file's.
            match d.original {
                Some(_) => f,
                None => f.edited(&d.path),
            }
            .into_py(py)
        })?;
        let Some(found) = found else {
            return Err(Failure::scenario(
                &d.path,
                "road",
                format!("variant `{variant}` has no road, so no ride model and no modes"),
            )
            .into_py(py));
        };
        let out = PyList::empty(py);
        for m in &found {
            let item = PyDict::new(py);
            item.set_item("label", modes::label(m))?;
            item.set_item("natural_hz", m.natural_hz)?;
            item.set_item("damped_hz", m.damped_hz)?;
            item.set_item("damping_ratio", m.damping_ratio)?;
            item.set_item("shape", m.shape.to_vec())?;
            out.append(item)?;
        }
        Ok(out)
    }

    /// The scenario (with every change made through `set`) as YAML text; comments are not kept.
    ///
    /// Returns:
    ///     str: YAML that `Scenario.from_yaml` (or a file written from it) loads as the same scenario.
    fn to_yaml(&self, py: Python<'_>) -> PyResult<String> {
        self.data.to_yaml().map_err(|f| f.into_py(py))
    }

    /// The scenario as plain Python data (the document as written, with changes).
    ///
    /// Returns:
    ///     dict: a new dict; changing it does not change the scenario.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        Ok(yaml::to_py(py, &self.data.doc)?.cast_into::<PyDict>()?)
    }

    /// An independent copy: changing one does not change the other.
    ///
    /// Returns:
    ///     Scenario: the copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// Pickle as (the YAML text, the path): `Scenario.from_yaml` rebuilds an equal scenario, checked.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let f = py.import("ashev")?.getattr("_scenario_from_state")?;
        let text = self.data.to_yaml().map_err(|f| f.into_py(py))?;
        Ok((f, (text, self.data.path.display().to_string())))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.data.doc == other.data.doc && self.data.path == other.data.path
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        self.get(py, path, None)
    }

    fn __setitem__(
        &mut self,
        py: Python<'_>,
        path: &str,
        value: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        self.set(py, path, value, None)
    }

    fn __contains__(&self, path: &str) -> bool {
        self.get_value(path, None).is_ok()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, path={:?}, variants={:?})",
            self.data.core.name,
            self.data.path.display().to_string(),
            self.variants()
        )
    }
}

/// Load and check a scenario file, or a shipped scenario by name.
///
/// Args:
///     path: The scenario YAML file (str or os.PathLike), or `"builtin:NAME"` for a scenario that ships
///         with ashev (`ashev.scenarios()` lists them); it needs no file and works from any folder.
///
/// Returns:
///     Scenario: the checked scenario, ready to inspect, change and run.
///
/// Raises:
///     ScenarioError: the file is missing or is not a valid scenario; the message names the file, the
///         field, the line and the column.
#[pyfunction]
pub fn load_scenario(py: Python<'_>, path: PathBuf) -> PyResult<PyScenario> {
    py.detach(|| ScenarioData::load(&path))
        .map(|data| PyScenario { data })
        .map_err(|f| f.into_py(py))
}
