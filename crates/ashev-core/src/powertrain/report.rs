//! What a run reports: the running totals beyond the audit (`Totals`), the summary
//! ([`Powertrain::summary`]), and the channels of each step: one table per subsystem of
//! `(name with unit, finite-checked, value)`, from which the names, the values and the divergence check
//! all come ([`Powertrain::channel_names`], [`Powertrain::channel_values`]).

use crate::error::{Error, Result};
use crate::powertrain::audit::{self, PowertrainSummary, StepFlows};
use crate::powertrain::electric::Electric;
use crate::powertrain::engine::species::{PerSpecies, Species};
use crate::powertrain::{Powertrain, PowertrainStep, SHORTAGE_TIME_THRESHOLD_W};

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

/// One table of channels: for each, its name with unit, whether a step must keep it finite (else
/// [`Error::Diverged`] names it), and its value in a [`PowertrainStep`]. Generates the names, the values
/// and the finiteness test from the one list, so they cannot drift apart.
macro_rules! channel_table {
    ($(#[$doc:meta])* $table:ident, |$s:ident| [$(($name:literal, $checked:literal, $value:expr)),* $(,)?]) => {
        $(#[$doc])*
        struct $table;

        impl $table {
            /// Channel names with units, in order.
            const NAMES: &'static [&'static str] = &[$($name),*];

            /// The values of step `s`, in the order of the names.
            #[inline]
            fn values($s: &PowertrainStep) -> [f64; <[&str]>::len(&[$($name),*])] {
                [$($value),*]
            }

            /// Every checked channel of step `s` is finite (one branch-free test).
            #[inline]
            fn finite($s: &PowertrainStep) -> bool {
                true $(& (!$checked || f64::is_finite($value)))*
            }

            /// The first checked channel of step `s` that is not finite.
            fn first_non_finite($s: &PowertrainStep) -> Option<&'static str> {
                $(
                    if $checked && !f64::is_finite($value) {
                        return Some($name);
                    }
                )*
                None
            }
        }
    };
}

channel_table! {
    /// The channels of both vehicles.
    CommonChannels, |s| [
        ("gear", false, s.gear as f64),
        ("vehicle_speed_m_per_s", false, s.vehicle_speed_m_per_s),
        ("wheel_power_w", true, s.wheel_power_w),
        ("engine_on", false, if s.engine.on { 1.0 } else { 0.0 }),
        ("engine_speed_rad_per_s", false, s.engine.speed_rad_per_s),
        ("engine_torque_demand_n_m", false, s.engine.demand_n_m),
        ("engine_torque_n_m", true, s.engine.torque_n_m),
        ("fuel_g_per_s", true, s.engine.fuel_g_per_s),
        ("hc_engine_out_g_per_s", false, s.engine.engine_out_g_per_s[Species::Hc]),
        ("co_engine_out_g_per_s", false, s.engine.engine_out_g_per_s[Species::Co]),
        ("nox_engine_out_g_per_s", false, s.engine.engine_out_g_per_s[Species::Nox]),
        ("hc_tailpipe_g_per_s", true, s.engine.thermal.tailpipe_g_per_s[Species::Hc]),
        ("co_tailpipe_g_per_s", false, s.engine.thermal.tailpipe_g_per_s[Species::Co]),
        ("nox_tailpipe_g_per_s", false, s.engine.thermal.tailpipe_g_per_s[Species::Nox]),
        ("engine_temp_c", true, s.engine.thermal.engine_temp_c),
        ("catalyst_temp_c", true, s.engine.thermal.catalyst_temp_c),
        ("clutch_slip_power_w", false, s.clutch_slip_power_w),
        ("friction_brake_power_w", true, s.friction_brake_power_w),
        ("shortage_power_w", true, s.shortage_power_w),
        ("as_power_w", false, s.as_power_w),
        ("trace_speed_error_m_per_s", false, s.trace_speed_error_m_per_s),
    ]
}

channel_table! {
    /// The HEV's additional channels (0 in a conventional car's step, so checking them there is free).
    HevChannels, |s| [
        ("motor_speed_rad_per_s", false, s.motor_speed_rad_per_s),
        ("motor_torque_n_m", false, s.motor_torque_n_m),
        ("motor_power_w", true, s.motor_power_w),
        ("battery_current_a", true, s.battery.current_a),
        ("battery_voltage_v", false, s.battery.voltage_v),
        ("soc", true, s.soc),
        ("bus_power_w", false, s.bus_power_w),
    ]
}

/// Turn a step `result` into [`Error::Diverged`] at `t_s` if a checked channel is not finite (naming
/// the first, in table order).
#[inline(always)]
pub(crate) fn check_finite(result: &mut Result<PowertrainStep>, t_s: f64) {
    if let Ok(step) = result {
        if !(CommonChannels::finite(step) & HevChannels::finite(step)) {
            let e = diverged(t_s, step);
            *result = Err(e);
        }
    }
}

#[cold]
#[inline(never)]
fn diverged(t_s: f64, step: &PowertrainStep) -> Error {
    let channel = CommonChannels::first_non_finite(step)
        .or_else(|| HevChannels::first_non_finite(step))
        .unwrap_or("unknown");
    Error::Diverged {
        t_s,
        channel: channel.to_string(),
    }
}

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
        }
    }
}
