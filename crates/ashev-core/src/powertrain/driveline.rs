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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shifts_follow_the_speed_table_with_hysteresis() {
        let mut s = ShiftSchedule::new(&[24.0, 40.0, 64.0, 75.0], 5.0, true);
        let kmh = |v: f64| v / 3.6;
        let any = |_: usize| Some(1e9);
        assert_eq!(s.select(kmh(10.0), 0.0, any), 0);
        assert_eq!(s.select(kmh(23.9), 0.0, any), 0);
        assert_eq!(s.select(kmh(24.0), 0.0, any), 1);
        // Back to 22 km/h: still second (downshift below 19 km/h).
        assert_eq!(s.select(kmh(22.0), 0.0, any), 1);
        assert_eq!(s.select(kmh(18.9), 0.0, any), 0);
        // Skipping gears in one step.
        assert_eq!(s.select(kmh(80.0), 0.0, any), 4);
        assert_eq!(s.select(kmh(71.0), 0.0, any), 4);
        assert_eq!(s.select(kmh(69.0), 0.0, any), 3);
        assert_eq!(s.select(kmh(30.0), 0.0, any), 1);
        assert_eq!(s.select(0.0, 0.0, any), 0);
    }

    #[test]
    fn kickdown_takes_a_lower_gear_under_full_load_and_releases_with_hysteresis() {
        let mut s = ShiftSchedule::new(&[24.0, 40.0, 64.0, 75.0], 5.0, true);
        let v = 70.0 / 3.6; // scheduled: 4th (index 3)
                            // Capacity rises in lower gears (faster engine); first gear over-speeds.
        let cap = |g: usize| [None, Some(32e3), Some(30e3), Some(22e3), Some(17e3)][g];
        assert_eq!(s.select(v, 10e3, cap), 3);
        assert_eq!(s.select(v, 25e3, cap), 2);
        // More than any gear can give: the one that gives most, never the over-speeding one.
        assert_eq!(s.select(v, 40e3, cap), 1);
        // Demand falls: back up one gear per step once below 85 % of the next gear's capacity.
        assert_eq!(s.select(v, 27e3, cap), 1);
        assert_eq!(s.select(v, 25e3, cap), 2);
        assert_eq!(s.select(v, 18e3, cap), 3);
        assert_eq!(s.scheduled_gear_index(), 3);
        let mut off = ShiftSchedule::new(&[24.0, 40.0, 64.0, 75.0], 5.0, false);
        off.select(v, 0.0, cap);
        assert_eq!(off.select(v, 40e3, cap), 3);
    }

    #[test]
    fn gearbox_flow_is_reversible_and_lossy() {
        let eta = 0.95;
        let t = input_torque_for(1000.0, 100.0, eta);
        assert!((output_power(t * 100.0, eta) - 1000.0).abs() < 1e-9);
        let t = input_torque_for(-1000.0, 100.0, eta);
        assert!((t * 100.0 - -950.0).abs() < 1e-9);
        assert!((output_power(t * 100.0, eta) - -1000.0).abs() < 1e-9);
        assert_eq!(input_torque_for(500.0, 0.0, eta), 0.0);
    }

    #[test]
    fn clutch_modes() {
        assert_eq!(ClutchMode::select(100.0, 84.0, -5.0), ClutchMode::Engaged);
        assert_eq!(ClutchMode::select(50.0, 84.0, 5.0), ClutchMode::Slipping);
        assert_eq!(ClutchMode::select(50.0, 84.0, 0.0), ClutchMode::Open);
        assert_eq!(ClutchMode::select(0.0, 84.0, 0.0), ClutchMode::Open);
    }
}
