//! The powertrain at full load, forward: the tractive force at the wheels and the equivalent mass of the
//! car in each gear at each speed, from the built [`Powertrain`]'s own components (engine and motor
//! torque limits, gearbox, battery limits at the SOC it holds, accessories, road load and inertias).
//!
//! # Equations (gear `g` of overall ratio `G`, efficiency `η`, wheel radius `r`, vehicle speed `v`)
//! - Gearbox input speed `ω_in = G v / r`. The clutch is engaged at `ω_in ≥ ω_idle` (the engine turns
//!   with the shaft); below idle it slips and the engine holds idle speed (as in the backward model,
//!   `driveline`), so the engine speed is `ω_e = max(ω_in, ω_idle)`.
//! - Engine torque at the shaft: its wide-open-throttle torque less the mechanical accessories,
//!   `T_e = max(T_wot(ω_e) − P_acc,mech / ω_e, 0)`; zero above the map's top speed (fuel cut).
//! - HEV: the motor's largest shaft torque at `ω_in` within its continuous curve and the battery's
//!   discharge limit at the held SOC, with the electrical accessories already on the bus
//!   ([`Electric::motor_limits_at_shaft`]); zero above the motor's top speed.
//! - Tractive force `F = (T_e + T_m) G η / r`, N.
//! - Equivalent mass `m_eq = m + J_w / r² + (J_shaft + J_e [engaged]) G² η / r²`, kg: the shaft's
//!   inertia torque `J α_in` (`α_in = G a / r`) is taken from the sources' torque before the gearbox,
//!   as the backward model books it; the slipping engine holds its speed, so its inertia is not
//!   accelerated with the car.
//! - Road force on a grade of angle `θ` (level: `θ = 0`): `½ρC_dA v² + m g (c_rr cos θ + sin θ)`, N; the
//!   rolling resistance is taken at `v = 0` too, so a car whose force at rest does not exceed it cannot
//!   move off.
//!
//! The engine's torque lag and the motor's are left out: a full-load run asks the limits throughout.

use crate::powertrain::electric::Electric;
use crate::powertrain::Powertrain;

/// Step of the forward acceleration run ([`super::runs`]), s; the battery's power limits are those over
/// a step of this length (the charge left in the pack never binds over it at mid-band SOC).
pub const STEP_S: f64 = 0.01;

/// The force and mass of one gear at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearForce {
    /// Tractive force at the wheels, N (≥ 0).
    pub tractive_n: f64,
    /// Equivalent mass of the car in this gear (car, wheels, shaft, engine when engaged), kg.
    pub equivalent_mass_kg: f64,
}

/// A built powertrain seen at full load (see the module docs).
#[derive(Debug, Clone)]
pub struct FullLoad {
    powertrain: Powertrain,
}

impl FullLoad {
    /// The full-load view of `powertrain` as built (an HEV at the SOC it holds: restart it at the SOC
    /// wanted first, [`Powertrain::restarted_at_soc`]).
    pub fn new(powertrain: Powertrain) -> Self {
        Self { powertrain }
    }

    /// The powertrain behind this view.
    pub fn powertrain(&self) -> &Powertrain {
        &self.powertrain
    }

    /// Number of gears.
    pub fn gear_count(&self) -> usize {
        self.powertrain.gearbox().gear_count()
    }

    /// Gearbox input speed in gear `gear` (0 = first) at vehicle speed `v`, rad/s.
    pub fn shaft_speed_rad_per_s(&self, gear: usize, speed_m_per_s: f64) -> f64 {
        self.powertrain.gearbox().ratios()[gear] * speed_m_per_s
            / self.powertrain.road_load().wheel_radius_m
    }

    /// `true` if gear `gear` at speed `v` turns the engine above its map's top speed.
    pub fn over_speed(&self, gear: usize, speed_m_per_s: f64) -> bool {
        self.shaft_speed_rad_per_s(gear, speed_m_per_s)
            > self.powertrain.engine().map().speed_max_rad_per_s()
    }

    /// The highest vehicle speed gear `gear` allows before the engine over-speeds, m/s.
    pub fn gear_speed_limit_m_per_s(&self, gear: usize) -> f64 {
        self.powertrain.engine().map().speed_max_rad_per_s()
            * self.powertrain.road_load().wheel_radius_m
            / self.powertrain.gearbox().ratios()[gear]
    }

    /// The engine's torque at the gearbox input at full load, N·m (see the module docs), and whether the
    /// clutch is engaged.
    fn engine_shaft_torque_n_m(&self, w_in: f64) -> (f64, bool) {
        let engine = self.powertrain.engine();
        if w_in > engine.map().speed_max_rad_per_s() {
            return (0.0, true);
        }
        let idle = engine.idle_speed_rad_per_s();
        let w_e = w_in.max(idle);
        let t = engine.torque_max_n_m(w_e) - self.powertrain.accessory_mech_power_w() / w_e;
        (t.max(0.0), w_in >= idle)
    }

    /// The HEV's motor torque at the gearbox input at full load, N·m (0 for the conventional car).
    fn motor_shaft_torque_n_m(&self, w_in: f64) -> f64 {
        let Some(e) = self.powertrain.electric() else {
            return 0.0;
        };
        if e.coupler_ratio() * w_in > e.motor().speed_max_rad_per_s() {
            return 0.0;
        }
        e.motor_limits_at_shaft(w_in, e.accessory_elec_power_w(), STEP_S)
            .0
    }

    /// Tractive force and equivalent mass in gear `gear` at speed `v`, every source at its limit.
    pub fn all_sources(&self, gear: usize, speed_m_per_s: f64) -> GearForce {
        let w_in = self.shaft_speed_rad_per_s(gear, speed_m_per_s);
        let (t_e, engaged) = self.engine_shaft_torque_n_m(w_in);
        let t_m = self.motor_shaft_torque_n_m(w_in);
        self.gear_force(gear, t_e + t_m, engaged)
    }

    /// Tractive force and equivalent mass in gear `gear` at speed `v` with the engine alone, which also
    /// carries the HEV's electrical accessories through the motor as a generator (the battery cannot
    /// for 20 minutes): the shaft torque less the generating torque whose electrical output is the
    /// accessory load ([`generating_torque_n_m`]). None where the motor cannot generate that load at
    /// this speed (a motor too small for the accessories): the battery would pay, and the engine is not
    /// alone.
    pub fn engine_alone(&self, gear: usize, speed_m_per_s: f64) -> Option<GearForce> {
        let w_in = self.shaft_speed_rad_per_s(gear, speed_m_per_s);
        let (mut t, engaged) = self.engine_shaft_torque_n_m(w_in);
        if let Some(e) = self.powertrain.electric() {
            t = (t - generating_torque_n_m(e, w_in, e.accessory_elec_power_w())?).max(0.0);
        }
        Some(self.gear_force(gear, t, engaged))
    }

    fn gear_force(&self, gear: usize, shaft_torque_n_m: f64, engaged: bool) -> GearForce {
        let pt = &self.powertrain;
        let g = pt.gearbox().ratios()[gear];
        let eta = pt.gearbox().efficiency();
        let r = pt.road_load().wheel_radius_m;
        let j = pt.shaft_inertia_kg_m2()
            + if engaged {
                pt.engine_inertia_kg_m2()
            } else {
                0.0
            };
        GearForce {
            tractive_n: shaft_torque_n_m * g * eta / r,
            equivalent_mass_kg: pt.road_load().effective_mass_kg() + j * g * g * eta / (r * r),
        }
    }

    /// Road force at speed `v` on a grade of angle `θ` (rad, uphill > 0), N (see the module docs).
    pub fn road_force_n(&self, speed_m_per_s: f64, grade_angle_rad: f64) -> f64 {
        let l = self.powertrain.road_load();
        let weight = l.mass_kg * l.gravity_m_per_s2;
        l.half_rho_cda_kg_per_m * speed_m_per_s * speed_m_per_s
            + weight
                * (l.rolling_resistance_coefficient * grade_angle_rad.cos() + grade_angle_rad.sin())
    }
}

/// The shaft torque (N·m, ≥ 0) the motor must absorb as a generator at shaft speed `w_in` for its
/// electrical output to be `power_w`: bisection on the motor's electrical power map, within its
/// continuous generating limit; 0 at a standstill or for no load). None if even the limit gives less
/// than `power_w`.
pub fn generating_torque_n_m(
    e: &Electric,
    shaft_speed_rad_per_s: f64,
    power_w: f64,
) -> Option<f64> {
    let k = e.coupler_ratio();
    let w_m = k * shaft_speed_rad_per_s;
    if power_w <= 0.0 || w_m <= 0.0 {
        return Some(0.0);
    }
    let t_limit = -e.motor().torque_min_n_m(w_m);
    let output = |t: f64| -e.motor().electrical_power_w(w_m, -t);
    if output(t_limit) < power_w {
        return None;
    }
    if output(t_limit) == power_w {
        return Some(t_limit * k);
    }
    let (mut lo, mut hi) = (0.0, t_limit);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if output(mid) < power_w {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi * k)
}
