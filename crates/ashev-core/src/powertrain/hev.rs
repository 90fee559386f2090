//! The parallel HEV at the engine shaft: the energy manager decides the engine, the powertrain makes the
//! decision feasible, the motor takes the rest, the bus and battery settle the electrical side.
//!
//! Each step:
//! 1. Motor limits at the shaft from the motor curves and the battery's power headroom after the
//!    accessories and the AS load ([`super::electric`]).
//! 2. The manager's [`SplitDecision`](super::strategy::SplitDecision); the engine is off at a standstill
//!    whatever it says. A running engine's torque is moved into `[request − motor max, request − motor
//!    min]` so that the engine covers what the motor cannot (and the motor takes what the engine need not).
//! 3. The engine runs as in the conventional car (clutch engaged, slipping at launch, open), with only its
//!    mechanical accessories on the crankshaft (0 W by default; the AS load is electrical here).
//! 4. The motor's target is `request − delivered engine torque` within its limits; it follows with its own
//!    fast lag. Whatever engine and motor together miss is shortage; what they deliver beyond a braking
//!    request the friction brakes take.
//! 5. Bus: motor electrical power + accessories + AS supply, drawn from the battery.

use crate::powertrain::conventional::{
    engine_at_shaft, engine_demand, transmitted_torque, EngineDemand,
};
use crate::powertrain::driveline::ClutchMode;
use crate::powertrain::electric::{Electric, MotorSpeed};
use crate::powertrain::engine::EngineUnit;
use crate::powertrain::shaft::{ShaftInput, ShaftOutput};
use crate::powertrain::strategy::manager::{EnergyManager, SplitCost, SplitPowers, SplitRequest};

/// The HEV's parts beside the engine.
#[derive(Debug, Clone)]
pub(crate) struct HevParts {
    /// Motor, battery and bus.
    pub electric: Electric,
    /// The energy manager (with its own memory).
    pub manager: Box<dyn EnergyManager>,
    /// The engine ran in the last step (off at the start).
    pub engine_was_on: bool,
}

impl HevParts {
    /// The HEV's parts at the start of a run: the engine stands still.
    pub fn new(electric: Electric, manager: Box<dyn EnergyManager>) -> Self {
        Self {
            electric,
            manager,
            engine_was_on: false,
        }
    }
}

/// Meet the shaft request with engine and motor (see the module docs).
pub(crate) fn split(
    engine: &mut EngineUnit,
    hev: &mut HevParts,
    accessory_mech_power_w: f64,
    engine_inertia_kg_m2: f64,
    input: &ShaftInput,
) -> ShaftOutput {
    let idle = engine.idle_speed_rad_per_s();
    let w_in = input.shaft_speed_rad_per_s;
    let t_req = input.torque_request_n_m;
    let other_bus_w = hev.electric.accessory_elec_power_w() + input.as_power_w;
    // Shaft speeds are ≥ 0 here (validated speeds, positive ratios): the located speed serves the limits
    // and the motor's power below.
    let motor_speed = hev.electric.motor_speed(w_in);
    // The battery's limits over the step, at this step's SOC: for the motor's limits and the battery step
    // alike (the SOC changes only in the battery step).
    let battery_limits = hev.electric.battery_limits_over_w(input.dt_s);
    let (m_max, m_min) =
        hev.electric
            .motor_limits_within(&motor_speed, other_bus_w, battery_limits);
    let w_e_on = w_in.max(idle);
    let t_e_max = engine.torque_max_n_m(w_e_on);
    let request = SplitRequest {
        dt_s: input.dt_s,
        shaft_speed_rad_per_s: w_in,
        shaft_torque_request_n_m: t_req,
        soc: hev.electric.soc(),
        engine_torque_max_n_m: t_e_max,
        motor_torque_max_n_m: m_max,
        motor_torque_min_n_m: m_min,
        vehicle_speed_m_per_s: input.vehicle_speed_m_per_s,
        engine_was_on: hev.engine_was_on,
    };
    let cost = StepCost {
        engine,
        electric: &hev.electric,
        input,
        motor_speed: &motor_speed,
        motor_limits_n_m: (m_max, m_min),
        battery_limits_w: battery_limits,
        other_bus_w,
        accessory_mech_power_w,
        engine_inertia_kg_m2,
    };
    let decision = hev.manager.decide_costed(&request, &cost);
    let on = decision.engine_on && !input.standstill;
    hev.engine_was_on = on;

    let mut out = if on {
        let t_cmd = feasible_engine_torque(decision.engine_torque_n_m, t_req, m_max, m_min);
        let mode = ClutchMode::select(w_in, idle, t_cmd);
        engine_at_shaft(
            engine,
            mode,
            t_cmd,
            accessory_mech_power_w,
            engine_inertia_kg_m2,
            input,
        )
    } else {
        ShaftOutput {
            engine: engine.off(input.dt_s),
            clutch: ClutchMode::Open,
            ..ShaftOutput::default()
        }
    };
    let t_e_shaft = out.shaft_torque_n_m;

    let target = (t_req - t_e_shaft).clamp(m_min, m_max);
    let t_m = hev
        .electric
        .motor_response(input.dt_s, target, m_min, m_max);
    let p_motor = hev.electric.motor_power_at(&motor_speed, t_m);
    let bus_w = p_motor + other_bus_w;
    let battery = hev
        .electric
        .battery_step_within(input.dt_s, bus_w, battery_limits);

    out.shaft_torque_n_m = t_e_shaft + t_m;
    out.motor_shaft_torque_n_m = t_m;
    out.motor_electrical_w = p_motor;
    out.bus_w = bus_w;
    out.accessory_elec_w = hev.electric.accessory_elec_power_w();
    out.battery = battery;
    // Spare at this speed: the engine at full torque (engaged, or slipping at idle) plus the motor.
    let engine_spare = if on {
        out.shaft_torque_max_n_m
    } else {
        t_e_max.max(0.0)
    };
    out.shaft_torque_max_n_m = engine_spare + m_max;
    out
}

/// A running engine's torque at the shaft moved into `[request − motor max, request − motor min]`, N·m:
/// the engine covers what the motor cannot, and the motor takes what the engine need not.
fn feasible_engine_torque(wanted_n_m: f64, t_req: f64, m_max: f64, m_min: f64) -> f64 {
    wanted_n_m.max(t_req - m_max).min(t_req - m_min)
}

/// The current step's [`SplitCost`]: [`split`]'s rules with the engine and the motor settled.
struct StepCost<'a> {
    engine: &'a EngineUnit,
    electric: &'a Electric,
    input: &'a ShaftInput,
    motor_speed: &'a MotorSpeed,
    /// (max ≥ 0, min ≤ 0) at the shaft, N·m.
    motor_limits_n_m: (f64, f64),
    battery_limits_w: (f64, f64),
    other_bus_w: f64,
    accessory_mech_power_w: f64,
    engine_inertia_kg_m2: f64,
}

impl SplitCost for StepCost<'_> {
    fn powers(&self, engine_on: bool, engine_torque_n_m: f64) -> SplitPowers {
        let input = self.input;
        let t_req = input.torque_request_n_m;
        let (m_max, m_min) = self.motor_limits_n_m;
        let (t_e_shaft, fuel_g_per_s, t_cmd) = if engine_on && !input.standstill {
            let idle = self.engine.idle_speed_rad_per_s();
            let t_cmd = feasible_engine_torque(engine_torque_n_m, t_req, m_max, m_min);
            let mode = ClutchMode::select(input.shaft_speed_rad_per_s, idle, t_cmd);
            let EngineDemand {
                w_e,
                t_loads,
                t_inertia,
                demand,
                ..
            } = engine_demand(
                idle,
                mode,
                t_cmd,
                self.accessory_mech_power_w,
                self.engine_inertia_kg_m2,
                input,
            );
            let (t_e, fuel) = self.engine.steady(w_e, demand);
            (
                transmitted_torque(mode, t_e - t_loads - t_inertia),
                fuel,
                t_cmd,
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let t_m = (t_req - t_e_shaft).clamp(m_min, m_max);
        let p_motor = self.electric.motor_power_at(self.motor_speed, t_m);
        let battery = self
            .electric
            .battery_response(p_motor + self.other_bus_w, self.battery_limits_w);
        SplitPowers {
            fuel_w: fuel_g_per_s * self.engine.map().fuel_lower_heating_value_j_per_g(),
            battery_chemical_w: battery.chemical_w,
            shaft_shortage_n_m: (t_req - t_e_shaft - t_m).max(0.0),
            engine_torque_n_m: t_cmd,
            motor_torque_n_m: t_m,
        }
    }
}
