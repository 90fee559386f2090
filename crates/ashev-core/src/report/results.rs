//! Reading an output folder back: `OUT/<scenario>/<variant>/summary.json` and `channels.csv`, as
//! [`crate::output`] writes them.

use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::channels::ChannelSet;
use super::comparison::{self, Comparison};
use crate::csv_table::CsvTable;
use crate::error::{Error, Result};

/// The channels of one variant: one column per channel (name with its unit), in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Channels {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Channels {
    /// Channels from their names and columns (one per name, of one length).
    pub(super) fn new(names: Vec<String>, columns: Vec<Vec<f64>>) -> Channels {
        Channels { names, columns }
    }

    /// The column named `name`, if the file has it.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// The channel names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One variant's result folder.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantResult {
    /// The variant's name (its folder's name).
    pub name: String,
    /// Its folder.
    pub dir: PathBuf,
    /// `summary.json`.
    pub summary: Value,
    /// `channels.csv`.
    pub channels: Channels,
    /// `scenario.yaml` (the variant as it ran), if the folder has one.
    pub scenario_yaml: Option<String>,
}

impl VariantResult {
    /// A number of the summary at a dotted path (`ride.bounce_acc_rms_m_per_s2`), if present and a number.
    pub fn number(&self, path: &str) -> Option<f64> {
        path.split('.')
            .try_fold(&self.summary, |v, k| v.get(k))
            .and_then(Value::as_f64)
    }

    /// A text of the summary at a dotted path (`run.cycle`).
    pub fn text(&self, path: &str) -> Option<&str> {
        path.split('.')
            .try_fold(&self.summary, |v, k| v.get(k))
            .and_then(Value::as_str)
    }
}

/// The variants of one scenario, in the scenario's order (its `comparison.json`; else by name), and its
/// sweep's table if it ran one.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioResults {
    /// The scenario's name (its folder's name).
    pub name: String,
    /// Its folder.
    pub dir: PathBuf,
    /// Its variants (none for a sweep written with `--formats none`).
    pub variants: Vec<VariantResult>,
    /// `sweep.csv`, when the scenario is a sweep.
    pub sweep: Option<SweepTable>,
    /// The order, the baseline and the pairs the scenario declared.
    pub comparison: Comparison,
    /// Variant folders left out: results of an earlier run that the last one did not write (a variant
    /// that failed or was dropped since, a sweep point no longer swept), by folder name.
    pub left_out: Vec<String>,
}

/// A sweep's `sweep.csv`: per run its variant, its point, the swept values and the metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The swept keys, dotted, in axis order.
    pub keys: Vec<String>,
    /// The metrics' summary paths.
    pub metrics: Vec<String>,
    /// The runs, in file order.
    pub rows: Vec<SweepRow>,
}

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The declared variant.
    pub variant: String,
    /// The point's name.
    pub point: String,
    /// The swept values as written (numbers or names such as an ISO 8608 class).
    pub values: Vec<String>,
    /// The metrics, `None` where the run gave none (an error, or a key its variant has not).
    pub metrics: Vec<Option<f64>>,
}

/// A folder's visible subfolders, sorted by name (hidden ones, such as staging folders, and `figures`
/// are skipped).
fn subfolders(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for entry in fs::read_dir(dir).map_err(Error::io(dir))? {
        let path = entry.map_err(Error::io(dir))?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        let visible = name.is_some_and(|n| !n.starts_with('.') && n != "figures");
        if visible && path.is_dir() {
            out.push(path);
        }
    }
    out.sort();
    Ok(out)
}

/// Every scenario of the output folder `dir` with its variants (folders holding a `summary.json`).
/// Refused: a folder that cannot be read or holds no result; a `summary.json` that is not a JSON object;
/// a result without `channels.csv` or with one that is not a table of numbers (each error names its
/// file).
pub fn read(dir: &Path) -> Result<Vec<ScenarioResults>> {
    let mut scenarios = Vec::new();
    for scenario_dir in subfolders(dir)? {
        let sweep_csv = scenario_dir.join("sweep.csv");
        let sweep = if sweep_csv.is_file() {
            Some(read_sweep(&sweep_csv)?)
        } else {
            None
        };
        // What the last run wrote: a sweep's runs are its sweep.csv's rows, another scenario's
        // variants are comparison.json's; a folder neither names is an earlier run's.
        let declared = comparison::read(&scenario_dir)?;
        let written: Option<HashSet<String>> = match (&sweep, &declared) {
            (Some(t), _) => Some(
                t.rows
                    .iter()
                    .flat_map(|r| [r.point.clone(), format!("{}--{}", r.variant, r.point)])
                    .collect(),
            ),
            (None, Some(c)) => Some(c.variants.iter().cloned().collect()),
            (None, None) => None,
        };
        let mut variants = Vec::new();
        let mut left_out = Vec::new();
        for variant_dir in subfolders(&scenario_dir)? {
            if variant_dir.join("summary.json").is_file() {
                let name = file_name(&variant_dir);
                match &written {
                    Some(w) if !w.contains(&name) => left_out.push(name),
                    _ => variants.push(read_variant_of(&variant_dir, ChannelSet::Report)?),
                }
            }
        }
        if !variants.is_empty() || sweep.is_some() {
            let names: Vec<String> = variants.iter().map(|v| v.name.clone()).collect();
            let comparison = match declared {
                // Only the variants that are here, in the declared order, then any others by name.
                Some(mut c) => {
                    let here: HashSet<&String> = names.iter().collect();
                    c.variants.retain(|v| here.contains(v));
                    let listed: HashSet<String> = c.variants.iter().cloned().collect();
                    let rest: Vec<String> = names
                        .iter()
                        .filter(|n| !listed.contains(*n))
                        .cloned()
                        .collect();
                    c.variants.extend(rest);
                    c
                }
                None => Comparison::by_name(names),
            };
            let order: std::collections::HashMap<&str, usize> = comparison
                .variants
                .iter()
                .enumerate()
                .map(|(i, n)| (n.as_str(), i))
                .collect();
            variants.sort_by_key(|v| order.get(v.name.as_str()).copied());
            scenarios.push(ScenarioResults {
                name: file_name(&scenario_dir),
                dir: scenario_dir,
                variants,
                sweep,
                comparison,
                left_out,
            });
        }
    }
    if scenarios.is_empty() {
        return Err(Error::Data {
            file: dir.display().to_string(),
            field: String::new(),
            message:
                "no results here: expected <scenario>/<variant>/summary.json as `ashev run` writes"
                    .into(),
        });
    }
    Ok(scenarios)
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// One variant folder: its summary and all its channels.
pub fn read_variant(dir: &Path) -> Result<VariantResult> {
    read_variant_of(dir, ChannelSet::All)
}

/// One variant folder: its summary and the channels of `set`.
fn read_variant_of(dir: &Path, set: ChannelSet) -> Result<VariantResult> {
    let path = dir.join("summary.json");
    let text = crate::input::read_text(&path, crate::input::FileKind::Summary)?;
    let summary: Value = serde_json::from_str(&text).map_err(|e| Error::Data {
        file: path.display().to_string(),
        field: format!("line {}, column {}", e.line(), e.column()),
        message: format!("not a summary written by ashev: {e}"),
    })?;
    if !summary.is_object() || summary.get("run").is_none() {
        return Err(Error::Data {
            file: path.display().to_string(),
            field: "run".into(),
            message: "not a summary written by ashev: no `run` section".into(),
        });
    }
    let csv_path = dir.join("channels.csv");
    if !csv_path.is_file() {
        return Err(Error::Data {
            file: csv_path.display().to_string(),
            field: String::new(),
            message: "the result has no channels.csv (a report needs the channels: run with \
                      `--formats csv`)"
                .into(),
        });
    }
    let channels = super::channels::read(&csv_path, set)?;
    let yaml_path = dir.join(crate::output::SCENARIO_FILE);
    let scenario_yaml = match yaml_path.exists() {
        true => Some(crate::input::read_text(
            &yaml_path,
            crate::input::FileKind::Scenario,
        )?),
        false => None,
    };
    Ok(VariantResult {
        scenario_yaml,
        name: file_name(dir),
        dir: dir.to_path_buf(),
        summary,
        channels,
    })
}

/// `sweep.csv`: `variant`, `point`, the swept keys (as many as the point name has `--`-joined parts),
/// the metrics (empty where the run gave none), `error`.
fn read_sweep(path: &Path) -> Result<SweepTable> {
    let t = CsvTable::read(path)?;
    let header: Vec<String> = t.header().map(str::to_owned).collect();
    let n = header.len();
    if n < 4 || header[0] != "variant" || header[1] != "point" || header[n - 1] != "error" {
        return Err(t.error(
            "header",
            "not a sweep.csv written by ashev (variant, point, keys, metrics, error)",
        ));
    }
    if t.len() == 0 {
        return Err(t.error("", "no rows"));
    }
    let n_keys = t.text(0, 1).split("--").count();
    if 2 + n_keys >= n {
        return Err(t.error("header", "no metric columns"));
    }
    let rows = (0..t.len())
        .map(|row| {
            let metric = |k: usize| match t.text(row, k) {
                "" => Ok(None),
                _ => t.number(row, k, &header[k]).map(Some),
            };
            Ok(SweepRow {
                variant: t.text(row, 0).to_owned(),
                point: t.text(row, 1).to_owned(),
                values: (2..2 + n_keys).map(|k| t.text(row, k).to_owned()).collect(),
                metrics: (2 + n_keys..n - 1).map(metric).collect::<Result<_>>()?,
            })
        })
        .collect::<Result<_>>()?;
    Ok(SweepTable {
        keys: header[2..2 + n_keys].to_vec(),
        metrics: header[2 + n_keys..n - 1].to_vec(),
        rows,
    })
}
