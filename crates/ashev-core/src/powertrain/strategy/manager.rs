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

/// An HEV energy-management strategy. Object safe; implementations must be deterministic. A manager is
/// built at the start of a run (its state is its own, as built), and cloned with the powertrain.
pub trait EnergyManager: Send + Sync + std::fmt::Debug {
    /// The engine decision for this step (updating what the manager remembers).
    fn decide(&mut self, request: &SplitRequest) -> SplitDecision;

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
