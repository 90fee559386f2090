//! Building a [`Powertrain`] from its spec: the maps resolved by [`crate::map_file`] (a built-in name or a
//! path relative to the scenario), scaled as the spec says, the shift schedule for the gearbox's gear
//! count, the HEV's electrical side and energy manager, and the state at t = 0.

use std::path::Path;

use crate::error::{Error, Result};
use crate::map_file;
use crate::powertrain::audit::EnergyAudit;
use crate::powertrain::checked::Checked;
use crate::powertrain::driveline::ShiftSchedule;
use crate::powertrain::electric::battery::BatteryModule;
use crate::powertrain::electric::motor::MotorMap;
use crate::powertrain::electric::Electric;
use crate::powertrain::engine::catalyst::CatalystMap;
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::engine::EngineUnit;
use crate::powertrain::gearbox::Gearbox;
use crate::powertrain::hev::HevParts;
use crate::powertrain::mass::{MassSources, TestMass};
use crate::powertrain::roadload::RoadLoad;
use crate::powertrain::spec::{HevSpec, PowertrainSpec};
use crate::powertrain::strategy::manager::EnergyManager;
use crate::powertrain::strategy::spec::StrategySpec;
use crate::powertrain::totals::Totals;
use crate::powertrain::trace::TraceEstimator;
use crate::powertrain::{Kind, Powertrain};
use crate::units::KMH_PER_M_PER_S;
use crate::vehicle::Vehicle;

impl Powertrain {
    /// Check `spec` and `vehicle`, then [`Powertrain::build`] with the spec's energy manager. A spec that
    /// fails [`PowertrainSpec::check`] (or a vehicle that fails [`Vehicle::validate`]) is [`Error::Data`]
    /// with the field path (`file` = `powertrain`); a map that cannot be read or scaled names its file.
    pub fn new(spec: &PowertrainSpec, vehicle: &Vehicle, base_dir: &Path) -> Result<Powertrain> {
        Self::with_manager(spec, vehicle, base_dir, None)
    }

    /// As [`Powertrain::new`], with the HEV's energy manager given (ignored for the conventional car;
    /// `None` builds the spec's strategy).
    pub fn with_manager(
        spec: &PowertrainSpec,
        vehicle: &Vehicle,
        base_dir: &Path,
        manager: Option<Box<dyn EnergyManager>>,
    ) -> Result<Powertrain> {
        let spec = spec.check().map_err(|e| e.in_file("powertrain"))?;
        vehicle
            .validate()
            .map_err(|e| e.within("vehicle").in_file("powertrain"))?;
        Self::build(spec, vehicle, base_dir, manager)
    }

    /// Build from a checked spec (nothing is checked again) for a valid `vehicle`, which gives the road
    /// load, wheel radius and inertia, and the mass: its test mass ([`TestMass`]: built from the parts
    /// for a vehicle whose `mass.mode` is `built_up`, else [`Vehicle::total_mass_kg`]). Maps resolve as
    /// [`crate::map_file`] says (a built-in name, or a path relative to `base_dir`). Errors: a map that
    /// cannot be read or scaled (naming its file), a shift schedule that does not fit the gearbox, a
    /// fuzzy rule base that cannot be read.
    pub fn build(
        spec: Checked<'_, PowertrainSpec>,
        vehicle: &Vehicle,
        base_dir: &Path,
        manager: Option<Box<dyn EnergyManager>>,
    ) -> Result<Powertrain> {
        let side = match spec.get() {
            PowertrainSpec::Conventional(c) => &c.engine_side,
            PowertrainSpec::ParallelHev(h) => &h.engine_side,
        };
        let gearbox: Gearbox = map_file::load(&side.gearbox, base_dir)?;
        Self::build_with_gearbox(spec, vehicle, gearbox, base_dir, manager)
    }

    /// As [`Powertrain::build`], with the gearbox the spec names already read (`gearbox`; the other maps
    /// are read here).
    pub fn build_with_gearbox(
        spec: Checked<'_, PowertrainSpec>,
        vehicle: &Vehicle,
        gearbox: Gearbox,
        base_dir: &Path,
        manager: Option<Box<dyn EnergyManager>>,
    ) -> Result<Powertrain> {
        let (side, parent) = match spec.get() {
            PowertrainSpec::Conventional(c) => (&c.engine_side, "conventional"),
            PowertrainSpec::ParallelHev(h) => (&h.engine_side, "parallel_hev"),
        };
        let mut engine_map: EngineMap = map_file::load(&side.engine, base_dir)?;
        if let Some(kw) = side.engine_power_kw {
            engine_map = engine_map
                .scaled_to_max_power(kw * 1000.0)
                .map_err(|e| e.in_file(&side.engine))?;
        }
        let catalyst: CatalystMap = map_file::load(&side.catalyst, base_dir)?;
        let upshift = side
            .shift
            .upshift_for(gearbox.gear_count())
            .map_err(|e| e.within("shift").within(parent).in_file("powertrain"))?;
        let shift = ShiftSchedule::new(&upshift, side.shift.hysteresis_kmh, side.shift.kickdown);
        let engine_inertia_kg_m2 = engine_map.inertia_kg_m2();
        let electric = match spec.get() {
            PowertrainSpec::Conventional(_) => None,
            PowertrainSpec::ParallelHev(h) => Some(electric_side(h, base_dir)?),
        };
        let (mass, at_mass) = TestMass::build(
            vehicle,
            &MassSources {
                engine: &engine_map,
                catalyst: &catalyst,
                gearbox: &gearbox,
                electric: electric.as_ref().map(|e| (e.motor(), e.pack())),
            },
        )
        .map_err(|e| e.within("vehicle").in_file("powertrain"))?;
        let engine = EngineUnit::new(
            engine_map,
            &catalyst,
            &side.thermal,
            side.idle_speed_rad_per_s,
            side.engine_time_constant_s,
        );
        let road = RoadLoad::of(&at_mass);
        let mut shaft_inertia_kg_m2 = gearbox.inertia_kg_m2();
        let kind = match (spec.get(), electric) {
            (PowertrainSpec::ParallelHev(h), Some(electric)) => {
                let k = electric.coupler_ratio();
                shaft_inertia_kg_m2 += electric.motor().inertia_kg_m2() * k * k;
                let manager = match manager {
                    Some(m) => m,
                    None => StrategySpec::build(
                        spec.part(&h.strategy),
                        engine.map(),
                        side.idle_speed_rad_per_s,
                        base_dir,
                    )?,
                };
                Kind::Hev(Box::new(HevParts::new(electric, manager)))
            }
            _ => Kind::Conventional,
        };
        // The conventional engine idles from t = 0; the HEV's stands still.
        let engine_speed = match kind {
            Kind::Conventional => side.idle_speed_rad_per_s,
            Kind::Hev(_) => 0.0,
        };
        let trace = TraceEstimator::new(
            road.effective_mass_kg(),
            side.trace_tolerance_kmh / KMH_PER_M_PER_S,
        );
        let mut pt = Powertrain {
            kind,
            road,
            mass,
            gearbox,
            shift,
            engine,
            accessory_mech_power_w: side.accessory_mech_power_w,
            engine_inertia_kg_m2,
            shaft_inertia_kg_m2,
            trace,
            speed_end_m_per_s: 0.0,
            shaft_speed_end_rad_per_s: 0.0,
            engine_speed_end_rad_per_s: engine_speed,
            kinetic_start_j: 0.0,
            audit: EnergyAudit::default(),
            totals: Totals::default(),
        };
        pt.kinetic_start_j = pt.kinetic_energy_j();
        Ok(pt)
    }
}

/// The HEV's motor (scaled to its power), battery pack, coupler and bus, at the spec's initial SOC.
fn electric_side(h: &HevSpec, base_dir: &Path) -> Result<Electric, Error> {
    let motor = map_file::load::<MotorMap>(&h.motor, base_dir)?
        .scaled_to_max_power(h.motor_power_kw * 1000.0)
        .map_err(|e| e.in_file(&h.motor))?;
    let pack = map_file::load::<BatteryModule>(&h.battery, base_dir)?
        .pack(h.modules, 1.0)
        .map_err(|e| e.in_file(&h.battery))?;
    Ok(Electric::new(
        motor,
        pack,
        h.torque_coupler_ratio,
        h.engine_side.thermal.ambient_c,
        h.soc_initial,
        h.motor_time_constant_s,
        h.accessory_elec_power_w,
    ))
}
