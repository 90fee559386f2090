//! `ashev.Result`: one variant's finished run, its `summary.json` as a dict and its channels as numpy
//! arrays.

use ashev_core::output::{self, Format};
use ashev_core::record::{channel_unit, MemorySink, Summary};
use numpy::PyArray1;
use pyo3::exceptions::{PyImportError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The result of running one variant of a scenario.
///
/// `summary` is exactly what the command line writes to `summary.json`; `channels` holds every
/// `output_decimation`-th step of each channel (the columns of `channels.csv`) as numpy arrays.
#[pyclass(module = "ashev", name = "Result", frozen)]
pub struct PyRunResult {
    /// Scenario and variant names (the folder a result writes into).
    scenario: String,
    variant: String,
    /// What `repr` shows after the names.
    headline: String,
    summary_json: String,
    channels: MemorySink,
    /// The variant as a scenario file of its own (`scenario.yaml`; empty for a loaded result that has
    /// none).
    spec_yaml: String,
}

impl PyRunResult {
    pub fn new(summary: Summary, channels: MemorySink, spec_yaml: String) -> Self {
        let run = &summary.run;
        let mut headline = format!(
            "{} s, {} rows",
            run.duration_s,
            channels.columns.first().map_or(0, Vec::len)
        );
        if let Some(r) = &summary.ride {
            headline.push_str(&format!(
                ", bounce rms {:.4} m/s^2",
                r.bounce_acc_rms_m_per_s2
            ));
        }
        if let Some(a) = &summary.active_suspension {
            headline.push_str(&format!(", AS energy {:.1} J", a.energy_j));
        }
        Self {
            scenario: run.scenario.clone(),
            variant: run.variant.clone(),
            headline,
            summary_json: output::summary_json(&summary),
            channels,
            spec_yaml,
        }
    }
}

/// Column `i` of `slf` as a read-only numpy array over the result's own memory (no copy): the array
/// keeps the Result alive, and a frozen Result never changes or moves its columns.
fn array<'py>(slf: &Bound<'py, PyRunResult>, i: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let column = numpy::ndarray::ArrayView1::from(&slf.get().channels.columns[i][..]);
    // SAFETY: `slf` is frozen (no `&mut` access) and its columns are never resized after it was made,
    // so the memory stays valid and in place while the array holds `slf` as its base object.
    let a = unsafe { PyArray1::borrow_from_array(&column, slf.clone().into_any()) };
    let kwargs = PyDict::new(slf.py());
    kwargs.set_item("write", false)?;
    a.call_method("setflags", (), Some(&kwargs))?;
    Ok(a)
}

/// What a pickled `Result` carries: scenario, variant, headline, summary.json text, channel names,
/// channel columns, channel groups (name, first, end), the variant's spec as YAML.
pub type ResultState = (
    String,
    String,
    String,
    String,
    Vec<String>,
    Vec<Vec<f64>>,
    Vec<(String, usize, usize)>,
    String,
);

/// Rebuild a `Result` from its pickled state (see `Result.__reduce__`; not public API).
#[pyfunction]
pub fn _result_from_state(state: ResultState) -> PyRunResult {
    let (scenario, variant, headline, summary_json, names, columns, groups, spec_yaml) = state;
    PyRunResult {
        scenario,
        variant,
        headline,
        summary_json,
        channels: MemorySink {
            names,
            columns,
            groups: groups.into_iter().map(|(t, a, b)| (t, a..b)).collect(),
        },
        spec_yaml,
    }
}

/// Load a result that was written (by `Result.write` or the command line's `ashev run`): its
/// `summary.json`, `channels.csv` and, if there, `scenario.yaml`.
///
/// Args:
///     path: The variant's folder, `OUT/<scenario>/<variant>/`.
///
/// Returns:
///     Result: the summary exactly as written, the channels of `channels.csv` and `spec_yaml` the text
///     of `scenario.yaml` ("" for a folder without one; writing it again gives `summary.json`,
///     `channels.csv` and that `scenario.yaml`; the MCAP topics are not known from the CSV, so `"mcap"`
///     is refused for a loaded result).
///
/// Raises:
///     ScenarioError: the folder has no summary.json or channels.csv, or one is not what ashev writes
///         (the message names the file).
#[pyfunction]
pub fn load_result(py: Python<'_>, path: PathBuf) -> PyResult<PyRunResult> {
    py.detach(|| {
        crate::errors::guarded(None, || {
            let v = ashev_core::report::read_variant(&path)?;
            let summary_path = path.join("summary.json");
            let text = std::fs::read_to_string(&summary_path)
                .map_err(ashev_core::Error::io(&summary_path))?;
            let field = |k: &str| {
                v.summary["run"][k]
                    .as_str()
                    .map(str::to_string)
                    .unwrap_or_default()
            };
            let names = v.channels.names().to_vec();
            let columns = names
                .iter()
                .map(|n| v.channels.get(n).unwrap_or(&[]).to_vec())
                .collect();
            let rows = v.channels.len();
            let spec_yaml = v.scenario_yaml.clone().unwrap_or_default();
            Ok(PyRunResult {
                scenario: field("scenario"),
                variant: field("variant"),
                headline: format!("loaded from {}, {rows} rows", path.display()),
                summary_json: text,
                channels: MemorySink {
                    names,
                    columns,
                    groups: Vec::new(),
                },
                spec_yaml,
            })
        })
    })
    .map_err(|f| f.into_py(py))
}

#[pymethods]
impl PyRunResult {
    /// The variant as it ran, as a scenario file of its own: its layered spec (the file, the variant's
    /// overrides and any sweep point, every default filled in, data files by absolute path) with one
    /// variant of its name; the text of the result folder's `scenario.yaml` (and of the `scenario` record
    /// of channels.mcap). `ashev run` of it gives the same `summary.json`. For a result loaded from a
    /// folder, that folder's `scenario.yaml` ("" if it has none).
    #[getter]
    fn spec_yaml(&self) -> String {
        self.spec_yaml.clone()
    }

    /// Name of the scenario that was run.
    #[getter]
    fn scenario(&self) -> String {
        self.scenario.clone()
    }

    /// Name of the variant that was run.
    #[getter]
    fn variant(&self) -> String {
        self.variant.clone()
    }

    /// The run's summary: the same dict as `json.load` of its `summary.json` (keys `run`, `ride`,
    /// `active_suspension`; see the README's Outputs section). A new dict on every access.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .getattr("loads")?
            .call1((self.summary_json.as_str(),))
    }

    /// The channels: channel name (unit in the name, e.g. `bounce_acc_m_per_s2`) to a 1-D numpy
    /// float64 array, in the column order of `channels.csv`. The arrays are read-only views of the
    /// Result's own memory (nothing is copied; `np.array(a)` makes a writable copy). Empty for a run
    /// with `record=False`.
    #[getter]
    fn channels<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(slf.py());
        for (i, name) in slf.get().channels.names.iter().enumerate() {
            d.set_item(name, array(slf, i)?)?;
        }
        Ok(d)
    }

    /// The unit of each channel: channel name to a unit string such as `m/s^2` (`1` for none).
    #[getter]
    fn units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in &self.channels.names {
            d.set_item(name, channel_unit(name))?;
        }
        Ok(d)
    }

    /// One channel as a numpy array (a read-only view, as in `channels`).
    ///
    /// Args:
    ///     name: Channel name, e.g. `as_supply_power_w` (see `units` for all names).
    ///
    /// Returns:
    ///     numpy.ndarray: 1-D float64 array, one value per recorded step.
    ///
    /// Raises:
    ///     KeyError: there is no channel of that name.
    fn channel<'py>(slf: &Bound<'py, Self>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let names = &slf.get().channels.names;
        match names.iter().position(|n| n == name) {
            Some(i) => array(slf, i),
            None => Err(PyKeyError::new_err(format!(
                "no channel `{name}` (channels: {})",
                names.join(", ")
            ))),
        }
    }

    /// The channels as a pandas DataFrame, one column per channel (needs pandas).
    ///
    /// Returns:
    ///     pandas.DataFrame: columns in `channels.csv` order; `df.attrs` holds `units` (channel to
    ///     unit), `scenario` and `variant`.
    ///
    /// Raises:
    ///     ImportError: pandas is not installed (`pip install pandas`).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let this = slf.get();
        let pd = py.import("pandas").map_err(|e| {
            if e.is_instance_of::<PyImportError>(py) {
                let err = PyImportError::new_err(
                    "ashev.Result.to_pandas() needs pandas, which is not installed: \
                     pip install pandas (the channels are also in Result.channels as numpy arrays)",
                );
                err.set_cause(py, Some(e));
                err
            } else {
                e
            }
        })?;
        let df = pd.getattr("DataFrame")?.call1((Self::channels(slf)?,))?;
        let attrs = df.getattr("attrs")?;
        attrs.set_item("units", this.units(py)?)?;
        attrs.set_item("scenario", this.scenario())?;
        attrs.set_item("variant", this.variant())?;
        Ok(df)
    }

    /// Write the result into the folder `ashev run --out OUT_DIR` would use,
    /// `OUT_DIR/<scenario>/<variant>/`: `summary.json` and `channels.csv` by default (the command line
    /// writes `channels.mcap` too unless told otherwise), `scenario.yaml` (`spec_yaml`, when not empty)
    /// and `provenance.json`. The folder appears only when complete and replaces an earlier one whole.
    ///
    /// Args:
    ///     out_dir: The output folder (the command line's `--out`); created if missing.
    ///     formats: Which files: any of `"summary"` (summary.json), `"csv"` (channels.csv) and
    ///         `"mcap"` (channels.mcap: the topics `/vehicle`, `/ride`, `/powertrain` as ROS 2 CDR).
    ///
    /// Returns:
    ///     pathlib.Path: the variant's folder.
    ///
    /// Raises:
    ///     ValueError: an unknown or empty `formats`.
    ///     ScenarioError: the folder cannot be written (the message names the path).
    #[pyo3(
        signature = (out_dir, formats = vec!["summary".to_string(), "csv".to_string()]),
        text_signature = "($self, out_dir, formats=('summary', 'csv'))"
    )]
    fn write<'py>(
        &self,
        py: Python<'py>,
        out_dir: PathBuf,
        formats: Vec<String>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut fmts = Vec::new();
        for f in &formats {
            fmts.push(match f.as_str() {
                "summary" => Format::Summary,
                "csv" => Format::Csv,
                "mcap" => Format::Mcap,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "unknown output format `{other}` (formats: summary, csv, mcap)"
                    )))
                }
            });
        }
        if fmts.contains(&Format::Mcap) && self.channels.groups.is_empty() {
            return Err(PyValueError::new_err(
                "this Result was loaded from channels.csv, which does not say the MCAP topics: \
                 write summary and csv",
            ));
        }
        if fmts.is_empty() {
            return Err(PyValueError::new_err(
                "formats is empty: name at least one of summary, csv, mcap",
            ));
        }
        let dir = out_dir.join(&self.scenario).join(&self.variant);
        let written = py
            .detach(|| {
                crate::errors::guarded(None, || {
                    let scenario = (!self.spec_yaml.is_empty())
                        .then_some((self.scenario.as_str(), self.spec_yaml.as_str()));
                    output::write_result_text(
                        &dir,
                        &self.summary_json,
                        Some(&self.channels),
                        &fmts,
                        scenario,
                    )
                })
            })
            .map_err(|f| f.into_py(py))?;
        py.import("pathlib")?.getattr("Path")?.call1((written,))
    }

    /// Draw channels against time with matplotlib (an optional dependency) and return the Axes.
    ///
    /// Args:
    ///     *channels: Channel names, e.g. `"bounce_acc_m_per_s2"` (see `units`); at least one.
    ///     ax: A matplotlib Axes to draw on; a new figure's when None.
    ///
    /// Returns:
    ///     matplotlib.axes.Axes: the Axes, one line per channel, labelled `variant: channel`.
    ///
    /// Raises:
    ///     ImportError: matplotlib is not installed.
    ///     KeyError: a name that is not a channel (the message lists them).
    ///     ValueError: no channel named.
    #[pyo3(signature = (*channels, ax = None))]
    fn plot<'py>(
        slf: &Bound<'py, Self>,
        channels: &Bound<'py, pyo3::types::PyTuple>,
        ax: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let plot = py.import("ashev._plot")?.getattr("plot")?;
        let mut args = vec![slf.clone().into_any()];
        args.extend(channels.iter());
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("ax", ax)?;
        plot.call(pyo3::types::PyTuple::new(py, args)?, Some(&kwargs))
    }

    /// Number of recorded steps (the length of every channel array).
    fn __len__(&self) -> usize {
        self.channels.columns.first().map_or(0, Vec::len)
    }

    fn __repr__(&self) -> String {
        format!(
            "<ashev.Result {} / {}: {}>",
            self.scenario, self.variant, self.headline
        )
    }

    /// Pickle as the names, the summary's JSON text and the channels: the copy equals the original.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (ResultState,))> {
        let f = py.import("ashev")?.getattr("_result_from_state")?;
        let ch = &self.channels;
        let groups = ch
            .groups
            .iter()
            .map(|(t, r)| (t.clone(), r.start, r.end))
            .collect();
        Ok((
            f,
            ((
                self.scenario.clone(),
                self.variant.clone(),
                self.headline.clone(),
                self.summary_json.clone(),
                ch.names.clone(),
                ch.columns.clone(),
                groups,
                self.spec_yaml.clone(),
            ),),
        ))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.scenario == other.scenario
            && self.variant == other.variant
            && self.summary_json == other.summary_json
            && self.channels == other.channels
    }
}
