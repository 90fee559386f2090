//! Backward-facing powertrains (docs/MODEL.md §7-§9): the conventional car and the parallel HEV, with cold-start
//! emissions, the engine's torque lag, shortage and trace-miss accounting, and a closed energy audit.
//!
//! # One step
//! [`Powertrain::step`] takes the cycle speed over `[t, t + dt]` going linearly `v0 → v1` and works back:
//! 1. **Road load** ([`roadload`]): the exact work of drag, rolling resistance and the car's and wheels'
//!    inertia over the step; wheel speed `v̄/r`, wheel power = work / dt.
//! 2. **Gear** ([`driveline`]): speed-based shift schedule with hysteresis; gearbox input speed
//!    `ratio · v/r` at both ends of the step, its mean and its acceleration.
//! 3. **Shaft request**: the gearbox input torque for the wheel power (efficiency η), plus the inertia of
//!    the input shaft (gearbox input and, in the HEV, the motor through the coupler, `J_m k²`).
//! 4. **Sources** ([`conventional`] or [`hev`]): engine (and motor) meet the request through the clutch;
//!    the engine's torque lags its demand ([`crate::numerics::lag`], [`engine`]); fuel, engine-out and tailpipe
//!    emissions and temperatures come with it; the HEV settles its bus and battery ([`electric`]).
//! 5. **Back to the wheels**: the torque the sources actually give passes the gearbox; if it is more than
//!    the wheels need while braking, the friction brakes take the rest; more while driving is surplus;
//!    less is shortage, and feeds the trace-miss estimate ([`trace`]).
//!
//! Every energy flow of the step is booked from its own quantity ([`audit`]); the audit's residual
//! closes to rounding at any dt. [`Powertrain::step`] is these stages in order; the shaft's interface
//! between the stages is `shaft.rs`, the build from the spec `build.rs` ([`Powertrain::build`]), the
//! totals, summary and channel tables [`report`].
//!
//! # Active-suspension coupling
//! Each step may carry an [`AsLoad`]: the supply energy the active suspension drew over the step. Its mean
//! power `E/dt` loads the engine's crankshaft in the conventional car (extra torque `P/ω_engine`, also at
//! idle), and the HEV's electrical bus beside the 700 W accessories. A negative supply energy (actuators
//! regenerating) is accepted only for the HEV, where it flows back onto the bus; the conventional car
//! refuses it. The energy the actuators return (`AsLoad::regenerated_energy_j`, docs/MODEL.md §9) is a negative
//! load on the HEV's bus; in the conventional car it offsets the mechanical accessory load up to that
//! load over the step, and the rest is lost (booked as `as_regen_lost_j`).
//!
//! # Modelling decisions (see the submodules for each)
//! - Shift schedule: ADVISOR's speed-dependent table for the 5-speed box (24/40/64/75 km/h) plus 5 km/h
//!   hysteresis, and a kickdown when the wheels ask more than the gear can give. The clutch slips at
//!   launch below idle speed, the engine holding idle.
//! - Idle: 84 rad/s; idle fuel from the map's lowest-torque column, per revolution below the map's speed
//!   range. Fuel cut-off when the engine is motored above idle.
//! - Shortage: where it arises, at the gearbox input shaft (and at the engine for its own loads, on the
//!   bus for the electrical loads). Trace miss: a forward estimate of the speed error from the missing
//!   force ([`trace`]).
//! - SOC correction: the energy of the SOC change at the run's mean engine and charge-path efficiencies
//!   ([`audit`]).
//! - Engine and shaft inertia speed jumps (gear changes, lock-up, engine start and stop) are booked as
//!   their own audit term, not driven through a torque.

pub mod audit;
mod build;
pub mod cars;
pub mod checked;
pub mod conventional;
pub mod driveline;
pub mod electric;
pub mod engine;
pub mod gearbox;
pub mod hev;
pub mod mass;
mod parts;
pub mod report;
pub mod roadload;
pub(crate) mod shaft;
pub mod spec;
pub mod step;
pub mod strategy;
mod totals;
pub mod trace;

use crate::error::{Error, Result};
use audit::{AsFlows, StepFlows};
use driveline::ShiftSchedule;
use driveline::WheelBalance;
use engine::EngineUnit;
use gearbox::Gearbox;
use hev::HevParts;
use roadload::{RoadLoad, WheelDemand};
use shaft::{ShaftInput, ShaftOutput};
use totals::Totals;
use trace::TraceEstimator;

pub use audit::{EnergyAudit, PowertrainSummary, SocBalance};
pub use checked::Checked;
pub use driveline::ClutchMode;
pub use spec::{ConventionalSpec, EngineSideSpec, HevSpec, PowertrainSpec, ShiftSpec};
pub use step::{AsLoad, PowertrainStep, SHORTAGE_TIME_THRESHOLD_W};
pub use strategy::{
    BaselineSpec, BaselineStrategy, EnergyManager, SplitDecision, SplitRequest, StrategySpec,
};

#[derive(Clone)]
enum Kind {
    Conventional,
    Hev(Box<HevParts>),
}

impl std::fmt::Debug for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Kind::Conventional => f.write_str("Conventional"),
            Kind::Hev(h) => f.debug_tuple("Hev").field(h).finish(),
        }
    }
}

/// A powertrain built from a [`PowertrainSpec`] ([`Powertrain::new`], [`Powertrain::build`]), with its
/// state over a run. Cloning copies the state (build once, clone for each run).
#[derive(Debug, Clone)]
pub struct Powertrain {
    kind: Kind,
    road: RoadLoad,
    mass: mass::TestMass,
    gearbox: Gearbox,
    shift: ShiftSchedule,
    engine: EngineUnit,
    accessory_mech_power_w: f64,
    engine_inertia_kg_m2: f64,
    shaft_inertia_kg_m2: f64,
    trace: TraceEstimator,
    // State at the end of the last step.
    speed_end_m_per_s: f64,
    shaft_speed_end_rad_per_s: f64,
    engine_speed_end_rad_per_s: f64,
    kinetic_start_j: f64,
    audit: EnergyAudit,
    totals: Totals,
}

/// The gear and the gearbox input shaft over one step (stage 2).
#[derive(Debug, Clone, Copy)]
struct Shaft {
    /// Gear index, 0 = first.
    gear: usize,
    /// Gearbox efficiency.
    efficiency: f64,
    /// Torque the input shaft's own inertia takes, N·m.
    inertia_torque_n_m: f64,
}

impl Powertrain {
    /// Kinetic energy now: car and wheels, input shaft (and motor), engine, J.
    fn kinetic_energy_j(&self) -> f64 {
        self.road.kinetic_energy_j(self.speed_end_m_per_s)
            + 0.5 * self.shaft_inertia_kg_m2 * self.shaft_speed_end_rad_per_s.powi(2)
            + 0.5 * self.engine_inertia_kg_m2 * self.engine_speed_end_rad_per_s.powi(2)
    }

    /// One backward step over `[t, t + dt_s]` with the cycle speed going linearly `v0 → v1` (see the
    /// module docs). Errors: a non-finite or non-positive `dt_s`, a negative or non-finite speed, a
    /// non-finite AS energy, a negative AS energy for the conventional car ([`Error::Argument`] naming the
    /// argument); a non-finite result ([`Error::Diverged`] naming the channel).
    pub fn step(
        &mut self,
        dt_s: f64,
        v0_m_per_s: f64,
        v1_m_per_s: f64,
        as_load: AsLoad,
    ) -> Result<PowertrainStep> {
        let mut report = PowertrainStep::default();
        self.step_into(dt_s, v0_m_per_s, v1_m_per_s, as_load, &mut report)?;
        Ok(report)
    }

    /// [`Powertrain::step`], writing the step's report into the caller's `report` (the run loop keeps
    /// one for the whole run). On an error `report` holds what was computed, not a valid step.
    pub fn step_into(
        &mut self,
        dt_s: f64,
        v0_m_per_s: f64,
        v1_m_per_s: f64,
        as_load: AsLoad,
        report: &mut PowertrainStep,
    ) -> Result<()> {
        let e_as = as_load.supply_energy_j;
        self.check_arguments(dt_s, v0_m_per_s, v1_m_per_s, &as_load)?;
        let (v0, v1) = (v0_m_per_s, v1_m_per_s);
        // The returned energy: all onto the HEV's bus; in the conventional car against the accessory
        // load up to that load, the rest lost (docs/MODEL.md §9).
        let e_regen = as_load.regenerated_energy_j;
        let (used_j, lost_j) = match self.kind {
            Kind::Hev(_) => (e_regen, 0.0),
            Kind::Conventional => {
                let used = e_regen.min(self.accessory_mech_power_w * dt_s);
                (used, e_regen - used)
            }
        };
        let as_power_w = (e_as - used_j) / dt_s;
        // 1. Road load.
        let demand = self.road.over_step(dt_s, v0, v1);
        // 2. Gear (with kickdown on the gears' capacities) and shaft kinematics; 3. the shaft request.
        let (shaft, input) = self.shaft_request(dt_s, v0, v1, &demand, as_power_w);
        // 4. Sources.
        let out = self.sources(&input);
        // 5. Back through the gearbox to the wheels.
        let wheels = WheelBalance::of(
            demand.power_w,
            out.shaft_torque_n_m - shaft.inertia_torque_n_m,
            input.shaft_speed_rad_per_s,
            shaft.efficiency,
        );
        let speed_jump_j = self.advance_speeds(v0, v1, &input, &out);
        // Booking.
        let flows = StepFlows::of(
            dt_s,
            &out,
            input.torque_request_n_m,
            input.shaft_speed_rad_per_s,
            &demand,
            &wheels,
            self.engine.map().fuel_lower_heating_value_j_per_g(),
            self.accessory_mech_power_w,
            AsFlows {
                supply_j: e_as,
                regenerated_j: e_regen,
                regen_lost_j: lost_j,
                copper_loss_j: as_load.copper_loss_j,
            },
            speed_jump_j,
        );
        self.audit.book(&flows);
        let electric = match &self.kind {
            Kind::Hev(h) => Some(&h.electric),
            Kind::Conventional => None,
        };
        let soc = self.totals.book(&flows, demand.distance_m, electric);
        let spare_w = ((out.shaft_torque_max_n_m - input.torque_request_n_m).max(0.0)
            * input.shaft_speed_rad_per_s)
            * shaft.efficiency;
        let trace_error =
            self.trace
                .step(dt_s, demand.speed_mean_m_per_s, wheels.shortage_w, spare_w);
        // Report, into the caller's slot.
        self.report_step(
            shaft.gear,
            &demand,
            &input,
            &out,
            &flows,
            soc,
            trace_error,
            report,
        );
        step::check_finite(report, self.totals.time_s)
    }

    /// The arguments of [`Powertrain::step`]: one combined test on the usual path, the per-argument
    /// error only when it fails.
    #[inline]
    fn check_arguments(&self, dt_s: f64, v0: f64, v1: f64, as_load: &AsLoad) -> Result<()> {
        let e_as = as_load.supply_energy_j;
        let non_negative = |e: f64| e.is_finite() && e >= 0.0;
        let ok = (dt_s.is_finite() && dt_s > 0.0)
            & (v0.is_finite() && v0 >= 0.0)
            & (v1.is_finite() && v1 >= 0.0)
            & (e_as.is_finite() && (e_as >= 0.0 || self.is_hev()))
            & non_negative(as_load.regenerated_energy_j)
            & non_negative(as_load.copper_loss_j);
        if ok {
            Ok(())
        } else {
            Err(self.argument_error(dt_s, v0, v1, as_load))
        }
    }

    /// The [`Error::Argument`] for the first invalid argument of [`Powertrain::step`].
    #[cold]
    #[inline(never)]
    fn argument_error(
        &self,
        dt_s: f64,
        v0_m_per_s: f64,
        v1_m_per_s: f64,
        as_load: &AsLoad,
    ) -> Error {
        let e_as = as_load.supply_energy_j;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Error::argument("dt_s", dt_s, "must be in (0, inf) s");
        }
        for (f, v) in [("v0_m_per_s", v0_m_per_s), ("v1_m_per_s", v1_m_per_s)] {
            if !(v.is_finite() && v >= 0.0) {
                return Error::argument(f, v, "must be in [0, inf) m/s");
            }
        }
        for (f, v) in [
            ("as_load.regenerated_energy_j", as_load.regenerated_energy_j),
            ("as_load.copper_loss_j", as_load.copper_loss_j),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Error::argument(f, v, "must be in [0, inf) J");
            }
        }
        let allowed = if self.is_hev() {
            "must be a finite number J"
        } else {
            "must be in [0, inf) J for a conventional car (only the HEV can take regenerated AS energy)"
        };
        Error::argument("as_load.supply_energy_j", e_as, allowed)
    }

    /// Stages 2 and 3: the gear for the step's mean speed and wheel power (kickdown when the scheduled
    /// gear cannot give it), the shaft's speeds and acceleration, and the torque asked of the sources
    /// (the gearbox input torque for the wheel power plus the input shaft's inertia).
    #[inline]
    fn shaft_request(
        &mut self,
        dt_s: f64,
        v0: f64,
        v1: f64,
        demand: &WheelDemand,
        as_power_w: f64,
    ) -> (Shaft, ShaftInput) {
        let gear = {
            let (engine, gearbox, kind, road) =
                (&self.engine, &self.gearbox, &self.kind, &self.road);
            let engine_loads_w = self.accessory_mech_power_w
                + if matches!(kind, Kind::Conventional) {
                    as_power_w
                } else {
                    0.0
                };
            let v = demand.speed_mean_m_per_s;
            self.shift.select(v, demand.power_w, |g| {
                wheel_capacity_w(engine, gearbox, kind, road, g, v, engine_loads_w)
            })
        };
        let ratio = self.gearbox.ratios()[gear];
        let eta = self.gearbox.efficiency();
        let r = self.road.wheel_radius_m;
        let w0 = ratio * v0 / r;
        let w1 = ratio * v1 / r;
        let w_in = ratio * demand.speed_mean_m_per_s / r;
        let alpha = (w1 - w0) / dt_s;
        let t_gb_req = driveline::input_torque_for(demand.power_w, w_in, eta);
        let t_shaft_inertia = self.shaft_inertia_kg_m2 * alpha;
        let input = ShaftInput {
            dt_s,
            vehicle_speed_m_per_s: demand.speed_mean_m_per_s,
            standstill: v0 == 0.0 && v1 == 0.0,
            shaft_speed_rad_per_s: w_in,
            shaft_speed_start_rad_per_s: w0,
            shaft_speed_end_rad_per_s: w1,
            shaft_accel_rad_per_s2: alpha,
            torque_request_n_m: t_gb_req + t_shaft_inertia,
            as_power_w,
        };
        let shaft = Shaft {
            gear,
            efficiency: eta,
            inertia_torque_n_m: t_shaft_inertia,
        };
        (shaft, input)
    }

    /// Stage 4: engine (and motor) meet the shaft request.
    #[inline]
    fn sources(&mut self, input: &ShaftInput) -> ShaftOutput {
        match &mut self.kind {
            Kind::Conventional => conventional::split(
                &mut self.engine,
                self.accessory_mech_power_w,
                self.engine_inertia_kg_m2,
                input,
            ),
            Kind::Hev(h) => hev::split(
                &mut self.engine,
                h,
                self.accessory_mech_power_w,
                self.engine_inertia_kg_m2,
                input,
            ),
        }
    }

    /// The step's end speeds become the state; returns the energy of the speed jumps at the step's start,
    /// J: the vehicle (a cycle not starting where the last step ended), the input shaft (gear change), the
    /// engine (lock-up, start, stop).
    #[inline]
    fn advance_speeds(&mut self, v0: f64, v1: f64, input: &ShaftInput, out: &ShaftOutput) -> f64 {
        let ke = |j: f64, w: f64| 0.5 * j * w * w;
        let jump_j = self.road.kinetic_energy_j(v0)
            - self.road.kinetic_energy_j(self.speed_end_m_per_s)
            + ke(self.shaft_inertia_kg_m2, input.shaft_speed_start_rad_per_s)
            - ke(self.shaft_inertia_kg_m2, self.shaft_speed_end_rad_per_s)
            + ke(self.engine_inertia_kg_m2, out.engine_speed_start_rad_per_s)
            - ke(self.engine_inertia_kg_m2, self.engine_speed_end_rad_per_s);
        self.speed_end_m_per_s = v1;
        self.shaft_speed_end_rad_per_s = input.shaft_speed_end_rad_per_s;
        self.engine_speed_end_rad_per_s = out.engine_speed_end_rad_per_s;
        jump_j
    }

    /// The step as reported (the values behind the channels), written into `report`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn report_step(
        &self,
        gear: usize,
        demand: &WheelDemand,
        input: &ShaftInput,
        out: &ShaftOutput,
        flows: &StepFlows,
        soc: f64,
        trace_error: f64,
        report: &mut PowertrainStep,
    ) {
        let w_in = input.shaft_speed_rad_per_s;
        let k = match &self.kind {
            Kind::Hev(h) => h.electric.coupler_ratio(),
            Kind::Conventional => 1.0,
        };
        // Field by field into the caller's slot.
        report.time_s = self.totals.time_s;
        report.gear = gear as u32 + 1;
        report.vehicle_speed_m_per_s = demand.speed_mean_m_per_s;
        report.wheel_power_w = demand.power_w;
        report.clutch = out.clutch;
        report.engine = out.engine;
        report.motor_torque_n_m = out.motor_shaft_torque_n_m / k;
        report.motor_speed_rad_per_s = if self.is_hev() { k * w_in } else { 0.0 };
        report.motor_power_w = out.motor_electrical_w;
        report.battery = out.battery;
        report.soc = soc;
        report.bus_power_w = out.bus_w;
        report.shortage_power_w = flows.source_shortage_w;
        report.friction_brake_power_w = flows.wheels.friction_w;
        report.clutch_slip_power_w = out.clutch_loss_w;
        report.as_power_w = flows.as_energy.supply_j / flows.dt_s;
        report.trace_speed_error_m_per_s = trace_error;
    }
}

/// The largest wheel power gear `g` gives at speed `v` (steady state: engine at wide-open throttle less
/// its crankshaft loads, plus the HEV's motor at its continuous limit), or `None` if the engine would
/// over-speed.
fn wheel_capacity_w(
    engine: &EngineUnit,
    gearbox: &Gearbox,
    kind: &Kind,
    road: &RoadLoad,
    gear: usize,
    speed_m_per_s: f64,
    engine_loads_w: f64,
) -> Option<f64> {
    let w_in = gearbox.ratios()[gear] * speed_m_per_s / road.wheel_radius_m;
    if w_in > engine.map().speed_max_rad_per_s() {
        return None;
    }
    let w_e = w_in.max(engine.idle_speed_rad_per_s());
    let mut t = (engine.torque_max_n_m(w_e) - engine_loads_w / w_e).max(0.0);
    if let Kind::Hev(h) = kind {
        let k = h.electric.coupler_ratio();
        t += k * h.electric.motor().torque_max_n_m(k * w_in);
    }
    Some(t * w_in * gearbox.efficiency())
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod ecms_tests;
