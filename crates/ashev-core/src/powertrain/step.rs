//! What one powertrain step takes and gives: the active suspension's load in ([`AsLoad`]), the result
//! ([`PowertrainStep`]), and the step's channels: one table per subsystem of `(name with unit,
//! finite-checked, value)`, from which the names, the values and the divergence check all come.

use crate::error::{Error, Result};
use crate::powertrain::driveline::ClutchMode;
use crate::powertrain::electric::BatteryStep;
use crate::powertrain::engine::species::Species;
use crate::powertrain::engine::EngineOp;

/// Mean shortage power above which a step counts towards `shortage_time_s`, W.
pub const SHORTAGE_TIME_THRESHOLD_W: f64 = 1.0;

/// The active suspension's draw and return over one powertrain step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AsLoad {
    /// Supply energy drawn over the step, J (mean power = energy / dt). Negative (regeneration to the bus)
    /// only for the HEV.
    pub supply_energy_j: f64,
    /// Energy the actuators returned over the step, J, ≥ 0 (docs/MODEL.md §9): the HEV's bus takes all of it;
    /// the conventional car's accessory supply takes it up to the accessory load, the rest is lost.
    pub regenerated_energy_j: f64,
    /// Copper loss of the actuators over the step, J, ≥ 0 (already inside `supply_energy_j` and
    /// `regenerated_energy_j`; booked for the audit's record, not again in its balance).
    pub copper_loss_j: f64,
}

impl AsLoad {
    /// A draw of `supply_energy_j` with nothing returned.
    pub fn drawn(supply_energy_j: f64) -> Self {
        Self {
            supply_energy_j,
            ..Self::default()
        }
    }
}

/// What happened in one step (the values behind the powertrain's channel names).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowertrainStep {
    /// Time at the end of the step, s.
    pub time_s: f64,
    /// Gear, 1 = first.
    pub gear: u32,
    /// Mean vehicle speed, m/s.
    pub vehicle_speed_m_per_s: f64,
    /// Mean wheel power asked by the cycle, W.
    pub wheel_power_w: f64,
    /// Clutch mode.
    pub clutch: ClutchMode,
    /// The engine's operation (speed, demand, delivered torque, fuel, emissions, temperatures).
    pub engine: EngineOp,
    /// Motor torque (at the motor), N·m.
    pub motor_torque_n_m: f64,
    /// Motor speed, rad/s.
    pub motor_speed_rad_per_s: f64,
    /// Motor electrical power, W (> 0 motoring).
    pub motor_power_w: f64,
    /// Battery (HEV).
    pub battery: BatteryStep,
    /// State of charge at the end of the step (HEV; 0 otherwise).
    pub soc: f64,
    /// Bus power: motor + accessories + AS, W (HEV).
    pub bus_power_w: f64,
    /// Mean shortage power (shaft, engine loads, bus), W.
    pub shortage_power_w: f64,
    /// Mean friction-brake power, W.
    pub friction_brake_power_w: f64,
    /// Mean clutch-slip power, W.
    pub clutch_slip_power_w: f64,
    /// Mean active-suspension supply power, W.
    pub as_power_w: f64,
    /// Estimated speed error behind the cycle, m/s.
    pub trace_speed_error_m_per_s: f64,
}

/// One table of channels: for each, its name with unit, whether a step must keep it finite (else
/// [`Error::Diverged`] names it), and its value in a [`PowertrainStep`]. Generates the names, the values
/// and the finiteness test from the one list, so they cannot drift apart.
macro_rules! channel_table {
    ($(#[$doc:meta])* $table:ident, |$s:ident| [$(($name:literal, $checked:literal, $value:expr)),* $(,)?]) => {
        $(#[$doc])*
        pub(crate) struct $table;

        impl $table {
            /// Channel names with units, in order.
            pub(crate) const NAMES: &'static [&'static str] = &[$($name),*];

            /// The values of step `s`, in the order of the names.
            #[inline]
            pub(crate) fn values($s: &PowertrainStep) -> [f64; <[&str]>::len(&[$($name),*])] {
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

/// [`Error::Diverged`] at `t_s` if a checked channel of `step` is not finite (naming the first, in table
/// order).
#[inline(always)]
pub(crate) fn check_finite(step: &PowertrainStep, t_s: f64) -> Result<()> {
    if CommonChannels::finite(step) & HevChannels::finite(step) {
        Ok(())
    } else {
        Err(diverged(t_s, step))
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
