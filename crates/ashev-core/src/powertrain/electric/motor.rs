//! Motor (with inverter) maps: efficiency over speed × torque in both quadrants, the torque limits, and the
//! electrical power ADVISOR derives from them.
//!
//! # Electrical power
//! [`MotorMap::electrical_power_w`] follows ADVISOR's loss method (`MC_AC75.m`), evaluated once at load time:
//! at grid points with T > 0 and ω > 0 the loss is `(1/η − 1)·T·ω`; losses are mirrored about zero torque
//! (so generating losses are the motoring losses at the same |T|, and the stored negative-torque
//! efficiencies are not used); the zero-torque column takes the losses of the lowest positive torque; a
//! zero-speed row takes those of the lowest positive speed. Electrical power = `T·ω + loss` at each grid
//! point, bilinear between them. This needs a torque axis symmetric about zero that contains zero.
//!
//! # Scaling
//! [`MotorMap::scaled_by_torque`] multiplies the torque axis and both torque limits by one factor at the
//! same speeds (ADVISOR's `mc_trq_scale`); the efficiency map is unchanged at the scaled torques, so losses
//! and electrical power scale by the same factor. Mass and inertia are scaled with it too (ashev's choice:
//! in proportion to power); current and voltage limits are left as they are.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::map_file::{self, check_each, check_grid, MapHeader, MapInfo};
use crate::numerics::table::{Cell1, Extrapolation, Table1, Table2};

/// Thermal data of the motor (values reached through a validated [`MotorMap`] have been checked).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorThermal {
    /// Specific heat of the motor, J/(kg·K) (> 0).
    pub specific_heat_j_per_kg_k: f64,
    /// Coolant thermostat temperature, °C (finite).
    pub thermostat_c: f64,
    /// Surface area, m² (≥ 0; ADVISOR scales it by (mass / 91 kg)^0.7).
    pub surface_area_m2: f64,
}

/// A motor map file as written, not yet checked (the raw twin of [`MotorMap`]).
///
/// The efficiency map is rows = `speed_rad_per_s`, columns = `torque_n_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotorMap {
    /// The header every map file shares (version, name, description, provenance).
    #[serde(flatten)]
    pub header: MapHeader,
    /// Speed axis, rad/s, strictly increasing, ≥ 0.
    pub speed_rad_per_s: Vec<f64>,
    /// Torque axis, N·m, strictly increasing, symmetric about zero and containing zero.
    pub torque_n_m: Vec<f64>,
    /// Efficiency (mechanical out / electrical in when motoring), in (0, 1].
    pub efficiency: Vec<Vec<f64>>,
    /// Continuous motoring torque limit at each speed of the axis, N·m (≥ 0, ≤ the largest torque).
    pub torque_max_n_m: Vec<f64>,
    /// Continuous generating torque limit at each speed (the most negative torque), N·m (≤ 0, ≥ the
    /// smallest torque).
    pub torque_min_n_m: Vec<f64>,
    /// Short-time (peak) torque as a multiple of the continuous limits (≥ 1).
    pub overtorque_factor: f64,
    /// Controller current limit, A (> 0).
    pub current_max_a: f64,
    /// Lowest controller voltage, V (> 0).
    pub voltage_min_v: f64,
    /// Rotor inertia, kg·m² (≥ 0).
    pub inertia_kg_m2: f64,
    /// Mass of motor and inverter, kg (≥ 0).
    pub mass_kg: f64,
    /// Thermal data.
    pub thermal: MotorThermal,
}

/// A validated motor map. Built by [`MotorMap::new`] or deserialised from a map file
/// (see [`crate::map_file::load`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawMotorMap", into = "RawMotorMap")]
pub struct MotorMap {
    info: MapInfo,
    efficiency: Table2,
    electrical_power_w: Table2,
    torque_max_n_m: Table1,
    torque_min_n_m: Table1,
    /// The two torque limit curves share their speed axis (one search serves both).
    limits_share_axis: bool,
    overtorque_factor: f64,
    current_max_a: f64,
    voltage_min_v: f64,
    inertia_kg_m2: f64,
    mass_kg: f64,
    thermal: MotorThermal,
}

crate::map_file::component_map!(MotorMap, RawMotorMap, Motor);

/// Index of the zero torque; the axis must be symmetric about it (relative tolerance 1e-9).
fn zero_torque_index(torque: &[f64]) -> Result<usize, Invalid> {
    let n = torque.len();
    let scale = torque.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    let tol = 1e-9 * scale;
    for j in 0..n {
        let mirror = torque[n - 1 - j];
        if (torque[j] + mirror).abs() > tol {
            return Err(Invalid::new(
                format!("torque_n_m[{j}]"),
                format!(
                    "the torque axis must be symmetric about zero (ADVISOR's loss method mirrors the \
                     motoring losses), but {} is not the negative of torque_n_m[{}] = {mirror}",
                    torque[j],
                    n - 1 - j
                ),
            ));
        }
    }
    // Symmetric and strictly increasing: an odd count has zero in the middle, an even one has no zero.
    if n.is_multiple_of(2) {
        return Err(Invalid::new(
            "torque_n_m",
            "must contain zero torque (an odd number of breakpoints, symmetric about 0)",
        ));
    }
    Ok(n / 2)
}

/// ADVISOR's electrical input power map from the efficiency map (see the module docs).
fn electrical_power_grid(eff: &Table2, zero: usize) -> Result<Table2, Invalid> {
    let speed = eff.x();
    let torque = eff.y();
    let nt = torque.len();
    // Index of the row whose losses a speed row uses: zero speed takes the lowest positive speed.
    let loss_row = |i: usize| if speed[i] > 0.0 { i } else { i + 1 };
    // Index of the positive-torque column whose losses a column uses.
    let loss_col = |j: usize| {
        if j > zero {
            j
        } else if j == zero {
            zero + 1
        } else {
            nt - 1 - j
        }
    };
    map_file::derived_grid("electrical_power_w", eff, |i, j| {
        let (li, lj) = (loss_row(i), loss_col(j));
        let loss = (1.0 / eff.at(li, lj) - 1.0) * torque[lj] * speed[li];
        torque[j] * speed[i] + loss
    })
}

impl MotorMap {
    /// Check a raw motor map and build the validated one (derives the electrical power map). Errors name
    /// the field with its index, e.g. `efficiency[3][4]`.
    pub fn new(raw: RawMotorMap) -> Result<Self, Invalid> {
        let info = MapInfo::from_header(raw.header)?;
        let speed = raw.speed_rad_per_s;
        let torque = raw.torque_n_m;
        let efficiency = map_file::grid(
            "speed_rad_per_s",
            &speed,
            "torque_n_m",
            &torque,
            "efficiency",
            raw.efficiency,
        )?;
        check_each("speed_rad_per_s", &speed, |f, v| {
            check::non_negative(f, v, "rad/s")
        })?;
        let zero = zero_torque_index(&torque)?;
        check_grid("efficiency", &efficiency, |f, v| {
            check::in_range_open_low(f, v, 0.0, 1.0, "")
        })?;
        let t_top = torque[torque.len() - 1];
        let tol = 1e-9 * t_top;
        let torque_max_n_m = map_file::curve(
            "speed_rad_per_s",
            &speed,
            "torque_max_n_m",
            raw.torque_max_n_m,
        )?;
        check_each("torque_max_n_m", torque_max_n_m.y(), |f, v| {
            check::in_range(f, v, 0.0, t_top + tol, "N·m (up to the largest torque_n_m)")
        })?;
        let torque_min_n_m = map_file::curve(
            "speed_rad_per_s",
            &speed,
            "torque_min_n_m",
            raw.torque_min_n_m,
        )?;
        check_each("torque_min_n_m", torque_min_n_m.y(), |f, v| {
            check::in_range(
                f,
                v,
                torque[0] - tol,
                0.0,
                "N·m (down to the smallest torque_n_m)",
            )
        })?;
        check::in_range(
            "overtorque_factor",
            raw.overtorque_factor,
            1.0,
            f64::MAX,
            "",
        )?;
        check::positive("current_max_a", raw.current_max_a, "A")?;
        check::positive("voltage_min_v", raw.voltage_min_v, "V")?;
        check::non_negative("inertia_kg_m2", raw.inertia_kg_m2, "kg·m²")?;
        check::non_negative("mass_kg", raw.mass_kg, "kg")?;
        let t = &raw.thermal;
        let w = |e: Invalid| e.within("thermal");
        check::positive(
            "specific_heat_j_per_kg_k",
            t.specific_heat_j_per_kg_k,
            "J/(kg K)",
        )
        .map_err(w)?;
        check::finite("thermostat_c", t.thermostat_c, "°C").map_err(w)?;
        check::non_negative("surface_area_m2", t.surface_area_m2, "m²").map_err(w)?;

        let electrical_power_w = electrical_power_grid(&efficiency, zero)?;
        let limits_share_axis = torque_max_n_m.same_axis(&torque_min_n_m);
        Ok(Self {
            limits_share_axis,
            info,
            efficiency,
            electrical_power_w,
            torque_max_n_m,
            torque_min_n_m,
            overtorque_factor: raw.overtorque_factor,
            current_max_a: raw.current_max_a,
            voltage_min_v: raw.voltage_min_v,
            inertia_kg_m2: raw.inertia_kg_m2,
            mass_kg: raw.mass_kg,
            thermal: raw.thermal,
        })
    }

    /// The file form of this map.
    pub fn to_raw(&self) -> RawMotorMap {
        RawMotorMap {
            header: self.info.header(),
            speed_rad_per_s: self.speed_axis_rad_per_s().to_vec(),
            torque_n_m: self.torque_axis_n_m().to_vec(),
            efficiency: map_file::rows(&self.efficiency),
            torque_max_n_m: self.torque_max_n_m.y().to_vec(),
            torque_min_n_m: self.torque_min_n_m.y().to_vec(),
            overtorque_factor: self.overtorque_factor,
            current_max_a: self.current_max_a,
            voltage_min_v: self.voltage_min_v,
            inertia_kg_m2: self.inertia_kg_m2,
            mass_kg: self.mass_kg,
            thermal: self.thermal.clone(),
        }
    }

    /// Name, description and provenance.
    pub fn info(&self) -> &MapInfo {
        &self.info
    }

    /// Speed breakpoints, rad/s.
    pub fn speed_axis_rad_per_s(&self) -> &[f64] {
        self.efficiency.x()
    }

    /// Torque breakpoints, N·m.
    pub fn torque_axis_n_m(&self) -> &[f64] {
        self.efficiency.y()
    }

    /// Highest speed of the map, rad/s.
    pub fn speed_max_rad_per_s(&self) -> f64 {
        let s = self.speed_axis_rad_per_s();
        s[s.len() - 1]
    }

    /// Stored efficiency at `(speed, torque)`: bilinear, edge value outside. Note the placeholders at zero
    /// speed and zero torque; power flows should use [`MotorMap::electrical_power_w`].
    pub fn efficiency(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.efficiency.eval(speed_rad_per_s, torque_n_m)
    }

    /// Electrical (DC) power at `(speed, torque)`, W: > 0 drawn from the bus, < 0 returned when
    /// generating. Bilinear in ADVISOR's input power map, edge value outside it: limit the torque to
    /// [`MotorMap::torque_min_n_m`]..[`MotorMap::torque_max_n_m`] first.
    pub fn electrical_power_w(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.electrical_power_w.eval(speed_rad_per_s, torque_n_m)
    }

    /// Loss at `(speed, torque)` within the map, W: electrical power − T·ω (exact between grid points,
    /// since T·ω is itself bilinear).
    pub fn loss_w(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.electrical_power_w(speed_rad_per_s, torque_n_m) - torque_n_m * speed_rad_per_s
    }

    /// The efficiency map.
    pub fn efficiency_map(&self) -> &Table2 {
        &self.efficiency
    }

    /// The electrical power map, W.
    pub fn electrical_power_map_w(&self) -> &Table2 {
        &self.electrical_power_w
    }

    /// Continuous motoring torque limit at `speed`, N·m (≥ 0; linear, edge value outside).
    pub fn torque_max_n_m(&self, speed_rad_per_s: f64) -> f64 {
        self.torque_max_n_m.eval(speed_rad_per_s)
    }

    /// Continuous generating torque limit at `speed`, N·m (≤ 0; linear, edge value outside).
    pub fn torque_min_n_m(&self, speed_rad_per_s: f64) -> f64 {
        self.torque_min_n_m.eval(speed_rad_per_s)
    }

    /// Both continuous torque limits at `speed`, (motoring max ≥ 0, generating min ≤ 0), N·m: the same
    /// values as [`MotorMap::torque_max_n_m`] and [`MotorMap::torque_min_n_m`], for one search of the speed
    /// axis when the two curves share it.
    #[inline]
    pub fn torque_limits_n_m(&self, speed_rad_per_s: f64) -> (f64, f64) {
        let (hi, lo) = (&self.torque_max_n_m, &self.torque_min_n_m);
        if self.limits_share_axis {
            let c = hi.locate(speed_rad_per_s);
            (hi.eval_at(c), lo.eval_at(c))
        } else {
            (hi.eval(speed_rad_per_s), lo.eval(speed_rad_per_s))
        }
    }

    /// `true` when both torque limits lie on `axis` with clamped ends, so that a speed located on another
    /// table with that axis and clamping serves [`MotorMap::torque_limits_at`].
    pub fn limits_on_axis(&self, axis: &[f64], extrapolation: Extrapolation) -> bool {
        let (hi, lo) = (&self.torque_max_n_m, &self.torque_min_n_m);
        self.limits_share_axis
            && hi.x() == axis
            && hi.extrapolation() == extrapolation
            && lo.x() == axis
            && lo.extrapolation() == extrapolation
    }

    /// [`MotorMap::torque_limits_n_m`] at a speed located on the limits' axis (see
    /// [`MotorMap::limits_on_axis`]): the same values.
    #[inline]
    pub fn torque_limits_at(&self, c: Cell1) -> (f64, f64) {
        (
            self.torque_max_n_m.eval_at(c),
            self.torque_min_n_m.eval_at(c),
        )
    }

    /// Short-time (peak) torque as a multiple of the continuous limits.
    pub fn overtorque_factor(&self) -> f64 {
        self.overtorque_factor
    }

    /// Continuous peak power, W: the largest `ω · T_max(ω)` over the speed breakpoints (ADVISOR's
    /// `max(mc_map_spd .* mc_max_trq)`).
    pub fn max_power_w(&self) -> f64 {
        let t = &self.torque_max_n_m;
        t.x()
            .iter()
            .zip(t.y())
            .map(|(w, tq)| w * tq)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Controller current limit, A.
    pub fn current_max_a(&self) -> f64 {
        self.current_max_a
    }

    /// Lowest controller voltage, V.
    pub fn voltage_min_v(&self) -> f64 {
        self.voltage_min_v
    }

    /// Rotor inertia, kg·m².
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// Mass of motor and inverter, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Thermal data.
    pub fn thermal(&self) -> &MotorThermal {
        &self.thermal
    }

    /// The same motor scaled by torque at the same speeds (ADVISOR's `mc_trq_scale`): torque axis and torque
    /// limits × `factor` (finite, > 0), efficiencies unchanged at the scaled torques; inertia and mass ×
    /// `factor` as well (ashev's choice).
    pub fn scaled_by_torque(&self, factor: f64) -> Result<Self, Invalid> {
        check::positive("torque_scale", factor, "")?;
        let mut raw = self.to_raw();
        raw.header.notes.push(format!(
            "scaled by torque: factor {factor} at the same speeds (continuous power {:.1} W → {:.1} W)",
            self.max_power_w(),
            self.max_power_w() * factor
        ));
        for t in raw
            .torque_n_m
            .iter_mut()
            .chain(raw.torque_max_n_m.iter_mut())
            .chain(raw.torque_min_n_m.iter_mut())
        {
            *t *= factor;
        }
        raw.inertia_kg_m2 *= factor;
        raw.mass_kg *= factor;
        MotorMap::new(raw)
    }

    /// The same motor scaled by torque so that its continuous peak power ([`MotorMap::max_power_w`]) is
    /// `target_w` (> 0), e.g. 13.5 kW for the study's HEV.
    pub fn scaled_to_max_power(&self, target_w: f64) -> Result<Self, Invalid> {
        check::positive("max_power_w", target_w, "W")?;
        self.scaled_by_torque(target_w / self.max_power_w())
    }
}
