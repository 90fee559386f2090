//! The running totals of a run beyond the energy audit: time, distance, fuel, emissions, shortage, engine
//! on-time, battery voltage range.

use crate::powertrain::audit::StepFlows;
use crate::powertrain::electric::Electric;
use crate::powertrain::engine::species::{PerSpecies, Species};
use crate::powertrain::step::SHORTAGE_TIME_THRESHOLD_W;

/// Running totals beyond the audit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Totals {
    pub time_s: f64,
    pub distance_m: f64,
    pub fuel_g: f64,
    pub engine_out_g: PerSpecies,
    pub tailpipe_g: PerSpecies,
    pub shortage_j: f64,
    pub shortage_time_s: f64,
    pub engine_deficit_j: f64,
    pub engine_on_time_s: f64,
    pub positive_brake_work_j: f64,
    pub charge_stored_j: f64,
    pub generator_input_j: f64,
    pub voltage_min_v: f64,
    pub voltage_max_v: f64,
    pub battery_limited_time_s: f64,
}

impl Default for Totals {
    /// Zero, with the voltage extremes waiting for their first value.
    fn default() -> Self {
        Self {
            time_s: 0.0,
            distance_m: 0.0,
            fuel_g: 0.0,
            engine_out_g: PerSpecies::ZERO,
            tailpipe_g: PerSpecies::ZERO,
            shortage_j: 0.0,
            shortage_time_s: 0.0,
            engine_deficit_j: 0.0,
            engine_on_time_s: 0.0,
            positive_brake_work_j: 0.0,
            charge_stored_j: 0.0,
            generator_input_j: 0.0,
            voltage_min_v: f64::INFINITY,
            voltage_max_v: f64::NEG_INFINITY,
            battery_limited_time_s: 0.0,
        }
    }
}

impl Totals {
    /// Add one step covering `distance_m`; `electric` is the HEV's electrical side after the step.
    /// Returns the SOC at the end of the step (0 for the conventional car).
    #[inline]
    pub fn book(&mut self, f: &StepFlows, distance_m: f64, electric: Option<&Electric>) -> f64 {
        let dt_s = f.dt_s;
        let op = f.engine;
        let bat = f.battery;
        self.time_s += dt_s;
        self.distance_m += distance_m;
        self.fuel_g += op.fuel_g_per_s * dt_s;
        for s in Species::ALL {
            self.engine_out_g[s] += op.engine_out_g_per_s[s] * dt_s;
            self.tailpipe_g[s] += op.thermal.tailpipe_g_per_s[s] * dt_s;
        }
        self.shortage_j += f.source_shortage_w * dt_s;
        if f.source_shortage_w > SHORTAGE_TIME_THRESHOLD_W {
            self.shortage_time_s += dt_s;
        }
        self.engine_deficit_j += op.deficit_j;
        if op.on {
            self.engine_on_time_s += dt_s;
        }
        self.positive_brake_work_j += f.brake_j.max(0.0);
        if f.motor_mech_w < 0.0 {
            self.generator_input_j += -f.motor_mech_w * dt_s;
        }
        if bat.chemical_w < 0.0 {
            self.charge_stored_j += -bat.chemical_w * dt_s;
        }
        match electric {
            Some(e) => {
                self.voltage_min_v = self.voltage_min_v.min(bat.voltage_v);
                self.voltage_max_v = self.voltage_max_v.max(bat.voltage_v);
                if bat.unmet_w > 0.0 || bat.refused_w > 0.0 {
                    self.battery_limited_time_s += dt_s;
                }
                e.soc()
            }
            None => 0.0,
        }
    }
}
