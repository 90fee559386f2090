//! The run loop of a [`Prepared`] variant: each base step advances the ride by one step (RK4, or the
//! exact discretisation with `simulation.integrator: exact`), accounts its actuators
//! ([`ActuatorAccounting`](crate::ride::ActuatorAccounting): supply and regenerated power, time
//! limited) and hands it to the recorder, steps the powertrain every n ride steps with the actuators'
//! energies of those steps (from the same accounting, not from the recorder), and streams every
//! `decimation`-th row to the sink.
//!
//! The coupling is one way (the ride hands the powertrain its energies and takes nothing back), so a
//! run of the same variant from another initial SOC has the same ride: the zero-ΔSOC iteration records
//! the energies handed over in its first run ([`RideTape`]) and replays them in the next, which then
//! step the powertrain only, to the same numbers.

use super::finite;
use super::observe::Observer;
use super::prepare::{Prepared, RidePart};
use super::sampler::{sample, Sampler};
use crate::cycle::{Cursor, DriveCycle};
use crate::error::{Error, Result};
use crate::powertrain::{AsLoad, Powertrain, PowertrainStep};
use crate::record::metrics::{ActiveSuspensionMetrics, RideMetrics, RideRecorder};
use crate::record::{
    write_channels, BaseFrame, NullSink, RideFrame, RunInfo, Sink, Summary, BASE_CHANNELS,
    RIDE_CHANNELS,
};
use crate::ride::{Carry, ExternalLaw, State, N_MECH};
use std::sync::atomic::AtomicU64;

/// The ride's running state during a run: the frame of the last step (with its actuators accounted)
/// and its recorder.
struct RideRun<'a> {
    frame: RideFrame,
    recorder: RideRecorder,
    /// Supply energy at the last powertrain hand-over, J.
    supply_handed_j: f64,
    /// Regenerated energy at the last powertrain hand-over, J.
    regen_handed_j: f64,
    /// Copper loss at the last powertrain hand-over, J.
    copper_handed_j: f64,
    /// The cycle segment of the last distance query.
    cursor: Cursor,
    /// What the last exact ride step left for the next (`simulation.integrator: exact`).
    carry: Carry,
    /// The sampled law's clock (`None`: the law acts continuously).
    sampler: Option<Sampler<'a>>,
}

impl<'a> RideRun<'a> {
    /// At rest in static equilibrium at the start of the road; `external` in place of the model's law
    /// (sampled every step unless the variant gives a control period).
    fn new(part: &RidePart, dt_s: f64, external: Option<&'a mut dyn ExternalLaw>) -> Result<Self> {
        let state = State::zeros();
        let road_m = part.road_at(0.0);
        let (derivative, corners) = part.model.derivative_and_corners(&state, &road_m);
        Ok(Self {
            frame: RideFrame {
                road_m,
                state,
                derivative,
                corners,
                ..RideFrame::default()
            },
            // The scenario loader refuses a step the comfort filter cannot take; a variant built
            // around it is API misuse, not a divergence.
            recorder: RideRecorder::new(dt_s, part.model.static_tyre_force_n())
                .map_err(|inv| Error::argument("dt_s", dt_s, inv.to_string()))?,
            supply_handed_j: 0.0,
            regen_handed_j: 0.0,
            copper_handed_j: 0.0,
            cursor: Cursor::default(),
            carry: Carry::default(),
            sampler: match (part.control_steps, external) {
                (None, None) => None,
                (every, external) => Some(Sampler {
                    every: every.unwrap_or(1),
                    left: 0,
                    held: [0.0; 4],
                    external,
                }),
            },
        })
    }

    /// Advance one step to `t` (the end of the step) and record it.
    #[inline]
    fn advance(&mut self, part: &RidePart, cycle: &DriveCycle, t: f64, h: f64) -> Result<()> {
        let road_mid = part.road_at(cycle.distance_m_from((t - h) + 0.5 * h, &mut self.cursor));
        let f = &mut self.frame;
        let road_start = f.road_m;
        f.road_m = part.road_at(cycle.distance_m_from(t, &mut self.cursor));
        match (&part.exact, &mut self.sampler) {
            (_, Some(s)) => {
                let fresh = s.left == 0;
                if fresh {
                    s.held = sample(part, s, &f.state, &road_start, t - h)?;
                    s.left = s.every;
                }
                s.left -= 1;
                part.model.rk4_step_held(
                    &s.held,
                    fresh,
                    &mut f.state,
                    &mut f.derivative,
                    &mut f.corners,
                    h,
                    &road_start,
                    &road_mid,
                    &f.road_m,
                );
            }
            (Some(exact), None) => {
                part.model.exact_step(
                    exact,
                    &mut self.carry,
                    &mut f.state,
                    &mut f.derivative,
                    &mut f.corners,
                    &road_start,
                    &road_mid,
                    &f.road_m,
                );
            }
            (None, None) => part.model.rk4_step(
                &mut f.state,
                &mut f.derivative,
                &mut f.corners,
                h,
                &road_mid,
                &f.road_m,
            ),
        }
        // One test per step (finite::sum_is_finite), the search for the entry only when it fails.
        let (x, k) = (&f.state, &f.derivative);
        if !(finite::sum_is_finite(&x.as_slice()[..N_MECH])
            && finite::sum_is_finite(&k.as_slice()[..N_MECH]))
        {
            let i = (0..N_MECH)
                .find(|&i| !x[i].is_finite() || !k[i].is_finite())
                .unwrap_or(0);
            let name = crate::ride::state_name(i);
            return Err(Error::Diverged {
                t_s: t,
                channel: if x[i].is_finite() {
                    format!("the rate of {name}")
                } else {
                    name
                },
            });
        }
        f.actuator = part
            .actuator
            .step(&f.actuator, &f.derivative, &f.corners, h);
        self.recorder.record(f, h);
        Ok(())
    }

    /// The supply energy drawn, the energy regenerated and the copper loss since the last hand-over,
    /// J, as `part`'s accounting gives them (nothing lost or invented between two: each is the
    /// difference of its running integral).
    fn hand_over(&mut self, part: &RidePart) -> AsLoad {
        let energy = part.actuator.energy(&self.frame.state);
        let now = energy.supply_energy_j;
        let regen = energy.regenerated_energy_j;
        let copper = energy.copper_loss_j;
        let load = AsLoad {
            supply_energy_j: now - self.supply_handed_j,
            regenerated_energy_j: regen - self.regen_handed_j,
            copper_loss_j: copper - self.copper_handed_j,
        };
        self.supply_handed_j = now;
        self.regen_handed_j = regen;
        self.copper_handed_j = copper;
        load
    }
}

/// The ride of one run as the powertrain saw it: the energies handed over at each powertrain step, in
/// order, and the ride's metrics; recorded by a live run, replayed by a run of the same variant from
/// another initial SOC (see the module docs).
pub(super) struct RideTape {
    loads: Vec<AsLoad>,
    metrics: (RideMetrics, ActiveSuspensionMetrics),
}

/// Most hand-overs a tape holds (24 bytes each, 48 MB): a longer run is not taped but run again.
const MAX_TAPE_LOADS: u64 = 2_000_000;

/// Where a run's ride comes from. One per run, on the stack: the live ride stays inline (no box to
/// follow at every step), however much larger than the tape's cursor it is.
#[allow(clippy::large_enum_variant)]
enum RideSource<'a> {
    /// Simulated as the run goes.
    Live(&'a RidePart, RideRun<'a>),
    /// Replayed from a tape: `next` is the next hand-over's index.
    Taped { tape: &'a RideTape, next: usize },
}

impl RideSource<'_> {
    /// The energies of the ride steps since the last hand-over.
    fn hand_over(&mut self) -> AsLoad {
        match self {
            RideSource::Live(part, run) => run.hand_over(part),
            RideSource::Taped { tape, next } => {
                let load = tape.loads.get(*next).copied().unwrap_or_default();
                *next += 1;
                load
            }
        }
    }
}

impl Prepared {
    /// Run from static equilibrium at rest; stream rows to `sink`; return the summary.
    pub fn run(&self, sink: &mut dyn Sink) -> Result<Summary> {
        self.run_observed(sink, None)
    }

    /// As [`Prepared::run`], counting finished steps into `progress` (every 4096 steps and at the end)
    /// so another thread can show how far the run is.
    ///
    /// With `simulation.soc_balance` the zero-ΔSOC iteration runs first (`balance.rs`): the runs that
    /// search the initial SOC stream nothing, the balanced one streams to `sink`, and its summary says
    /// how the SOC was found.
    pub fn run_observed(
        &self,
        sink: &mut dyn Sink,
        progress: Option<&AtomicU64>,
    ) -> Result<Summary> {
        let observer = Observer {
            steps: progress,
            cancel: None,
        };
        self.run_watched(sink, observer)
    }

    /// As [`Prepared::run`], watched by `progress` (a step count, a cancel flag: [`Observer`]).
    pub fn run_watched(&self, sink: &mut dyn Sink, progress: Observer<'_>) -> Result<Summary> {
        match &self.soc_balance {
            Some(spec) => self.run_balanced(spec, sink, progress),
            None => self.run_with_offset(self.powertrain.clone(), sink, progress, 0),
        }
    }

    /// One run with `pt` as the powertrain at t = 0 (a clone of the prepared one, or one restarted
    /// at another SOC); its step n counted as `offset + n` in `progress` (the runs of a balance before it).
    pub(super) fn run_with_offset(
        &self,
        pt: Option<Powertrain>,
        sink: &mut dyn Sink,
        progress: Observer<'_>,
        offset: u64,
    ) -> Result<Summary> {
        let ride = self.live_ride()?;
        self.run_with(pt, ride, sink, progress, None, offset)
    }

    /// [`Prepared::run_with_offset`] to a sink that keeps nothing, with the ride's tape if the run has a
    /// ride and the tape fits in [`MAX_TAPE_LOADS`].
    pub(super) fn run_taping(
        &self,
        pt: Option<Powertrain>,
        progress: Observer<'_>,
        offset: u64,
    ) -> Result<(Summary, Option<RideTape>)> {
        let hand_overs = self.steps.div_ceil(self.powertrain_every);
        if self.ride.is_none() || hand_overs > MAX_TAPE_LOADS {
            return Ok((
                self.run_with_offset(pt, &mut NullSink, progress, offset)?,
                None,
            ));
        }
        let mut loads = Vec::with_capacity(hand_overs as usize);
        let ride = self.live_ride()?;
        let summary = self.run_with(pt, ride, &mut NullSink, progress, Some(&mut loads), offset)?;
        let metrics = match (&summary.ride, &summary.active_suspension) {
            (Some(r), Some(a)) => (r.clone(), a.clone()),
            _ => return Ok((summary, None)),
        };
        Ok((summary, Some(RideTape { loads, metrics })))
    }

    /// [`Prepared::run_with_offset`] to a sink that keeps nothing, with the ride replayed from `tape` (a
    /// run of this variant's): the same summary as a live run, the powertrain's work only.
    pub(super) fn run_taped(
        &self,
        pt: Option<Powertrain>,
        tape: &RideTape,
        progress: Observer<'_>,
        offset: u64,
    ) -> Result<Summary> {
        let ride = Some(RideSource::Taped { tape, next: 0 });
        self.run_with(pt, ride, &mut NullSink, progress, None, offset)
    }

    /// The ride simulated as the run goes (None without a road).
    fn live_ride(&self) -> Result<Option<RideSource<'_>>> {
        match &self.ride {
            Some(part) => Ok(Some(RideSource::Live(
                part,
                RideRun::new(part, self.dt_s, None)?,
            ))),
            None => Ok(None),
        }
    }

    /// As [`Prepared::run_watched`] with `law` in place of the variant's control law: a sampled law
    /// called once per control period (the variant's `suspension.control_period_s`, else every step)
    /// with the time, the named states and the road under the wheels, its forces held over the
    /// period; the variant's actuator (limit, lag, electrical model), springs and accounting are
    /// kept. The variant needs a ride with a control law (its actuator) and no
    /// `simulation.soc_balance` (an [`Error::Argument`] for `law` otherwise); the law's error or a
    /// force that is not finite stops the run ([`Error::Law`]).
    pub fn run_with_law(
        &self,
        sink: &mut dyn Sink,
        progress: Observer<'_>,
        law: &mut dyn ExternalLaw,
    ) -> Result<Summary> {
        let refuse = |why: &str| Err(Error::argument("law", "a callable", why.to_string()));
        let Some(part) = &self.ride else {
            return refuse("the variant simulates no ride (it has no road); give it a road");
        };
        if !part.model.has_law() {
            return refuse("the variant's suspension is passive (no actuator to hold the law's force); give it a control law, whose actuator and springs the law then uses");
        }
        if self.soc_balance.is_some() {
            return refuse("a law given here does not run with simulation.soc_balance; remove it");
        }
        let run = RideRun::new(part, self.dt_s, Some(law))?;
        let ride = Some(RideSource::Live(part, run));
        self.run_with(self.powertrain.clone(), ride, sink, progress, None, 0)
    }

    /// The loop: `ride` live or taped (a taped ride streams no ride channels: its sink keeps nothing),
    /// each hand-over also pushed to `tape` if given, step n counted as `offset + n` in `progress`.
    fn run_with(
        &self,
        mut pt: Option<Powertrain>,
        mut ride: Option<RideSource<'_>>,
        sink: &mut dyn Sink,
        progress: Observer<'_>,
        mut tape: Option<&mut Vec<AsLoad>>,
        offset: u64,
    ) -> Result<Summary> {
        let h = self.dt_s;
        let cycle = &self.cycle;
        // Channel layout: base, ride, powertrain.
        let mut names: Vec<&str> = BASE_CHANNELS.iter().map(|(name, _)| *name).collect();
        let mut groups: Vec<(&str, std::ops::Range<usize>)> =
            vec![("/vehicle", 1..BASE_CHANNELS.len())];
        if ride.is_some() {
            groups.push(("/ride", names.len()..names.len() + RIDE_CHANNELS.len()));
            names.extend(RIDE_CHANNELS.iter().map(|(name, _)| *name));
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
        let ride_start = BASE_CHANNELS.len();
        let mut pt_values: Vec<f64> = Vec::with_capacity(names.len() - pt_start);
        // The t = 0 row shows the powertrain's initial state, not zeros.
        let mut last_step = pt
            .as_ref()
            .map_or_else(PowertrainStep::default, initial_step);
        let mut pt_t0 = 0.0;
        let mut pt_cursor = Cursor::default();
        let mut row_cursor = Cursor::default();
        // Steps to the next powertrain step and the next output row, counted down.
        let (mut to_pt, mut to_row) = (self.powertrain_every, 0u64);
        for n in 0..=self.steps {
            let t = n as f64 * h;
            progress.at(n, offset, t)?;
            if n > 0 {
                if let Some(RideSource::Live(part, run)) = ride.as_mut() {
                    run.advance(part, cycle, t, h)?;
                }
                if let Some(p) = pt.as_mut() {
                    to_pt -= 1;
                    if to_pt == 0 || n == self.steps {
                        // Hand over the AS energies of exactly these ride steps.
                        let as_load = ride
                            .as_mut()
                            .map_or(AsLoad::default(), RideSource::hand_over);
                        finite::check_as_load(&as_load, t)?;
                        if let Some(tape) = tape.as_mut() {
                            tape.push(as_load);
                        }
                        p.step_into(
                            t - pt_t0,
                            cycle.speed_m_per_s_from(pt_t0, &mut pt_cursor),
                            cycle.speed_m_per_s_from(t, &mut pt_cursor),
                            as_load,
                            &mut last_step,
                        )?;
                        pt_t0 = t;
                        to_pt = self.powertrain_every;
                    }
                }
            }
            // Every `decimation`-th step, and the last step whatever the decimation.
            if to_row == 0 || n == self.steps {
                to_row = self.decimation;
                let base = BaseFrame {
                    time_s: t,
                    speed_m_per_s: cycle.speed_m_per_s_from(t, &mut row_cursor),
                    distance_m: cycle.distance_m_from(t, &mut row_cursor),
                };
                write_channels(BASE_CHANNELS, &base, &mut row[..ride_start]);
                if let Some(RideSource::Live(_, run)) = &ride {
                    write_channels(RIDE_CHANNELS, &run.frame, &mut row[ride_start..pt_start]);
                }
                if let Some(p) = &pt {
                    // The channels of the last powertrain step, formed only for the rows written.
                    pt_values.clear();
                    p.channel_values(&last_step, &mut pt_values);
                    row[pt_start..].copy_from_slice(&pt_values);
                }
                finite::check_row(&names, &row, t)?;
                sink.row(&row)?;
            }
            to_row -= 1;
        }
        progress.done(offset + self.steps);
        let duration = self.steps as f64 * h;
        let (ride_m, as_m) = match &ride {
            Some(RideSource::Live(part, run)) => {
                let energy = part.actuator.energy(&run.frame.state);
                let (r, a) = run.recorder.metrics(&run.frame, &energy, duration);
                finite::check_section("ride", &r, duration)?;
                finite::check_section("active_suspension", &a, duration)?;
                (Some(r), Some(a))
            }
            Some(RideSource::Taped { tape, .. }) => {
                (Some(tape.metrics.0.clone()), Some(tape.metrics.1.clone()))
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

/// The channels of the powertrain at rest before its first step: the initial SOC and the battery's
/// open-circuit voltage (HEV), the engine's and catalyst's initial temperatures; flows are zero.
fn initial_step(p: &Powertrain) -> PowertrainStep {
    let mut s = PowertrainStep::default();
    let thermal = p.engine().thermal();
    s.engine.thermal.engine_temp_c = thermal.engine_temp_c();
    s.engine.thermal.catalyst_temp_c = thermal.catalyst_temp_c();
    if let Some(e) = p.electric() {
        s.soc = e.soc();
        s.battery.voltage_v = e.voc_v(e.soc());
    }
    s
}
