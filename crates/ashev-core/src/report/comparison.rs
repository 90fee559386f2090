//! `OUT/<scenario>/comparison.json`: the scenario's variant order and its `compare:` section (baseline
//! and pairs), written by `ashev run` beside the variants so the report keeps the scenario's order and
//! measures each variant against the reference the scenario declares. Without the file (a folder
//! written by hand or by an older ashev) the variants are in name order and the first is the baseline.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::output::write_file_atomic;
use crate::scenario::Compare;

/// The file's name in a scenario's folder.
pub const FILE: &str = "comparison.json";

/// What the file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    /// The variants in the scenario's order.
    pub variants: Vec<String>,
    /// The baseline variant.
    pub baseline: String,
    /// `[variant, reference]` pairs.
    pub pairs: Vec<(String, String)>,
}

impl Comparison {
    /// The comparison of `variants` (in the scenario's order) under `compare`.
    pub fn new(variants: Vec<String>, compare: &Compare) -> Self {
        Self {
            variants,
            baseline: compare.baseline.clone(),
            pairs: compare.pairs.clone(),
        }
    }

    /// Name order, the first the baseline, no pairs.
    pub fn by_name(mut variants: Vec<String>) -> Self {
        variants.sort();
        Self {
            baseline: variants.first().cloned().unwrap_or_default(),
            variants,
            pairs: Vec::new(),
        }
    }

    /// As the scenario's [`Compare`].
    pub fn compare(&self) -> Compare {
        Compare {
            baseline: self.baseline.clone(),
            pairs: self.pairs.clone(),
        }
    }
}

/// Write `c` into the scenario folder `dir`.
pub fn write(dir: &Path, c: &Comparison) -> Result<PathBuf> {
    let path = dir.join(FILE);
    let mut text = serde_json::to_string_pretty(c).map_err(|e| Error::Data {
        file: path.display().to_string(),
        field: String::new(),
        message: e.to_string(),
    })?;
    text.push('\n');
    write_file_atomic(&path, &text)?;
    Ok(path)
}

/// The file of the scenario folder `dir`, if it has one.
pub fn read(dir: &Path) -> Result<Option<Comparison>> {
    let path = dir.join(FILE);
    if !path.is_file() {
        return Ok(None);
    }
    let text = crate::input::read_text(&path, crate::input::FileKind::Summary)?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| Error::Data {
            file: path.display().to_string(),
            field: format!("line {}, column {}", e.line(), e.column()),
            message: format!("not a comparison written by ashev: {e}"),
        })
}
