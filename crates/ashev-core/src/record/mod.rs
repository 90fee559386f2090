//! What a run records: the channel rows streamed to a [`Sink`] (one table of `(name, accessor)` per
//! subsystem), the ride metrics with the ISO 2631-1 comfort weighting, the [`Summary`] of a run and
//! its [`headline`] metrics (the tables' rows).

mod channels;
pub mod headline;
pub mod iso2631;
pub mod metrics;

pub use channels::{
    channel_unit, write_channels, BaseFrame, Channel, RideFrame, BASE_CHANNELS, RIDE_CHANNELS,
};

use crate::error::Result;
use crate::powertrain::PowertrainSummary;
use metrics::{ActiveSuspensionMetrics, RideMetrics};
use serde::Serialize;

/// Column of the time (`time_s`) in every row: the first of [`BASE_CHANNELS`].
pub const TIME_COLUMN: usize = 0;

/// Receives the decimated channel rows as the run goes (so memory does not grow with the run).
pub trait Sink {
    /// Called once before the first row with the channel names (each ends in its unit, see [`channel_unit`]).
    fn begin(&mut self, channels: &[&str]) -> Result<()>;
    /// One row, in the order of the names given to [`Sink::begin`].
    fn row(&mut self, values: &[f64]) -> Result<()>;
    /// Called before [`Sink::begin`] with the channels grouped by subsystem: `(topic, column range)`.
    /// Column [`TIME_COLUMN`] (`time_s`) belongs to every group. Sinks that keep one table ignore it.
    fn groups(&mut self, _groups: &[(&str, std::ops::Range<usize>)]) -> Result<()> {
        Ok(())
    }
    /// Whether the sink keeps anything of the rows (a run whose summary is known already need not be
    /// repeated for a sink that keeps nothing).
    fn keeps_rows(&self) -> bool {
        true
    }
}

/// A sink that keeps nothing.
pub struct NullSink;

impl Sink for NullSink {
    fn begin(&mut self, _channels: &[&str]) -> Result<()> {
        Ok(())
    }
    fn row(&mut self, _values: &[f64]) -> Result<()> {
        Ok(())
    }
    fn keeps_rows(&self) -> bool {
        false
    }
}

/// A sink that keeps every row in memory, one vector per channel.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct MemorySink {
    /// Channel names, in column order.
    pub names: Vec<String>,
    /// One vector per channel, in `names` order.
    pub columns: Vec<Vec<f64>>,
    /// Subsystem groups as given to [`Sink::groups`].
    pub groups: Vec<(String, std::ops::Range<usize>)>,
}

impl MemorySink {
    /// The samples of channel `name`, if there is one.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
}

impl Sink for MemorySink {
    fn groups(&mut self, groups: &[(&str, std::ops::Range<usize>)]) -> Result<()> {
        self.groups = groups
            .iter()
            .map(|(t, r)| (t.to_string(), r.clone()))
            .collect();
        Ok(())
    }
    fn begin(&mut self, channels: &[&str]) -> Result<()> {
        self.names = channels.iter().map(|c| c.to_string()).collect();
        self.columns = vec![Vec::new(); channels.len()];
        Ok(())
    }
    fn row(&mut self, values: &[f64]) -> Result<()> {
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push(*v);
        }
        Ok(())
    }
}

/// Facts about the run itself, reported beside the metrics.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RunInfo {
    /// Scenario name.
    pub scenario: String,
    /// Variant name.
    pub variant: String,
    /// Road description (`none` for a powertrain-only run).
    pub road: String,
    /// Drive-cycle description.
    pub cycle: String,
    /// Suspension description (`none` for a powertrain-only run).
    pub suspension: String,
    /// Powertrain description (`none` for a ride-only run).
    pub powertrain: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Ride step (the run's base step), s.
    pub dt_s: f64,
    /// Powertrain step, s.
    pub powertrain_dt_s: f64,
    /// Number of base steps.
    pub steps: u64,
    /// Distance driven, m.
    pub distance_m: f64,
}

/// Everything `summary.json` holds. Key names are public interface; a part that was not simulated is
/// left out.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Summary {
    /// What was run.
    pub run: RunInfo,
    /// Ride metrics.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ride: Option<RideMetrics>,
    /// Active-suspension power and energy.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub active_suspension: Option<ActiveSuspensionMetrics>,
    /// Powertrain results.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub powertrain: Option<PowertrainSummary>,
}

impl Summary {
    /// The ride metrics (panics on a powertrain-only run: for tests and callers that know).
    pub fn ride(&self) -> &RideMetrics {
        self.ride.as_ref().expect("this run simulated no ride")
    }
    /// The active-suspension metrics (panics on a powertrain-only run).
    pub fn active(&self) -> &ActiveSuspensionMetrics {
        self.active_suspension
            .as_ref()
            .expect("this run simulated no ride")
    }
    /// The powertrain results (panics on a ride-only run).
    pub fn pt(&self) -> &PowertrainSummary {
        self.powertrain
            .as_ref()
            .expect("this run simulated no powertrain")
    }
}

/// Every dotted path to a value `summary.json` can hold (`ride.bounce_acc_rms_m_per_s2`,
/// `powertrain.audit.fuel_energy_j`, ...), sorted: the leaves of [`Summary`]'s JSON Schema, so the list
/// has one source with the types serde writes. A sweep's `metrics` must name one of them.
pub fn summary_paths() -> Vec<String> {
    let schema = serde_json::to_value(schemars::schema_for!(Summary)).unwrap_or_default();
    let mut out = Vec::new();
    leaves(&schema, &schema, String::new(), &mut out);
    out.sort();
    out
}

/// The leaf paths under `node` of `root` (a JSON Schema with `$defs`), prefixed by `path`.
fn leaves(root: &serde_json::Value, node: &serde_json::Value, path: String, out: &mut Vec<String>) {
    if let Some(r) = node.get("$ref").and_then(|r| r.as_str()) {
        let target = r
            .strip_prefix("#/$defs/")
            .and_then(|name| root.get("$defs")?.get(name));
        if let Some(t) = target {
            leaves(root, t, path, out);
        }
        return;
    }
    if let Some(props) = node.get("properties").and_then(|p| p.as_object()) {
        for (k, v) in props {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            leaves(root, v, p, out);
        }
        return;
    }
    let alternatives = ["anyOf", "oneOf"]
        .iter()
        .find_map(|k| node.get(*k).and_then(|a| a.as_array()));
    if let Some(alts) = alternatives {
        let before = out.len();
        for a in alts
            .iter()
            .filter(|a| a.get("type").and_then(|t| t.as_str()) != Some("null"))
        {
            leaves(root, a, path.clone(), out);
        }
        if out.len() > before {
            return;
        }
    }
    if !path.is_empty() {
        out.push(path);
    }
}

#[cfg(test)]
mod tests;
