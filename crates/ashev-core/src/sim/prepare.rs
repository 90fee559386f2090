//! A variant built and ready to run: its cycle, road and ride model, its powertrain at the initial
//! state, and the step counts.

use super::build::BuiltRoad;
use crate::cycle::DriveCycle;
use crate::error::Result;
use crate::powertrain::Powertrain;
use crate::ride::{ActuatorAccounting, ExactStep, RideModel};
use crate::road::{Road, RoadSpec};
use crate::scenario::{Integrator, Scenario, SocBalanceSpec, Variant};
use std::path::Path;

/// The ride half of a prepared run.
pub(super) struct RidePart {
    pub(super) model: RideModel,
    /// The exact discretisation at the run's step (`simulation.integrator: exact` and a variant it
    /// covers), else `None`: RK4 throughout.
    pub(super) exact: Option<ExactStep>,
    road: Road,
    /// The road's spec and the length it was built for, m: what a build after an edit compares to take
    /// this road instead of building it again ([`Prepared::rebuilt`]).
    road_spec: RoadSpec,
    road_length_m: f64,
    wheelbase_m: f64,
    /// The actuators' energy accounting (supply and regeneration efficiency, force limit).
    pub(super) actuator: ActuatorAccounting,
    /// The control period in steps of a sampled law (`None`: the law acts continuously).
    pub(super) control_steps: Option<u64>,
}

impl RidePart {
    /// Road heights under the four tyres (corner order) when the front axle is at `x_m`.
    #[inline]
    pub(super) fn road_at(&self, x_m: f64) -> [f64; 4] {
        let [fl, fr] = self.road.heights_m(x_m);
        let [rl, rr] = self.road.heights_m(x_m - self.wheelbase_m);
        [fl, fr, rl, rr]
    }
}

/// A variant built and ready to run (any number of times; each run starts afresh).
pub struct Prepared {
    pub(super) scenario: String,
    pub(super) variant: String,
    pub(super) cycle: DriveCycle,
    pub(super) ride: Option<RidePart>,
    /// The powertrain at its initial state; each run steps a clone.
    pub(super) powertrain: Option<Powertrain>,
    pub(super) dt_s: f64,
    pub(super) steps: u64,
    pub(super) powertrain_every: u64,
    pub(super) decimation: u64,
    pub(super) road_desc: String,
    pub(super) cycle_desc: String,
    pub(super) suspension_desc: String,
    pub(super) powertrain_desc: String,
    /// The zero-ΔSOC iteration asked for (an HEV only; the loader checks that).
    pub(super) soc_balance: Option<SocBalanceSpec>,
    /// The step budget (`simulation.max_steps` or its default): the steps of all runs of one
    /// [`Prepared::run`], a balance's included.
    pub(super) max_steps: u64,
    /// How the ride is stepped.
    integrator: Integrator,
}

impl Prepared {
    /// Build a loaded variant (its cycle, road, ride model and powertrain, each once: `build.rs`);
    /// `base_dir` resolves relative data paths. What cannot be built is refused at the variant's field
    /// in its scenario file (line and column), as a refusal at load is.
    pub fn new(scenario: &str, v: &Variant, base_dir: &Path) -> Result<Self> {
        Self::build(scenario, v, base_dir, None)
    }

    /// `v`, a variant this was built from, built again after an edit (as [`Prepared::new`] builds it),
    /// taking this build's road (a clone) where the edit left the road's spec and the length it is
    /// driven as they were: a CSV road is not read again, an ISO 8608 road not synthesised again.
    pub fn rebuilt(&self, v: &Variant, base_dir: &Path) -> Result<Self> {
        let reuse = self.ride.as_ref().map(|r| BuiltRoad {
            spec: &r.road_spec,
            length_m: r.road_length_m,
            road: &r.road,
        });
        Self::build(&self.scenario, v, base_dir, reuse)
    }

    fn build(
        scenario: &str,
        v: &Variant,
        base_dir: &Path,
        reuse: Option<BuiltRoad<'_>>,
    ) -> Result<Self> {
        let spec = &v.spec;
        let built = super::build::build(v, base_dir, reuse).map_err(|r| v.origin.locate(r))?;
        let cycle = built.cycle;
        let dt = spec.simulation.dt_s;
        let steps = built.steps;
        let wheelbase = v.vehicle.wheelbase_m();
        // Checked by the build (`sim/build.rs`, `ride_model`).
        let control_steps = spec.suspension.control_steps(dt).unwrap_or(None);
        let ride = built
            .ride
            .zip(spec.road.as_ref())
            .map(|((model, road, length), road_spec)| RidePart {
                // A sampled law is stepped by RK4 under its held force (`ride/sampled.rs`).
                exact: match (spec.simulation.integrator, control_steps) {
                    (Integrator::Exact, None) => ExactStep::new(&model, dt),
                    _ => None,
                },
                control_steps,
                road,
                road_spec: road_spec.clone(),
                road_length_m: length,
                wheelbase_m: wheelbase,
                actuator: ActuatorAccounting::new(&model, &spec.suspension),
                model,
            });
        let powertrain = built.powertrain;
        let none = || "none".to_string();
        Ok(Self {
            scenario: scenario.to_string(),
            variant: v.name.clone(),
            cycle,
            ride,
            powertrain,
            dt_s: dt,
            steps,
            // Multi-rate only where there is a ride and a powertrain to couple.
            powertrain_every: if spec.road.is_some() && spec.powertrain.is_some() {
                spec.simulation.powertrain_every_n_steps.max(1) as u64
            } else {
                1
            },
            decimation: spec.simulation.output_decimation as u64,
            road_desc: spec.road.as_ref().map_or_else(none, |r| r.describe()),
            cycle_desc: spec.cycle.describe(),
            suspension_desc: if spec.road.is_some() {
                spec.suspension.describe()
            } else {
                none()
            },
            powertrain_desc: spec.powertrain.as_ref().map_or_else(none, |p| p.describe()),
            soc_balance: spec.simulation.soc_balance,
            max_steps: spec
                .simulation
                .max_steps
                .unwrap_or(crate::scenario::DEFAULT_MAX_STEPS),
            integrator: spec.simulation.integrator,
        })
    }

    /// Every variant of `s` built (load + build: what a scenario needs to run, nothing run), in order;
    /// the first variant's refusal otherwise.
    pub fn all(s: &Scenario) -> Result<Vec<Prepared>> {
        s.variants
            .iter()
            .map(|v| Prepared::new(&s.name, v, &s.base_dir))
            .collect()
    }

    /// Check `v` after a change in its `section` (a scenario edited in place,
    /// [`Scenario::edit_in_place`]): the parts the change reaches built and checked as [`Prepared::new`]
    /// checks them, the others not built (a road not touched is not read or made again).
    pub fn check_section(v: &Variant, base_dir: &Path, section: &str) -> Result<()> {
        super::build::check_section(v, base_dir, section).map_err(|r| v.origin.locate(r))
    }

    /// Run `model` instead of the variant's ride model, unchecked: its step limit is the caller's
    /// concern (a study of a model edited after the checks; a run that diverges stops as
    /// [`Error::Diverged`](crate::error::Error::Diverged)). Without a road it changes nothing.
    pub fn with_ride_model(mut self, model: RideModel) -> Self {
        if let Some(ride) = &mut self.ride {
            ride.exact = match (self.integrator, ride.control_steps) {
                (Integrator::Exact, None) => ExactStep::new(&model, self.dt_s),
                _ => None,
            };
            ride.model = model;
        }
        self
    }

    /// The ride model, if the run simulates the ride.
    pub fn model(&self) -> Option<&RideModel> {
        self.ride.as_ref().map(|r| &r.model)
    }

    /// Change the output decimation (every n-th step is streamed; n >= 1).
    pub fn set_decimation(&mut self, n: u64) {
        self.decimation = n.max(1);
    }

    /// Number of base steps a run takes (for progress reporting).
    pub fn steps(&self) -> u64 {
        self.steps
    }
}
