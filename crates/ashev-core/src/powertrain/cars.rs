//! The two cars' specs, `conventional:` and `parallel_hev:` under `powertrain:` ([`super::spec`]): the
//! engine side both compose ([`EngineSideSpec`]), what the HEV adds, their defaults and range checks, and
//! their flat YAML forms (the engine-side keys sit directly in the car's mapping, written once here for
//! both forms).

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::powertrain::driveline::ShiftSpec;
use crate::powertrain::engine::thermal_spec::ThermalSpec;
use crate::powertrain::strategy::spec::StrategySpec;

/// The allowed state of charge at the start of an HEV run, `[low, high]`: the range of
/// `parallel_hev.soc_initial`, which the zero-ΔSOC iteration keeps its guesses in.
pub const SOC_INITIAL_RANGE: [f64; 2] = [0.05, 0.95];

/// The most battery modules in series (`parallel_hev.modules`).
const MODULES_MAX: u32 = 1000;

/// `soc` checked against [`SOC_INITIAL_RANGE`], as the key `soc_initial`.
pub fn check_soc_initial(soc: f64) -> check::Check {
    let [low, high] = SOC_INITIAL_RANGE;
    check::in_range("soc_initial", soc, low, high, "")
}

fn default_engine() -> String {
    "fc_si41_emis".to_string()
}
fn default_catalyst() -> String {
    "ex_si_cc".to_string()
}
fn default_gearbox() -> String {
    "tx_5spd".to_string()
}
fn default_motor() -> String {
    "mc_ac75".to_string()
}
fn default_battery() -> String {
    "ess_pb25".to_string()
}

/// The engine side both cars share: engine, catalyst, gearbox and shift schedule, thermal start, idle,
/// the engine's lag, mechanical accessories and the trace tolerance. In YAML its keys sit directly in the
/// car's mapping (`conventional: {engine: .., idle_speed_rad_per_s: ..}`).
#[derive(Debug, Clone, PartialEq)]
pub struct EngineSideSpec {
    /// Engine map: a built-in name or a file relative to the scenario (default `fc_si41_emis`).
    pub engine: String,
    /// Scale the engine by torque to this peak power, kW, in (0, 1000] (default: unscaled, 41 kW).
    pub engine_power_kw: Option<f64>,
    /// Catalyst map (default `ex_si_cc`, close-coupled).
    pub catalyst: String,
    /// Gearbox (default `tx_5spd`).
    pub gearbox: String,
    /// Shift schedule.
    pub shift: ShiftSpec,
    /// Start temperatures and thermal options (default: cold start at 20 °C).
    pub thermal: ThermalSpec,
    /// Engine idle speed, rad/s, in (0, 300] (default 84, ≈ 800 rpm).
    pub idle_speed_rad_per_s: f64,
    /// Time constant of the engine's torque response, s, in [0, 10] (default 0.2; 0 = instantaneous).
    pub engine_time_constant_s: f64,
    /// Mechanical accessory load on the engine while it runs, W, in [0, 20000] (default 700 for the
    /// conventional car, ADVISOR `ACC_CONV`; 0 for the HEV, `ACC_HYBRID`).
    pub accessory_mech_power_w: f64,
    /// Trace-miss tolerance: the estimated speed error above which the car counts as off the trace,
    /// km/h, in (0, 50] (default 2).
    pub trace_tolerance_kmh: f64,
}

impl EngineSideSpec {
    /// The study's engine side with `accessory_mech_power_w` on the crankshaft.
    fn with_accessories(accessory_mech_power_w: f64) -> Self {
        Self {
            engine: default_engine(),
            engine_power_kw: None,
            catalyst: default_catalyst(),
            gearbox: default_gearbox(),
            shift: ShiftSpec::default(),
            thermal: ThermalSpec::default(),
            idle_speed_rad_per_s: 84.0,
            engine_time_constant_s: 0.2,
            accessory_mech_power_w,
            trace_tolerance_kmh: 2.0,
        }
    }

    /// Range checks; `field` relative to the car's mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        for (f, v) in [
            ("engine", &self.engine),
            ("catalyst", &self.catalyst),
            ("gearbox", &self.gearbox),
        ] {
            if v.trim().is_empty() {
                return Err(Invalid::new(
                    f,
                    "must name a built-in map or a file, got an empty string",
                ));
            }
        }
        if let Some(p) = self.engine_power_kw {
            check::in_range_open_low("engine_power_kw", p, 0.0, 1000.0, "kW")?;
        }
        self.shift.validate().map_err(|e| e.within("shift"))?;
        self.thermal.validate().map_err(|e| e.within("thermal"))?;
        check::in_range_open_low(
            "idle_speed_rad_per_s",
            self.idle_speed_rad_per_s,
            0.0,
            300.0,
            "rad/s",
        )?;
        check::in_range(
            "engine_time_constant_s",
            self.engine_time_constant_s,
            0.0,
            10.0,
            "s",
        )?;
        check::in_range(
            "accessory_mech_power_w",
            self.accessory_mech_power_w,
            0.0,
            20_000.0,
            "W",
        )?;
        check::in_range_open_low(
            "trace_tolerance_kmh",
            self.trace_tolerance_kmh,
            0.0,
            50.0,
            "km/h",
        )
    }
}

/// The conventional car (docs/MODEL.md §7.8): the engine side alone. Read from YAML through its flat file form
/// (the engine-side keys directly in `conventional:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(from = "RawConventionalSpec", into = "RawConventionalSpec")]
pub struct ConventionalSpec {
    /// Engine, catalyst, gearbox, thermal start, accessories (default 700 W mechanical).
    pub engine_side: EngineSideSpec,
}

impl Default for ConventionalSpec {
    fn default() -> Self {
        Self {
            engine_side: EngineSideSpec::with_accessories(700.0),
        }
    }
}

/// The parallel HEV (docs/MODEL.md §8): the conventional car's engine side plus a motor on the engine shaft
/// through the torque coupler, a battery, an electrical bus and an energy-management strategy. Read from
/// YAML through its flat file form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(from = "RawHevSpec", into = "RawHevSpec")]
pub struct HevSpec {
    /// Engine, catalyst, gearbox, thermal start (its ambient is also the battery's temperature); no
    /// mechanical accessories by default (ADVISOR `ACC_HYBRID`).
    pub engine_side: EngineSideSpec,
    /// Electrical accessory load on the bus, W, in [0, 20000] (default 700, ADVISOR `ACC_HYBRID`).
    pub accessory_elec_power_w: f64,
    /// Motor map (default `mc_ac75`).
    pub motor: String,
    /// Scale the motor by torque to this continuous peak power, kW, in (0, 1000] (default 13.5).
    pub motor_power_kw: f64,
    /// Time constant of the motor's torque response, s, in [0, 1] (default 0.01; 0 = instantaneous).
    pub motor_time_constant_s: f64,
    /// Motor speed / engine-shaft speed of the lossless torque coupler, in (0, 20] (default 1.7368,
    /// ADVISOR `TC_DUMMY`).
    pub torque_coupler_ratio: f64,
    /// Battery module (default `ess_pb25`).
    pub battery: String,
    /// Modules in series, in [1, 1000] (default 14).
    pub modules: u32,
    /// State of charge at the start, in [0.05, 0.95] (default 0.65, the middle of the 0.6-0.7 band).
    pub soc_initial: f64,
    /// Energy-management strategy (default `{fuzzy: {}}`: the fuzzy controller with ADVISOR's efficiency
    /// rule base on the peak-efficiency line; `{baseline: {}}` for the simple electric-assist strategy).
    pub strategy: StrategySpec,
}

impl Default for HevSpec {
    fn default() -> Self {
        Self {
            engine_side: EngineSideSpec::with_accessories(0.0),
            accessory_elec_power_w: 700.0,
            motor: default_motor(),
            motor_power_kw: 13.5,
            motor_time_constant_s: 0.01,
            torque_coupler_ratio: 1.7368,
            battery: default_battery(),
            modules: 14,
            soc_initial: 0.65,
            strategy: StrategySpec::default(),
        }
    }
}

impl ConventionalSpec {
    /// Range checks; `field` relative to the `conventional` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.engine_side.validate()
    }
}

impl HevSpec {
    /// Range checks; `field` relative to the `parallel_hev` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.engine_side.validate()?;
        check::in_range(
            "accessory_elec_power_w",
            self.accessory_elec_power_w,
            0.0,
            20_000.0,
            "W",
        )?;
        for (f, v) in [("motor", &self.motor), ("battery", &self.battery)] {
            if v.trim().is_empty() {
                return Err(Invalid::new(
                    f,
                    "must name a built-in map or a file, got an empty string",
                ));
            }
        }
        check::in_range_open_low("motor_power_kw", self.motor_power_kw, 0.0, 1000.0, "kW")?;
        check::in_range(
            "motor_time_constant_s",
            self.motor_time_constant_s,
            0.0,
            1.0,
            "s",
        )?;
        check::in_range_open_low(
            "torque_coupler_ratio",
            self.torque_coupler_ratio,
            0.0,
            20.0,
            "",
        )?;
        if !(1..=MODULES_MAX).contains(&self.modules) {
            return Err(Invalid::new(
                "modules",
                format!(
                    "must be an integer in [1, {MODULES_MAX}], got {}",
                    self.modules
                ),
            ));
        }
        check_soc_initial(self.soc_initial)?;
        self.strategy.validate().map_err(|e| e.within("strategy"))
    }
}

/// The flat file form of a car: the engine-side keys written once here, with the car's own keys after
/// `accessory_mech_power_w` (`$mid`) and after `trace_tolerance_kmh` (`$tail`), in the order the
/// mapping has always listed them. Each form's defaults are its car's.
macro_rules! raw_car_spec {
    ($(#[$doc:meta])* $raw:ident for $spec:ident = $expecting:literal { $($mid:tt)* } { $($tail:tt)* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
        #[serde(default, deny_unknown_fields, expecting = $expecting)]
        struct $raw {
            engine: String,
            #[serde(skip_serializing_if = "Option::is_none")]
            engine_power_kw: Option<f64>,
            catalyst: String,
            gearbox: String,
            shift: ShiftSpec,
            thermal: ThermalSpec,
            idle_speed_rad_per_s: f64,
            engine_time_constant_s: f64,
            accessory_mech_power_w: f64,
            $($mid)*
            trace_tolerance_kmh: f64,
            $($tail)*
        }

        impl Default for $raw {
            fn default() -> Self {
                $spec::default().into()
            }
        }
    };
}

raw_car_spec! {
    /// The YAML form of [`ConventionalSpec`].
    RawConventionalSpec for ConventionalSpec = "struct ConventionalSpec" {} {}
}

raw_car_spec! {
    /// The YAML form of [`HevSpec`].
    RawHevSpec for HevSpec = "struct HevSpec" {
        accessory_elec_power_w: f64,
    } {
        motor: String,
        motor_power_kw: f64,
        motor_time_constant_s: f64,
        torque_coupler_ratio: f64,
        battery: String,
        modules: u32,
        soc_initial: f64,
        strategy: StrategySpec,
    }
}

/// The engine side of a flat file form (the same keys in both).
macro_rules! engine_side_of {
    ($r:expr) => {
        EngineSideSpec {
            engine: $r.engine,
            engine_power_kw: $r.engine_power_kw,
            catalyst: $r.catalyst,
            gearbox: $r.gearbox,
            shift: $r.shift,
            thermal: $r.thermal,
            idle_speed_rad_per_s: $r.idle_speed_rad_per_s,
            engine_time_constant_s: $r.engine_time_constant_s,
            accessory_mech_power_w: $r.accessory_mech_power_w,
            trace_tolerance_kmh: $r.trace_tolerance_kmh,
        }
    };
}

/// A flat file form from an engine side and the car's own keys.
macro_rules! raw_of {
    ($raw:ident, $e:expr, { $($own:tt)* }) => {{
        let e: EngineSideSpec = $e;
        $raw {
            engine: e.engine,
            engine_power_kw: e.engine_power_kw,
            catalyst: e.catalyst,
            gearbox: e.gearbox,
            shift: e.shift,
            thermal: e.thermal,
            idle_speed_rad_per_s: e.idle_speed_rad_per_s,
            engine_time_constant_s: e.engine_time_constant_s,
            accessory_mech_power_w: e.accessory_mech_power_w,
            trace_tolerance_kmh: e.trace_tolerance_kmh,
            $($own)*
        }
    }};
}

impl From<RawConventionalSpec> for ConventionalSpec {
    fn from(r: RawConventionalSpec) -> Self {
        ConventionalSpec {
            engine_side: engine_side_of!(r),
        }
    }
}

impl From<ConventionalSpec> for RawConventionalSpec {
    fn from(c: ConventionalSpec) -> Self {
        raw_of!(RawConventionalSpec, c.engine_side, {})
    }
}

impl From<RawHevSpec> for HevSpec {
    fn from(r: RawHevSpec) -> Self {
        HevSpec {
            accessory_elec_power_w: r.accessory_elec_power_w,
            motor: r.motor,
            motor_power_kw: r.motor_power_kw,
            motor_time_constant_s: r.motor_time_constant_s,
            torque_coupler_ratio: r.torque_coupler_ratio,
            battery: r.battery,
            modules: r.modules,
            soc_initial: r.soc_initial,
            strategy: r.strategy,
            engine_side: engine_side_of!(r),
        }
    }
}

impl From<HevSpec> for RawHevSpec {
    fn from(h: HevSpec) -> Self {
        raw_of!(RawHevSpec, h.engine_side, {
            accessory_elec_power_w: h.accessory_elec_power_w,
            motor: h.motor,
            motor_power_kw: h.motor_power_kw,
            motor_time_constant_s: h.motor_time_constant_s,
            torque_coupler_ratio: h.torque_coupler_ratio,
            battery: h.battery,
            modules: h.modules,
            soc_initial: h.soc_initial,
            strategy: h.strategy,
        })
    }
}
