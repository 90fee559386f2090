//! Conversion between YAML values and Python objects. Dotted field paths into a value are the core's
//! [`ashev_core::scenario::path::FieldPath`].

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use pyo3::IntoPyObjectExt;
use serde_yaml::{Mapping, Number, Value};

/// A YAML value as a new Python object (None, bool, int, float, str, list, dict).
pub fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    match v {
        Value::Null => Ok(py.None().into_bound(py)),
        Value::Bool(b) => b.into_bound_py_any(py),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)
            }
        }
        Value::String(s) => s.into_bound_py_any(py),
        Value::Sequence(seq) => {
            let items = seq
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            Ok(PyList::new(py, items)?.into_any())
        }
        Value::Mapping(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(to_py(py, k)?, to_py(py, x)?)?;
            }
            Ok(d.into_any())
        }
        Value::Tagged(t) => to_py(py, &t.value),
    }
}

/// A Python object as a YAML value: None, bool, int, float, str, lists/tuples and dicts of them (and
/// numpy arrays, as lists, and anything with `__index__` or `__float__`, such as numpy scalars).
pub fn from_py(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        return int_value(obj);
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Value::Number(Number::from(f.value())));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Value::String(obj.extract::<String>()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut m = Mapping::new();
        for (k, x) in d.iter() {
            m.insert(from_py(&k)?, from_py(&x)?);
        }
        return Ok(Value::Mapping(m));
    }
    if let Ok(l) = obj.cast::<PyList>() {
        return l
            .iter()
            .map(|x| from_py(&x))
            .collect::<PyResult<_>>()
            .map(Value::Sequence);
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        return t
            .iter()
            .map(|x| from_py(&x))
            .collect::<PyResult<_>>()
            .map(Value::Sequence);
    }
    if obj.hasattr("tolist")? && obj.hasattr("ndim")? {
        // A numpy array (or a pandas Series): its values as Python numbers and lists, e.g. a cycle's
        // `samples: {time_s: array, speed_kmh: array}`.
        return from_py(&obj.call_method0("tolist")?);
    }
    if obj.hasattr("__index__")? {
        return int_value(obj);
    }
    if obj.hasattr("__float__")? {
        return Ok(Value::Number(Number::from(obj.extract::<f64>()?)));
    }
    Err(PyTypeError::new_err(format!(
        "a scenario value must be None, bool, int, float, str, a numpy array, or a list or dict of them, got {}",
        obj.get_type().name()?
    )))
}

fn int_value(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    if let Ok(i) = obj.extract::<i64>() {
        return Ok(Value::Number(Number::from(i)));
    }
    if let Ok(u) = obj.extract::<u64>() {
        return Ok(Value::Number(Number::from(u)));
    }
    Err(PyValueError::new_err(format!(
        "the integer {} is too large for a scenario value",
        obj.str()?
    )))
}
