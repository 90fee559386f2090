//! What a scenario file holds once read: the spec of one layered variant ([`ScenarioSpec`]: vehicle,
//! suspension, road, cycle, powertrain, simulation), a checked runnable [`Variant`], the [`Scenario`]
//! with all its variants and, for a sweep, its expanded points ([`Sweep`]; the expansion is `sweep.rs`).

use super::origin::Origin;
use crate::check;
use crate::cycle::CycleSpec;
use crate::error::Invalid;
use crate::powertrain::PowertrainSpec;
use crate::ride::SuspensionSpec;
use crate::road::RoadSpec;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};
use serde_yaml::Value;
use std::path::PathBuf;

/// The only scenario format version so far.
pub const SCENARIO_VERSION: u32 = 1;

fn default_dt() -> f64 {
    1e-3
}
fn default_decimation() -> u32 {
    10
}

/// Time stepping and output rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Suspension (ride) step, s (default 0.001). Must resolve the fastest (wheel-hop) mode.
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Simulated time, s (default: the drive cycle's duration, repeats included).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Write every n-th step, and the last, to the channel outputs (default 10: 100 Hz at 1 ms).
    #[serde(default = "default_decimation")]
    pub output_decimation: u32,
    /// With a ride and a powertrain: the powertrain steps every n ride steps (default 2, the largest n
    /// whose shipped summaries stay within 0.1 % of n = 1, docs/PERFORMANCE.md; n = 1 is the study's
    /// single-rate "fined" powertrain; n > 1 is multi-rate, the AS energy of the n steps handed over as
    /// mean power).
    #[serde(default = "default_pt_every")]
    pub powertrain_every_n_steps: u32,
    /// With a parallel HEV: run the zero-ΔSOC iteration (docs/MODEL.md §11) and report the balanced run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soc_balance: Option<SocBalanceSpec>,
    /// The step budget: most base steps (duration_s / dt_s) a run may take, in [1, 1e12] (default
    /// [`DEFAULT_MAX_STEPS`]); a longer run is refused before it starts. `--max-steps` overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
    /// The ride integrator: `rk4` (default) or `exact` (the exact discretisation in contact, RK4 where a
    /// tyre lifts off or a limit bites; `ride/exact.rs`).
    #[serde(default)]
    pub integrator: Integrator,
}

/// `simulation.integrator`: how the ride is stepped.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical RK4 on the full nonlinear model, every step.
    #[default]
    Rk4,
    /// `x' = Φ x + Γ r` (exact for the linear model in contact, the road held as a quadratic over the
    /// step), RK4 on the steps where a tyre lifts off, a force limit bites or the semi-active damper's
    /// clip is active, and throughout for an actuator with lag or copper loss.
    Exact,
}

/// The default step budget (`simulation.max_steps`): 2e8 steps, 55 h simulated at the default 1 ms step,
/// some 90 s of computing at the coupled run's ~0.45 µs a step (docs/PERFORMANCE.md).
pub const DEFAULT_MAX_STEPS: u64 = 200_000_000;
/// The largest step budget that may be asked for.
pub const MAX_MAX_STEPS: u64 = 1_000_000_000_000;

fn default_balance_tolerance() -> f64 {
    0.001
}
/// 16: the search took up to 10 runs at the default tolerance and 15 at 1e-6 from the shipped HEV
/// cases' worst starts (docs/MODEL.md §11).
fn default_balance_runs() -> u32 {
    16
}

/// `simulation.soc_balance`: search the initial SOC (bracketed, then narrowed: docs/MODEL.md §11) until
/// |SOC_end - SOC_start| <= `tolerance`, in at most `max_runs` runs (and within the step budget, every
/// run counted); more is an error, not a result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SocBalanceSpec {
    /// Largest |SOC_end - SOC_start| accepted, in (0, 0.1] (default 0.001, ADVISOR's).
    #[serde(default = "default_balance_tolerance")]
    pub tolerance: f64,
    /// Most runs, in [2, 50] (default 16).
    #[serde(default = "default_balance_runs")]
    pub max_runs: u32,
    /// Where SOC_end - SOC_start jumps across zero (a rule-based controller switching) and no start
    /// balances exactly: `error` (default) or `nearest` (the run on the side nearer zero is the result,
    /// its jump reported in the summary).
    #[serde(default, skip_serializing_if = "OnJump::is_error")]
    pub on_jump: OnJump,
}

/// `simulation.soc_balance.on_jump`: what a jump across zero ends in.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum OnJump {
    /// `NotBalanced`, naming both sides.
    #[default]
    Error,
    /// The side whose |SOC_end - SOC_start| is smaller.
    Nearest,
}

impl OnJump {
    fn is_error(&self) -> bool {
        *self == OnJump::Error
    }
}

impl Default for SocBalanceSpec {
    fn default() -> Self {
        Self {
            tolerance: default_balance_tolerance(),
            max_runs: default_balance_runs(),
            on_jump: OnJump::Error,
        }
    }
}

impl SocBalanceSpec {
    /// Range checks; `field` relative to the `soc_balance` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range_open_low("tolerance", self.tolerance, 0.0, 0.1, "")?;
        if !(2..=50).contains(&self.max_runs) {
            return Err(Invalid::new(
                "max_runs",
                format!("must be an integer in [2, 50], got {}", self.max_runs),
            ));
        }
        Ok(())
    }
}

/// The default coupling rate, chosen from measurements (docs/PERFORMANCE.md, "Default coupling rate"):
/// at n = 2 every shipped summary's fuel, emissions, AS energy, shortage and SOC stay within 0.1 % of
/// n = 1 (worst 0.058 %, a shortage energy); at n = 3, 4 and 5 a shortage energy moves 7.4 %, 0.28 %
/// and 0.45 %.
fn default_pt_every() -> u32 {
    2
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            dt_s: default_dt(),
            duration_s: None,
            output_decimation: default_decimation(),
            powertrain_every_n_steps: default_pt_every(),
            soc_balance: None,
            max_steps: None,
            integrator: Integrator::default(),
        }
    }
}

impl SimulationSpec {
    /// Range checks; `Invalid.field` is relative to the `simulation` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range_open_low("dt_s", self.dt_s, 0.0, 1.0, "s")?;
        if let Some(d) = self.duration_s {
            check::in_range_open_low("duration_s", d, 0.0, 1e7, "s")?;
        }
        if self.output_decimation == 0 {
            return Err(Invalid::new(
                "output_decimation",
                "must be an integer >= 1, got 0",
            ));
        }
        if let Some(b) = &self.soc_balance {
            b.validate().map_err(|e| e.within("soc_balance"))?;
        }
        if let Some(m) = self.max_steps {
            if !(1..=MAX_MAX_STEPS).contains(&m) {
                return Err(Invalid::new(
                    "max_steps",
                    format!("must be an integer in [1, {MAX_MAX_STEPS}], got {m}"),
                ));
            }
        }
        if !(1..=100_000).contains(&self.powertrain_every_n_steps) {
            return Err(Invalid::new(
                "powertrain_every_n_steps",
                format!(
                    "must be an integer in [1, 100000], got {}",
                    self.powertrain_every_n_steps
                ),
            ));
        }
        Ok(())
    }
}

/// The `vehicle:` mapping of a scenario: a base vehicle and overrides of its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleSelection {
    /// A built-in vehicle name (see `ashev list`) or a vehicle YAML file relative to the scenario.
    pub base: String,
    /// Overrides of the base's `ride` values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<std::collections::BTreeMap<String, f64>>")]
    pub ride: Option<Value>,
    /// Overrides of the base's `road_load` values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<std::collections::BTreeMap<String, f64>>")]
    pub road_load: Option<Value>,
    /// Overrides of the base's `mass` section (`mass: {mode: fixed}` keeps the ride section's masses
    /// whatever the powertrain; docs/MODEL.md §2.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<MassOverride>")]
    pub mass: Option<Value>,
}

/// The schema of a vehicle's `mass` override (the scenario keeps it as YAML, merged over the base's).
#[derive(schemars::JsonSchema)]
#[allow(dead_code)]
#[schemars(deny_unknown_fields)]
struct MassOverride {
    /// `built_up` (the test mass built from the parts) or `fixed` (the ride section's masses).
    mode: Option<crate::vehicle::MassMode>,
    /// Glider mass, kg.
    glider_kg: Option<f64>,
    /// Cargo mass, kg.
    cargo_kg: Option<f64>,
}

/// One variant's scenario after layering, as deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Format version; must be 1.
    pub version: u32,
    /// Name used for the output folder and tables (default: the file's stem).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The vehicle.
    pub vehicle: VehicleSelection,
    /// The suspension (default passive).
    #[serde(default)]
    pub suspension: SuspensionSpec,
    /// The road profile; without one the ride is not simulated (a powertrain-only run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road: Option<RoadSpec>,
    /// The drive cycle the vehicle follows.
    pub cycle: CycleSpec,
    /// The powertrain; without one only the ride is simulated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub powertrain: Option<PowertrainSpec>,
    /// Time stepping and output.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

/// One loaded variant: its name, its checked spec and its resolved vehicle (nothing built: the
/// cycle, road, ride model and powertrain are built by `sim::Prepared`).
#[derive(Debug, Clone)]
pub struct Variant {
    /// Variant name (`base` when the file declares no variants).
    pub name: String,
    /// The layered, checked scenario.
    pub spec: ScenarioSpec,
    /// The vehicle with the scenario's overrides applied.
    pub vehicle: Vehicle,
    /// Where it came from in its file, to locate a refusal found when it is built (`sim::Prepared`).
    pub(crate) origin: Origin,
}

/// A loaded scenario file.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The folder relative paths in it are resolved against.
    pub base_dir: PathBuf,
    /// Scenario name (`name:` or the file stem).
    pub name: String,
    /// Its variants, in file order (one named `base` if none are declared); with a `sweep:`, every
    /// declared variant at every point (see [`Scenario::sweep`]).
    pub variants: Vec<Variant>,
    /// The expanded `sweep:` section, if the file has one: which variant and point each entry of
    /// `variants` is.
    pub sweep: Option<Sweep>,
    /// The `compare:` section, checked: the baseline and the pairs by declared variant name.
    pub compare: super::compare::Compare,
}

impl VehicleSelection {
    /// The vehicle `base` (a built-in name or a file relative to the scenario) without overrides.
    pub fn new(base: impl Into<String>) -> Self {
        Self {
            base: base.into(),
            ride: None,
            road_load: None,
            mass: None,
        }
    }
}

/// One point of a sweep: its name and one value per axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Made from the values (see the module docs).
    pub name: String,
    /// One value per axis, in axis order.
    pub values: Vec<Value>,
}

/// Which declared variant ran at which point: one per entry of the scenario's expanded variants.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// The variant as the file declares it (`base` when it declares none).
    pub variant: String,
    /// Index into [`Sweep::points`].
    pub point: usize,
}

/// A scenario's sweep, expanded: the scenario's `variants` are the runs, in [`Sweep::runs`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The swept keys, dotted, in axis order.
    pub keys: Vec<String>,
    /// The points, in expansion order (grid: the last axis fastest).
    pub points: Vec<Point>,
    /// The summary paths `sweep.csv` reports.
    pub metrics: Vec<String>,
    /// For each run (variant) of the scenario, in order: its declared variant and its point. Point
    /// major: every variant at point 0, then at point 1, ...
    pub runs: Vec<SweepRun>,
}
