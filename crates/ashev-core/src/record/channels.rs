//! The channel tables: every streamed channel as `(name with unit, accessor)`, one table per subsystem,
//! so a name and its value cannot drift apart. Names and order are public interface (CSV header, MCAP
//! fields, Python columns). The powertrain's channels come from
//! [`Powertrain::channel_names`](crate::powertrain::Powertrain::channel_names).

use crate::ride::{
    ActuatorStep, CornerOutputs, State, FL, FR, I_BOUNCE, I_BOUNCE_VEL, I_PITCH, I_PITCH_VEL,
    I_ROLL, I_ROLL_VEL, RL, RR,
};

/// One channel of a subsystem whose quantities at a step are an `F`: its name (ending in its unit, see
/// [`channel_unit`]) and how to read its value.
pub type Channel<F> = (&'static str, fn(&F) -> f64);

/// Write the values of `table` read from `frame` into `row` (one entry per channel, in table order).
#[inline]
pub fn write_channels<F>(table: &[Channel<F>], frame: &F, row: &mut [f64]) {
    for (value, (_, read)) in row.iter_mut().zip(table) {
        *value = read(frame);
    }
}

/// What every run streams first: the time and the drive cycle at that time.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BaseFrame {
    /// Simulated time, s.
    pub time_s: f64,
    /// The cycle's speed, m/s.
    pub speed_m_per_s: f64,
    /// The cycle's distance, m.
    pub distance_m: f64,
}

/// Channels every run streams first (column 0 is the time).
pub const BASE_CHANNELS: &[Channel<BaseFrame>] = &[
    ("time_s", |f| f.time_s),
    ("speed_m_per_s", |f| f.speed_m_per_s),
    ("distance_m", |f| f.distance_m),
];

/// The ride's quantities at the end of a step: what the ride channels and the ride metrics read.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RideFrame {
    /// Road heights under the four tyres (corner order), m.
    pub road_m: [f64; 4],
    /// The ride state.
    pub state: State,
    /// Its time derivative on `road_m`.
    pub derivative: State,
    /// Its per-corner quantities on `road_m`.
    pub corners: [CornerOutputs; 4],
    /// ISO 2631-1 Wk-weighted bounce acceleration at the CG, m/s².
    pub bounce_acc_wk_m_per_s2: f64,
    /// The actuators' supply powers and force limit at the end of the step, as the ride side
    /// accounts them ([`crate::ride::ActuatorAccounting::step`]).
    pub actuator: ActuatorStep,
}

/// The ride channels, in row order after [`BASE_CHANNELS`].
pub const RIDE_CHANNELS: &[Channel<RideFrame>] = &[
    ("road_fl_m", |f| f.road_m[FL]),
    ("road_fr_m", |f| f.road_m[FR]),
    ("road_rl_m", |f| f.road_m[RL]),
    ("road_rr_m", |f| f.road_m[RR]),
    ("body_bounce_m", |f| f.state[I_BOUNCE]),
    ("body_pitch_rad", |f| f.state[I_PITCH]),
    ("body_roll_rad", |f| f.state[I_ROLL]),
    ("bounce_acc_m_per_s2", |f| f.derivative[I_BOUNCE_VEL]),
    ("pitch_acc_rad_per_s2", |f| f.derivative[I_PITCH_VEL]),
    ("roll_acc_rad_per_s2", |f| f.derivative[I_ROLL_VEL]),
    ("bounce_acc_wk_m_per_s2", |f| f.bounce_acc_wk_m_per_s2),
    ("travel_fl_m", |f| f.corners[FL].travel_m),
    ("travel_fr_m", |f| f.corners[FR].travel_m),
    ("travel_rl_m", |f| f.corners[RL].travel_m),
    ("travel_rr_m", |f| f.corners[RR].travel_m),
    ("tyre_force_fl_n", |f| f.corners[FL].tyre_force_n),
    ("tyre_force_fr_n", |f| f.corners[FR].tyre_force_n),
    ("tyre_force_rl_n", |f| f.corners[RL].tyre_force_n),
    ("tyre_force_rr_n", |f| f.corners[RR].tyre_force_n),
    ("actuator_force_fl_n", |f| f.corners[FL].actuator_force_n),
    ("actuator_force_fr_n", |f| f.corners[FR].actuator_force_n),
    ("actuator_force_rl_n", |f| f.corners[RL].actuator_force_n),
    ("actuator_force_rr_n", |f| f.corners[RR].actuator_force_n),
    ("actuator_power_fl_w", |f| f.corners[FL].actuator_power_w),
    ("actuator_power_fr_w", |f| f.corners[FR].actuator_power_w),
    ("actuator_power_rl_w", |f| f.corners[RL].actuator_power_w),
    ("actuator_power_rr_w", |f| f.corners[RR].actuator_power_w),
    ("actuator_force_asked_fl_n", |f| {
        f.corners[FL].actuator_force_asked_n
    }),
    ("actuator_force_asked_fr_n", |f| {
        f.corners[FR].actuator_force_asked_n
    }),
    ("actuator_force_asked_rl_n", |f| {
        f.corners[RL].actuator_force_asked_n
    }),
    ("actuator_force_asked_rr_n", |f| {
        f.corners[RR].actuator_force_asked_n
    }),
    ("actuator_electrical_power_fl_w", |f| {
        f.corners[FL].actuator_electrical_power_w
    }),
    ("actuator_electrical_power_fr_w", |f| {
        f.corners[FR].actuator_electrical_power_w
    }),
    ("actuator_electrical_power_rl_w", |f| {
        f.corners[RL].actuator_electrical_power_w
    }),
    ("actuator_electrical_power_rr_w", |f| {
        f.corners[RR].actuator_electrical_power_w
    }),
    ("as_supply_power_w", |f| f.actuator.supply_power_w),
    ("as_regenerated_power_w", |f| f.actuator.regenerated_power_w),
];

/// Unit suffixes of channel names and how they are written for people, longest first.
const UNITS: &[(&str, &str)] = &[
    ("_rad_per_s2", "rad/s^2"),
    ("_m_per_s2", "m/s^2"),
    ("_rad_per_s", "rad/s"),
    ("_m_per_s", "m/s"),
    ("_g_per_s", "g/s"),
    ("_n_m", "N m"),
    ("_rad", "rad"),
    ("_kw", "kW"),
    ("_km", "km"),
    ("_j", "J"),
    ("_w", "W"),
    ("_n", "N"),
    ("_m", "m"),
    ("_s", "s"),
    ("_a", "A"),
    ("_v", "V"),
    ("_c", "degC"),
];

/// The unit of a channel, read from its name's suffix (`bounce_acc_m_per_s2` → `m/s^2`); `1` for
/// dimensionless channels such as `soc` or `gear`.
pub fn channel_unit(name: &str) -> &'static str {
    UNITS
        .iter()
        .find(|(suffix, _)| name.ends_with(suffix))
        .map_or("1", |(_, u)| *u)
}
