//! The run's totals: the energy audit (every term from its own physical quantity, so that closure is a
//! real check), and the summary with its SOC correction.
//!
//! # Energy audit
//! Sources: fuel chemical energy, battery chemical energy out (net, negative when the battery gained
//! charge), shortage (what the cycle took but the powertrain did not deliver: at the wheels, plus engine
//! and bus loads left unsupplied), and speed jumps (kinetic energy put into the rotating engine, shaft and
//! motor by instantaneous speed changes the backward model does not drive through a torque: gear
//! changes, clutch lock-up, engine start (> 0) and stop (< 0); and a cycle that does not start where the
//! previous step ended), and the energy the active suspension's actuators returned. Sinks: engine, motor, battery, gearbox and clutch-slip losses, aerodynamic drag,
//! rolling resistance, friction braking, accessories (mechanical and electrical), active-suspension
//! supply, returned AS energy the conventional car could not use (beyond its accessory load), the change of kinetic energy (car, wheels, shaft, engine, motor; end state minus start state),
//! and surplus (torque delivered beyond the demand while a response lags a falling demand, and charge the
//! battery could not accept). `residual_j = sources − sinks`.
//!
//! # SOC correction
//! The energy of the SOC change, `ΔE = (SOC_start − SOC_end) · Q · V_oc(SOC_mid)` (> 0 when the battery
//! was depleted), is converted to fuel with the run's mean engine efficiency (positive brake work / fuel
//! energy) and charge-path efficiency (chemical energy stored / mechanical energy into the motor while it
//! generated): `fuel_corrected = fuel + ΔE / (η_engine η_path LHV)`. Linear and symmetric (a surplus of
//! charge is credited at the same rate), zero when ΔSOC = 0. Fall-backs when the run has no fuel or no
//! charging: η_engine = 0.25, η_path = 0.8.

use serde::Serialize;

use crate::powertrain::driveline::WheelBalance;
use crate::powertrain::electric::BatteryStep;
use crate::powertrain::engine::EngineOp;
use crate::powertrain::roadload::WheelDemand;
use crate::powertrain::shaft::ShaftOutput;

/// Mean engine efficiency used for the SOC correction when the run burned no fuel.
pub const FALLBACK_ENGINE_EFFICIENCY: f64 = 0.25;
/// Charge-path efficiency used for the SOC correction when the run never charged.
pub const FALLBACK_CHARGE_PATH_EFFICIENCY: f64 = 0.8;

/// Where the energy of a run came from and went (see the module docs). All terms J.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, schemars::JsonSchema)]
pub struct EnergyAudit {
    /// Source: fuel mass × lower heating value.
    pub fuel_energy_j: f64,
    /// Source: `∫ V_oc I dt` (`η_c` applied on charge), net.
    pub battery_chemical_out_j: f64,
    /// Source: energy the powertrain failed to deliver (wheels, engine loads, bus loads).
    pub shortage_j: f64,
    /// Source: kinetic energy given to rotating parts by instantaneous speed changes (signed).
    pub speed_jump_energy_j: f64,
    /// Sink: fuel energy − engine brake work.
    pub engine_losses_j: f64,
    /// Sink: motor and inverter losses, `∫ (P_elec − T ω) dt`.
    pub motor_losses_j: f64,
    /// Sink: battery resistive and coulombic losses.
    pub battery_losses_j: f64,
    /// Sink: gearbox losses.
    pub gearbox_losses_j: f64,
    /// Sink: clutch slip at launch, `∫ T (ω_engine − ω_shaft) dt`.
    pub clutch_slip_losses_j: f64,
    /// Sink: `∫ ½ ρ C_d A v³ dt`.
    pub aero_j: f64,
    /// Sink: `∫ m g c_rr v dt`.
    pub rolling_j: f64,
    /// Sink: friction brakes.
    pub friction_braking_j: f64,
    /// Sink: mechanical accessories on the engine.
    pub accessories_mech_j: f64,
    /// Sink: electrical accessories on the bus.
    pub accessories_elec_j: f64,
    /// Sink: active-suspension supply energy (negative when regenerated to the HEV bus).
    pub as_supply_j: f64,
    /// Source: energy the actuators returned (`η_regen ∫ Σ max(-P_el, 0) dt`): onto the HEV's bus, or
    /// against the conventional car's accessory load.
    pub as_regenerated_j: f64,
    /// Sink: returned energy the conventional car could not use (beyond its accessory load).
    pub as_regen_lost_j: f64,
    /// Not in the balance: the actuators' copper loss (inside `as_supply_j` and `as_regenerated_j`).
    pub as_copper_loss_j: f64,
    /// Sink: kinetic energy at the end − at the start (car, wheels, shaft, engine, motor).
    pub kinetic_energy_change_j: f64,
    /// Sink: delivered beyond demand (lagging response) and charge the battery refused.
    pub surplus_j: f64,
    /// Not in the balance: engine brake work `∫ T ω dt`.
    pub engine_brake_work_j: f64,
    /// Not in the balance: motor shaft work `∫ T ω dt` (negative when generating).
    pub motor_mechanical_j: f64,
    /// Not in the balance: battery terminal energy `∫ V I dt`.
    pub battery_terminal_j: f64,
    /// Sum of the sources.
    pub sources_j: f64,
    /// Sum of the sinks.
    pub sinks_j: f64,
    /// Sources − sinks.
    pub residual_j: f64,
}

/// The active suspension's energies over one step, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct AsFlows {
    /// Supply energy drawn (< 0 regenerated to the HEV bus by the caller).
    pub supply_j: f64,
    /// Energy the actuators returned.
    pub regenerated_j: f64,
    /// Returned energy that found no load (conventional car).
    pub regen_lost_j: f64,
    /// Copper loss (already inside the two above).
    pub copper_loss_j: f64,
}

/// The flows of one step, each from its own quantity: what [`EnergyAudit::book`] and the run's totals
/// add up. Powers are step means, W; energies J.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepFlows<'a> {
    /// Step, s.
    pub dt_s: f64,
    /// The engine's operation.
    pub engine: &'a EngineOp,
    /// Fuel chemical energy, J.
    pub fuel_j: f64,
    /// Engine brake work `T ω dt`, J.
    pub brake_j: f64,
    /// Mechanical accessories on the engine (while it runs), J.
    pub accessories_mech_j: f64,
    /// Electrical accessories on the bus, W.
    pub accessories_elec_w: f64,
    /// The active suspension's energies over the step.
    pub as_energy: AsFlows,
    /// Clutch slip, W.
    pub clutch_loss_w: f64,
    /// Aerodynamic drag over the step, J.
    pub aero_j: f64,
    /// Rolling resistance over the step, J.
    pub rolling_j: f64,
    /// The wheels' side: gearbox loss, friction brakes, surplus, shortage.
    pub wheels: WheelBalance,
    /// Engine loads left unsupplied, W.
    pub load_shortage_w: f64,
    /// Engine torque beyond its loads with the clutch open, W.
    pub engine_surplus_w: f64,
    /// Motor shaft power `T ω`, W (< 0 generating).
    pub motor_mech_w: f64,
    /// Motor electrical power, W.
    pub motor_electrical_w: f64,
    /// The battery's step.
    pub battery: &'a BatteryStep,
    /// Kinetic energy of the speed jumps at the step's start, J.
    pub speed_jump_j: f64,
    /// Shortage where it arose: at the shaft, engine loads, bus, W.
    pub source_shortage_w: f64,
}

impl<'a> StepFlows<'a> {
    /// The flows of a step whose sources gave `out` for the wheel `demand`, ending in `wheels`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn of(
        dt_s: f64,
        out: &'a ShaftOutput,
        torque_request_n_m: f64,
        shaft_speed_rad_per_s: f64,
        demand: &WheelDemand,
        wheels: &WheelBalance,
        lhv_j_per_g: f64,
        accessory_mech_power_w: f64,
        as_energy: AsFlows,
        speed_jump_j: f64,
    ) -> Self {
        let op = &out.engine;
        let w_in = shaft_speed_rad_per_s;
        let bat = &out.battery;
        let shaft_shortage_w = (torque_request_n_m - out.shaft_torque_n_m).max(0.0) * w_in;
        Self {
            dt_s,
            engine: op,
            fuel_j: op.fuel_g_per_s * dt_s * lhv_j_per_g,
            brake_j: op.torque_n_m * op.speed_rad_per_s * dt_s,
            accessories_mech_j: if op.on {
                accessory_mech_power_w * dt_s
            } else {
                0.0
            },
            accessories_elec_w: out.accessory_elec_w,
            as_energy,
            clutch_loss_w: out.clutch_loss_w,
            aero_j: demand.aero_j,
            rolling_j: demand.rolling_j,
            wheels: *wheels,
            load_shortage_w: out.load_shortage_w,
            engine_surplus_w: out.surplus_w,
            motor_mech_w: out.motor_shaft_torque_n_m * w_in,
            motor_electrical_w: out.motor_electrical_w,
            battery: bat,
            speed_jump_j,
            source_shortage_w: shaft_shortage_w + out.load_shortage_w + bat.unmet_w,
        }
    }
}

impl EnergyAudit {
    /// Add one step's flows to the terms.
    #[inline]
    pub(crate) fn book(&mut self, f: &StepFlows) {
        let dt_s = f.dt_s;
        let bat = f.battery;
        self.fuel_energy_j += f.fuel_j;
        self.engine_brake_work_j += f.brake_j;
        self.engine_losses_j += f.fuel_j - f.brake_j;
        self.accessories_mech_j += f.accessories_mech_j;
        self.accessories_elec_j += f.accessories_elec_w * dt_s;
        self.as_supply_j += f.as_energy.supply_j;
        self.as_regenerated_j += f.as_energy.regenerated_j;
        self.as_regen_lost_j += f.as_energy.regen_lost_j;
        self.as_copper_loss_j += f.as_energy.copper_loss_j;
        self.clutch_slip_losses_j += f.clutch_loss_w * dt_s;
        self.gearbox_losses_j += f.wheels.gearbox_loss_w * dt_s;
        self.aero_j += f.aero_j;
        self.rolling_j += f.rolling_j;
        self.friction_braking_j += f.wheels.friction_w * dt_s;
        self.surplus_j += (f.wheels.surplus_w + f.engine_surplus_w + bat.refused_w) * dt_s;
        self.shortage_j += (f.wheels.shortage_w + f.load_shortage_w + bat.unmet_w) * dt_s;
        self.motor_mechanical_j += f.motor_mech_w * dt_s;
        self.motor_losses_j += (f.motor_electrical_w - f.motor_mech_w) * dt_s;
        self.battery_chemical_out_j += bat.chemical_w * dt_s;
        self.battery_losses_j += bat.loss_w * dt_s;
        self.battery_terminal_j += bat.terminal_w * dt_s;
        self.speed_jump_energy_j += f.speed_jump_j;
    }

    /// Fill in `sources_j`, `sinks_j` and `residual_j` from the terms.
    pub fn close(mut self) -> Self {
        self.sources_j = self.fuel_energy_j
            + self.battery_chemical_out_j
            + self.shortage_j
            + self.speed_jump_energy_j
            + self.as_regenerated_j;
        self.sinks_j = self.engine_losses_j
            + self.motor_losses_j
            + self.battery_losses_j
            + self.gearbox_losses_j
            + self.clutch_slip_losses_j
            + self.aero_j
            + self.rolling_j
            + self.friction_braking_j
            + self.accessories_mech_j
            + self.accessories_elec_j
            + self.as_supply_j
            + self.as_regen_lost_j
            + self.kinetic_energy_change_j
            + self.surplus_j;
        self.residual_j = self.sources_j - self.sinks_j;
        self
    }
}

/// The public summary of a powertrain run.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PowertrainSummary {
    /// `conventional` or `parallel_hev`.
    pub kind: &'static str,
    /// The engine map's name (from its header), as the report finds it again.
    pub engine_map: String,
    /// The engine's maximum power as it ran (after any `engine_power_kw` scaling), kW.
    pub engine_max_power_kw: f64,
    /// The test mass the run used and its parts (docs/MODEL.md §2.5).
    pub mass: crate::powertrain::mass::TestMass,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Distance, km.
    pub distance_km: f64,
    /// Fuel, L/100 km (0 when the distance is 0).
    pub fuel_l_per_100km: f64,
    /// Fuel, g.
    pub fuel_g: f64,
    /// Tailpipe HC, g/km (0 when the distance is 0, as all per-km values).
    pub hc_g_per_km: f64,
    /// Tailpipe CO, g/km.
    pub co_g_per_km: f64,
    /// Tailpipe NOx, g/km.
    pub nox_g_per_km: f64,
    /// Engine-out HC, g/km.
    pub engine_out_hc_g_per_km: f64,
    /// Engine-out CO, g/km.
    pub engine_out_co_g_per_km: f64,
    /// Engine-out NOx, g/km.
    pub engine_out_nox_g_per_km: f64,
    /// SOC at the start (HEV; null for the conventional car).
    pub soc_start: Option<f64>,
    /// SOC at the end (HEV).
    pub soc_end: Option<f64>,
    /// Fuel corrected for the SOC change (see the module docs), L/100 km; equal to `fuel_l_per_100km`
    /// for the conventional car.
    pub fuel_l_per_100km_soc_corrected: f64,
    /// Fuel equivalent of the SOC change, g (> 0 when the battery was depleted).
    pub soc_correction_fuel_g: f64,
    /// Energy the power sources failed to deliver where it was asked (at the gearbox input shaft, plus
    /// unsupplied engine and bus loads), J.
    pub shortage_energy_j: f64,
    /// Time with a mean shortage power above 1 W, s.
    pub shortage_time_s: f64,
    /// The engine's own deficit `∫ (demand − delivered) ω dt` (limit and lag); in the HEV the motor covers
    /// most of it, J.
    pub engine_deficit_energy_j: f64,
    /// Time with the estimated speed error above the trace tolerance, s.
    pub trace_miss_s: f64,
    /// Largest estimated speed error (see [`super::trace`]), m/s.
    pub trace_speed_error_max_m_per_s: f64,
    /// Time the catalyst first reached light-off, s (null when it never did).
    pub catalyst_light_off_s: Option<f64>,
    /// Tailpipe HC, g.
    pub hc_g: f64,
    /// Tailpipe CO, g.
    pub co_g: f64,
    /// Tailpipe NOx, g.
    pub nox_g: f64,
    /// Time with the engine running, s.
    pub engine_on_time_s: f64,
    /// Positive engine brake work / fuel energy (0 when no fuel).
    pub engine_mean_efficiency: f64,
    /// Engine temperature at the end, °C.
    pub engine_temp_end_c: f64,
    /// Catalyst temperature at the end, °C.
    pub catalyst_temp_end_c: f64,
    /// Lowest battery terminal voltage, V (HEV).
    pub battery_voltage_min_v: Option<f64>,
    /// Highest battery terminal voltage, V (HEV).
    pub battery_voltage_max_v: Option<f64>,
    /// Time the battery's power limit bound the bus loads, s (HEV; 0 for the conventional car).
    pub battery_limited_time_s: f64,
    /// Active-suspension supply energy, J.
    pub as_supply_energy_j: f64,
    /// The energy audit.
    pub audit: EnergyAudit,
    /// The zero-ΔSOC iteration that chose `soc_start` (with `simulation.soc_balance`; docs/MODEL.md §11): then
    /// this run's fuel is the balanced fuel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soc_balance: Option<SocBalance>,
}

/// How the initial SOC of a balanced run was found (the bracketed search on SOC_end - SOC_start).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SocBalance {
    /// Runs made, this one included.
    pub runs: u32,
    /// SOC_end - SOC_start of this run, |.| <= `tolerance`.
    pub delta_soc: f64,
    /// The initial SOC this run used (the balanced one).
    pub soc_initial: f64,
    /// The tolerance asked for.
    pub tolerance: f64,
    /// With `on_jump: nearest`, where no start balanced exactly: the two sides of the jump across zero,
    /// each `[SOC_start, SOC_end - SOC_start]` (this run is the one nearer zero; |delta_soc| may exceed
    /// the tolerance).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jump: Option<[[f64; 2]; 2]>,
}

/// The SOC correction's fuel equivalent, g: `ΔE / (η_engine η_path LHV)` with the fall-backs of the module
/// docs for non-positive or non-finite efficiencies.
pub fn soc_correction_fuel_g(
    delta_chemical_j: f64,
    engine_efficiency: f64,
    charge_path_efficiency: f64,
    lhv_j_per_g: f64,
) -> f64 {
    if delta_chemical_j == 0.0 {
        return 0.0;
    }
    let ok = |x: f64, fallback: f64| {
        if x.is_finite() && x > 0.0 && x <= 1.0 {
            x
        } else {
            fallback
        }
    };
    let eta_e = ok(engine_efficiency, FALLBACK_ENGINE_EFFICIENCY);
    let eta_p = ok(charge_path_efficiency, FALLBACK_CHARGE_PATH_EFFICIENCY);
    delta_chemical_j / (eta_e * eta_p * lhv_j_per_g)
}
