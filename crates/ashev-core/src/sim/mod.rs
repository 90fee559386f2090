//! The simulation loop: one variant's ride model driven along its drive cycle over its road, stepped by
//! RK4, and its powertrain stepped every n ride steps with the active suspension's supply energy of those
//! steps as its load (DESIGN §7). Every step is recorded into the metrics and every n-th step streamed to
//! a [`Sink`]. Either part may be absent: a ride-only or a powertrain-only run.

use crate::cycle::{Cursor, DriveCycle};
use crate::error::{Error, Result};
use crate::powertrain::{AsLoad, Powertrain, PowertrainStep, PowertrainSummary};
use crate::record::iso2631::WkFilter;
use crate::record::metrics::{mean_over, ActiveSuspensionMetrics, RideMetrics, Stat};
use crate::ride::{CornerOutputs, RideModel, State, I_ACT_NET_J, I_ACT_POS_J, I_DAMPER_J, N_MECH};
use crate::road::Road;
use crate::scenario::Variant;
use serde::Serialize;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// Channels every run streams first: time and the cycle's speed and distance.
pub const BASE_CHANNELS: &[&str] = &["time_s", "speed_m_per_s", "distance_m"];

/// Names (with units) of the ride channels, in row order after [`BASE_CHANNELS`].
pub const RIDE_CHANNELS: &[&str] = &[
    "road_fl_m",
    "road_fr_m",
    "road_rl_m",
    "road_rr_m",
    "body_bounce_m",
    "body_pitch_rad",
    "body_roll_rad",
    "bounce_acc_m_per_s2",
    "pitch_acc_rad_per_s2",
    "roll_acc_rad_per_s2",
    "bounce_acc_wk_m_per_s2",
    "travel_fl_m",
    "travel_fr_m",
    "travel_rl_m",
    "travel_rr_m",
    "tyre_force_fl_n",
    "tyre_force_fr_n",
    "tyre_force_rl_n",
    "tyre_force_rr_n",
    "actuator_force_fl_n",
    "actuator_force_fr_n",
    "actuator_force_rl_n",
    "actuator_force_rr_n",
    "actuator_power_fl_w",
    "actuator_power_fr_w",
    "actuator_power_rl_w",
    "actuator_power_rr_w",
    "as_supply_power_w",
];

/// Receives the decimated channel rows as the run goes (so memory does not grow with the run).
pub trait Sink {
    /// Called once before the first row with the channel names (each ends in its unit, see [`channel_unit`]).
    fn begin(&mut self, channels: &[&str]) -> Result<()>;
    /// One row, in the order of the names given to [`Sink::begin`].
    fn row(&mut self, values: &[f64]) -> Result<()>;
    /// Called before [`Sink::begin`] with the channels grouped by subsystem: `(topic, column range)`.
    /// Column 0 (`time_s`) belongs to every group. Sinks that keep one table ignore it.
    fn groups(&mut self, _groups: &[(&str, std::ops::Range<usize>)]) -> Result<()> {
        Ok(())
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

/// Unit suffixes of channel names and how they are written for people, longest first.
const UNITS: &[(&str, &str)] = &[
    ("_rad_per_s2", "rad/s^2"),
    ("_m_per_s2", "m/s^2"),
    ("_rad_per_s", "rad/s"),
    ("_m_per_s", "m/s"),
    ("_g_per_s", "g/s"),
    ("_n_m", "N m"),
    ("_rad", "rad"),
    ("_kw", "kW"),
    ("_km", "km"),
    ("_j", "J"),
    ("_w", "W"),
    ("_n", "N"),
    ("_m", "m"),
    ("_s", "s"),
    ("_a", "A"),
    ("_v", "V"),
    ("_c", "degC"),
];

/// The unit of a channel, read from its name's suffix (`bounce_acc_m_per_s2` → `m/s^2`); `1` for
/// dimensionless channels such as `soc` or `gear`.
pub fn channel_unit(name: &str) -> &'static str {
    UNITS
        .iter()
        .find(|(suffix, _)| name.ends_with(suffix))
        .map_or("1", |(_, u)| *u)
}

/// Facts about the run itself, reported beside the metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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

/// The ride half of a prepared run.
struct RidePart {
    model: RideModel,
    road: Road,
    wheelbase_m: f64,
    eta_act: f64,
}

impl RidePart {
    /// Road heights under the four tyres when the front axle is at `x_m`.
    #[inline]
    fn road_at(&self, x_m: f64) -> [f64; 4] {
        let [fl, fr] = self.road.heights_m(x_m);
        let [rl, rr] = self.road.heights_m(x_m - self.wheelbase_m);
        [fl, fr, rl, rr]
    }
}

/// The ride's running state and statistics during a run.
struct RideRun {
    x: State,
    k: State,
    wk: WkFilter,
    bounce: Stat,
    pitch: Stat,
    roll: Stat,
    wk_stat: Stat,
    travel: Stat,
    lift_s: f64,
    tyre_min: f64,
    peak_supply: f64,
    /// Supply energy at the last powertrain hand-over, J.
    supply_handed_j: f64,
    zr: [f64; 4],
    corners: [CornerOutputs; 4],
    a_w: f64,
    supply_w: f64,
    /// The cycle segment of the last distance query.
    cursor: Cursor,
}

impl RideRun {
    fn new(part: &RidePart, dt_s: f64) -> Result<Self> {
        let x = State::zeros();
        let zr = part.road_at(0.0);
        let k = part.model.derivative(&x, &zr);
        Ok(Self {
            x,
            k,
            wk: WkFilter::new(dt_s).map_err(|inv| Error::Diverged {
                t_s: 0.0,
                channel: inv.to_string(),
            })?,
            bounce: Stat::default(),
            pitch: Stat::default(),
            roll: Stat::default(),
            wk_stat: Stat::default(),
            travel: Stat::default(),
            lift_s: 0.0,
            tyre_min: f64::INFINITY,
            peak_supply: 0.0,
            supply_handed_j: 0.0,
            zr,
            corners: part.model.corner_outputs(&x, &zr),
            a_w: 0.0,
            supply_w: 0.0,
            cursor: Cursor::default(),
        })
    }

    /// Supply energy drawn so far, J.
    fn supply_j(&self, part: &RidePart) -> f64 {
        self.x[I_ACT_POS_J] / part.eta_act
    }

    /// Advance one step to `t` (the end of the step) and record it.
    #[inline]
    fn advance(&mut self, part: &RidePart, cycle: &DriveCycle, t: f64, h: f64) -> Result<()> {
        let road_mid = part.road_at(cycle.distance_m_from((t - h) + 0.5 * h, &mut self.cursor));
        self.zr = part.road_at(cycle.distance_m_from(t, &mut self.cursor));
        part.model.rk4_step(
            &mut self.x,
            &mut self.k,
            &mut self.corners,
            h,
            &road_mid,
            &self.zr,
        );
        // A non-finite entry makes the sum non-finite (inf - inf is NaN): one test per step, the search
        // for the entry only when it fails.
        let sum: f64 = (0..N_MECH).map(|i| self.x[i] + self.k[i]).sum();
        if !sum.is_finite() {
            let i = (0..N_MECH)
                .find(|&i| !self.x[i].is_finite() || !self.k[i].is_finite())
                .unwrap_or(0);
            return Err(Error::Diverged {
                t_s: t,
                channel: format!("ride state {i}"),
            });
        }
        self.a_w = self.wk.step(self.k[7]);
        // The derivative's positive-work entry is Σ max(P_i, 0) at the end of the step.
        self.supply_w = self.k[I_ACT_POS_J] / part.eta_act;
        self.bounce.push(self.k[7]);
        self.pitch.push(self.k[8]);
        self.roll.push(self.k[9]);
        self.wk_stat.push(self.a_w);
        for c in &self.corners {
            self.travel.push(c.travel_m);
            if c.tyre_force_n < self.tyre_min {
                self.tyre_min = c.tyre_force_n;
            }
        }
        if self.corners.iter().any(|c| c.tyre_force_n <= 0.0) {
            self.lift_s += h;
        }
        self.peak_supply = self.peak_supply.max(self.supply_w);
        Ok(())
    }

    fn write_row(&self, row: &mut [f64]) {
        row[0..4].copy_from_slice(&self.zr);
        row[4] = self.x[0];
        row[5] = self.x[1];
        row[6] = self.x[2];
        row[7] = self.k[7];
        row[8] = self.k[8];
        row[9] = self.k[9];
        row[10] = self.a_w;
        for (i, c) in self.corners.iter().enumerate() {
            row[11 + i] = c.travel_m;
            row[15 + i] = c.tyre_force_n;
            row[19 + i] = c.actuator_force_n;
            row[23 + i] = c.actuator_power_w;
        }
        row[27] = self.supply_w;
    }

    fn metrics(&self, part: &RidePart, duration: f64) -> (RideMetrics, ActiveSuspensionMetrics) {
        let x = &self.x;
        (
            RideMetrics {
                bounce_acc_rms_m_per_s2: self.bounce.rms(),
                bounce_acc_peak_m_per_s2: self.bounce.peak(),
                pitch_acc_rms_rad_per_s2: self.pitch.rms(),
                pitch_acc_peak_rad_per_s2: self.pitch.peak(),
                roll_acc_rms_rad_per_s2: self.roll.rms(),
                roll_acc_peak_rad_per_s2: self.roll.peak(),
                iso2631_wk_rms_m_per_s2: self.wk_stat.rms(),
                tyre_contact_loss_s: self.lift_s,
                tyre_force_min_n: if self.tyre_min.is_finite() {
                    self.tyre_min
                } else {
                    0.0
                },
                suspension_travel_max_m: self.travel.peak(),
                suspension_travel_rms_m: self.travel.rms(),
                damper_energy_j: x[I_DAMPER_J],
            },
            ActiveSuspensionMetrics {
                energy_j: self.supply_j(part),
                mean_power_w: mean_over(x[I_ACT_NET_J], duration),
                mean_positive_power_w: mean_over(x[I_ACT_POS_J], duration),
                peak_power_w: self.peak_supply,
            },
        )
    }
}

/// A variant built and ready to run (any number of times; each run starts afresh).
pub struct Prepared {
    scenario: String,
    variant: String,
    cycle: DriveCycle,
    ride: Option<RidePart>,
    /// The powertrain at its initial state; each run steps a clone.
    powertrain: Option<Powertrain>,
    dt_s: f64,
    steps: u64,
    powertrain_every: u64,
    decimation: u64,
    road_desc: String,
    cycle_desc: String,
    suspension_desc: String,
    powertrain_desc: String,
}

impl Prepared {
    /// Build the models, road and cycle of a loaded variant; `base_dir` resolves relative data paths.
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
        let ride = match &spec.road {
            Some(road_spec) => {
                // The front wheels reach at most the cycle's distance (a constant cycle run longer goes on).
                let reach = cycle.distance_m(steps as f64 * dt) + wheelbase + 10.0;
                Some(RidePart {
                    model: RideModel::with_gravity(
                        &v.vehicle.ride,
                        &spec.suspension,
                        v.vehicle.road_load.gravity_m_per_s2,
                    ),
                    road: Road::build(road_spec, reach, base_dir)?,
                    wheelbase_m: wheelbase,
                    eta_act: spec.suspension.actuator_efficiency,
                })
            }
            None => None,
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
            powertrain_every: if spec.road.is_some() {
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

    /// Run from static equilibrium at rest; stream rows to `sink`; return the summary.
    pub fn run(&self, sink: &mut dyn Sink) -> Result<Summary> {
        self.run_observed(sink, None)
    }

    /// As [`Prepared::run`], counting finished steps into `progress` (every 4096 steps and at the end)
    /// so another thread can show how far the run is.
    pub fn run_observed(
        &self,
        sink: &mut dyn Sink,
        progress: Option<&AtomicU64>,
    ) -> Result<Summary> {
        let h = self.dt_s;
        let cycle = &self.cycle;
        let mut pt = self.powertrain.clone();
        let mut ride = match &self.ride {
            Some(part) => Some((part, RideRun::new(part, h)?)),
            None => None,
        };
        // Channel layout: base, ride, powertrain.
        let mut names: Vec<&str> = BASE_CHANNELS.to_vec();
        let mut groups: Vec<(&str, std::ops::Range<usize>)> =
            vec![("/vehicle", 1..BASE_CHANNELS.len())];
        if ride.is_some() {
            groups.push(("/ride", names.len()..names.len() + RIDE_CHANNELS.len()));
            names.extend_from_slice(RIDE_CHANNELS);
        }
        let pt_start = names.len();
        if let Some(p) = &pt {
            let pn = p.channel_names();
            groups.push(("/powertrain", pt_start..pt_start + pn.len()));
            names.extend(pn);
        }
        sink.groups(&groups)?;
        sink.begin(&names)?;
        let mut row = vec![0.0; names.len()];
        let mut pt_values: Vec<f64> = Vec::with_capacity(names.len() - pt_start);
        let mut last_step = PowertrainStep::default();
        let mut pt_t0 = 0.0;
        let mut pt_cursor = Cursor::default();
        let mut row_cursor = Cursor::default();
        // Countdowns instead of `n % k` (a 64-bit division per test and step).
        let (mut to_pt, mut to_row) = (self.powertrain_every, 0u64);
        for n in 0..=self.steps {
            if n & 4095 == 0 {
                if let Some(p) = progress {
                    p.store(n, Ordering::Relaxed);
                }
            }
            let t = n as f64 * h;
            if n > 0 {
                if let Some((part, run)) = ride.as_mut() {
                    run.advance(part, cycle, t, h)?;
                }
                if let Some(p) = pt.as_mut() {
                    to_pt -= 1;
                    if to_pt == 0 || n == self.steps {
                        // Hand over the AS supply energy of exactly these ride steps: nothing lost or invented.
                        let supply_j = match ride.as_mut() {
                            Some((part, run)) => {
                                let now = run.supply_j(part);
                                let e = now - run.supply_handed_j;
                                run.supply_handed_j = now;
                                e
                            }
                            None => 0.0,
                        };
                        last_step = p.step(
                            t - pt_t0,
                            cycle.speed_m_per_s_from(pt_t0, &mut pt_cursor),
                            cycle.speed_m_per_s_from(t, &mut pt_cursor),
                            AsLoad {
                                supply_energy_j: supply_j,
                            },
                        )?;
                        pt_t0 = t;
                        to_pt = self.powertrain_every;
                    }
                }
            }
            // Every `decimation`-th step, and the last step whatever the decimation.
            if to_row == 0 || n == self.steps {
                to_row = self.decimation;
                row[0] = t;
                row[1] = cycle.speed_m_per_s_from(t, &mut row_cursor);
                row[2] = cycle.distance_m_from(t, &mut row_cursor);
                if let Some((_, run)) = &ride {
                    run.write_row(&mut row[BASE_CHANNELS.len()..pt_start]);
                }
                if let Some(p) = &pt {
                    // The channels of the last powertrain step, formed only for the rows written.
                    pt_values.clear();
                    p.channel_values(&last_step, &mut pt_values);
                    row[pt_start..].copy_from_slice(&pt_values);
                }
                sink.row(&row)?;
            }
            to_row -= 1;
        }
        if let Some(p) = progress {
            p.store(self.steps, Ordering::Relaxed);
        }
        let duration = self.steps as f64 * h;
        let (ride_m, as_m) = match &ride {
            Some((part, run)) => {
                let (r, a) = run.metrics(part, duration);
                (Some(r), Some(a))
            }
            None => (None, None),
        };
        Ok(Summary {
            run: RunInfo {
                scenario: self.scenario.clone(),
                variant: self.variant.clone(),
                road: self.road_desc.clone(),
                cycle: self.cycle_desc.clone(),
                suspension: self.suspension_desc.clone(),
                powertrain: self.powertrain_desc.clone(),
                duration_s: duration,
                dt_s: h,
                powertrain_dt_s: h * self.powertrain_every as f64,
                steps: self.steps,
                distance_m: cycle.distance_m(duration),
            },
            ride: ride_m,
            active_suspension: as_m,
            powertrain: pt.map(|p| p.summary()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_channel_has_a_unit_from_its_name() {
        assert_eq!(channel_unit("bounce_acc_m_per_s2"), "m/s^2");
        assert_eq!(channel_unit("pitch_acc_rad_per_s2"), "rad/s^2");
        assert_eq!(channel_unit("speed_m_per_s"), "m/s");
        assert_eq!(channel_unit("tyre_force_fl_n"), "N");
        assert_eq!(channel_unit("soc"), "1");
        for c in BASE_CHANNELS.iter().chain(RIDE_CHANNELS) {
            assert_ne!(channel_unit(c), "1", "{c} has no unit suffix");
        }
    }
}
