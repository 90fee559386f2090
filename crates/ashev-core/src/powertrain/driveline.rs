//! Gearbox and clutch: the speed-based shift schedule with hysteresis, the gearbox's power flow with its
//! efficiency, and the clutch modes.
//!
//! # Shift schedule
//! Gear `g` (1-based) shifts up when the step's mean vehicle speed reaches `up[g-1]` and down when it
//! falls below `up[g-2] − hysteresis` (ADVISOR's speed-dependent table for the 5-speed box: 24 / 40 / 64 /
//! 75 km/h; ashev adds the hysteresis, default 5 km/h, so that a speed hovering at a threshold does not
//! hunt). Several gears may change in one step. At a standstill the box is in first gear.
//!
//! **Kickdown** (on by default): a speed schedule alone keeps the engine slow in a high gear under full
//! load (at 40-80 km/h it offers 15-23 kW of the engine's 41 kW), so, like ADVISOR's load-based shifting,
//! the box goes down a gear (several if needed, one per step) when the wheels ask for more than the
//! current gear can give at this speed and a lower gear can give more without over-speeding the engine;
//! it comes back up one gear per step once the demand is below [`KICKDOWN_RELEASE_FRACTION`] of what the
//! next higher gear can give.
//!
//! # Gearbox flow
//! One efficiency `η` for every gear and both directions: power into the gearbox `P_in` gives
//! `η P_in` at the wheels when driving (`P_in ≥ 0`) and `P_in / η` is taken from the wheels when they drive
//! the shaft (`P_in < 0`); the loss is `P_in − P_out ≥ 0` either way.
//!
//! # Clutch
//! Between the engine and the gearbox input (in the HEV: and the torque coupler with the motor).
//! - **Engaged** when the input shaft turns at least at idle speed: the engine turns with the shaft.
//! - **Slipping** at launch: the shaft is below idle but needs positive torque; the engine holds idle
//!   speed and the clutch passes the engine's torque, dissipating `T (ω_engine − ω_shaft)`.
//! - **Open** when the shaft is below idle and needs no positive torque (standstill, braking to a stop):
//!   the engine idles on its own loads; friction brakes do all the braking.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;

/// How the clutch works this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ClutchMode {
    /// Engine and shaft turn together.
    Engaged,
    /// Launch: engine at idle, shaft slower, torque passed through the slipping clutch.
    Slipping,
    /// Engine declutched, idling (or off).
    #[default]
    Open,
}

impl ClutchMode {
    /// The mode for a running engine with the input shaft at `shaft_speed` that must deliver `torque`.
    pub fn select(shaft_speed_rad_per_s: f64, idle_speed_rad_per_s: f64, torque_n_m: f64) -> Self {
        if shaft_speed_rad_per_s >= idle_speed_rad_per_s {
            ClutchMode::Engaged
        } else if torque_n_m > 0.0 {
            ClutchMode::Slipping
        } else {
            ClutchMode::Open
        }
    }
}

/// A kicked-down gearbox shifts back up once the demand is below this fraction of the next higher
/// gear's capacity.
pub const KICKDOWN_RELEASE_FRACTION: f64 = 0.85;

/// Vehicle-speed shift schedule with hysteresis and kickdown (see the module docs); holds the scheduled
/// gear and the kickdown depth.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftSchedule {
    up_m_per_s: Vec<f64>,
    down_m_per_s: Vec<f64>,
    gear_index: usize,
    kickdown: bool,
    kick: usize,
}

impl ShiftSchedule {
    /// `upshift_kmh` (one per gear change, increasing), `hysteresis_kmh` (≥ 0, below the first) and
    /// whether to kick down.
    pub fn new(upshift_kmh: &[f64], hysteresis_kmh: f64, kickdown: bool) -> Self {
        let up_m_per_s: Vec<f64> = upshift_kmh.iter().map(|v| v / 3.6).collect();
        let down_m_per_s = up_m_per_s
            .iter()
            .map(|v| v - hysteresis_kmh / 3.6)
            .collect();
        Self {
            up_m_per_s,
            down_m_per_s,
            gear_index: 0,
            kickdown,
            kick: 0,
        }
    }

    /// `true` if the box kicks down when the wheels ask for more than the gear in use gives.
    pub fn kickdown(&self) -> bool {
        self.kickdown
    }

    /// The gear the speed schedule asks for (0 = first gear), before kickdown.
    pub fn scheduled_gear_index(&self) -> usize {
        self.gear_index
    }

    /// Update the gear for mean vehicle speed `v` and wheel power `p_wheel_w`, and return the gear index in
    /// use (0 = first gear). `capacity(g)` is the largest wheel power gear `g` can give at this speed (≥ 0),
    /// or `None` if it would over-speed the engine. A demand ≤ 0 is within any gear's capacity, so it asks
    /// for none.
    pub fn select(
        &mut self,
        speed_m_per_s: f64,
        p_wheel_w: f64,
        capacity: impl Fn(usize) -> Option<f64>,
    ) -> usize {
        let g = self.scheduled(speed_m_per_s);
        if !self.kickdown || speed_m_per_s <= 0.0 {
            self.kick = 0;
            return g;
        }
        let mut k = self.kick.min(g);
        // Release one gear when the next higher one has room to spare.
        if k > 0 {
            // A negative demand is below 85 % of any capacity (≥ 0).
            if p_wheel_w < 0.0 {
                k -= 1;
            } else {
                match capacity(g - k + 1) {
                    Some(p) if p_wheel_w < KICKDOWN_RELEASE_FRACTION * p => k -= 1,
                    None => k -= 1,
                    _ => {}
                }
            }
        }
        // Kick down while the gear in use cannot give the demand and the next lower one gives more.
        // A demand ≤ 0 is within the gear in use (capacity ≥ 0): no kickdown, no capacity needed.
        while k < g && p_wheel_w > 0.0 {
            let here = capacity(g - k).unwrap_or(0.0);
            if p_wheel_w <= here {
                break;
            }
            match capacity(g - k - 1) {
                Some(lower) if lower > here => k += 1,
                _ => break,
            }
        }
        self.kick = k;
        g - k
    }

    /// The speed schedule with hysteresis alone.
    fn scheduled(&mut self, speed_m_per_s: f64) -> usize {
        if speed_m_per_s <= 0.0 {
            self.gear_index = 0;
            return 0;
        }
        let mut g = self.gear_index;
        while g < self.up_m_per_s.len() && speed_m_per_s >= self.up_m_per_s[g] {
            g += 1;
        }
        while g > 0 && speed_m_per_s < self.down_m_per_s[g - 1] {
            g -= 1;
        }
        self.gear_index = g;
        g
    }
}

/// Gearbox input torque that delivers the mean wheel power `p_wheel_w` at input speed `w_in`, N·m
/// (0 when the shaft stands still).
pub fn input_torque_for(p_wheel_w: f64, input_speed_rad_per_s: f64, efficiency: f64) -> f64 {
    if input_speed_rad_per_s <= 0.0 {
        return 0.0;
    }
    let p_in = if p_wheel_w >= 0.0 {
        p_wheel_w / efficiency
    } else {
        p_wheel_w * efficiency
    };
    p_in / input_speed_rad_per_s
}

/// Power at the wheels for power `p_in_w` into the gearbox, W (see the module docs).
pub fn output_power(p_in_w: f64, efficiency: f64) -> f64 {
    if p_in_w >= 0.0 {
        p_in_w * efficiency
    } else {
        p_in_w / efficiency
    }
}

/// Where the torque the sources gave goes once it has passed the gearbox (stage 5 of a step): to the
/// wheels as asked, to the friction brakes (more than a braking step needs), surplus (more than a driving
/// step needs) or short (less). Powers are step means, W.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelBalance {
    /// Gearbox losses, W (≥ 0 driving).
    pub gearbox_loss_w: f64,
    /// Taken by the friction brakes, W (≥ 0).
    pub friction_w: f64,
    /// Delivered beyond a driving demand, W (≥ 0).
    pub surplus_w: f64,
    /// Missing at the wheels, W (≥ 0).
    pub shortage_w: f64,
}

impl WheelBalance {
    /// For a wheel demand `demand_w` (W) and `torque_n_m` at the gearbox input (the sources' torque less
    /// the input shaft's inertia) at `input_speed_rad_per_s`, through efficiency `efficiency`.
    #[inline]
    pub fn of(demand_w: f64, torque_n_m: f64, input_speed_rad_per_s: f64, efficiency: f64) -> Self {
        let p_in = torque_n_m * input_speed_rad_per_s;
        let p_out = output_power(p_in, efficiency);
        let mismatch_w = p_out - demand_w;
        let (friction_w, surplus_w, shortage_w) = if mismatch_w >= 0.0 {
            if demand_w <= 0.0 {
                (mismatch_w, 0.0, 0.0)
            } else {
                (0.0, mismatch_w, 0.0)
            }
        } else {
            (0.0, 0.0, -mismatch_w)
        };
        Self {
            gearbox_loss_w: p_in - p_out,
            friction_w,
            surplus_w,
            shortage_w,
        }
    }
}

/// ADVISOR's speed-dependent shift speeds for a 5-speed box (`PTC_CONV.m`, `tx_spd_dep_upshift`), km/h.
pub const DEFAULT_UPSHIFT_KMH: [f64; 4] = [24.0, 40.0, 64.0, 75.0];

/// The gear-shift schedule: vehicle-speed thresholds with hysteresis.
///
/// Gear `g` shifts up to `g + 1` when the step's mean vehicle speed reaches `upshift_kmh[g-1]`, and down
/// to `g - 1` when it falls below `upshift_kmh[g-2] - hysteresis_kmh`. Standing still selects first gear.
/// With `kickdown` a lower gear is taken under full load (see [`ShiftSchedule`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
