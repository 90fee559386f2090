//! Lumped cold-start thermal models: engine temperature, catalyst temperature, and the catalyst's
//! HC/CO/NOx conversion at that temperature (docs/MODEL.md §7.7).
//!
//! # Engine node
//! One node of heat capacity `C_e = m_engine,bare · c_p,engine` (ADVISOR's mass model for the bare engine,
//! 1.8 kg/kW × 41.0 kW = 73.8 kg, × 500 J/(kg·K) = 36.9 kJ/K for `FC_SI41_emis`; coolant and oil are not in
//! the data and are not counted). It is heated by the waste heat that does not leave with the exhaust,
//! `Q_e = (1 − f(ω)) · max(0, ṁ_fuel·LHV − T·ω)`, with `f(ω)` the engine file's share of waste heat to
//! the exhaust (0.4 at the map's lowest speed to 0.3 at its highest, linear, held outside), and cooled to
//! ambient through the file's conductances in series, cylinder → interior → exterior → compartment
//! (`1/G_e = 1/500 + 1/500 + 1/10`, G_e = 9.62 W/K; the compartment is taken at ambient). Above the
//! thermostat (96 °C) the coolant circuit holds the temperature, modelled as an extra conductance
//! `G_th (T − T_thermostat)` sized in [`ThermalModel::new`] so that the largest waste heat anywhere on the
//! map raises the node at most [`THERMOSTAT_OFFSET_K`] above the thermostat. Time constants for
//! `FC_SI41_emis`: below the thermostat `C_e/G_e` ≈ 3 840 s (a soak cools slowly); at 2000 rpm, 20 N·m
//! (4.2 kW brake, 0.48 g/s fuel, 10.1 kW into the engine) it reaches 95 °C in ≈ 280 s, at idle in ≈ 980 s;
//! above the thermostat `G_th` ≈ 206 kW/K and `C_e/(G_e + G_th)` ≈ 0.18 s.
//!
//! # Catalyst node
//! One node: monolith + internal shell (the can around the mat) at ADVISOR's sizing for the engine's peak
//! power (`s = P_max / 144 kW`, masses × s): `C_c = 2.2 s · 1070 + 2.3 s · 460` = 970 J/K for the 41 kW
//! engine. The external shield, pipes, manifold and muffler are not in the node. Heated by the exhaust gas,
//! `Q_gas = ε · ṁ_ex · c_p,gas · (T_ex − T_c)`, where `ṁ_ex = ṁ_fuel (1 + AFR)` and `T_ex` is ADVISOR's
//! engine-out exhaust temperature formula evaluated at the step's own operating point and fuel,
//! `T_ex = T_ambient + f(ω)(ṁ_fuel·LHV − T·ω)/(ṁ_ex c_p,gas)` (equal to
//! [`EngineMap::exhaust_temperature_c`] at the map's grid points at the test ambient; evaluating it at the
//! actual point keeps the split fuel = brake + engine heat + exhaust heat exact for any fuel the caller
//! passes, e.g. idle fuel off the grid). The effectiveness ε ([`ThermalSpec::catalyst_effectiveness`],
//! default 0.9): the honeycomb alone is a very effective exchanger (NTU = hA/(ṁc_p) ≈ 15 with laminar
//! h ≈ 140 W/(m²·K) on its 0.86 m² and ṁc_p ≈ 8 W/K at 2000 rpm, 20 N·m), the 10 % allows for the gas bypassing the can's heat
//! capacity and for the heat the cold manifold takes, which this one-node model does not resolve. Cooled to
//! ambient through the file's conductances internal shell → external shield (1.0 W/K) and internal shell
//! → pipes (0.2 W/K), shield and pipes taken at ambient (G_c = 1.2 W/K; soak time constant
//! `C_c/G_c` ≈ 810 s; at 2000 rpm, 20 N·m `C_c/(ε ṁc_p + G_c)` ≈ 115 s).
//!
//! Exothermic heat (on by default, [`ThermalSpec::exotherm`]): the converted HC and CO are oxidised in the
//! monolith, `Q_x = Σ ṁ_eo,i · η_i · Δh_i` with Δh_HC = the fuel's lower heating value (engine-out HC is
//! mostly unburnt fuel) and Δh_CO = 10.1 kJ/g (283 kJ/mol / 28.01 g/mol); NOx reduction is not counted (small
//! mass, and its reductant is the CO already counted). Once lit it is ≈ 0.7 kW at 2000 rpm, 20 N·m and raises
//! the warm steady temperature by ≈ 85 K (758 vs 673 °C); it moves light-off little (62 vs 63 s), as the CO
//! curve starts only at 220 °C.
//!
//! # Stepping
//! Over a step the inputs are held constant and each node follows its linear ODE `C dT/dt = a − g T`
//! exactly: `T_{n+1} = T_eq + (T_n − T_eq) e^{−dt/τ}` with `T_eq = a/g`, `τ = C/g` (written with `expm1` so
//! `g = 0` is the pure integrator). The engine's thermostat kink is crossed exactly: the time to reach the
//! thermostat is solved for and the rest of the step continues in the other regime. The update is
//! unconditionally stable and exact for constant input at any step; differences between dt = 1 ms and
//! dt = 1 s come from the inputs only (the operating point and the conversion held over the step).
//!
//! Conversion, tailpipe rates and the exothermic heat of a step use the catalyst temperature at the **start**
//! of the step (explicit, so tailpipe = engine-out × (1 − conversion) holds exactly for the reported
//! conversion). At dt = 1 s the catalyst moves ≲ 4 K per step during warm-up: a conversion lag ≲ 0.03.
//! The breakthrough limit of the catalyst file is not applied.
//!
//! # Light-off
//! The light-off temperature is the lowest temperature at which the HC curve reaches 50 % of its maximum
//! (298 °C for `EX_SI_CC`: 0.425 between 0 at 240 °C and 0.51 at 310 °C); the light-off time is the exact
//! time the catalyst node first reaches it (solved within the step), so it does not depend on dt.
//!
//! # Start conditions
//! Cold: both nodes at ambient. Hot: engine at the thermostat; catalyst at the lowest temperature at which
//! all three conversion curves have reached their maxima (550 °C for `EX_SI_CC`). Warm steady temperatures
//! in this model are ≈ 710 °C at idle and 730-760 °C at urban loads, so a hot start converts at its maximum
//! from t = 0 and stays there while the engine runs (after ≈ 10 min with the engine off it is below 550 °C).
//!
//! Cold-start light-off (20 °C ambient, from the engine map's fuel and emissions): 62 s at 2000 rpm, 20 N·m;
//! 42 s at 2800 rpm, 34 N·m; 182 s at a constant idle.

use crate::numerics::table::Table1;
use crate::powertrain::engine::catalyst::CatalystMap;
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::engine::node::{time_to_reach, PhiMemo};
use crate::powertrain::engine::species::{PerSpecies, Species};

use crate::powertrain::engine::thermal_spec::{default_ambient_c, default_effectiveness};

pub use crate::powertrain::engine::thermal_spec::{StartCondition, ThermalSpec, AMBIENT_RANGE_C};

/// Largest rise above the thermostat, K, at the largest waste heat anywhere on the engine map: sizes the
/// thermostat conductance.
pub const THERMOSTAT_OFFSET_K: f64 = 0.5;

/// Heat of oxidation of CO to CO₂, J/g (283 kJ/mol over 28.01 g/mol).
pub const CO_OXIDATION_J_PER_G: f64 = 10_100.0;

/// What one [`ThermalModel::step`] produced.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThermalStep {
    /// Tailpipe rates over the step, g/s: engine-out × (1 − conversion).
    pub tailpipe_g_per_s: PerSpecies,
    /// Conversion fractions used over the step (at the step's starting catalyst temperature).
    pub conversion: PerSpecies,
    /// Engine temperature at the end of the step, °C.
    pub engine_temp_c: f64,
    /// Catalyst temperature at the end of the step, °C.
    pub catalyst_temp_c: f64,
}

/// Lumped engine and catalyst temperatures and the catalyst's conversion (see the module docs).
#[derive(Debug, Clone)]
pub struct ThermalModel {
    ambient_c: f64,
    // Engine node.
    pub(super) engine_heat_capacity_j_per_k: f64,
    pub(super) engine_loss_w_per_k: f64,
    thermostat_c: f64,
    pub(super) thermostat_w_per_k: f64,
    lhv_j_per_g: f64,
    air_fuel_ratio: f64,
    exhaust_cp_j_per_kg_k: f64,
    share_speed_lo_rad_per_s: f64,
    share_speed_hi_rad_per_s: f64,
    share_lo: f64,
    share_hi: f64,
    // Catalyst node.
    pub(super) catalyst_heat_capacity_j_per_k: f64,
    pub(super) catalyst_loss_w_per_k: f64,
    effectiveness: f64,
    oxidation_j_per_g: PerSpecies,
    conversion: [Table1; 3],
    /// The three conversion curves share one temperature axis (one search serves all three).
    conversion_shared_axis: bool,
    light_off_temp_c: Option<f64>,
    /// Remembered update factors of the engine node below and above the thermostat, and of the catalyst.
    engine_below_memo: PhiMemo,
    engine_above_memo: PhiMemo,
    catalyst_memo: PhiMemo,
    // State.
    time_s: f64,
    engine_temp_c: f64,
    catalyst_temp_c: f64,
    light_off_time_s: Option<f64>,
}

/// Lowest temperature at which `curve` reaches `level` (linear between breakpoints), if it does.
fn first_reaching(curve: &Table1, level: f64) -> Option<f64> {
    let (x, y) = (curve.x(), curve.y());
    if y.first().is_some_and(|&y0| y0 >= level) {
        return x.first().copied();
    }
    for i in 1..x.len() {
        if y[i] >= level && y[i - 1] < level {
            return Some(x[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (x[i] - x[i - 1]));
        }
    }
    None
}

fn curve_max(curve: &Table1) -> f64 {
    curve.y().iter().copied().fold(0.0, f64::max)
}

impl ThermalModel {
    /// Build the model for `engine` and `catalyst` (sized for the engine's peak power
    /// [`EngineMap::max_power_w`]; ADVISOR sizes with the unscaled engine's power) and set the start
    /// temperatures of `spec`. `spec` should have passed [`ThermalSpec::validate`]; out-of-range values are
    /// clamped into range here rather than refused.
    pub fn new(engine: &EngineMap, catalyst: &CatalystMap, spec: &ThermalSpec) -> ThermalModel {
        let ambient_c = if spec.ambient_c.is_finite() {
            spec.ambient_c.clamp(AMBIENT_RANGE_C.0, AMBIENT_RANGE_C.1)
        } else {
            default_ambient_c()
        };
        let effectiveness = if spec.catalyst_effectiveness.is_finite() {
            spec.catalyst_effectiveness.clamp(0.0, 1.0)
        } else {
            default_effectiveness()
        };
        let et = engine.thermal();
        let ex = engine.exhaust();

        // Engine node. Guard against a zero heat capacity (not refused by the map checks).
        let engine_heat_capacity_j_per_k =
            (engine.base_mass_kg() * et.engine_specific_heat_j_per_kg_k).max(1.0);
        let series = [
            et.cylinder_to_interior_conductance_w_per_k,
            et.interior_to_exterior_conductance_w_per_k,
            et.engine_to_compartment_conductance_w_per_k,
        ];
        let engine_loss_w_per_k = if series.iter().all(|&g| g > 0.0) {
            1.0 / series.iter().map(|g| 1.0 / g).sum::<f64>()
        } else {
            0.0
        };
        let speed = engine.speed_axis_rad_per_s();
        let torque = engine.torque_axis_n_m();
        let share_speed_lo_rad_per_s = speed.first().copied().unwrap_or(0.0);
        let share_speed_hi_rad_per_s = speed.last().copied().unwrap_or(0.0);
        let lhv_j_per_g = engine.fuel_lower_heating_value_j_per_g();

        let mut model = ThermalModel {
            ambient_c,
            engine_heat_capacity_j_per_k,
            engine_loss_w_per_k,
            thermostat_c: et.thermostat_c,
            thermostat_w_per_k: 0.0,
            lhv_j_per_g,
            air_fuel_ratio: ex.air_fuel_ratio,
            exhaust_cp_j_per_kg_k: ex.exhaust_gas_specific_heat_j_per_kg_k,
            share_speed_lo_rad_per_s,
            share_speed_hi_rad_per_s,
            share_lo: ex.waste_heat_to_exhaust_fraction_at_speed_min,
            share_hi: ex.waste_heat_to_exhaust_fraction_at_speed_max,
            catalyst_heat_capacity_j_per_k: 1.0,
            catalyst_loss_w_per_k: 0.0,
            effectiveness,
            oxidation_j_per_g: if spec.exotherm {
                PerSpecies::from_fn(|s| match s {
                    Species::Hc => lhv_j_per_g,
                    Species::Co => CO_OXIDATION_J_PER_G,
                    Species::Nox => 0.0,
                })
            } else {
                PerSpecies::ZERO
            },
            conversion: Species::ALL.map(|s| catalyst.conversion_curve(s).clone()),
            conversion_shared_axis: false,
            light_off_temp_c: None,
            engine_below_memo: PhiMemo::EMPTY,
            engine_above_memo: PhiMemo::EMPTY,
            catalyst_memo: PhiMemo::EMPTY,
            time_s: 0.0,
            engine_temp_c: ambient_c,
            catalyst_temp_c: ambient_c,
            light_off_time_s: None,
        };

        let [c0, c1, c2] = &model.conversion;
        model.conversion_shared_axis = c0.same_axis(c1) && c0.same_axis(c2);

        // Thermostat conductance: the largest engine heat on the grid held within THERMOSTAT_OFFSET_K.
        let mut q_max_w: f64 = 0.0;
        for &w in speed {
            for &t in torque {
                let fuel = engine.fuel_g_per_s(w, t);
                q_max_w = q_max_w.max(model.heat_split_w(w, t, fuel).0);
            }
        }
        model.thermostat_w_per_k = (q_max_w / THERMOSTAT_OFFSET_K).max(100.0);

        // Catalyst node.
        let p = engine.max_power_w();
        let s = catalyst.size_scale(p);
        let ct = catalyst.thermal();
        let cp = &ct.specific_heat_j_per_kg_k;
        model.catalyst_heat_capacity_j_per_k = (s
            * (ct.mass_kg.monolith * cp.monolith + ct.mass_kg.internal_shell * cp.internal_shell))
            .max(1.0);
        model.catalyst_loss_w_per_k =
            ct.conductance_w_per_k.internal_to_external + ct.conductance_w_per_k.internal_to_pipes;

        let hc = &model.conversion[Species::Hc.index()];
        let hc_max = curve_max(hc);
        model.light_off_temp_c = if hc_max > 0.0 {
            first_reaching(hc, 0.5 * hc_max)
        } else {
            None
        };

        if spec.start == StartCondition::Hot {
            model.engine_temp_c = model.thermostat_c;
            model.catalyst_temp_c = model.hot_catalyst_temp_c();
        }
        if model
            .light_off_temp_c
            .is_some_and(|t| model.catalyst_temp_c >= t)
        {
            model.light_off_time_s = Some(0.0);
        }
        model
    }

    /// Warm catalyst temperature of a hot start, °C: the lowest temperature at which every conversion curve
    /// has reached its maximum.
    pub(super) fn hot_catalyst_temp_c(&self) -> f64 {
        self.conversion
            .iter()
            .filter_map(|c| first_reaching(c, curve_max(c)))
            .fold(self.ambient_c, f64::max)
    }

    /// Share of the waste heat leaving with the exhaust at `speed`, linear between the map's lowest and
    /// highest speed, held outside.
    fn exhaust_share(&self, speed_rad_per_s: f64) -> f64 {
        let (lo, hi) = (self.share_speed_lo_rad_per_s, self.share_speed_hi_rad_per_s);
        if hi <= lo {
            return self.share_lo;
        }
        let x = ((speed_rad_per_s - lo) / (hi - lo)).clamp(0.0, 1.0);
        self.share_lo + (self.share_hi - self.share_lo) * x
    }

    /// (heat into the engine node, heat carried by the exhaust above ambient), W.
    pub(super) fn heat_split_w(
        &self,
        speed_rad_per_s: f64,
        torque_n_m: f64,
        fuel_g_per_s: f64,
    ) -> (f64, f64) {
        let waste_w = (fuel_g_per_s * self.lhv_j_per_g - torque_n_m * speed_rad_per_s).max(0.0);
        let to_exhaust_w = self.exhaust_share(speed_rad_per_s) * waste_w;
        (waste_w - to_exhaust_w, to_exhaust_w)
    }

    /// Heat-capacity rate of the exhaust flow for `fuel_g_per_s`, W/K.
    fn exhaust_capacity_rate_w_per_k(&self, fuel_g_per_s: f64) -> f64 {
        fuel_g_per_s * (1.0 + self.air_fuel_ratio) / 1000.0 * self.exhaust_cp_j_per_kg_k
    }

    /// Advance `dt_s` with the engine's mean operating point over the step (engine_on false → speed, torque,
    /// fuel all 0: engine and catalyst cool) and engine-out rates, g/s.
    ///
    /// Non-finite or negative `dt_s` is treated as 0; non-finite operating inputs as 0, negative fuel as 0.
    /// The tailpipe rates are `engine_out × (1 − conversion)` with the conversion at the catalyst temperature
    /// at the start of the step.
    pub fn step(
        &mut self,
        dt_s: f64,
        engine_on: bool,
        speed_rad_per_s: f64,
        torque_n_m: f64,
        fuel_g_per_s: f64,
        engine_out_g_per_s: PerSpecies,
    ) -> ThermalStep {
        let dt_s = if dt_s.is_finite() && dt_s > 0.0 {
            dt_s
        } else {
            0.0
        };
        let clean = |v: f64| if v.is_finite() { v } else { 0.0 };
        let (w, tq, fuel) = if engine_on {
            (
                clean(speed_rad_per_s),
                clean(torque_n_m),
                clean(fuel_g_per_s).max(0.0),
            )
        } else {
            (0.0, 0.0, 0.0)
        };

        let t_cat0 = self.catalyst_temp_c;
        let mut conversion = PerSpecies::ZERO;
        let mut tailpipe_g_per_s = PerSpecies::ZERO;
        let mut exotherm_w = 0.0;
        let cell = self.conversion[Species::Hc.index()].locate(t_cat0);
        for s in Species::ALL {
            let curve = &self.conversion[s.index()];
            conversion[s] = if self.conversion_shared_axis {
                curve.eval_at(cell)
            } else {
                curve.eval(t_cat0)
            };
            let eo = engine_out_g_per_s[s];
            tailpipe_g_per_s[s] = eo * (1.0 - conversion[s]);
            if eo.is_finite() && eo > 0.0 {
                exotherm_w += eo * conversion[s] * self.oxidation_j_per_g[s];
            }
        }

        let (q_engine_w, q_exhaust_w) = self.heat_split_w(w, tq, fuel);
        self.engine_temp_c = self.advance_engine(dt_s, q_engine_w);

        // Catalyst: C dT/dt = ε(q_ex + ṁc_p (T_amb − T)) + Q_x − G (T − T_amb) = a − g T.
        let mcp = self.exhaust_capacity_rate_w_per_k(fuel);
        let eps = self.effectiveness;
        let g = eps * mcp + self.catalyst_loss_w_per_k;
        let a = eps * q_exhaust_w + exotherm_w + g * self.ambient_c;
        let c = self.catalyst_heat_capacity_j_per_k;
        let t_cat1 = self.catalyst_memo.advance(t_cat0, dt_s, c, a, g);
        if self.light_off_time_s.is_none() {
            if let Some(t_lo) = self.light_off_temp_c {
                if t_cat0 < t_lo && t_cat1 >= t_lo {
                    let within = time_to_reach(t_cat0, t_lo, c, a, g)
                        .unwrap_or(dt_s)
                        .clamp(0.0, dt_s);
                    self.light_off_time_s = Some(self.time_s + within);
                }
            }
        }
        self.catalyst_temp_c = t_cat1;
        self.time_s += dt_s;

        ThermalStep {
            tailpipe_g_per_s,
            conversion,
            engine_temp_c: self.engine_temp_c,
            catalyst_temp_c: self.catalyst_temp_c,
        }
    }

    /// Exact engine-node update over `dt_s` with `q_w` into the node, crossing the thermostat kink exactly.
    fn advance_engine(&mut self, dt_s: f64, q_w: f64) -> f64 {
        let c = self.engine_heat_capacity_j_per_k;
        let (g, ta) = (self.engine_loss_w_per_k, self.ambient_c);
        let (gt, tt) = (self.thermostat_w_per_k, self.thermostat_c);
        let below = (q_w + g * ta, g);
        let above = (q_w + g * ta + gt * tt, g + gt);
        let mut t = self.engine_temp_c;
        let mut rem = dt_s;
        // Constant input: the trajectory is monotone, so it crosses the kink at most once.
        for _ in 0..2 {
            let is_above = t > tt || (t == tt && below.0 - below.1 * tt > 0.0);
            let (a, gg) = if is_above { above } else { below };
            let memo = if is_above {
                &mut self.engine_above_memo
            } else {
                &mut self.engine_below_memo
            };
            let next = memo.advance(t, rem, c, a, gg);
            let crosses = if is_above { next < tt } else { next > tt };
            if !crosses {
                return next;
            }
            match time_to_reach(t, tt, c, a, gg) {
                Some(ts) if ts < rem => {
                    t = tt;
                    rem -= ts;
                }
                _ => return next,
            }
        }
        t
    }

    /// First time the HC conversion reached 50 % of its maximum (the usual light-off definition), s since
    /// start: the exact time the catalyst node first reached the light-off temperature (0 for a hot start;
    /// `None` before light-off).
    pub fn light_off_time_s(&self) -> Option<f64> {
        self.light_off_time_s
    }

    /// Light-off temperature, °C: the lowest temperature at which the HC curve reaches 50 % of its maximum
    /// (`None` if the HC curve is zero everywhere).
    pub fn light_off_temp_c(&self) -> Option<f64> {
        self.light_off_temp_c
    }

    /// Engine temperature, °C.
    pub fn engine_temp_c(&self) -> f64 {
        self.engine_temp_c
    }

    /// Catalyst temperature, °C.
    pub fn catalyst_temp_c(&self) -> f64 {
        self.catalyst_temp_c
    }

    /// Simulated time since the start, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
}
