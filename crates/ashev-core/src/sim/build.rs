//! Building a loaded variant, each part once: its drive cycle (a CSV cycle read) and the run's length,
//! its ride model (the LQR design and the eigen-analysis) and the step that model allows, its road (a
//! CSV road read, an ISO 8608 road synthesised) and its powertrain (the gearbox map read once, the shift
//! schedule fitted to its gear count). What cannot be built is refused as a field of the variant's
//! layered document ([`Refused`]); [`super::Prepared::new`] has the variant's origin locate it in the
//! file, at the line and column a refusal at load would have.

use super::run_length;
use crate::cycle::{CycleKind, DriveCycle};
use crate::error::{Error, Invalid};
use crate::map_file;
use crate::powertrain::gearbox::Gearbox;
use crate::powertrain::{Powertrain, PowertrainSpec};
use crate::record::iso2631::WkFilter;
use crate::ride::{RideModel, SuspensionSpec};
use crate::road::{Road, RoadSpec};
use crate::scenario::path::FieldPath;
use crate::scenario::{Refused, ScenarioSpec, StepLimit, Variant};
use crate::vehicle::{MassMode, Vehicle};
use std::path::Path;

/// A road a variant was built with, which a build of the same variant after an edit takes (a clone)
/// instead of building it again, when the road's spec and the length it was built for are the same.
pub(super) struct BuiltRoad<'a> {
    pub(super) spec: &'a RoadSpec,
    /// The length the road was built for (what the front wheels reach), m.
    pub(super) length_m: f64,
    pub(super) road: &'a Road,
}

/// A variant's parts, built.
pub(super) struct Built {
    pub(super) cycle: DriveCycle,
    /// Base steps of the run (at least 1).
    pub(super) steps: u64,
    /// The ride model, the road and the length it was built for, m (None without a road).
    pub(super) ride: Option<(RideModel, Road, f64)>,
    /// The powertrain at its initial state (None without one).
    pub(super) powertrain: Option<Powertrain>,
}

/// Build every part of `v`; relative data paths resolve against `base_dir`. The checks run in the
/// order a load ran them before the build was its own phase: the ride model and its step, the cycle
/// and the run's length, the shift schedule against the gearbox, the road, the powertrain's maps.
/// `reuse`, a road this variant was built with before, is taken instead of building the road again
/// when its spec and length are this build's.
pub(super) fn build(
    v: &Variant,
    base_dir: &Path,
    reuse: Option<BuiltRoad<'_>>,
) -> Result<Built, Refused> {
    let spec = &v.spec;
    let model = ride_model(v, &v.vehicle)?;
    let cycle =
        DriveCycle::build(&spec.cycle, base_dir).map_err(|e| data_file(cycle_field(spec), e))?;
    let steps = run_length::steps(spec, &cycle)?;
    if let Some(RoadSpec::Sine(sine)) = &spec.road {
        check_sine_resolved(sine.wavelength_m, &cycle, spec.simulation.dt_s)?;
    }
    let gearbox = match &spec.powertrain {
        Some(p) => Some(gearbox(p, base_dir)?),
        None => None,
    };
    let ride = match (model, &spec.road) {
        (Some(model), Some(road_spec)) => {
            let wheelbase = v.vehicle.wheelbase_m();
            // The front wheels reach at most the cycle's distance (a constant cycle run longer goes on).
            let reach = cycle.distance_m(steps as f64 * spec.simulation.dt_s) + wheelbase + 10.0;
            let road = match reuse {
                Some(r) if r.spec == road_spec && r.length_m == reach => r.road.clone(),
                _ => Road::build(road_spec, reach, base_dir).map_err(|e| match road_spec {
                    RoadSpec::Csv(_) => {
                        data_file(FieldPath::root().key("road").key("csv").key("path"), e)
                    }
                    _ => Refused::Located(e),
                })?,
            };
            let driven_m = cycle.distance_m(steps as f64 * spec.simulation.dt_s);
            check_road_long_enough(road_spec, &road, driven_m)?;
            Some((model, road, reach))
        }
        _ => None,
    };
    let powertrain = match (&spec.powertrain, gearbox) {
        (Some(p), Some(gearbox)) => Some(powertrain(p, &v.vehicle, gearbox, base_dir)?),
        _ => None,
    };
    // A test mass built from the parts moves the ride's sprung mass and inertias: the ride model is
    // built again for the vehicle at that mass (and its step checked again).
    let ride = match (ride, &powertrain) {
        (Some((_, road, reach)), Some(pt)) if pt.mass().mode == MassMode::BuiltUp => {
            let at_mass = v
                .vehicle
                .with_test_mass(pt.mass().test_mass_kg)
                .map_err(|e| at(e.within("vehicle")))?;
            ride_model(v, &at_mass)?.map(|model| (model, road, reach))
        }
        (ride, _) => ride,
    };
    Ok(Built {
        cycle,
        steps,
        ride,
        powertrain,
    })
}

/// A measured road (CSV or samples) must reach as far as the front wheels drive (`driven_m`, m), unless
/// its spec says what it is past its end (`past_end`): else the run would describe a road the user did
/// not give. Refused at the road's `past_end` (the field to add), naming both lengths.
fn check_road_long_enough(spec: &RoadSpec, road: &Road, driven_m: f64) -> Result<(), Refused> {
    let (Some(end_m), None) = (road.end_m(), spec.past_end()) else {
        return Ok(());
    };
    if end_m >= driven_m {
        return Ok(());
    }
    let kind = match spec {
        RoadSpec::Samples(_) => "samples",
        _ => "csv",
    };
    Err(Refused::At(
        FieldPath::root().key("road").key(kind),
        format!(
            "the road ends at {} m but the cycle drives {driven_m:.1} m; give past_end: repeat, hold \
             or flat to say what the road is past its end, or a road as long as the drive",
            crate::check::num(end_m),
        ),
    ))
}

/// The fewest steps per wavelength of a sine road at the cycle's top speed. Sampling needs two
/// (shorter waves alias into longer ones, a road the user did not give); at ten, a linear
/// interpolation between the sampled heights misses the crest by under 5 % ((π/10)²/2).
const SINE_STEPS_PER_WAVELENGTH: f64 = 10.0;

/// A sine road's wavelength must be resolved by the step at the cycle's top speed.
fn check_sine_resolved(wavelength_m: f64, cycle: &DriveCycle, dt_s: f64) -> Result<(), Refused> {
    let per_step_m = cycle.max_speed_m_per_s() * dt_s;
    let shortest_m = SINE_STEPS_PER_WAVELENGTH * per_step_m;
    if wavelength_m >= shortest_m {
        return Ok(());
    }
    Err(Refused::At(
        FieldPath::root()
            .key("road")
            .key("sine")
            .key("wavelength_m"),
        format!(
            "must be at least {} m: at the cycle's top speed the car moves {} m per step \
             (simulation.dt_s), and a wave needs {SINE_STEPS_PER_WAVELENGTH} steps to be resolved \
             (shorter ones alias into a road that was not given), got {}",
            crate::check::sig(shortest_m),
            crate::check::sig(per_step_m),
            crate::check::num(wavelength_m)
        ),
    ))
}

/// Build the parts of `v` that a change in its `section` reaches and check them as [`build`] does:
/// the ride model and its step (`suspension`), with the cycle and the run's length (`simulation`), the
/// cycle and the run's length (`cycle`); for `road`, `powertrain` or any other section, every part.
pub(super) fn check_section(v: &Variant, base_dir: &Path, section: &str) -> Result<(), Refused> {
    let spec = &v.spec;
    let run_length = || -> Result<(), Refused> {
        let cycle = DriveCycle::build(&spec.cycle, base_dir)
            .map_err(|e| data_file(cycle_field(spec), e))?;
        run_length::steps(spec, &cycle)?;
        // The cycle's top speed and the step set the shortest sine a road may have.
        match &spec.road {
            Some(RoadSpec::Sine(sine)) => {
                check_sine_resolved(sine.wavelength_m, &cycle, spec.simulation.dt_s)
            }
            _ => Ok(()),
        }
    };
    match section {
        // A built-up mass needs the powertrain's parts: the whole build.
        "suspension" | "simulation"
            if v.vehicle.mass_mode() == MassMode::BuiltUp && spec.powertrain.is_some() =>
        {
            build(v, base_dir, None).map(|_| ())
        }
        "suspension" => ride_model(v, &v.vehicle).map(|_| ()),
        "simulation" => {
            ride_model(v, &v.vehicle)?;
            run_length()
        }
        "cycle" => run_length(),
        _ => build(v, base_dir, None).map(|_| ()),
    }
}

/// The ride model of `v` for `vehicle` (its own, or at the test mass built from its parts; None without
/// a road), checked against the step: `simulation.dt_s` must resolve the model's fastest mode and suit
/// the ISO 2631 filter.
pub(crate) fn ride_model(v: &Variant, vehicle: &Vehicle) -> Result<Option<RideModel>, Refused> {
    let spec = &v.spec;
    if spec.road.is_none() {
        return Ok(None);
    }
    let g = vehicle.road_load.gravity_m_per_s2;
    let model = RideModel::build(&vehicle.ride, &spec.suspension, g)
        .map_err(|e| at(e.within("suspension")))?;
    let dt = spec.simulation.dt_s;
    spec.suspension
        .control_steps(dt)
        .map_err(|e| at(e.within("suspension")))?;
    if !model.step_within_limit(dt) {
        let max_dt = model.max_step_s();
        let two_pi = 2.0 * std::f64::consts::PI;
        let f_max = model.max_eigen_rad_per_s() / two_pi;
        // The passive car's fastest mode is its wheel hop; a faster one is the control law's.
        let passive = RideModel::build(&vehicle.ride, &SuspensionSpec::default(), g)
            .map(|m| m.max_eigen_rad_per_s() / two_pi)
            .unwrap_or(f_max);
        let (limit, mode) = if f_max > 1.5 * passive {
            (StepLimit::ControlLaw, format!("a mode of the suspension's control law at {f_max:.2} Hz (the passive car's wheel hop is at {passive:.2} Hz)"))
        } else {
            (
                StepLimit::WheelHop,
                format!("the fastest (wheel-hop) mode at {f_max:.2} Hz"),
            )
        };
        return Err(Refused::StepTooLarge {
            message: format!("must be in (0, {max_dt:.6}] s to resolve {mode}, got {dt}"),
            limit,
        });
    }
    WkFilter::new(dt).map_err(|e| at(e.within("simulation")))?;
    Ok(Some(model))
}

/// The gearbox map `p` names, read once, and the shift schedule checked against its gear count (refused
/// at `shift.upshift_kmh` or `shift`). A map that cannot be read names its own file, line and column.
fn gearbox(p: &PowertrainSpec, base_dir: &Path) -> Result<Gearbox, Refused> {
    let (car, side) = match p {
        PowertrainSpec::Conventional(c) => ("conventional", &c.engine_side),
        PowertrainSpec::ParallelHev(h) => ("parallel_hev", &h.engine_side),
    };
    let gearbox: Gearbox = map_file::load(&side.gearbox, base_dir).map_err(Refused::Located)?;
    if let Err(inv) = side.shift.upshift_for(gearbox.gear_count()) {
        let shift = FieldPath::root().key("powertrain").key(car).key("shift");
        return Err(Refused::At(
            shift.key(&inv.field),
            format!("{} (gearbox {})", inv.message, side.gearbox),
        ));
    }
    Ok(gearbox)
}

/// The powertrain of `p` for `vehicle` with its `gearbox` (read by [`gearbox`]).
fn powertrain(
    p: &PowertrainSpec,
    vehicle: &Vehicle,
    gearbox: Gearbox,
    base_dir: &Path,
) -> Result<Powertrain, Refused> {
    let checked = p
        .check()
        .map_err(|e| Refused::Located(e.in_file("powertrain")))?;
    vehicle
        .validate()
        .map_err(|e| Refused::Located(e.within("vehicle").in_file("powertrain")))?;
    Powertrain::build_with_gearbox(checked, vehicle, gearbox, base_dir, None)
        .map_err(Refused::Located)
}

/// The field of the cycle's file (for a CSV cycle) or of the cycle, to blame for a cycle that cannot
/// be built.
fn cycle_field(spec: &ScenarioSpec) -> FieldPath {
    match spec.cycle.kind {
        CycleKind::Csv { .. } => FieldPath::root().key("cycle").key("csv").key("path"),
        CycleKind::Samples(_) => FieldPath::root().key("cycle").key("samples"),
        _ => FieldPath::root().key("cycle"),
    }
}

/// A data file named at `field` that failed: one that cannot be read (missing, empty path, not a
/// regular file, too large) is the field's error, at its line; bad content is the file's own error.
fn data_file(field: FieldPath, e: Error) -> Refused {
    match e {
        Error::Io { .. } => Refused::At(field, e.to_string()),
        other => Refused::Located(other),
    }
}

/// A check's refusal at the field it names (a path from the document's root).
fn at(inv: Invalid) -> Refused {
    Refused::At(
        FieldPath::parse(&inv.field).unwrap_or_default(),
        inv.message,
    )
}

#[cfg(test)]
mod tests {
    use crate::build_count::{count, Build};
    use crate::record::NullSink;
    use crate::scenario::load_str;
    use crate::scenario::path::FieldPath;
    use crate::scenario::Variant;
    use crate::sim::Prepared;

    /// A coupled variant with a CSV road and a CSV cycle: loading reads neither file nor the gearbox
    /// map, and building and running it reads each once.
    #[test]
    fn a_run_builds_its_cycle_road_and_gearbox_once() {
        let d = std::env::temp_dir().join(format!("ashev-build-count-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(
            d.join("road.csv"),
            "distance_m,height_m\n0,0\n50,0.01\n100,0\n",
        )
        .unwrap();
        std::fs::write(d.join("cycle.csv"), "time_s,speed_kmh\n0,0\n2,20\n4,20\n").unwrap();
        let yaml = "version: 1\nvehicle: {base: small_car}\nroad: {csv: {path: road.csv}}\n\
                    cycle: {csv: {path: cycle.csv}}\npowertrain: {conventional: {}}\n\
                    variants:\n  - name: a\n  - name: b\n    suspension: {mode: skyhook}\n";
        let before = [Build::Cycle, Build::Road, Build::GearboxMap].map(count);
        let s = load_str(yaml, &d.join("s.yaml")).unwrap();
        let after_load = [Build::Cycle, Build::Road, Build::GearboxMap].map(count);
        assert_eq!(after_load, before, "loading builds nothing");
        for (i, v) in s.variants.iter().enumerate() {
            let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
            p.run(&mut NullSink).unwrap();
            let n = (i + 1) as u32;
            let now = [Build::Cycle, Build::Road, Build::GearboxMap].map(count);
            assert_eq!(
                now,
                [before[0] + n, before[1] + n, before[2] + n],
                "after variant {}",
                v.name
            );
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A variant built again after an edit that leaves its road as it was takes the road it was built
    /// with (the CSV is not read again) and runs as a fresh build of the edited variant does; an edit
    /// of the road builds it again.
    #[test]
    fn a_rebuild_after_an_edit_reads_an_unchanged_road_once() {
        let d = std::env::temp_dir().join(format!("ashev-rebuild-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let rows: String = (0..=200)
            .map(|i| format!("{},{}\n", i, 0.01 * (i as f64 * 0.3).sin()))
            .collect();
        std::fs::write(d.join("road.csv"), format!("distance_m,height_m\n{rows}")).unwrap();
        let yaml = "version: 1\nvehicle: {base: small_car}\nroad: {csv: {path: road.csv}}\n\
                    cycle: {constant: {speed_kmh: 30, duration_s: 2}}\n\
                    suspension: {mode: skyhook, c_sky_n_s_per_m: 2500}\n";
        let s = load_str(yaml, &d.join("s.yaml")).unwrap();
        let first = Prepared::new(&s.name, &s.variants[0], &s.base_dir).unwrap();
        let edited_yaml = yaml.replace("2500", "4000");
        let edited = load_str(&edited_yaml, &d.join("s.yaml")).unwrap();
        let roads = count(Build::Road);
        let again = first
            .rebuilt(&edited.variants[0], &edited.base_dir)
            .unwrap();
        assert_eq!(
            count(Build::Road),
            roads,
            "the unchanged road is not built again"
        );
        let fresh = Prepared::new(&edited.name, &edited.variants[0], &edited.base_dir).unwrap();
        let (a, b) = (
            again.run(&mut NullSink).unwrap(),
            fresh.run(&mut NullSink).unwrap(),
        );
        assert_eq!(
            crate::output::summary_json(&a),
            crate::output::summary_json(&b)
        );
        let other_road = load_str(
            &yaml.replace("road: {csv: {path: road.csv}}", "road: {flat: {}}"),
            &d.join("s.yaml"),
        )
        .unwrap();
        first
            .rebuilt(&other_road.variants[0], &other_road.base_dir)
            .unwrap();
        assert_eq!(
            count(Build::Road),
            roads + 2,
            "a changed road is built again"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A scalar change of a scenario with a 200 000-sample road written in it is made in place: the
    /// variant it reaches gets the value, the same spec as a reload of the edited document gives, and
    /// no road is built; a refused value leaves the scenario as it was.
    #[test]
    fn a_scalar_edit_is_made_in_place_without_building_the_road() {
        let n = 200_000;
        let distance: Vec<String> = (0..n).map(|i| format!("{}", i as f64 * 0.05)).collect();
        let height: Vec<String> = (0..n)
            .map(|i| format!("{}", 0.01 * (i as f64 * 0.01).sin()))
            .collect();
        let yaml = format!(
            "version: 1\nvehicle: {{base: small_car}}\n\
             road: {{samples: {{distance_m: [{}], height_m: [{}]}}}}\n\
             cycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n\
             suspension: {{mode: skyhook, c_sky_n_s_per_m: 2500}}\n\
             variants:\n  - name: a\n  - name: b\n    suspension: {{c_sky_n_s_per_m: 1000}}\n",
            distance.join(", "),
            height.join(", ")
        );
        let path = std::path::Path::new("edit.yaml");
        let s = load_str(&yaml, path).unwrap();
        let doc: serde_yaml::Value = serde_yaml::from_str(&yaml).unwrap();
        let at = FieldPath::parse("suspension.c_sky_n_s_per_m").unwrap();
        let roads = count(Build::Road);
        let base_dir = s.base_dir.clone();
        let built =
            |v: &Variant, section: &str| Prepared::check_section(v, &base_dir, section).is_ok();
        let mut edited = doc.clone();
        let mut fast = s.clone();
        let start = std::time::Instant::now();
        at.set(&mut edited, 3000.0.into()).unwrap();
        let done = fast.edit_in_place(&edited, &at, built).unwrap();
        let took = start.elapsed();
        println!("in-place scalar edit with a {n}-sample road: {took:?}");
        assert_eq!(done.section, "suspension");
        assert_eq!(done.variants, [0, 1]);
        assert_eq!(count(Build::Road), roads, "no road is built");
        // Not a timing check of the machine: a reload of the document takes over a second here.
        assert!(took.as_secs_f64() < 0.5, "{took:?}");
        let reloaded = load_str(&serde_yaml::to_string(&edited).unwrap(), path).unwrap();
        for (a, b) in fast.variants.iter().zip(&reloaded.variants) {
            assert_eq!(a.spec, b.spec, "{}", a.name);
        }
        // Variant a runs with the new gain; b keeps its own.
        assert_ne!(fast.variants[0].spec, s.variants[0].spec);
        assert_eq!(fast.variants[1].spec, s.variants[1].spec);
        // A value the checks refuse is not made in place, and nothing changes.
        let mut bad = doc.clone();
        at.set(&mut bad, (-1.0).into()).unwrap();
        let mut kept = s.clone();
        assert!(kept.edit_in_place(&bad, &at, built).is_none());
        // Nor is one the build's checks refuse.
        assert!(kept.edit_in_place(&edited, &at, |_, _| false).is_none());
        for (a, b) in kept.variants.iter().zip(&s.variants) {
            assert_eq!(a.spec, b.spec);
        }
    }
}
