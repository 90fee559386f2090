//! `ashev.map(NAME)`: a built-in component map or rule base as the file holds it, its numeric lists
//! as numpy arrays (a table of rows as a 2-D array), so its data can be plotted or checked without
//! a YAML reader.

use ashev_core::resources::{self, ResourceKind};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_yaml::Value;

/// The kinds `map` looks in.
const MAP_KINDS: [ResourceKind; 6] = [
    ResourceKind::Engine,
    ResourceKind::Catalyst,
    ResourceKind::Motor,
    ResourceKind::Battery,
    ResourceKind::Gearbox,
    ResourceKind::RuleBase,
];

/// A built-in component map (engine, catalyst, motor, battery, gearbox) or fuzzy rule base, as numpy
/// arrays.
///
/// Args:
///     name: A built-in map's name, e.g. `fc_si41_emis` (`ashev list` names them).
///
/// Returns:
///     dict[str, Any]: the file's keys (their names carry the units, e.g. `speed_rad_per_s`); a list of
///     numbers is a 1-D float array, a list of equal-length lists of numbers a 2-D array (row per
///     first index), a mapping a dict; the header (name, description, source, licence, notes) as text.
///
/// Raises:
///     KeyError: no built-in map or rule base of that name (the message lists them).
#[pyfunction]
pub fn map<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let Some(r) = MAP_KINDS
        .iter()
        .find_map(|&kind| resources::find(kind, name))
    else {
        let known: Vec<String> = MAP_KINDS.iter().map(|&k| resources::names(k)).collect();
        return Err(PyKeyError::new_err(format!(
            "no built-in map `{name}` (maps: {})",
            known.join(", ")
        )));
    };
    let value: Value = serde_yaml::from_str(r.text).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!("built-in map `{name}`: {e}"))
    })?;
    to_python(py, &value)
}

/// `v` as Python: numbers as float (integers as int), numeric lists as numpy arrays.
fn to_python<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py)?.into_any(),
            None => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Sequence(items) => {
            if let Some(xs) = numbers(items) {
                PyArray1::from_vec(py, xs).into_any()
            } else if let Some(rows) = rows(items) {
                PyArray2::from_vec2(py, &rows)?.into_any()
            } else {
                let list = PyList::empty(py);
                for item in items {
                    list.append(to_python(py, item)?)?;
                }
                list.into_any()
            }
        }
        Value::Mapping(m) => {
            let d = PyDict::new(py);
            for (k, item) in m {
                let key = match k {
                    Value::String(s) => s.clone(),
                    other => serde_yaml::to_string(other)
                        .unwrap_or_default()
                        .trim()
                        .to_string(),
                };
                d.set_item(key, to_python(py, item)?)?;
            }
            d.into_any()
        }
        Value::Tagged(t) => to_python(py, &t.value)?,
    })
}

/// The items as numbers, if every one is a number (and there is at least one).
fn numbers(items: &[Value]) -> Option<Vec<f64>> {
    if items.is_empty() {
        return None;
    }
    items.iter().map(Value::as_f64).collect()
}

/// The items as rows of numbers of one length, if they are.
fn rows(items: &[Value]) -> Option<Vec<Vec<f64>>> {
    let rows: Vec<Vec<f64>> = items
        .iter()
        .map(|i| i.as_sequence().and_then(|s| numbers(s)))
        .collect::<Option<_>>()?;
    let n = rows.first()?.len();
    rows.iter().all(|r| r.len() == n).then_some(rows)
}
