//! What a run reports: the summary ([`Powertrain::summary`]) and the channels of each step, from the
//! channel tables of `step.rs` ([`Powertrain::channel_names`], [`Powertrain::channel_values`]).

use crate::powertrain::audit::{self, PowertrainSummary};
use crate::powertrain::engine::species::Species;
use crate::powertrain::step::{CommonChannels, HevChannels, PowertrainStep};
use crate::powertrain::Powertrain;

impl Powertrain {
    /// Channel names (with units) for the recorder, in the order [`Powertrain::channel_values`] writes
    /// them. The HEV adds the motor, battery and bus channels.
    pub fn channel_names(&self) -> Vec<&'static str> {
        let mut names = CommonChannels::NAMES.to_vec();
        if self.is_hev() {
            names.extend_from_slice(HevChannels::NAMES);
        }
        names
    }

    /// Append the values of `step` in the order of [`Powertrain::channel_names`] (no allocation once `out`
    /// has the capacity).
    pub fn channel_values(&self, step: &PowertrainStep, out: &mut Vec<f64>) {
        out.extend_from_slice(&CommonChannels::values(step));
        if self.is_hev() {
            out.extend_from_slice(&HevChannels::values(step));
        }
    }

    /// The run so far: fuel, emissions, SOC, shortage, trace miss and the energy audit.
    pub fn summary(&self) -> PowertrainSummary {
        let t = &self.totals;
        let map = self.engine.map();
        let lhv = map.fuel_lower_heating_value_j_per_g();
        let km = t.distance_m / 1000.0;
        let per_km = |g: f64| if km > 0.0 { g / km } else { 0.0 };
        let l_per_100km = |g: f64| {
            if km > 0.0 {
                g / map.fuel_density_g_per_l() / km * 100.0
            } else {
                0.0
            }
        };
        let mut audit = self.audit;
        audit.kinetic_energy_change_j = self.kinetic_energy_j() - self.kinetic_start_j;
        let audit = audit.close();
        let engine_eff = if audit.fuel_energy_j > 0.0 {
            t.positive_brake_work_j / audit.fuel_energy_j
        } else {
            0.0
        };
        let (soc_start, soc_end, correction_g, v_min, v_max) = match self.electric() {
            Some(e) => {
                let (s0, s1) = (e.soc_initial(), e.soc());
                let delta_j = (s0 - s1) * e.capacity_a_s() * e.voc_v(0.5 * (s0 + s1));
                let path = if t.generator_input_j > 0.0 {
                    t.charge_stored_j / t.generator_input_j
                } else {
                    0.0
                };
                let g = audit::soc_correction_fuel_g(delta_j, engine_eff, path, lhv);
                let finite = |v: f64| v.is_finite().then_some(v);
                (
                    Some(s0),
                    Some(s1),
                    g,
                    finite(t.voltage_min_v),
                    finite(t.voltage_max_v),
                )
            }
            None => (None, None, 0.0, None, None),
        };
        let thermal = self.engine.thermal();
        let (tailpipe, engine_out) = (&t.tailpipe_g, &t.engine_out_g);
        PowertrainSummary {
            kind: if self.is_hev() {
                "parallel_hev"
            } else {
                "conventional"
            },
            engine_map: map.info().name.clone(),
            engine_max_power_kw: map.max_power_w() / 1000.0,
            mass: self.mass.clone(),
            duration_s: t.time_s,
            distance_km: km,
            fuel_l_per_100km: l_per_100km(t.fuel_g),
            fuel_g: t.fuel_g,
            hc_g_per_km: per_km(tailpipe[Species::Hc]),
            co_g_per_km: per_km(tailpipe[Species::Co]),
            nox_g_per_km: per_km(tailpipe[Species::Nox]),
            engine_out_hc_g_per_km: per_km(engine_out[Species::Hc]),
            engine_out_co_g_per_km: per_km(engine_out[Species::Co]),
            engine_out_nox_g_per_km: per_km(engine_out[Species::Nox]),
            soc_start,
            soc_end,
            fuel_l_per_100km_soc_corrected: l_per_100km(t.fuel_g + correction_g),
            soc_correction_fuel_g: correction_g,
            shortage_energy_j: t.shortage_j,
            shortage_time_s: t.shortage_time_s,
            engine_deficit_energy_j: t.engine_deficit_j,
            trace_miss_s: self.trace.miss_time_s(),
            trace_speed_error_max_m_per_s: self.trace.worst_m_per_s(),
            catalyst_light_off_s: thermal.light_off_time_s(),
            hc_g: tailpipe[Species::Hc],
            co_g: tailpipe[Species::Co],
            nox_g: tailpipe[Species::Nox],
            engine_on_time_s: t.engine_on_time_s,
            engine_mean_efficiency: engine_eff,
            engine_temp_end_c: thermal.engine_temp_c(),
            catalyst_temp_end_c: thermal.catalyst_temp_c(),
            battery_voltage_min_v: v_min,
            battery_voltage_max_v: v_max,
            battery_limited_time_s: t.battery_limited_time_s,
            as_supply_energy_j: audit.as_supply_j,
            audit,
            soc_balance: None,
        }
    }
}
