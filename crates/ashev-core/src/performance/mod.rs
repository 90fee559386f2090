//! Vehicle performance (docs/MODEL.md §12, PNGV, the study's ref. 12): forward full-load runs of a variant's
//! powertrain, built from the same spec and components as the backward model.
//!
//! [`evaluate`] builds the variant's [`Powertrain`] (an HEV restarted at its SOC band's middle, which the
//! battery holds through the runs), views it at full load ([`full_load`]: engine and motor at their
//! torque limits, battery at its power limits, the accessories on, the road load and rotating inertias
//! of the vehicle) and runs it ([`runs`]): 0-60 mph, 40-60 mph (from the same run from rest) and
//! 0-85 mph times, the maximum speed, and the steepest grade held at 55 mph by the engine alone. Each is
//! judged against its PNGV target ([`PNGV`]). A speed the car never reaches has no time (`None`, `null`
//! in JSON), never a number.
//!
//! Room: beside `sim` (it reads a checked [`Scenario`] and builds a [`Powertrain`]); nothing below it
//! imports it. The CLI's `ashev perf` and the Python module's `ashev.performance` call [`evaluate`].

pub mod full_load;
pub mod runs;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::powertrain::{Powertrain, PowertrainSpec};
use crate::scenario::locate::locate;
use crate::scenario::Scenario;
use crate::units::{KMH_PER_MPH, KMH_PER_M_PER_S};
use full_load::FullLoad;

/// The PNGV passenger-car targets (docs/MODEL.md §12).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PngvTargets {
    /// 0-60 mph at most, s.
    pub accel_0_60mph_s: f64,
    /// 40-60 mph at most, s.
    pub accel_40_60mph_s: f64,
    /// 0-85 mph at most, s.
    pub accel_0_85mph_s: f64,
    /// Maximum speed at least, mph.
    pub max_speed_mph: f64,
    /// Grade held at 55 mph by the engine alone at least, %.
    pub grade_at_55mph_pct: f64,
}

/// The targets of docs/MODEL.md §12: 0-60 mph ≤ 12 s, 40-60 mph ≤ 5.3 s, 0-85 mph ≤ 23.4 s, maximum speed
/// ≥ 85 mph, 6.5 % held at 55 mph.
pub const PNGV: PngvTargets = PngvTargets {
    accel_0_60mph_s: 12.0,
    accel_40_60mph_s: 5.3,
    accel_0_85mph_s: 23.4,
    max_speed_mph: 85.0,
    grade_at_55mph_pct: 6.5,
};

/// Pass (true) or fail of each PNGV target; a time not reached fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct PngvPass {
    /// 0-60 mph.
    pub accel_0_60mph: bool,
    /// 40-60 mph.
    pub accel_40_60mph: bool,
    /// 0-85 mph.
    pub accel_0_85mph: bool,
    /// Maximum speed.
    pub max_speed: bool,
    /// Grade at 55 mph.
    pub grade_at_55mph: bool,
    /// Every target.
    pub all: bool,
}

/// The performance of one variant (the keys of `performance.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Performance {
    /// Scenario name.
    pub scenario: String,
    /// Variant name.
    pub variant: String,
    /// `conventional` or `parallel_hev`.
    pub powertrain: String,
    /// The SOC the HEV's battery holds through the runs (its band's middle), fraction; None for the
    /// conventional car.
    pub battery_soc: Option<f64>,
    /// The test mass the runs move (docs/MODEL.md §2.5: built from the parts, or the vehicle's fixed
    /// mass), kg.
    pub test_mass_kg: f64,
    /// 0-60 mph from rest, s (None: not reached).
    pub accel_0_60mph_s: Option<f64>,
    /// 40-60 mph in the same run, s (None: 60 mph not reached).
    pub accel_40_60mph_s: Option<f64>,
    /// 0-85 mph from rest, s (None: not reached).
    pub accel_0_85mph_s: Option<f64>,
    /// Maximum speed on the level, km/h.
    pub max_speed_kmh: f64,
    /// Steepest grade held at 55 mph by the engine alone, % (None: the engine cannot hold 55 mph on the
    /// level, or the HEV's motor cannot generate the electrical accessories' load at 55 mph, so the
    /// battery would pay and the engine is not alone).
    pub grade_at_55mph_pct: Option<f64>,
    /// The gear (1 = first) that holds that grade.
    pub grade_at_55mph_gear: Option<u32>,
    /// The PNGV verdicts.
    pub pngv: PngvPass,
}

impl Performance {
    /// The PNGV verdicts of these figures.
    pub fn judge(&self) -> PngvPass {
        let at_most = |x: Option<f64>, limit: f64| x.is_some_and(|x| x <= limit);
        let t = PNGV;
        let mut p = PngvPass {
            accel_0_60mph: at_most(self.accel_0_60mph_s, t.accel_0_60mph_s),
            accel_40_60mph: at_most(self.accel_40_60mph_s, t.accel_40_60mph_s),
            accel_0_85mph: at_most(self.accel_0_85mph_s, t.accel_0_85mph_s),
            max_speed: self.max_speed_kmh >= t.max_speed_mph * KMH_PER_MPH,
            grade_at_55mph: self
                .grade_at_55mph_pct
                .is_some_and(|g| g >= t.grade_at_55mph_pct),
            all: false,
        };
        p.all = p.accel_0_60mph
            && p.accel_40_60mph
            && p.accel_0_85mph
            && p.max_speed
            && p.grade_at_55mph;
        p
    }

    /// `performance.json`'s text (keys in declaration order, `null` for a target not reached).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }
}

/// Speed in m/s of `mph`.
fn mph(mph: f64) -> f64 {
    mph * KMH_PER_MPH / KMH_PER_M_PER_S
}

/// The performance of variant `index` of `scenario` (see the module docs). Errors: a variant without
/// a powertrain, a car that cannot move off ([`Error::Scenario`] pointing at the variant's
/// `powertrain`, or the file's); a map that cannot be read (as [`Powertrain::new`]).
pub fn evaluate(scenario: &Scenario, index: usize) -> Result<Performance> {
    let v = scenario.variants.get(index).ok_or_else(|| {
        Error::argument(
            "index",
            index,
            format!(
                "must be below the scenario's {} variant(s)",
                scenario.variants.len()
            ),
        )
    })?;
    let Some(spec) = &v.spec.powertrain else {
        return Err(input_error(
            scenario,
            index,
            "powertrain",
            "the performance runs need a powertrain (`conventional` or `parallel_hev`); this variant has none",
        ));
    };
    let mut pt = Powertrain::new(spec, &v.vehicle, &scenario.base_dir)?;
    let (kind, battery_soc) = match spec {
        PowertrainSpec::Conventional(_) => ("conventional", None),
        PowertrainSpec::ParallelHev(h) => {
            let (lo, hi) = h.strategy.soc_band();
            let soc = 0.5 * (lo + hi);
            pt = pt.restarted_at_soc(soc).map_err(|e| {
                e.within("parallel_hev.strategy")
                    .within("powertrain")
                    .in_file(scenario.path.display().to_string())
            })?;
            ("parallel_hev", Some(soc))
        }
    };
    let car = FullLoad::new(pt);
    let force_at_rest = car.all_sources(0, 0.0).tractive_n;
    let resistance_at_rest = car.road_force_n(0.0, 0.0);
    if force_at_rest <= resistance_at_rest {
        return Err(input_error(
            scenario,
            index,
            "powertrain",
            &format!(
                "the car cannot move off: its full-load force at rest in first gear, {force_at_rest:.1} N, \
                 must be above the rolling resistance of its {:.1} kg, {resistance_at_rest:.1} N (a larger \
                 engine or motor, or a lighter vehicle)",
                car.powertrain().road_load().mass_kg
            ),
        ));
    }
    let v_max = runs::max_speed_m_per_s(&car);
    let times = runs::times_to_speeds(&car, &[mph(40.0), mph(60.0), mph(85.0)], v_max);
    let grade = runs::grade_at(&car, mph(55.0));
    let mut p = Performance {
        scenario: scenario.name.clone(),
        variant: v.name.clone(),
        powertrain: kind.to_string(),
        battery_soc,
        test_mass_kg: car.powertrain().mass().test_mass_kg,
        accel_0_60mph_s: times[1],
        accel_40_60mph_s: times[0].zip(times[1]).map(|(a, b)| b - a),
        accel_0_85mph_s: times[2],
        max_speed_kmh: v_max * KMH_PER_M_PER_S,
        grade_at_55mph_pct: grade.map(|g| g.0),
        grade_at_55mph_gear: grade.map(|g| g.1 as u32 + 1),
        pngv: PngvPass::default(),
    };
    p.pngv = p.judge();
    Ok(p)
}

/// An input error about `field` of variant `index`: located in the variant's entry when the file
/// declares variants (`variants[i].field`, or the entry itself when the field is inherited), else at
/// the field in the file.
fn input_error(scenario: &Scenario, index: usize, field: &str, message: &str) -> Error {
    let text = std::fs::read_to_string(&scenario.path).unwrap_or_default();
    let in_variant = format!("variants[{index}].{field}");
    let (shown, loc) = match locate(&text, &format!("variants[{index}]")) {
        Some(_) => (in_variant.clone(), locate(&text, &in_variant)),
        None => (field.to_string(), locate(&text, field)),
    };
    Error::Scenario {
        path: scenario.path.clone(),
        line: loc.map(|l| l.0),
        column: loc.map(|l| l.1),
        field: shown,
        message: message.to_string(),
    }
}

#[cfg(test)]
mod tests;
