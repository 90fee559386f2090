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
use crate::powertrain::engine::thermal::{StartCondition, ThermalSpec};
use crate::powertrain::strategy::StrategySpec;

pub(crate) use crate::units::KMH_PER_M_PER_S;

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

/// The conventional car (DESIGN §5): engine, catalyst, gearbox, mechanical accessories.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConventionalSpec {
    /// Engine map: a built-in name or a file relative to the scenario (default `fc_si41_emis`).
    pub engine: String,
    /// Scale the engine by torque to this peak power, kW, in (0, 1000] (default: unscaled, 41 kW).
    #[serde(skip_serializing_if = "Option::is_none")]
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
    /// Mechanical accessory load on the engine, W, in [0, 20000] (default 700, ADVISOR `ACC_CONV`).
    pub accessory_mech_power_w: f64,
    /// Trace-miss tolerance: the estimated speed error above which the car counts as off the trace,
    /// km/h, in (0, 50] (default 2).
    pub trace_tolerance_kmh: f64,
}

impl Default for ConventionalSpec {
    fn default() -> Self {
        Self {
            engine: default_engine(),
            engine_power_kw: None,
            catalyst: default_catalyst(),
            gearbox: default_gearbox(),
            shift: ShiftSpec::default(),
            thermal: ThermalSpec::default(),
            idle_speed_rad_per_s: 84.0,
            engine_time_constant_s: 0.2,
            accessory_mech_power_w: 700.0,
            trace_tolerance_kmh: 2.0,
        }
    }
}

/// The parallel HEV (DESIGN §5, §6): the conventional driveline plus a motor on the engine shaft through
/// the torque coupler, a battery, an electrical bus and an energy-management strategy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HevSpec {
    /// Engine map (default `fc_si41_emis`).
    pub engine: String,
    /// Scale the engine by torque to this peak power, kW, in (0, 1000] (default: unscaled).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine_power_kw: Option<f64>,
    /// Catalyst map (default `ex_si_cc`).
    pub catalyst: String,
    /// Gearbox (default `tx_5spd`).
    pub gearbox: String,
    /// Shift schedule.
    pub shift: ShiftSpec,
    /// Start temperatures and thermal options (default: cold start at 20 °C).
    pub thermal: ThermalSpec,
    /// Engine idle speed, rad/s, in (0, 300] (default 84).
    pub idle_speed_rad_per_s: f64,
    /// Time constant of the engine's torque response, s, in [0, 10] (default 0.2).
    pub engine_time_constant_s: f64,
    /// Mechanical accessory load on the engine while it runs, W, in [0, 20000] (default 0, ADVISOR
    /// `ACC_HYBRID`).
    pub accessory_mech_power_w: f64,
    /// Electrical accessory load on the bus, W, in [0, 20000] (default 700, ADVISOR `ACC_HYBRID`).
    pub accessory_elec_power_w: f64,
    /// Trace-miss tolerance, km/h, in (0, 50] (default 2).
    pub trace_tolerance_kmh: f64,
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
        let c = ConventionalSpec::default();
        Self {
            engine: c.engine,
            engine_power_kw: None,
            catalyst: c.catalyst,
            gearbox: c.gearbox,
            shift: c.shift,
            thermal: c.thermal,
            idle_speed_rad_per_s: c.idle_speed_rad_per_s,
            engine_time_constant_s: c.engine_time_constant_s,
            accessory_mech_power_w: 0.0,
            accessory_elec_power_w: 700.0,
            trace_tolerance_kmh: c.trace_tolerance_kmh,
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

/// The engine-side settings both vehicles share (a view, so both specs are checked by the same code).
#[derive(Debug, Clone, Copy)]
pub(crate) struct EngineSide<'a> {
    pub engine: &'a str,
    pub engine_power_kw: Option<f64>,
    pub catalyst: &'a str,
    pub gearbox: &'a str,
    pub shift: &'a ShiftSpec,
    pub thermal: &'a ThermalSpec,
    pub idle_speed_rad_per_s: f64,
    pub engine_time_constant_s: f64,
    pub accessory_mech_power_w: f64,
    pub trace_tolerance_kmh: f64,
}

impl EngineSide<'_> {
    fn validate(&self) -> Result<(), Invalid> {
        for (f, v) in [
            ("engine", self.engine),
            ("catalyst", self.catalyst),
            ("gearbox", self.gearbox),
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

impl ConventionalSpec {
    pub(crate) fn engine_side(&self) -> EngineSide<'_> {
        EngineSide {
            engine: &self.engine,
            engine_power_kw: self.engine_power_kw,
            catalyst: &self.catalyst,
            gearbox: &self.gearbox,
            shift: &self.shift,
            thermal: &self.thermal,
            idle_speed_rad_per_s: self.idle_speed_rad_per_s,
            engine_time_constant_s: self.engine_time_constant_s,
            accessory_mech_power_w: self.accessory_mech_power_w,
            trace_tolerance_kmh: self.trace_tolerance_kmh,
        }
    }

    /// Range checks; `field` relative to the `conventional` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.engine_side().validate()
    }
}

impl HevSpec {
    pub(crate) fn engine_side(&self) -> EngineSide<'_> {
        EngineSide {
            engine: &self.engine,
            engine_power_kw: self.engine_power_kw,
            catalyst: &self.catalyst,
            gearbox: &self.gearbox,
            shift: &self.shift,
            thermal: &self.thermal,
            idle_speed_rad_per_s: self.idle_speed_rad_per_s,
            engine_time_constant_s: self.engine_time_constant_s,
            accessory_mech_power_w: self.accessory_mech_power_w,
            trace_tolerance_kmh: self.trace_tolerance_kmh,
        }
    }

    /// Range checks; `field` relative to the `parallel_hev` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.engine_side().validate()?;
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

/// Deserialise a key that is present as `Some`, a present null (`conventional:`) as the default.
pub(crate) fn present_or_default<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de> + Default,
{
    Ok(Some(Option::<T>::deserialize(d)?.unwrap_or_default()))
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
        match self {
            PowertrainSpec::Conventional(c) => format!(
                "conventional {}, {}, {}",
                engine(&c.engine, c.engine_power_kw),
                c.gearbox,
                start(&c.thermal)
            ),
            PowertrainSpec::ParallelHev(h) => format!(
                "parallel HEV {} + {} {} kW, {} × {}, {}, {}",
                engine(&h.engine, h.engine_power_kw),
                h.motor,
                h.motor_power_kw,
                h.modules,
                h.battery,
                h.strategy.describe(),
                start(&h.thermal)
            ),
        }
    }

    /// The thermal settings of either vehicle.
    pub fn thermal(&self) -> &ThermalSpec {
        match self {
            PowertrainSpec::Conventional(c) => &c.thermal,
            PowertrainSpec::ParallelHev(h) => &h.thermal,
        }
    }

    /// `true` for the parallel HEV.
    pub fn is_hev(&self) -> bool {
        matches!(self, PowertrainSpec::ParallelHev(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<PowertrainSpec, serde_yaml::Error> {
        serde_yaml::from_str(text)
    }

    #[test]
    fn empty_mappings_are_the_studys_cars() {
        let c = parse("conventional: {}").unwrap();
        assert_eq!(c, PowertrainSpec::Conventional(ConventionalSpec::default()));
        c.validate().unwrap();
        assert_eq!(parse("conventional:").unwrap(), c);
        let h = parse("parallel_hev: {}").unwrap();
        assert_eq!(h, PowertrainSpec::ParallelHev(HevSpec::default()));
        assert_eq!(parse("parallel_hev: ~").unwrap(), h);
        h.validate().unwrap();
        let PowertrainSpec::ParallelHev(h) = h else {
            unreachable!()
        };
        assert_eq!(h.modules, 14);
        assert_eq!(h.motor_power_kw, 13.5);
        assert_eq!(h.soc_initial, 0.65);
        assert_eq!(h.accessory_elec_power_w, 700.0);
        assert_eq!(h.torque_coupler_ratio, 1.7368);
    }

    #[test]
    fn values_are_read_and_round_trip() {
        let s = parse(
            "conventional: {engine: fc_si41_emis, engine_power_kw: 10, thermal: {start: hot}, \
             shift: {upshift_kmh: [20, 35, 60, 80], hysteresis_kmh: 3}}",
        )
        .unwrap();
        s.validate().unwrap();
        let PowertrainSpec::Conventional(c) = &s else {
            panic!()
        };
        assert_eq!(c.engine_power_kw, Some(10.0));
        assert_eq!(c.thermal.start, StartCondition::Hot);
        assert_eq!(c.shift.hysteresis_kmh, 3.0);
        let back: PowertrainSpec =
            serde_yaml::from_str(&serde_yaml::to_string(&s).unwrap()).unwrap();
        assert_eq!(s, back);
        let h = parse("parallel_hev: {strategy: {baseline: {soc_low: 0.5}}}").unwrap();
        let back: PowertrainSpec =
            serde_yaml::from_str(&serde_yaml::to_string(&h).unwrap()).unwrap();
        assert_eq!(h, back);
        assert!(h.describe().contains("parallel HEV"), "{}", h.describe());
        assert!(s.describe().contains("scaled to 10 kW"), "{}", s.describe());
    }

    #[test]
    fn shape_errors_name_the_key() {
        let e = parse("conventional: {}\nparallel_hev: {}").unwrap_err();
        assert!(e.to_string().contains("exactly one"), "{e}");
        let e = parse("{}").unwrap_err();
        assert!(e.to_string().contains("got none"), "{e}");
        let e = parse("series_hev: {}").unwrap_err();
        assert!(e.to_string().contains("series_hev"), "{e}");
        let e = parse("conventional: {idle_rpm: 800}").unwrap_err();
        assert!(e.to_string().contains("idle_rpm"), "{e}");
        let e = parse("conventional: {thermal: {start: lukewarm}}").unwrap_err();
        assert!(e.to_string().contains("lukewarm"), "{e}");
        let e = parse("parallel_hev: {modules: -3}").unwrap_err();
        assert!(e.to_string().contains("modules"), "{e}");
    }

    #[test]
    fn out_of_range_values_are_refused_with_their_path() {
        let cases = [
            (
                "conventional: {idle_speed_rad_per_s: -1}",
                "conventional.idle_speed_rad_per_s",
                "(0, 300]",
            ),
            (
                "conventional: {engine_time_constant_s: 20}",
                "conventional.engine_time_constant_s",
                "[0, 10]",
            ),
            (
                "conventional: {engine_power_kw: 0}",
                "conventional.engine_power_kw",
                "(0, 1000]",
            ),
            (
                "conventional: {accessory_mech_power_w: .nan}",
                "conventional.accessory_mech_power_w",
                "[0, 20000]",
            ),
            (
                "conventional: {thermal: {ambient_c: 90}}",
                "conventional.thermal.ambient_c",
                "[-40, 50]",
            ),
            (
                "conventional: {shift: {upshift_kmh: [24, 20, 64, 75]}}",
                "conventional.shift.upshift_kmh[1]",
                "strictly increasing",
            ),
            (
                "conventional: {shift: {hysteresis_kmh: 30}}",
                "conventional.shift.hysteresis_kmh",
                "below the first upshift",
            ),
            ("conventional: {engine: ''}", "conventional.engine", "empty"),
            (
                "parallel_hev: {soc_initial: 1.5}",
                "parallel_hev.soc_initial",
                "[0.05, 0.95]",
            ),
            (
                "parallel_hev: {modules: 0}",
                "parallel_hev.modules",
                "[1, 1000]",
            ),
            (
                "parallel_hev: {motor_power_kw: -13.5}",
                "parallel_hev.motor_power_kw",
                "(0, 1000]",
            ),
            (
                "parallel_hev: {torque_coupler_ratio: 0}",
                "parallel_hev.torque_coupler_ratio",
                "(0, 20]",
            ),
            (
                "parallel_hev: {strategy: {baseline: {soc_low: 0.8, soc_high: 0.7}}}",
                "parallel_hev.strategy.baseline.soc_high",
                "above soc_low",
            ),
            (
                "parallel_hev: {strategy: {baseline: {min_torque_fraction: 2}}}",
                "parallel_hev.strategy.baseline.min_torque_fraction",
                "[0, 1]",
            ),
        ];
        for (text, field, msg) in cases {
            let e = parse(text)
                .unwrap_or_else(|e| panic!("{text}: {e}"))
                .validate()
                .unwrap_err();
            assert_eq!(e.field, field, "{text}");
            assert!(e.message.contains(msg), "{text}: {}", e.message);
        }
    }

    #[test]
    fn shift_speeds_must_match_the_gear_count() {
        let s = ShiftSpec::default();
        assert_eq!(s.upshift_for(5).unwrap(), DEFAULT_UPSHIFT_KMH.to_vec());
        assert_eq!(s.upshift_for(4).unwrap_err().field, "upshift_kmh");
        let s = ShiftSpec {
            upshift_kmh: Some(vec![20.0, 40.0]),
            hysteresis_kmh: 2.0,
            kickdown: true,
        };
        assert_eq!(s.upshift_for(3).unwrap(), vec![20.0, 40.0]);
        let e = s.upshift_for(5).unwrap_err();
        assert!(e.message.contains("got 2"), "{}", e.message);
    }
}
