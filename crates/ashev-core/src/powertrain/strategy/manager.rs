//! The interface an HEV energy manager implements: each step the HEV asks it ([`SplitRequest`], data in)
//! for the engine's state and torque at the shaft ([`SplitDecision`], data out).

/// What the manager is asked each step. Torques are at the engine shaft (the gearbox input).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitRequest {
    /// Powertrain step, s.
    pub dt_s: f64,
    /// Shaft (gearbox input) speed, rad/s; the engine runs at `max(shaft, idle)` when on.
    pub shaft_speed_rad_per_s: f64,
    /// Torque the shaft must deliver to follow the cycle (negative when braking), N·m.
    pub shaft_torque_request_n_m: f64,
    /// Battery state of charge, fraction.
    pub soc: f64,
    /// Engine wide-open-throttle torque at the speed it would run, N·m (≥ 0).
    pub engine_torque_max_n_m: f64,
    /// Largest motoring torque of the motor at the shaft, within motor and battery limits, N·m (≥ 0).
    pub motor_torque_max_n_m: f64,
    /// Largest regenerating torque at the shaft (most negative), within motor and battery limits, N·m (≤ 0).
    pub motor_torque_min_n_m: f64,
    /// Vehicle speed (step mean), m/s (≥ 0).
    pub vehicle_speed_m_per_s: f64,
    /// The engine ran in the previous step (as the powertrain ran it: off at a standstill whatever the
    /// manager said); `false` at the start of a run.
    pub engine_was_on: bool,
}

/// The manager's answer.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitDecision {
    /// Run the engine this step.
    pub engine_on: bool,
    /// Engine torque wanted at the shaft, N·m (ignored when the engine is off).
    pub engine_torque_n_m: f64,
}

/// What one candidate split would cost over the step, as the powertrain would run it in steady state
/// ([`SplitCost::powers`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitPowers {
    /// Fuel power, W: fuel rate × lower heating value (0 with the engine off or in fuel cut).
    pub fuel_w: f64,
    /// Battery chemical power, W (> 0 discharging): `V_oc I`, times the coulombic efficiency when
    /// charging, for the bus load of the split (motor, accessories, AS).
    pub battery_chemical_w: f64,
    /// Shaft torque the split leaves undelivered, N·m (≥ 0).
    pub shaft_shortage_n_m: f64,
    /// Engine torque at the shaft the powertrain would actually command, N·m (0 with the engine off).
    pub engine_torque_n_m: f64,
    /// Motor torque at the shaft, N·m (> 0 motoring).
    pub motor_torque_n_m: f64,
}

/// Evaluates candidate splits of the current step with the powertrain's own engine, motor and battery
/// models (for managers that optimise, e.g. ECMS), without changing the powertrain.
pub trait SplitCost {
    /// The step's powers if the manager answered `engine_on`, `engine_torque_n_m` (N·m at the shaft): the
    /// powertrain's feasibility rules applied (engine torque moved into what the motor can complement,
    /// engine and motor limits, the battery's limits), engine and motor settled (no lag). With the engine
    /// on, its speed is the shaft's or idle and the clutch mode is the powertrain's.
    fn powers(&self, engine_on: bool, engine_torque_n_m: f64) -> SplitPowers;
}

/// An HEV energy-management strategy. Object safe; implementations must be deterministic. A manager is
/// built at the start of a run (its state is its own, as built), and cloned with the powertrain.
pub trait EnergyManager: Send + Sync + std::fmt::Debug {
    /// The engine decision for this step (updating what the manager remembers).
    fn decide(&mut self, request: &SplitRequest) -> SplitDecision;

    /// [`EnergyManager::decide`] with the step's split evaluator at hand; the default ignores it.
    fn decide_costed(&mut self, request: &SplitRequest, _cost: &dyn SplitCost) -> SplitDecision {
        self.decide(request)
    }

    /// Short name for tables (e.g. `baseline`).
    fn name(&self) -> &'static str;

    /// A boxed copy (so that a [`crate::powertrain::Powertrain`] can be cloned): `Box::new(self.clone())`.
    fn clone_box(&self) -> Box<dyn EnergyManager>;
}

impl Clone for Box<dyn EnergyManager> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
