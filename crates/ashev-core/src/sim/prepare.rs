//! A variant built and ready to run: its cycle, road and ride model, its powertrain at the initial
//! state, and the step counts.

use crate::cycle::DriveCycle;
use crate::error::{Error, Result};
use crate::powertrain::Powertrain;
use crate::ride::{ActuatorAccounting, ExactStep, RideModel};
use crate::road::Road;
use crate::scenario::{Integrator, SocBalanceSpec, Variant};
use std::path::Path;

/// The ride half of a prepared run.
pub(super) struct RidePart {
    pub(super) model: RideModel,
    /// The exact discretisation at the run's step (`simulation.integrator: exact` and a variant it
    /// covers), else `None`: RK4 throughout.
    pub(super) exact: Option<ExactStep>,
    road: Road,
    wheelbase_m: f64,
    /// The actuators' energy accounting (supply and regeneration efficiency, force limit).
    pub(super) actuator: ActuatorAccounting,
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
}

impl Prepared {
    /// Build the road, cycle and powertrain of a loaded variant (its ride model was built when it was
    /// checked); `base_dir` resolves relative data paths.
    pub fn new(scenario: &str, v: &Variant, base_dir: &Path) -> Result<Self> {
        let spec = &v.spec;
        let cycle = DriveCycle::build(&spec.cycle, base_dir)?;
        let duration = spec
            .simulation
            .duration_s
            .unwrap_or_else(|| cycle.duration_s());
        if duration > cycle.duration_s() + 1e-9 {
            return Err(Error::Data {
                file: format!("scenario {scenario}, variant {}", v.name),
                field: "simulation.duration_s".into(),
                message: format!(
                    "must be in (0, {}] s, the drive cycle's duration (repeat the cycle for longer runs), got {duration}",
                    cycle.duration_s()
                ),
            });
        }
        let dt = spec.simulation.dt_s;
        let steps = (duration / dt).round().max(1.0) as u64;
        let wheelbase = v.vehicle.wheelbase_m();
        let ride = match (&spec.road, &v.ride_model) {
            (Some(road_spec), Some(model)) => {
                // The front wheels reach at most the cycle's distance (a constant cycle run longer goes on).
                let reach = cycle.distance_m(steps as f64 * dt) + wheelbase + 10.0;
                Some(RidePart {
                    model: model.clone(),
                    exact: match spec.simulation.integrator {
                        Integrator::Exact => ExactStep::new(model, dt),
                        Integrator::Rk4 => None,
                    },
                    road: Road::build(road_spec, reach, base_dir)?,
                    wheelbase_m: wheelbase,
                    actuator: ActuatorAccounting::new(model, &spec.suspension),
                })
            }
            (Some(_), None) => return Err(Error::argument(
                "variant.ride_model",
                "None",
                "the ride model built when the variant was checked (a variant with a road has one)",
            )),
            (None, _) => None,
        };
        let powertrain = match &spec.powertrain {
            Some(p) => Some(Powertrain::new(p, &v.vehicle, base_dir)?),
            None => None,
        };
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
        })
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
