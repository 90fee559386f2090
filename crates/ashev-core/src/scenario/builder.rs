//! [`ScenarioBuilder`]: a runnable scenario from Rust values, without writing YAML, checked by the same
//! code as a loaded file (the builder writes the document the loader would read and loads it).

use super::load::{first_failure, load_document};
use super::source::Document;
use super::spec::{Scenario, ScenarioSpec, SimulationSpec, VehicleSelection, SCENARIO_VERSION};
use crate::cycle::CycleSpec;
use crate::error::{Error, Result};
use crate::powertrain::PowertrainSpec;
use crate::ride::SuspensionSpec;
use crate::road::RoadSpec;
use serde_yaml::{Mapping, Value};
use std::path::PathBuf;
use std::sync::Arc;

/// A scenario with one variant, made from Rust values:
///
/// ```
/// use ashev_core::cycle::CycleSpec;
/// use ashev_core::road::{BumpsSpec, RoadSpec};
/// use ashev_core::scenario::{ScenarioBuilder, VehicleSelection};
/// use ashev_core::record::NullSink;
/// use ashev_core::sim::Prepared;
///
/// let s = ScenarioBuilder::new("demo", VehicleSelection::new("small_car"))
///     .road(RoadSpec::Bumps(BumpsSpec::default()))
///     .cycle(CycleSpec::constant(40.0, 2.0))
///     .build()?;
/// let v = &s.variants[0];
/// let summary = Prepared::new(&s.name, v, &s.base_dir)?.run(&mut NullSink)?;
/// assert_eq!(summary.run.variant, "base");
/// # Ok::<(), ashev_core::Error>(())
/// ```
///
/// [`ScenarioBuilder::build`] runs every check of [`super::load`] (the ones that need the built model,
/// cycle or road are `sim::Prepared::new`'s); a bad value is an
/// [`Error::Scenario`] naming its field (the file is `<scenario NAME built in Rust>`, without a line).
#[derive(Debug, Clone)]
pub struct ScenarioBuilder {
    spec: ScenarioSpec,
    variant: Option<String>,
    base_dir: PathBuf,
}

impl ScenarioBuilder {
    /// A scenario `name` (letters, digits, `_`, `-`) for `vehicle`, with the loader's defaults: passive
    /// suspension, one ECE-15, no road and no powertrain (give at least one), 1 ms steps.
    pub fn new(name: impl Into<String>, vehicle: VehicleSelection) -> Self {
        Self {
            spec: ScenarioSpec {
                version: SCENARIO_VERSION,
                name: Some(name.into()),
                description: String::new(),
                vehicle,
                suspension: SuspensionSpec::default(),
                road: None,
                cycle: CycleSpec::default(),
                powertrain: None,
                simulation: SimulationSpec::default(),
            },
            variant: None,
            base_dir: PathBuf::from("."),
        }
    }

    /// Free text (the scenario's `description:`).
    pub fn description(mut self, text: impl Into<String>) -> Self {
        self.spec.description = text.into();
        self
    }

    /// The suspension (default passive).
    pub fn suspension(mut self, suspension: SuspensionSpec) -> Self {
        self.spec.suspension = suspension;
        self
    }

    /// The road profile (the ride is simulated only with one).
    pub fn road(mut self, road: RoadSpec) -> Self {
        self.spec.road = Some(road);
        self
    }

    /// The drive cycle (default one ECE-15).
    pub fn cycle(mut self, cycle: CycleSpec) -> Self {
        self.spec.cycle = cycle;
        self
    }

    /// The powertrain (the powertrain is simulated only with one).
    pub fn powertrain(mut self, powertrain: PowertrainSpec) -> Self {
        self.spec.powertrain = Some(powertrain);
        self
    }

    /// Time stepping and output.
    pub fn simulation(mut self, simulation: SimulationSpec) -> Self {
        self.spec.simulation = simulation;
        self
    }

    /// The variant's name (default `base`, as for a file without `variants:`).
    pub fn variant(mut self, name: impl Into<String>) -> Self {
        self.variant = Some(name.into());
        self
    }

    /// The folder that relative paths (a vehicle file, CSV roads and cycles) resolve against (default
    /// the current folder).
    pub fn base_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.base_dir = dir.into();
        self
    }

    /// The checked scenario with its one variant.
    pub fn build(self) -> Result<Scenario> {
        let name = self.spec.name.clone().unwrap_or_default();
        let path = PathBuf::from(format!("<scenario {name} built in Rust>"));
        let mut root = serde_yaml::to_value(&self.spec).map_err(|e| Error::Scenario {
            path: path.clone(),
            line: None,
            column: None,
            field: String::new(),
            message: format!("cannot be written as a scenario document: {e}"),
        })?;
        if let (Value::Mapping(m), Some(v)) = (&mut root, self.variant) {
            let mut named = Mapping::new();
            named.insert("name".into(), Value::String(v));
            m.insert(
                "variants".into(),
                Value::Sequence(vec![Value::Mapping(named)]),
            );
        }
        let kept = Document {
            path,
            positions: Default::default(),
            root,
        };
        first_failure(load_document(Arc::new(kept), self.base_dir)?)
    }
}
