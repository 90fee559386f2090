//! The conventional car at the engine shaft: the engine alone meets the shaft's torque request, through
//! the clutch, with its mechanical accessories and the active-suspension load on its crankshaft.
//!
//! The engine's demand is `request + (P_acc + P_AS)/ω_e + J_e α_e` with the clutch engaged (the engine
//! also accelerates its own inertia), `request + loads/ω_idle` when the clutch slips at launch, and the
//! loads alone when it is open (standstill, braking to a stop). An idling engine still drives its
//! accessories and the active suspension. What the engine delivers (lagged, limited) minus its loads is
//! what reaches the clutch; a slipping or open clutch cannot pass a negative torque, so an engine that
//! falls short of its own loads there is a shortage at the engine shaft, and one that delivers more than
//! its loads with the clutch open is a surplus.

use crate::powertrain::driveline::ClutchMode;
use crate::powertrain::engine::EngineUnit;
use crate::powertrain::shaft::{ShaftInput, ShaftOutput};

/// Meet the shaft request with the engine (see the module docs).
pub(crate) fn split(
    engine: &mut EngineUnit,
    accessory_mech_power_w: f64,
    engine_inertia_kg_m2: f64,
    input: &ShaftInput,
) -> ShaftOutput {
    let idle = engine.idle_speed_rad_per_s();
    let mode = ClutchMode::select(input.shaft_speed_rad_per_s, idle, input.torque_request_n_m);
    let loads_w = accessory_mech_power_w + input.as_power_w;
    engine_at_shaft(
        engine,
        mode,
        input.torque_request_n_m,
        loads_w,
        engine_inertia_kg_m2,
        input,
    )
}

/// A running engine asked for `torque_n_m` at the shaft in clutch `mode`, with `loads_w` on its crankshaft;
/// shared by both vehicles. Fills the engine's part of the output (torque at the shaft, clutch loss,
/// shortage or surplus of its loads, its speeds, spare torque).
pub(crate) fn engine_at_shaft(
    engine: &mut EngineUnit,
    mode: ClutchMode,
    torque_n_m: f64,
    loads_w: f64,
    engine_inertia_kg_m2: f64,
    input: &ShaftInput,
) -> ShaftOutput {
    let EngineDemand {
        w_e,
        w_e0,
        w_e1,
        t_loads,
        t_inertia,
        demand,
    } = engine_demand(
        engine.idle_speed_rad_per_s(),
        mode,
        torque_n_m,
        loads_w,
        engine_inertia_kg_m2,
        input,
    );
    let op = engine.run(input.dt_s, w_e, demand);
    let t_tr = op.torque_n_m - t_loads - t_inertia;
    let mut out = ShaftOutput {
        engine: op,
        clutch: mode,
        engine_speed_start_rad_per_s: w_e0,
        engine_speed_end_rad_per_s: w_e1,
        engine_loads_w: loads_w,
        ..ShaftOutput::default()
    };
    out.shaft_torque_n_m = transmitted_torque(mode, t_tr);
    match mode {
        ClutchMode::Engaged => {}
        ClutchMode::Slipping => {
            if t_tr >= 0.0 {
                out.clutch_loss_w = t_tr * (w_e - input.shaft_speed_rad_per_s);
            } else {
                out.load_shortage_w = -t_tr * w_e;
            }
        }
        ClutchMode::Open => {
            if t_tr >= 0.0 {
                out.surplus_w = t_tr * w_e;
            } else {
                out.load_shortage_w = -t_tr * w_e;
            }
        }
    }
    // What the engine could give the shaft at most at this speed (for the trace-miss recovery).
    out.shaft_torque_max_n_m = match mode {
        ClutchMode::Open => 0.0,
        _ => (op.torque_max_n_m - t_loads - t_inertia).max(0.0),
    };
    out
}

/// A running engine's speeds and crankshaft demand for a shaft torque in a clutch mode
/// ([`engine_demand`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EngineDemand {
    /// Mean engine speed, rad/s (the shaft's when engaged, idle otherwise).
    pub w_e: f64,
    /// Engine speed at the start of the step, rad/s.
    pub w_e0: f64,
    /// Engine speed at the end of the step, rad/s.
    pub w_e1: f64,
    /// Torque of the crankshaft loads, N·m.
    pub t_loads: f64,
    /// Torque accelerating the engine's own inertia, N·m (0 unless engaged).
    pub t_inertia: f64,
    /// Torque the engine is asked for, N·m.
    pub demand: f64,
}

/// The engine's speeds and demand when asked for `torque_n_m` at the shaft in clutch `mode` with
/// `loads_w` on its crankshaft (see the module docs): engaged, the shaft's speed and the request plus the
/// loads plus the inertia torque; slipping, idle speed and the request plus the loads; open, idle speed
/// and the loads alone.
pub(crate) fn engine_demand(
    idle_speed_rad_per_s: f64,
    mode: ClutchMode,
    torque_n_m: f64,
    loads_w: f64,
    engine_inertia_kg_m2: f64,
    input: &ShaftInput,
) -> EngineDemand {
    let idle = idle_speed_rad_per_s;
    let (w_e, w_e0, w_e1, alpha_e) = match mode {
        ClutchMode::Engaged => (
            input.shaft_speed_rad_per_s,
            input.shaft_speed_start_rad_per_s,
            input.shaft_speed_end_rad_per_s,
            input.shaft_accel_rad_per_s2,
        ),
        ClutchMode::Slipping | ClutchMode::Open => (idle, idle, idle, 0.0),
    };
    let t_loads = loads_w / w_e;
    let t_inertia = engine_inertia_kg_m2 * alpha_e;
    let demand = match mode {
        ClutchMode::Open => t_loads,
        _ => torque_n_m + t_loads + t_inertia,
    };
    EngineDemand {
        w_e,
        w_e0,
        w_e1,
        t_loads,
        t_inertia,
        demand,
    }
}

/// Torque that reaches the shaft from an engine whose torque beyond its loads and inertia is `t_tr`, in
/// clutch `mode`, N·m: all of it engaged, what is not negative slipping (a slipping clutch passes no
/// negative torque), none open.
pub(crate) fn transmitted_torque(mode: ClutchMode, t_tr: f64) -> f64 {
    match mode {
        ClutchMode::Engaged => t_tr,
        ClutchMode::Slipping => t_tr.max(0.0),
        ClutchMode::Open => 0.0,
    }
}
