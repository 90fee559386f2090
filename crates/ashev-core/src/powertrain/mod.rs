//! Backward-facing powertrains (DESIGN §5-§7): the conventional car and the parallel HEV, with cold-start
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
//!    the engine's torque lags its demand ([`lag`], [`engine_unit`]); fuel, engine-out and tailpipe
//!    emissions and temperatures come with it; the HEV settles its bus and battery ([`electric`]).
//! 5. **Back to the wheels**: the torque the sources actually give passes the gearbox; if it is more than
//!    the wheels need while braking, the friction brakes take the rest; more while driving is surplus;
//!    less is shortage, and feeds the trace-miss estimate ([`trace`]).
//!
//! Every energy flow of the step is booked from its own quantity ([`audit`]); the audit's residual
//! closes to rounding at any dt.
//!
//! # Active-suspension coupling
//! Each step may carry an [`AsLoad`]: the supply energy the active suspension drew over the step. Its mean
//! power `E/dt` loads the engine's crankshaft in the conventional car (extra torque `P/ω_engine`, also at
//! idle), and the HEV's electrical bus beside the 700 W accessories. A negative supply energy (actuators
//! regenerating) is accepted only for the HEV, where it flows back onto the bus; the conventional car
//! refuses it.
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
pub mod conventional;
pub mod driveline;
pub mod electric;
pub mod engine;
pub mod gearbox;
pub mod hev;
pub mod roadload;
pub mod spec;
pub mod strategy;
pub mod trace;

use std::path::Path;

use crate::cycle::DriveCycle;
use crate::error::{Error, Invalid, Result};
use crate::map_file;
use crate::vehicle::Vehicle;
use electric::battery::BatteryModule;
use electric::motor::MotorMap;
use engine::catalyst::CatalystMap;
use engine::map::EngineMap;
use gearbox::Gearbox;

pub use audit::{EnergyAudit, PowertrainSummary};
pub use driveline::ClutchMode;
pub use spec::{ConventionalSpec, HevSpec, PowertrainSpec, ShiftSpec};
pub use strategy::{
    BaselineSpec, BaselineStrategy, EnergyManager, ManagerState, SplitDecision, SplitRequest,
    StrategySpec,
};

use driveline::ShiftSchedule;
use electric::{BatteryStep, Electric};
use engine::{EngineOp, EngineUnit};
use hev::HevParts;
use roadload::RoadLoad;
use trace::TraceEstimator;

/// Mean shortage power above which a step counts towards `shortage_time_s`, W.
pub const SHORTAGE_TIME_THRESHOLD_W: f64 = 1.0;

/// The active suspension's draw over one powertrain step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AsLoad {
    /// Supply energy drawn over the step, J (mean power = energy / dt). Negative (regeneration to the bus)
    /// only for the HEV.
    pub supply_energy_j: f64,
}

/// What happened in one step (the values behind [`Powertrain::channel_names`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowertrainStep {
    /// Time at the end of the step, s.
    pub time_s: f64,
    /// Gear, 1 = first.
    pub gear: u32,
    /// Mean vehicle speed, m/s.
    pub vehicle_speed_m_per_s: f64,
    /// Mean wheel power asked by the cycle, W.
    pub wheel_power_w: f64,
    /// Clutch mode.
    pub clutch: ClutchMode,
    /// The engine's operation (speed, demand, delivered torque, fuel, emissions, temperatures).
    pub engine: EngineOp,
    /// Motor torque (at the motor), N·m.
    pub motor_torque_n_m: f64,
    /// Motor speed, rad/s.
    pub motor_speed_rad_per_s: f64,
    /// Motor electrical power, W (> 0 motoring).
    pub motor_power_w: f64,
    /// Battery (HEV).
    pub battery: BatteryStep,
    /// State of charge at the end of the step (HEV; 0 otherwise).
    pub soc: f64,
    /// Bus power: motor + accessories + AS, W (HEV).
    pub bus_power_w: f64,
    /// Mean shortage power (shaft, engine loads, bus), W.
    pub shortage_power_w: f64,
    /// Mean friction-brake power, W.
    pub friction_brake_power_w: f64,
    /// Mean clutch-slip power, W.
    pub clutch_slip_power_w: f64,
    /// Mean active-suspension supply power, W.
    pub as_power_w: f64,
    /// Estimated speed error behind the cycle, m/s.
    pub trace_speed_error_m_per_s: f64,
}

/// What the sources are asked at the gearbox input shaft (shared by both vehicles).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ShaftInput {
    pub dt_s: f64,
    pub vehicle_speed_m_per_s: f64,
    pub standstill: bool,
    pub shaft_speed_rad_per_s: f64,
    pub shaft_speed_start_rad_per_s: f64,
    pub shaft_speed_end_rad_per_s: f64,
    pub shaft_accel_rad_per_s2: f64,
    /// Torque the shaft must give the gearbox input, including the input shaft's inertia, N·m.
    pub torque_request_n_m: f64,
    pub as_power_w: f64,
}

/// What the sources gave (shared by both vehicles).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ShaftOutput {
    /// Torque delivered to the shaft by engine (through the clutch) and motor, N·m.
    pub shaft_torque_n_m: f64,
    /// Largest torque the sources could give the shaft at this speed (steady state), N·m.
    pub shaft_torque_max_n_m: f64,
    pub engine: EngineOp,
    pub clutch: ClutchMode,
    pub engine_speed_start_rad_per_s: f64,
    pub engine_speed_end_rad_per_s: f64,
    /// Loads on the crankshaft (mechanical accessories, AS in the conventional car), W.
    pub engine_loads_w: f64,
    pub clutch_loss_w: f64,
    /// Engine loads left unsupplied (slipping/open clutch), W.
    pub load_shortage_w: f64,
    /// Engine torque beyond its loads with the clutch open, W.
    pub surplus_w: f64,
    pub motor_shaft_torque_n_m: f64,
    pub motor_electrical_w: f64,
    pub bus_w: f64,
    pub accessory_elec_w: f64,
    pub battery: BatteryStep,
}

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

/// Running totals beyond the audit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Totals {
    time_s: f64,
    distance_m: f64,
    fuel_g: f64,
    engine_out_g: [f64; 3],
    tailpipe_g: [f64; 3],
    shortage_j: f64,
    shortage_time_s: f64,
    engine_deficit_j: f64,
    engine_on_time_s: f64,
    positive_brake_work_j: f64,
    charge_stored_j: f64,
    generator_input_j: f64,
    voltage_min_v: f64,
    voltage_max_v: f64,
    battery_limited_time_s: f64,
}

/// A powertrain built from a [`PowertrainSpec`], with its state over a run. Cloning copies the state
/// (build once, clone for each run).
#[derive(Debug, Clone)]
pub struct Powertrain {
    kind: Kind,
    road: RoadLoad,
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

fn spec_error(e: Invalid) -> Error {
    e.in_file("powertrain")
}

fn input_error(field: &str, message: String) -> Error {
    Error::Data {
        file: "powertrain step".to_string(),
        field: field.to_string(),
        message,
    }
}

impl Powertrain {
    /// Build with the maps resolved by [`crate::map_file`] (a built-in name, or a path relative to `base_dir`),
    /// scaled as the spec says. `vehicle` gives the mass ([`Vehicle::total_mass_kg`]), road load, wheel
    /// radius and inertia. A spec that fails [`PowertrainSpec::validate`] is [`Error::Data`] with the field
    /// path (`file` = `powertrain`); a map that cannot be read or scaled names its file.
    pub fn new(spec: &PowertrainSpec, vehicle: &Vehicle, base_dir: &Path) -> Result<Powertrain> {
        Self::with_manager(spec, vehicle, base_dir, None)
    }

    /// As [`Powertrain::new`], with the HEV's energy manager given (ignored for the conventional car;
    /// `None` builds the spec's strategy).
    pub fn with_manager(
        spec: &PowertrainSpec,
        vehicle: &Vehicle,
        base_dir: &Path,
        manager: Option<Box<dyn EnergyManager>>,
    ) -> Result<Powertrain> {
        spec.validate().map_err(spec_error)?;
        vehicle
            .validate()
            .map_err(|e| e.within("vehicle").in_file("powertrain"))?;
        let (side, parent) = match spec {
            PowertrainSpec::Conventional(c) => (c.engine_side(), "conventional"),
            PowertrainSpec::ParallelHev(h) => (h.engine_side(), "parallel_hev"),
        };
        let mut engine_map: EngineMap = map_file::load(side.engine, base_dir)?;
        if let Some(kw) = side.engine_power_kw {
            engine_map = engine_map
                .scaled_to_max_power(kw * 1000.0)
                .map_err(|e| e.in_file(side.engine))?;
        }
        let catalyst: CatalystMap = map_file::load(side.catalyst, base_dir)?;
        let gearbox: Gearbox = map_file::load(side.gearbox, base_dir)?;
        let upshift = side
            .shift
            .upshift_for(gearbox.gear_count())
            .map_err(|e| e.within("shift").within(parent).in_file("powertrain"))?;
        let shift = ShiftSchedule::new(&upshift, side.shift.hysteresis_kmh, side.shift.kickdown);
        let engine_inertia_kg_m2 = engine_map.inertia_kg_m2();
        let engine = EngineUnit::new(
            engine_map,
            &catalyst,
            side.thermal,
            side.idle_speed_rad_per_s,
            side.engine_time_constant_s,
        );
        let road = RoadLoad::of(vehicle);
        let mut shaft_inertia_kg_m2 = gearbox.inertia_kg_m2();
        let kind = match spec {
            PowertrainSpec::Conventional(_) => Kind::Conventional,
            PowertrainSpec::ParallelHev(h) => {
                let motor = map_file::load::<MotorMap>(&h.motor, base_dir)?
                    .scaled_to_max_power(h.motor_power_kw * 1000.0)
                    .map_err(|e| e.in_file(&h.motor))?;
                let pack = map_file::load::<BatteryModule>(&h.battery, base_dir)?
                    .pack(h.modules, 1.0)
                    .map_err(|e| e.in_file(&h.battery))?;
                let k = h.torque_coupler_ratio;
                shaft_inertia_kg_m2 += motor.inertia_kg_m2() * k * k;
                let electric = Electric::new(
                    motor,
                    pack,
                    k,
                    h.thermal.ambient_c,
                    h.soc_initial,
                    h.motor_time_constant_s,
                    h.accessory_elec_power_w,
                );
                let manager = match manager {
                    Some(m) => m,
                    None => h
                        .strategy
                        .build(engine.map(), side.idle_speed_rad_per_s, base_dir)?,
                };
                Kind::Hev(Box::new(HevParts {
                    electric,
                    manager,
                    state: ManagerState::default(),
                    soc_start: h.soc_initial,
                }))
            }
        };
        // The conventional engine idles from t = 0; the HEV's stands still.
        let engine_speed = match kind {
            Kind::Conventional => side.idle_speed_rad_per_s,
            Kind::Hev(_) => 0.0,
        };
        let trace = TraceEstimator::new(
            road.effective_mass_kg(),
            side.trace_tolerance_kmh / spec::KMH_PER_M_PER_S,
        );
        let mut pt = Powertrain {
            kind,
            road,
            gearbox,
            shift,
            engine,
            accessory_mech_power_w: side.accessory_mech_power_w,
            engine_inertia_kg_m2,
            shaft_inertia_kg_m2,
            trace,
            speed_end_m_per_s: 0.0,
            shaft_speed_end_rad_per_s: 0.0,
            engine_speed_end_rad_per_s: engine_speed,
            kinetic_start_j: 0.0,
            audit: EnergyAudit::default(),
            totals: Totals {
                voltage_min_v: f64::INFINITY,
                voltage_max_v: f64::NEG_INFINITY,
                ..Totals::default()
            },
        };
        pt.kinetic_start_j = pt.kinetic_energy_j();
        Ok(pt)
    }

    /// `true` for the HEV.
    pub fn is_hev(&self) -> bool {
        matches!(self.kind, Kind::Hev(_))
    }

    /// The road load in use.
    pub fn road_load(&self) -> &RoadLoad {
        &self.road
    }

    /// The engine (map, idle speed, thermal state).
    pub fn engine(&self) -> &EngineUnit {
        &self.engine
    }

    /// The gearbox in use.
    pub fn gearbox(&self) -> &Gearbox {
        &self.gearbox
    }

    /// The HEV's electrical side (None for the conventional car).
    pub fn electric(&self) -> Option<&Electric> {
        match &self.kind {
            Kind::Hev(h) => Some(&h.electric),
            Kind::Conventional => None,
        }
    }

    /// Simulated time so far, s.
    pub fn time_s(&self) -> f64 {
        self.totals.time_s
    }

    /// Kinetic energy now: car and wheels, input shaft (and motor), engine, J.
    fn kinetic_energy_j(&self) -> f64 {
        self.road.kinetic_energy_j(self.speed_end_m_per_s)
            + 0.5 * self.shaft_inertia_kg_m2 * self.shaft_speed_end_rad_per_s.powi(2)
            + 0.5 * self.engine_inertia_kg_m2 * self.engine_speed_end_rad_per_s.powi(2)
    }

    /// The error for the first invalid argument of [`Powertrain::step`] (called only when one is).
    #[cold]
    #[inline(never)]
    fn input_error_of(&self, dt_s: f64, v0_m_per_s: f64, v1_m_per_s: f64, e_as: f64) -> Error {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return input_error("dt_s", format!("must be in (0, inf) s, got {dt_s}"));
        }
        for (f, v) in [("v0_m_per_s", v0_m_per_s), ("v1_m_per_s", v1_m_per_s)] {
            if !(v.is_finite() && v >= 0.0) {
                return input_error(f, format!("must be in [0, inf) m/s, got {v}"));
            }
        }
        let allowed = if self.is_hev() {
            "a finite number"
        } else {
            "in [0, inf) for a conventional car (only the HEV can take regenerated AS energy)"
        };
        input_error(
            "as_load.supply_energy_j",
            format!("must be {allowed} J, got {e_as}"),
        )
    }

    /// One backward step over `[t, t + dt_s]` with the cycle speed going linearly `v0 → v1` (see the
    /// module docs). Errors: a non-finite or non-positive `dt_s`, a negative or non-finite speed, a
    /// non-finite AS energy, a negative AS energy for the conventional car ([`Error::Data`] naming the
    /// argument); a non-finite result ([`Error::Diverged`]).
    pub fn step(
        &mut self,
        dt_s: f64,
        v0_m_per_s: f64,
        v1_m_per_s: f64,
        as_load: AsLoad,
    ) -> Result<PowertrainStep> {
        let e_as = as_load.supply_energy_j;
        // One combined test on the usual path; the per-argument messages only when it fails.
        let inputs_ok = (dt_s.is_finite() && dt_s > 0.0)
            & (v0_m_per_s.is_finite() && v0_m_per_s >= 0.0)
            & (v1_m_per_s.is_finite() && v1_m_per_s >= 0.0)
            & (e_as.is_finite() && (e_as >= 0.0 || self.is_hev()));
        if !inputs_ok {
            return Err(self.input_error_of(dt_s, v0_m_per_s, v1_m_per_s, e_as));
        }
        let (v0, v1) = (v0_m_per_s, v1_m_per_s);
        let as_power_w = e_as / dt_s;

        // 1. Road load.
        let demand = self.road.over_step(dt_s, v0, v1);
        // 2. Gear (with kickdown on the gears' capacities) and shaft kinematics.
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
        // 3. Shaft request.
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
        // 4. Sources.
        let out = match &mut self.kind {
            Kind::Conventional => conventional::split(
                &mut self.engine,
                self.accessory_mech_power_w,
                self.engine_inertia_kg_m2,
                &input,
            ),
            Kind::Hev(h) => hev::split(
                &mut self.engine,
                h,
                self.accessory_mech_power_w,
                self.engine_inertia_kg_m2,
                &input,
            ),
        };
        // 5. Back through the gearbox to the wheels.
        let p_in = (out.shaft_torque_n_m - t_shaft_inertia) * w_in;
        let p_out = driveline::output_power(p_in, eta);
        let gearbox_loss_w = p_in - p_out;
        let mismatch_w = p_out - demand.power_w;
        let (friction_w, wheel_surplus_w, wheel_shortage_w) = if mismatch_w >= 0.0 {
            if demand.power_w <= 0.0 {
                (mismatch_w, 0.0, 0.0)
            } else {
                (0.0, mismatch_w, 0.0)
            }
        } else {
            (0.0, 0.0, -mismatch_w)
        };

        // Speed jumps: the vehicle (a cycle not starting where the last step ended), the input shaft (gear
        // change), the engine (lock-up, start, stop).
        let ke = |j: f64, w: f64| 0.5 * j * w * w;
        let jump_j = self.road.kinetic_energy_j(v0)
            - self.road.kinetic_energy_j(self.speed_end_m_per_s)
            + ke(self.shaft_inertia_kg_m2, w0)
            - ke(self.shaft_inertia_kg_m2, self.shaft_speed_end_rad_per_s)
            + ke(self.engine_inertia_kg_m2, out.engine_speed_start_rad_per_s)
            - ke(self.engine_inertia_kg_m2, self.engine_speed_end_rad_per_s);
        self.speed_end_m_per_s = v1;
        self.shaft_speed_end_rad_per_s = w1;
        self.engine_speed_end_rad_per_s = out.engine_speed_end_rad_per_s;

        // Audit.
        let op = out.engine;
        let lhv = self.engine.map().fuel_lower_heating_value_j_per_g();
        let fuel_j = op.fuel_g_per_s * dt_s * lhv;
        let brake_j = op.torque_n_m * op.speed_rad_per_s * dt_s;
        let motor_mech_w = out.motor_shaft_torque_n_m * w_in;
        let bat = out.battery;
        let shaft_shortage_w = (input.torque_request_n_m - out.shaft_torque_n_m).max(0.0) * w_in;
        let source_shortage_w = shaft_shortage_w + out.load_shortage_w + bat.unmet_w;
        let a = &mut self.audit;
        a.fuel_energy_j += fuel_j;
        a.engine_brake_work_j += brake_j;
        a.engine_losses_j += fuel_j - brake_j;
        a.accessories_mech_j += if op.on {
            self.accessory_mech_power_w * dt_s
        } else {
            0.0
        };
        a.accessories_elec_j += out.accessory_elec_w * dt_s;
        a.as_supply_j += e_as;
        a.clutch_slip_losses_j += out.clutch_loss_w * dt_s;
        a.gearbox_losses_j += gearbox_loss_w * dt_s;
        a.aero_j += demand.aero_j;
        a.rolling_j += demand.rolling_j;
        a.friction_braking_j += friction_w * dt_s;
        a.surplus_j += (wheel_surplus_w + out.surplus_w + bat.refused_w) * dt_s;
        a.shortage_j += (wheel_shortage_w + out.load_shortage_w + bat.unmet_w) * dt_s;
        a.motor_mechanical_j += motor_mech_w * dt_s;
        a.motor_losses_j += (out.motor_electrical_w - motor_mech_w) * dt_s;
        a.battery_chemical_out_j += bat.chemical_w * dt_s;
        a.battery_losses_j += bat.loss_w * dt_s;
        a.battery_terminal_j += bat.terminal_w * dt_s;
        a.speed_jump_energy_j += jump_j;

        let t = &mut self.totals;
        t.time_s += dt_s;
        t.distance_m += demand.distance_m;
        t.fuel_g += op.fuel_g_per_s * dt_s;
        for i in 0..3 {
            t.engine_out_g[i] += op.engine_out_g_per_s[i] * dt_s;
            t.tailpipe_g[i] += op.thermal.tailpipe_g_per_s[i] * dt_s;
        }
        t.shortage_j += source_shortage_w * dt_s;
        if source_shortage_w > SHORTAGE_TIME_THRESHOLD_W {
            t.shortage_time_s += dt_s;
        }
        t.engine_deficit_j += op.deficit_j;
        if op.on {
            t.engine_on_time_s += dt_s;
        }
        t.positive_brake_work_j += brake_j.max(0.0);
        if motor_mech_w < 0.0 {
            t.generator_input_j += -motor_mech_w * dt_s;
        }
        if bat.chemical_w < 0.0 {
            t.charge_stored_j += -bat.chemical_w * dt_s;
        }
        let soc = match &self.kind {
            Kind::Hev(h) => {
                t.voltage_min_v = t.voltage_min_v.min(bat.voltage_v);
                t.voltage_max_v = t.voltage_max_v.max(bat.voltage_v);
                if bat.unmet_w > 0.0 || bat.refused_w > 0.0 {
                    t.battery_limited_time_s += dt_s;
                }
                h.electric.soc()
            }
            Kind::Conventional => 0.0,
        };

        let spare_w = ((out.shaft_torque_max_n_m - input.torque_request_n_m).max(0.0) * w_in) * eta;
        let trace_error =
            self.trace
                .step(dt_s, demand.speed_mean_m_per_s, wheel_shortage_w, spare_w);

        let k = match &self.kind {
            Kind::Hev(h) => h.electric.coupler_ratio(),
            Kind::Conventional => 1.0,
        };
        // The values that must be finite (in the order of `FINITE_CHECKED`), tested before the step is
        // formed, so that it is built in place as the result.
        let checked = [
            demand.power_w,
            op.torque_n_m,
            op.fuel_g_per_s,
            op.thermal.engine_temp_c,
            op.thermal.catalyst_temp_c,
            op.thermal.tailpipe_g_per_s[0],
            out.motor_electrical_w,
            bat.current_a,
            soc,
            source_shortage_w,
            friction_w,
        ];
        // One branch-free test on the usual path; the channel is looked for only when it fails.
        if !checked.iter().fold(true, |ok, v| ok & v.is_finite()) {
            return Err(diverged(self.totals.time_s, &checked));
        }
        Ok(PowertrainStep {
            time_s: self.totals.time_s,
            gear: gear as u32 + 1,
            vehicle_speed_m_per_s: demand.speed_mean_m_per_s,
            wheel_power_w: demand.power_w,
            clutch: out.clutch,
            engine: op,
            motor_torque_n_m: out.motor_shaft_torque_n_m / k,
            motor_speed_rad_per_s: if self.is_hev() { k * w_in } else { 0.0 },
            motor_power_w: out.motor_electrical_w,
            battery: bat,
            soc,
            bus_power_w: out.bus_w,
            shortage_power_w: source_shortage_w,
            friction_brake_power_w: friction_w,
            clutch_slip_power_w: out.clutch_loss_w,
            as_power_w,
            trace_speed_error_m_per_s: trace_error,
        })
    }

    /// The run so far: fuel, emissions, SOC, shortage, trace miss and the energy audit.
    pub fn summary(&self) -> PowertrainSummary {
        let t = &self.totals;
        let map = self.engine.map();
        let lhv = map.fuel_lower_heating_value_j_per_g();
        let km = t.distance_m / 1000.0;
        let per_km = |g: f64| if km > 0.0 { g / km } else { 0.0 };
        let l_per_100km = |g: f64| {
            if km > 0.0 {
                g / map.fuel_density_g_per_l() / km * 100.0
            } else {
                0.0
            }
        };
        let mut audit = self.audit;
        audit.kinetic_energy_change_j = self.kinetic_energy_j() - self.kinetic_start_j;
        let audit = audit.close();
        let engine_eff = if audit.fuel_energy_j > 0.0 {
            t.positive_brake_work_j / audit.fuel_energy_j
        } else {
            0.0
        };
        let (soc_start, soc_end, correction_g, v_min, v_max) = match &self.kind {
            Kind::Hev(h) => {
                let e = &h.electric;
                let (s0, s1) = (h.soc_start, e.soc());
                let delta_j = (s0 - s1) * e.capacity_a_s() * e.voc_v(0.5 * (s0 + s1));
                let path = if t.generator_input_j > 0.0 {
                    t.charge_stored_j / t.generator_input_j
                } else {
                    0.0
                };
                let g = audit::soc_correction_fuel_g(delta_j, engine_eff, path, lhv);
                let finite = |v: f64| v.is_finite().then_some(v);
                (
                    Some(s0),
                    Some(s1),
                    g,
                    finite(t.voltage_min_v),
                    finite(t.voltage_max_v),
                )
            }
            Kind::Conventional => (None, None, 0.0, None, None),
        };
        let thermal = self.engine.thermal();
        PowertrainSummary {
            kind: if self.is_hev() {
                "parallel_hev"
            } else {
                "conventional"
            },
            duration_s: t.time_s,
            distance_km: km,
            fuel_l_per_100km: l_per_100km(t.fuel_g),
            fuel_g: t.fuel_g,
            hc_g_per_km: per_km(t.tailpipe_g[0]),
            co_g_per_km: per_km(t.tailpipe_g[1]),
            nox_g_per_km: per_km(t.tailpipe_g[2]),
            engine_out_hc_g_per_km: per_km(t.engine_out_g[0]),
            engine_out_co_g_per_km: per_km(t.engine_out_g[1]),
            engine_out_nox_g_per_km: per_km(t.engine_out_g[2]),
            soc_start,
            soc_end,
            fuel_l_per_100km_soc_corrected: l_per_100km(t.fuel_g + correction_g),
            soc_correction_fuel_g: correction_g,
            shortage_energy_j: t.shortage_j,
            shortage_time_s: t.shortage_time_s,
            engine_deficit_energy_j: t.engine_deficit_j,
            trace_miss_s: self.trace.miss_time_s(),
            trace_speed_error_max_m_per_s: self.trace.worst_m_per_s(),
            catalyst_light_off_s: thermal.light_off_time_s(),
            hc_g: t.tailpipe_g[0],
            co_g: t.tailpipe_g[1],
            nox_g: t.tailpipe_g[2],
            engine_on_time_s: t.engine_on_time_s,
            engine_mean_efficiency: engine_eff,
            engine_temp_end_c: thermal.engine_temp_c(),
            catalyst_temp_end_c: thermal.catalyst_temp_c(),
            battery_voltage_min_v: v_min,
            battery_voltage_max_v: v_max,
            battery_limited_time_s: t.battery_limited_time_s,
            as_supply_energy_j: audit.as_supply_j,
            audit,
        }
    }

    /// Channel names (with units) for the recorder, in the order [`Powertrain::channel_values`] writes
    /// them. The HEV adds the motor, battery and bus channels.
    pub fn channel_names(&self) -> Vec<&'static str> {
        let mut names = COMMON_CHANNELS.to_vec();
        if self.is_hev() {
            names.extend_from_slice(&HEV_CHANNELS);
        }
        names
    }

    /// Append the values of `step` in the order of [`Powertrain::channel_names`] (no allocation once `out`
    /// has the capacity).
    pub fn channel_values(&self, step: &PowertrainStep, out: &mut Vec<f64>) {
        let e = &step.engine;
        out.extend_from_slice(&[
            step.gear as f64,
            step.vehicle_speed_m_per_s,
            step.wheel_power_w,
            if e.on { 1.0 } else { 0.0 },
            e.speed_rad_per_s,
            e.demand_n_m,
            e.torque_n_m,
            e.fuel_g_per_s,
            e.engine_out_g_per_s[0],
            e.engine_out_g_per_s[1],
            e.engine_out_g_per_s[2],
            e.thermal.tailpipe_g_per_s[0],
            e.thermal.tailpipe_g_per_s[1],
            e.thermal.tailpipe_g_per_s[2],
            e.thermal.engine_temp_c,
            e.thermal.catalyst_temp_c,
            step.clutch_slip_power_w,
            step.friction_brake_power_w,
            step.shortage_power_w,
            step.as_power_w,
            step.trace_speed_error_m_per_s,
        ]);
        if self.is_hev() {
            out.extend_from_slice(&[
                step.motor_speed_rad_per_s,
                step.motor_torque_n_m,
                step.motor_power_w,
                step.battery.current_a,
                step.battery.voltage_v,
                step.soc,
                step.bus_power_w,
            ]);
        }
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

/// Channels of both vehicles.
const COMMON_CHANNELS: [&str; 21] = [
    "gear",
    "vehicle_speed_m_per_s",
    "wheel_power_w",
    "engine_on",
    "engine_speed_rad_per_s",
    "engine_torque_demand_n_m",
    "engine_torque_n_m",
    "fuel_g_per_s",
    "hc_engine_out_g_per_s",
    "co_engine_out_g_per_s",
    "nox_engine_out_g_per_s",
    "hc_tailpipe_g_per_s",
    "co_tailpipe_g_per_s",
    "nox_tailpipe_g_per_s",
    "engine_temp_c",
    "catalyst_temp_c",
    "clutch_slip_power_w",
    "friction_brake_power_w",
    "shortage_power_w",
    "as_power_w",
    "trace_speed_error_m_per_s",
];

/// The HEV's additional channels.
const HEV_CHANNELS: [&str; 7] = [
    "motor_speed_rad_per_s",
    "motor_torque_n_m",
    "motor_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "bus_power_w",
];

/// Names of the values a step checks for finiteness, in its order.
const FINITE_CHECKED: [&str; 11] = [
    "wheel_power_w",
    "engine_torque_n_m",
    "fuel_g_per_s",
    "engine_temp_c",
    "catalyst_temp_c",
    "hc_tailpipe_g_per_s",
    "motor_power_w",
    "battery_current_a",
    "soc",
    "shortage_power_w",
    "friction_brake_power_w",
];

/// The [`Error::Diverged`] at `t_s` naming the first non-finite of `values` (in [`FINITE_CHECKED`]'s
/// order).
#[cold]
#[inline(never)]
fn diverged(t_s: f64, values: &[f64; 11]) -> Error {
    let i = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Error::Diverged {
        t_s,
        channel: FINITE_CHECKED[i].to_string(),
    }
}

/// Drive a whole cycle at step `dt_s` (the last step is shortened to end on the cycle's end) with no AS
/// load and return the summary. For tests, docs and powertrain-only runs.
pub fn run_cycle(pt: &mut Powertrain, cycle: &DriveCycle, dt_s: f64) -> Result<PowertrainSummary> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(input_error(
            "dt_s",
            format!("must be in (0, inf) s, got {dt_s}"),
        ));
    }
    let duration = cycle.duration_s();
    let n = ((duration / dt_s) - 1e-9).ceil().max(0.0) as u64;
    for k in 0..n {
        let t0 = k as f64 * dt_s;
        let t1 = ((k + 1) as f64 * dt_s).min(duration);
        if t1 <= t0 {
            continue;
        }
        pt.step(
            t1 - t0,
            cycle.speed_m_per_s(t0),
            cycle.speed_m_per_s(t1),
            AsLoad::default(),
        )?;
    }
    Ok(pt.summary())
}

#[cfg(test)]
mod tests;
