//! The HEV's electrical side: the motor on the engine shaft through the torque coupler, the battery pack,
//! and the bus between them with the accessory (and active-suspension) loads.
//!
//! # Motor
//! Motor speed = `k ×` shaft speed (lossless coupler, ADVISOR `TC_DUMMY`, k = 1.7368); motor torque at the
//! shaft = `k ×` motor torque. Electrical power from the map ([`MotorMap::electrical_power_w`]) within the
//! continuous torque limits; a motor commanded exactly 0 N·m has its inverter off and draws nothing (the
//! map's zero-torque column holds the losses of its lowest torque). Regeneration is only offered where it
//! pays: at speeds where even the largest generating torque would draw power from the bus (near
//! standstill), the regenerative limit is 0 and the friction brakes stop the car. The torque response is
//! the exact first-order lag of [`crate::numerics::lag`] (τ default 10 ms).
//!
//! # Battery (R-int)
//! `n` modules in series ([`BatteryPack`]), at a fixed temperature (the thermal spec's ambient).
//! Terminal power `P = V_oc I − R I²`, so `I = 2P / (V_oc + √(V_oc² − 4RP))` (R = R_dis for `P ≥ 0`,
//! R_chg otherwise), terminal voltage `V = V_oc − R I`. The power is limited so that `V` stays within
//! `n ×` the module's voltage limits: discharge at most `V_min (V_oc − V_min)/R_dis` (or `V_oc²/4R_dis`,
//! the maximum-power point, if `V_min < V_oc/2`), charge at most `V_max (V_max − V_oc)/R_chg`; no discharge
//! at SOC ≤ 0, no charge at SOC ≥ 1, and over a step no more charge than fills the pack (no more discharge
//! than empties it), so the SOC stays within [0, 1]. `V_oc` and `R` are taken at the SOC at the start of
//! the step.
//! Charge: `dSOC = −I dt / Q` discharging and `−η_c I dt / Q` charging (coulombic efficiency η_c on
//! charge). Chemical power = `V_oc I` discharging, `η_c V_oc I` charging; losses = chemical − terminal
//! (the `R I²` heat plus, on charge, the coulombic loss `(1 − η_c) V_oc |I|`).
//!
//! # Bus
//! Battery terminal power = motor electrical + accessories + AS supply. The motor's limits are computed
//! with the other loads already on the bus, so only those loads alone can exceed the battery's limits;
//! then the battery gives what it can and the rest is reported (unmet load: shortage; refused charge:
//! surplus).

pub mod battery;
pub mod motor;
mod motor_power;

use crate::numerics::lag::FirstOrderLag;
use crate::powertrain::electric::battery::{BatteryPack, PackTemperature};
use crate::powertrain::electric::motor::MotorMap;
use crate::powertrain::electric::motor_power::{PowerAtSpeed, MOTOR_OFF_N_M};

pub use crate::powertrain::electric::motor_power::MotorSpeed;

/// What the battery did over one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BatteryStep {
    /// Current, A (> 0 discharging).
    pub current_a: f64,
    /// Terminal voltage, V.
    pub voltage_v: f64,
    /// Terminal power delivered (> 0) or accepted (< 0), W.
    pub terminal_w: f64,
    /// Chemical power out of the cells (< 0 when charging), W.
    pub chemical_w: f64,
    /// Losses (resistive and coulombic), W.
    pub loss_w: f64,
    /// Bus demand the battery could not deliver, W (≥ 0).
    pub unmet_w: f64,
    /// Bus charge the battery could not accept, W (≥ 0).
    pub refused_w: f64,
}

/// Motor, coupler, battery and bus (see the module docs).
#[derive(Debug, Clone)]
pub struct Electric {
    motor: MotorMap,
    pack: BatteryPack,
    coupler_ratio: f64,
    temperature_c: f64,
    /// The battery temperature located on the pack's tables (it is fixed).
    at_temperature: PackTemperature,
    capacity_a_s: f64,
    coulombic_efficiency: f64,
    /// State of charge at the start of the run.
    soc_initial: f64,
    soc: f64,
    /// Open-circuit voltage and resistances (discharge, charge) at `soc`: refreshed whenever `soc`
    /// changes, so the several uses in a step share one set of lookups.
    at_soc: PackAtSoc,
    motor_lag: FirstOrderLag,
    accessory_elec_power_w: f64,
    /// The motor's torque limits lie on its power map's speed axis: a located speed serves both.
    limits_on_power_axis: bool,
}

/// The pack's state-dependent parameters at one SOC.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PackAtSoc {
    voc_v: f64,
    r_dis_ohm: f64,
    r_chg_ohm: f64,
    /// The SOC interval of these lookups: where the next SOC's search starts.
    soc_interval: usize,
}

impl PackAtSoc {
    /// The parameters at `soc`, the SOC axis searched from the interval of `self` first (the same
    /// numbers whatever the start).
    fn at(&self, pack: &BatteryPack, soc: f64, at: &PackTemperature) -> Self {
        let ((voc_v, r_dis_ohm, r_chg_ohm), soc_interval) =
            pack.voc_and_resistances_near(at, soc, self.soc_interval);
        Self {
            voc_v,
            r_dis_ohm,
            r_chg_ohm,
            soc_interval,
        }
    }

    fn of(pack: &BatteryPack, soc: f64, at: &PackTemperature) -> Self {
        let ((voc_v, r_dis_ohm, r_chg_ohm), soc_interval) =
            pack.voc_and_resistances_near(at, soc, 0);
        Self {
            voc_v,
            r_dis_ohm,
            r_chg_ohm,
            soc_interval,
        }
    }
}

impl Electric {
    /// The electrical side with `motor` (already scaled), `pack`, coupler ratio `k`, battery temperature,
    /// initial SOC, motor time constant and the electrical accessory load.
    pub fn new(
        motor: MotorMap,
        pack: BatteryPack,
        coupler_ratio: f64,
        temperature_c: f64,
        soc_initial: f64,
        motor_time_constant_s: f64,
        accessory_elec_power_w: f64,
    ) -> Self {
        let capacity_a_s = pack.capacity_ah(temperature_c) * 3600.0;
        let coulombic_efficiency = pack.coulombic_efficiency(temperature_c);
        let at_temperature = pack.at_temperature(temperature_c);
        let at_soc = PackAtSoc::of(&pack, soc_initial, &at_temperature);
        let power_map = motor.electrical_power_map_w();
        let limits_on_power_axis = motor.limits_on_axis(power_map.x(), power_map.extrapolation());
        Self {
            at_soc,
            at_temperature,
            motor,
            pack,
            coupler_ratio,
            temperature_c,
            capacity_a_s,
            coulombic_efficiency,
            soc_initial,
            soc: soc_initial,
            motor_lag: FirstOrderLag::new(motor_time_constant_s, 0.0),
            accessory_elec_power_w,
            limits_on_power_axis,
        }
    }

    /// Start the run at `soc` instead (before the first step; a run in progress would lose its
    /// charge bookkeeping).
    pub(crate) fn restart_at_soc(&mut self, soc: f64) {
        self.soc_initial = soc;
        self.soc = soc;
        self.at_soc = PackAtSoc::of(&self.pack, soc, &self.at_temperature);
    }

    /// State of charge, fraction.
    pub fn soc(&self) -> f64 {
        self.soc
    }

    /// State of charge at the start of the run, fraction.
    pub fn soc_initial(&self) -> f64 {
        self.soc_initial
    }

    /// The battery pack.
    pub fn pack(&self) -> &BatteryPack {
        &self.pack
    }

    /// The (scaled) motor.
    pub fn motor(&self) -> &MotorMap {
        &self.motor
    }

    /// Motor speed / shaft speed.
    pub fn coupler_ratio(&self) -> f64 {
        self.coupler_ratio
    }

    /// Pack capacity, A·s.
    pub fn capacity_a_s(&self) -> f64 {
        self.capacity_a_s
    }

    /// Coulombic efficiency on charge.
    pub fn coulombic_efficiency(&self) -> f64 {
        self.coulombic_efficiency
    }

    /// Battery temperature, °C (fixed over a run).
    pub fn temperature_c(&self) -> f64 {
        self.temperature_c
    }

    /// Electrical accessory load, W.
    pub fn accessory_elec_power_w(&self) -> f64 {
        self.accessory_elec_power_w
    }

    /// Pack open-circuit voltage at `soc`, V.
    pub fn voc_v(&self, soc: f64) -> f64 {
        self.pack.voc_v(soc, self.temperature_c)
    }

    /// Battery terminal power limits at the current SOC: (largest discharge ≥ 0, largest charge ≤ 0), W.
    pub fn battery_limits_w(&self) -> (f64, f64) {
        let PackAtSoc {
            voc_v: voc,
            r_dis_ohm: r_dis,
            r_chg_ohm: r_chg,
            ..
        } = self.at_soc;
        let (v_min, v_max) = (self.pack.voltage_min_v(), self.pack.voltage_max_v());
        let discharge = if self.soc <= 0.0 || voc <= v_min {
            0.0
        } else if 2.0 * v_min >= voc {
            v_min * (voc - v_min) / r_dis
        } else {
            voc * voc / (4.0 * r_dis)
        };
        let charge = if self.soc >= 1.0 || voc >= v_max {
            0.0
        } else {
            -v_max * (v_max - voc) / r_chg
        };
        (discharge, charge)
    }

    /// Battery terminal power limits over a step of `dt_s` (> 0): [`Electric::battery_limits_w`], and
    /// within the charge left to full (to empty): at most the power whose current fills (empties) the pack
    /// exactly in this step, `I = −(1 − SOC) Q / (η_c dt)` (`I = SOC · Q / dt`) at the R-int terminal power
    /// `V_oc I − R I²`. So a step never carries the SOC past 1 (below 0), and the motor's limits, which
    /// use these, never ask the battery for charge it cannot take.
    pub fn battery_limits_over_w(&self, dt_s: f64) -> (f64, f64) {
        let (mut discharge, mut charge) = self.battery_limits_w();
        let PackAtSoc {
            voc_v: voc,
            r_dis_ohm: r_dis,
            r_chg_ohm: r_chg,
            ..
        } = self.at_soc;
        let (q, eta) = (self.capacity_a_s, self.coulombic_efficiency);
        // Skipped (no divisions) where the charge left cannot bind: the current at the charge limit is at
        // most |P|/V_oc, at the discharge limit at most 2P/V_oc (the R-int quadratic).
        if charge < 0.0 && -charge * eta * dt_s > (1.0 - self.soc) * q * voc {
            let i_full = -(1.0 - self.soc) * q / (eta * dt_s);
            charge = charge.max(voc * i_full - r_chg * i_full * i_full);
        }
        // Terminal power rises with the current up to the maximum-power point V_oc/2R only.
        if discharge > 0.0 && 2.0 * discharge * dt_s > self.soc * q * voc {
            let i_empty = self.soc * q / dt_s;
            if 2.0 * r_dis * i_empty < voc {
                discharge = discharge.min(voc * i_empty - r_dis * i_empty * i_empty);
            }
        }
        (discharge, charge)
    }

    /// Motor electrical power at shaft speed `w_in` and shaft torque `t_shaft`, W (0 with the inverter off).
    pub fn motor_power_w(&self, shaft_speed_rad_per_s: f64, shaft_torque_n_m: f64) -> f64 {
        let t = shaft_torque_n_m / self.coupler_ratio;
        if t.abs() < MOTOR_OFF_N_M {
            0.0
        } else {
            self.motor
                .electrical_power_w(self.coupler_ratio * shaft_speed_rad_per_s, t)
        }
    }

    /// Motor torque limits at the shaft, (max ≥ 0, min ≤ 0), N·m, at shaft speed `w_in` with
    /// `other_bus_load_w` (accessories, AS) already on the bus, for a step of `dt_s`: within the motor's
    /// continuous curves, the battery's power limits over the step ([`Electric::battery_limits_over_w`]),
    /// and no regeneration where it would draw power.
    ///
    /// Where the battery binds, the limit is the torque at which the motor's electrical power equals the
    /// battery's headroom, solved exactly: at the step's speed the bilinear power map is linear in torque
    /// between the torque breakpoints, so the breakpoints are walked outwards from zero torque to the
    /// interval where the power crosses the headroom and the linear equation is solved there (then checked
    /// against the lookup itself, so the limit never asks more of the battery than it allows).
    pub fn motor_limits_at_shaft(
        &self,
        shaft_speed_rad_per_s: f64,
        other_bus_load_w: f64,
        dt_s: f64,
    ) -> (f64, f64) {
        self.motor_limits_at(
            &self.motor_speed(shaft_speed_rad_per_s),
            other_bus_load_w,
            dt_s,
        )
    }

    /// Shaft speed `w_in` (≥ 0) located on the motor's maps, for [`Electric::motor_limits_at`] and
    /// [`Electric::motor_power_at`] within one step.
    pub fn motor_speed(&self, shaft_speed_rad_per_s: f64) -> MotorSpeed {
        let w_m = self.coupler_ratio * shaft_speed_rad_per_s.max(0.0);
        MotorSpeed {
            motor_speed_rad_per_s: w_m,
            at_speed: self.motor.electrical_power_map_w().locate_x(w_m),
        }
    }

    /// [`Electric::motor_power_w`] at a located speed: the same number.
    pub fn motor_power_at(&self, speed: &MotorSpeed, shaft_torque_n_m: f64) -> f64 {
        self.power_at_speed(speed).power(shaft_torque_n_m)
    }

    fn power_at_speed(&self, speed: &MotorSpeed) -> PowerAtSpeed<'_> {
        PowerAtSpeed {
            map: self.motor.electrical_power_map_w(),
            at_speed: speed.at_speed,
            k: self.coupler_ratio,
        }
    }

    /// [`Electric::motor_limits_at_shaft`] at a located speed.
    pub fn motor_limits_at(
        &self,
        speed: &MotorSpeed,
        other_bus_load_w: f64,
        dt_s: f64,
    ) -> (f64, f64) {
        self.motor_limits_within(speed, other_bus_load_w, self.battery_limits_over_w(dt_s))
    }

    /// [`Electric::motor_limits_at`] with the battery's limits over the step
    /// ([`Electric::battery_limits_over_w`]) already computed.
    pub(crate) fn motor_limits_within(
        &self,
        speed: &MotorSpeed,
        other_bus_load_w: f64,
        battery_limits_w: (f64, f64),
    ) -> (f64, f64) {
        let k = self.coupler_ratio;
        let (p_dis, p_chg) = battery_limits_w;
        let (t_max_m, t_min_m) = if self.limits_on_power_axis {
            self.motor.torque_limits_at(speed.at_speed)
        } else {
            self.motor.torque_limits_n_m(speed.motor_speed_rad_per_s)
        };
        let t_hi = t_max_m * k;
        let t_lo = t_min_m * k;
        let row = self.power_at_speed(speed);
        // Motoring: largest torque with power ≤ the battery's discharge headroom.
        let avail = p_dis - other_bus_load_w;
        let t_max = if avail <= 0.0 || t_hi <= 0.0 {
            0.0
        } else if row.power(t_hi) <= avail {
            t_hi
        } else {
            row.motoring_limit(t_hi, other_bus_load_w, p_dis)
        };
        // Generating: only where the largest generating torque returns power, then within the charge
        // headroom (`avail_chg` ≤ 0 is the most negative motor power the battery accepts).
        let avail_chg = p_chg - other_bus_load_w;
        let t_min = if avail_chg >= 0.0 || t_lo >= 0.0 {
            0.0
        } else {
            // The power at the generating limit, looked up once.
            let p_lo = row.power(t_lo);
            if p_lo >= 0.0 {
                0.0
            } else if p_lo >= avail_chg {
                t_lo
            } else {
                row.generating_limit(t_lo, other_bus_load_w, p_chg)
            }
        };
        (t_max, t_min)
    }

    /// Advance the motor's torque response towards `target` (at the shaft, within `[lo, hi]`) over `dt_s`;
    /// returns the mean shaft torque.
    pub fn motor_response(&mut self, dt_s: f64, target: f64, lo: f64, hi: f64) -> f64 {
        self.motor_lag.advance(dt_s, target, lo, hi).average
    }

    /// Draw `demand_w` at the battery terminals over `dt_s` (see the module docs); updates the SOC.
    pub fn battery_step(&mut self, dt_s: f64, demand_w: f64) -> BatteryStep {
        self.battery_step_within(dt_s, demand_w, self.battery_limits_over_w(dt_s))
    }

    /// [`Electric::battery_step`] with the limits over this step at the current SOC
    /// ([`Electric::battery_limits_over_w`]) already computed.
    pub(crate) fn battery_step_within(
        &mut self,
        dt_s: f64,
        demand_w: f64,
        battery_limits_w: (f64, f64),
    ) -> BatteryStep {
        let step = self.battery_response(demand_w, battery_limits_w);
        let charge_factor = if step.current_a < 0.0 {
            self.coulombic_efficiency
        } else {
            1.0
        };
        // Within [0, 1] by the limits over the step; the clamp takes off the rounding of a step that fills
        // (empties) the pack exactly.
        let soc =
            (self.soc - charge_factor * step.current_a * dt_s / self.capacity_a_s).clamp(0.0, 1.0);
        self.soc = soc;
        self.at_soc = self.at_soc.at(&self.pack, self.soc, &self.at_temperature);
        step
    }

    /// What the battery does at the current SOC asked for `demand_w` at its terminals (> 0 discharging)
    /// within `battery_limits_w` ([`Electric::battery_limits_over_w`]): current, terminal voltage and
    /// power, chemical power `V_oc I η` (η the coulombic efficiency when charging, else 1), loss, unmet and
    /// refused power. Does not change the SOC ([`Electric::battery_step`] does).
    pub fn battery_response(&self, demand_w: f64, battery_limits_w: (f64, f64)) -> BatteryStep {
        let (p_dis, p_chg) = battery_limits_w;
        let p = demand_w.clamp(p_chg, p_dis);
        let voc = self.at_soc.voc_v;
        let r = if p >= 0.0 {
            self.at_soc.r_dis_ohm
        } else {
            self.at_soc.r_chg_ohm
        };
        let disc = (voc * voc - 4.0 * r * p).max(0.0);
        let current_a = 2.0 * p / (voc + disc.sqrt());
        let charge_factor = if current_a < 0.0 {
            self.coulombic_efficiency
        } else {
            1.0
        };
        let chemical_w = voc * current_a * charge_factor;
        BatteryStep {
            current_a,
            voltage_v: voc - r * current_a,
            terminal_w: p,
            chemical_w,
            loss_w: chemical_w - p,
            unmet_w: (demand_w - p_dis).max(0.0),
            refused_w: (p_chg - demand_w).max(0.0),
        }
    }
}

#[cfg(test)]
mod tests;
