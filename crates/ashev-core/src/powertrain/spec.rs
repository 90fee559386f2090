//! What the user writes under `powertrain:` in a scenario, with the documented defaults (DESIGN §1, §5, §6)
//! and the range checks.
//!
//! ```yaml
//! powertrain: {conventional: {}}                  # the study's conventional car
//! powertrain:
//!   conventional: {engine: fc_si41_emis, catalyst: ex_si_cc, gearbox: tx_5spd, thermal: {start: hot}}
//! powertrain:
//!   parallel_hev: {motor: mc_ac75, motor_power_kw: 13.5, battery: ess_pb25, modules: 14,
//!                  soc_initial: 0.65, strategy: {fuzzy: {rule_base: fuzzy_efficiency, soc_low: 0.6, soc_high: 0.7}}}
//! powertrain:
//!   parallel_hev: {strategy: {baseline: {}}}       # the baseline strategy, for comparison
//! ```
//!
//! The outer mapping has exactly one key. serde_yaml 0.9 cannot read externally tagged enums written as
//! maps, so it is read through a struct of options and checked by `try_from`; the inner mappings are plain
//! structs with `#[serde(default, deny_unknown_fields)]`, so type errors keep their field path and an
//! omitted key takes its default. Values are checked by [`PowertrainSpec::validate`], whose
//! [`Invalid::field`] is relative to the `powertrain` mapping (`conventional.idle_speed_rad_per_s`,
//! `parallel_hev.strategy.baseline.soc_high`, ...).

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::powertrain::checked::{present_or_default, Checked};
use crate::powertrain::engine::thermal::{StartCondition, ThermalSpec};
use crate::powertrain::strategy::StrategySpec;

/// ADVISOR's speed-dependent shift speeds for a 5-speed box (`PTC_CONV.m`, `tx_spd_dep_upshift`), km/h.
pub const DEFAULT_UPSHIFT_KMH: [f64; 4] = [24.0, 40.0, 64.0, 75.0];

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

/// The gear-shift schedule: vehicle-speed thresholds with hysteresis.
///
/// Gear `g` shifts up to `g + 1` when the step's mean vehicle speed reaches `upshift_kmh[g-1]`, and down
/// to `g - 1` when it falls below `upshift_kmh[g-2] - hysteresis_kmh`. Standing still selects first gear.
/// With `kickdown` a lower gear is taken under full load (see [`super::driveline`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShiftSpec {
    /// Upshift speeds, km/h, one per gear change (gear count − 1 values), strictly increasing, in (0, 400].
    /// Default: ADVISOR's `tx_spd_dep_upshift` for 5 gears, 24 / 40 / 64 / 75 km/h; required for other
    /// gear counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub upshift_kmh: Option<Vec<f64>>,
    /// Downshift happens this much below the upshift speed, km/h, in [0, first upshift speed) (default 5).
    pub hysteresis_kmh: f64,
    /// Go down a gear when the wheels ask for more than the scheduled gear can give (default true; see
    /// [`super::driveline`]).
    pub kickdown: bool,
}

impl Default for ShiftSpec {
    fn default() -> Self {
        Self {
            upshift_kmh: None,
            hysteresis_kmh: 5.0,
            kickdown: true,
        }
    }
}

impl ShiftSpec {
    /// Range checks; `field` relative to the `shift` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range("hysteresis_kmh", self.hysteresis_kmh, 0.0, 100.0, "km/h")?;
        if let Some(up) = &self.upshift_kmh {
            for (i, &v) in up.iter().enumerate() {
                check::in_range_open_low(&format!("upshift_kmh[{i}]"), v, 0.0, 400.0, "km/h")?;
                if i > 0 && v <= up[i - 1] {
                    return Err(Invalid::new(
                        format!("upshift_kmh[{i}]"),
                        format!(
                            "upshift speeds must be strictly increasing, but {v} follows {}",
                            up[i - 1]
                        ),
                    ));
                }
            }
            if let Some(&first) = up.first() {
                if self.hysteresis_kmh >= first {
                    return Err(Invalid::new(
                        "hysteresis_kmh",
                        format!(
                            "must be below the first upshift speed ({first} km/h), got {}",
                            self.hysteresis_kmh
                        ),
                    ));
                }
            }
        } else if self.hysteresis_kmh >= DEFAULT_UPSHIFT_KMH[0] {
            return Err(Invalid::new(
                "hysteresis_kmh",
                format!(
                    "must be below the first upshift speed ({} km/h), got {}",
                    DEFAULT_UPSHIFT_KMH[0], self.hysteresis_kmh
                ),
            ));
        }
        Ok(())
    }

    /// The upshift speeds for a gearbox of `gear_count` gears, km/h, or why there are none.
    pub fn upshift_for(&self, gear_count: usize) -> Result<Vec<f64>, Invalid> {
        let up = match &self.upshift_kmh {
            Some(v) => v.clone(),
            None if gear_count == 5 => DEFAULT_UPSHIFT_KMH.to_vec(),
            None if gear_count == 1 => Vec::new(),
            None => {
                return Err(Invalid::new(
                    "upshift_kmh",
                    format!(
                        "has no default for a {gear_count}-speed gearbox: give {} upshift speeds",
                        gear_count - 1
                    ),
                ))
            }
        };
        if up.len() + 1 != gear_count {
            return Err(Invalid::new(
                "upshift_kmh",
                format!(
                    "needs one speed per gear change of the {gear_count}-speed gearbox ({}), got {}",
                    gear_count - 1,
                    up.len()
                ),
            ));
        }
        Ok(up)
    }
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

/// The conventional car (DESIGN §5): the engine side alone. Read from YAML through its flat file form
/// (the engine-side keys directly in `conventional:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

/// The parallel HEV (DESIGN §5, §6): the conventional car's engine side plus a motor on the engine shaft
/// through the torque coupler, a battery, an electrical bus and an energy-management strategy. Read from
/// YAML through its flat file form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
        if self.modules == 0 || self.modules > 1000 {
            return Err(Invalid::new(
                "modules",
                format!("must be an integer in [1, 1000], got {}", self.modules),
            ));
        }
        check::in_range("soc_initial", self.soc_initial, 0.05, 0.95, "")?;
        self.strategy.validate().map_err(|e| e.within("strategy"))
    }
}

/// The flat file form of a car: the engine-side keys written once here, with the car's own keys after
/// `accessory_mech_power_w` (`$mid`) and after `trace_tolerance_kmh` (`$tail`), in the order the
/// mapping has always listed them. Each form's defaults are its car's.
macro_rules! raw_car_spec {
    ($(#[$doc:meta])* $raw:ident for $spec:ident { $($mid:tt)* } { $($tail:tt)* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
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
    RawConventionalSpec for ConventionalSpec {} {}
}

raw_car_spec! {
    /// The YAML form of [`HevSpec`].
    RawHevSpec for HevSpec {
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

/// What the user writes under `powertrain:` (see the module docs). Every field has its default, so
/// `powertrain: {conventional: {}}` is the study's conventional car and `powertrain: {parallel_hev: {}}` its
/// HEV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawPowertrainSpec", into = "RawPowertrainSpec")]
pub enum PowertrainSpec {
    /// Engine-only car.
    Conventional(ConventionalSpec),
    /// Parallel hybrid.
    ParallelHev(HevSpec),
}

impl Default for PowertrainSpec {
    /// The study's conventional car.
    fn default() -> Self {
        PowertrainSpec::Conventional(ConventionalSpec::default())
    }
}

/// The YAML shape of [`PowertrainSpec`]: exactly one of the keys.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPowertrainSpec {
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    conventional: Option<ConventionalSpec>,
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    parallel_hev: Option<HevSpec>,
}

impl TryFrom<RawPowertrainSpec> for PowertrainSpec {
    type Error = String;
    fn try_from(r: RawPowertrainSpec) -> Result<Self, String> {
        match (r.conventional, r.parallel_hev) {
            (Some(c), None) => Ok(PowertrainSpec::Conventional(c)),
            (None, Some(h)) => Ok(PowertrainSpec::ParallelHev(h)),
            (c, h) => Err(format!(
                "a powertrain needs exactly one of the keys `conventional`, `parallel_hev`, got {}",
                if c.is_some() && h.is_some() {
                    "both"
                } else {
                    "none"
                }
            )),
        }
    }
}

impl From<PowertrainSpec> for RawPowertrainSpec {
    fn from(s: PowertrainSpec) -> Self {
        match s {
            PowertrainSpec::Conventional(c) => RawPowertrainSpec {
                conventional: Some(c),
                parallel_hev: None,
            },
            PowertrainSpec::ParallelHev(h) => RawPowertrainSpec {
                conventional: None,
                parallel_hev: Some(h),
            },
        }
    }
}

impl PowertrainSpec {
    /// Range checks; [`Invalid::field`] is relative to the `powertrain` mapping, e.g.
    /// `conventional.engine_time_constant_s` or `parallel_hev.strategy.baseline.soc_low`.
    pub fn validate(&self) -> Result<(), Invalid> {
        match self {
            PowertrainSpec::Conventional(c) => c.validate().map_err(|e| e.within("conventional")),
            PowertrainSpec::ParallelHev(h) => h.validate().map_err(|e| e.within("parallel_hev")),
        }
    }

    /// [`PowertrainSpec::validate`], and the spec as checked for [`super::Powertrain::build`].
    pub fn check(&self) -> Result<Checked<'_, Self>, Invalid> {
        Checked::after(self, self.validate())
    }

    /// The engine side of either vehicle.
    pub fn engine_side(&self) -> &EngineSideSpec {
        match self {
            PowertrainSpec::Conventional(c) => &c.engine_side,
            PowertrainSpec::ParallelHev(h) => &h.engine_side,
        }
    }

    /// Short description for tables, e.g. `conventional fc_si41_emis, tx_5spd, cold start` or
    /// `parallel HEV fc_si41_emis + mc_ac75 13.5 kW, 14 × ess_pb25, fuzzy fuzzy_efficiency, hot start`.
    pub fn describe(&self) -> String {
        fn start(t: &ThermalSpec) -> &'static str {
            match t.start {
                StartCondition::Cold => "cold start",
                StartCondition::Hot => "hot start",
            }
        }
        fn engine(name: &str, kw: Option<f64>) -> String {
            match kw {
                Some(p) => format!("{name} scaled to {p} kW"),
                None => name.to_string(),
            }
        }
        let e = self.engine_side();
        match self {
            PowertrainSpec::Conventional(_) => format!(
                "conventional {}, {}, {}",
                engine(&e.engine, e.engine_power_kw),
                e.gearbox,
                start(&e.thermal)
            ),
            PowertrainSpec::ParallelHev(h) => format!(
                "parallel HEV {} + {} {} kW, {} × {}, {}, {}",
                engine(&e.engine, e.engine_power_kw),
                h.motor,
                h.motor_power_kw,
                h.modules,
                h.battery,
                h.strategy.describe(),
                start(&e.thermal)
            ),
        }
    }

    /// The thermal settings of either vehicle.
    pub fn thermal(&self) -> &ThermalSpec {
        &self.engine_side().thermal
    }

    /// `true` for the parallel HEV.
    pub fn is_hev(&self) -> bool {
        matches!(self, PowertrainSpec::ParallelHev(_))
    }
}
