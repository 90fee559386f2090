//! `ashev.performance(scenario, variant)`: the PNGV full-load runs of one variant
//! ([`ashev_core::performance::evaluate`]), returned as the dict of `performance.json`.

use crate::errors::{guarded, Failure};
use crate::scenario::{variant_index, PyScenario, ScenarioData};
use crate::yaml;
use ashev_core::performance::evaluate;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::PathBuf;

/// What `scenario` was: a `Scenario` object (a snapshot of it) or a file.
enum Source {
    Data(Box<ScenarioData>),
    File(PathBuf),
}

/// The PNGV performance of one variant: full-load 0-60, 40-60 and 0-85 mph times, the maximum speed and
/// the steepest grade the engine alone holds at 55 mph, with a verdict per PNGV target.
///
/// Args:
///     scenario: An `ashev.Scenario` or a scenario file path.
///     variant: The variant's name.
///
/// Returns:
///     dict[str, Any]: the keys of `performance.json` (`test_mass_kg`, `accel_0_60mph_s`, `accel_40_60mph_s`,
///     `accel_0_85mph_s`, `max_speed_kmh`, `grade_at_55mph_pct`, ..., and `pngv`: one bool per target
///     and `all`); a speed the car never reaches is None.
///
/// Raises:
///     ScenarioError: an unknown variant, a variant without a powertrain, a car that cannot move off.
#[pyfunction]
pub fn performance(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    variant: &str,
) -> PyResult<Py<PyAny>> {
    let source = if let Ok(s) = scenario.cast::<PyScenario>() {
        Source::Data(Box::new(s.borrow().snapshot()))
    } else if scenario.is_instance_of::<PyString>() || scenario.hasattr("__fspath__")? {
        Source::File(scenario.extract::<PathBuf>()?)
    } else {
        return Err(PyTypeError::new_err(format!(
            "expected an ashev.Scenario or a scenario file path (str or os.PathLike), got {}",
            scenario.get_type().name()?
        )));
    };
    let variant = variant.to_string();
    let result = py.detach(move || -> Result<serde_yaml::Value, Failure> {
        // A Scenario object is checked again (files it names may have changed); a path is loaded.
        let core = match source {
            Source::Data(data) => data.recheck()?,
            Source::File(path) => ScenarioData::load_unbuilt(&path)?,
        };
        let i = variant_index(&core, &variant)?;
        let p = guarded(None, || evaluate(&core, i))?;
        Ok(serde_yaml::to_value(&p).unwrap_or(serde_yaml::Value::Null))
    });
    let value = result.map_err(|f| f.into_py(py))?;
    Ok(yaml::to_py(py, &value)?.unbind())
}
