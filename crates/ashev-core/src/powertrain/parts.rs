//! What a built [`Powertrain`] is made of, read-only: its parts (road load, engine, gearbox, shift
//! schedule, electrical side), inertias and loads, the kickdown's gear capacity, and the restart at
//! another SOC that the zero-ΔSOC iteration uses. The step itself is in the folder's `mod.rs`.

use super::driveline::ShiftSchedule;
use super::electric::Electric;
use super::engine::EngineUnit;
use super::gearbox::Gearbox;
use super::roadload::RoadLoad;
use super::wheel_capacity_w;
use super::{Kind, Powertrain};

impl Powertrain {
    /// `true` for the HEV.
    pub fn is_hev(&self) -> bool {
        matches!(self.kind, Kind::Hev(_))
    }

    /// The road load in use.
    pub fn road_load(&self) -> &RoadLoad {
        &self.road
    }

    /// The test mass the road load uses and its parts.
    pub fn mass(&self) -> &super::mass::TestMass {
        &self.mass
    }

    /// The engine (map, idle speed, thermal state).
    pub fn engine(&self) -> &EngineUnit {
        &self.engine
    }

    /// The gearbox in use.
    pub fn gearbox(&self) -> &Gearbox {
        &self.gearbox
    }

    /// The shift schedule at its state now (first gear at t = 0); clone it to drive a gear choice of
    /// one's own (the full-load runs of [`crate::performance`]).
    pub fn shift_schedule(&self) -> &ShiftSchedule {
        &self.shift
    }

    /// Mechanical accessory load on the running engine's crankshaft, W.
    pub fn accessory_mech_power_w(&self) -> f64 {
        self.accessory_mech_power_w
    }

    /// Rotating inertia of the engine, kg·m².
    pub fn engine_inertia_kg_m2(&self) -> f64 {
        self.engine_inertia_kg_m2
    }

    /// Rotating inertia on the gearbox input shaft (the gearbox's, and in the HEV the motor's through
    /// the coupler, `J_m k²`), kg·m².
    pub fn shaft_inertia_kg_m2(&self) -> f64 {
        self.shaft_inertia_kg_m2
    }

    /// The largest wheel power gear `gear` (0 = first) gives at vehicle speed `speed_m_per_s` in steady
    /// state, as the kickdown sees it (engine at wide-open throttle less the mechanical accessories, the
    /// HEV's motor at its continuous limit), W; `None` if the engine would over-speed.
    pub fn gear_capacity_w(&self, gear: usize, speed_m_per_s: f64) -> Option<f64> {
        wheel_capacity_w(
            &self.engine,
            &self.gearbox,
            &self.kind,
            &self.road,
            gear,
            speed_m_per_s,
            self.accessory_mech_power_w,
        )
    }

    /// The HEV's electrical side (None for the conventional car).
    pub fn electric(&self) -> Option<&Electric> {
        match &self.kind {
            Kind::Hev(h) => Some(&h.electric),
            Kind::Conventional => None,
        }
    }

    /// The HEV at t = 0 with its battery at `soc` instead of the spec's initial SOC (the zero-ΔSOC
    /// iteration's handle). `soc` must be in [`SOC_INITIAL_RANGE`](super::cars::SOC_INITIAL_RANGE), the range of `soc_initial`; the
    /// conventional car and a powertrain that has stepped are refused.
    pub fn restarted_at_soc(&self, soc: f64) -> Result<Powertrain, crate::error::Invalid> {
        super::cars::check_soc_initial(soc)?;
        if self.totals.time_s != 0.0 {
            return Err(crate::error::Invalid::new(
                "soc_initial",
                "the powertrain has already stepped; only a powertrain at t = 0 can be restarted",
            ));
        }
        let mut pt = self.clone();
        match &mut pt.kind {
            Kind::Hev(h) => h.electric.restart_at_soc(soc),
            Kind::Conventional => {
                return Err(crate::error::Invalid::new(
                    "soc_initial",
                    "the conventional car has no battery",
                ))
            }
        }
        Ok(pt)
    }

    /// Simulated time so far, s.
    pub fn time_s(&self) -> f64 {
        self.totals.time_s
    }
}
