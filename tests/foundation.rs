//! The foundation rooms of the core, through their public API: the registry of embedded files
//! ([`ashev_core::resources`]), the range checks ([`ashev_core::check`]), the vehicle
//! ([`ashev_core::vehicle`]) and the thread pool ([`ashev_core::batch`]).

use ashev_core::batch::{map, Panicked};
use ashev_core::check::*;
use ashev_core::resources::*;
use ashev_core::vehicle::Vehicle;
use std::collections::HashSet;
use std::sync::Mutex;

#[test]
fn every_resource_is_found_by_kind_and_name_and_names_are_unique_per_kind() {
    for r in all() {
        assert_eq!(find(r.kind, r.name), Some(r));
        assert_eq!(find(r.kind, &r.name.to_uppercase()), Some(r));
        assert_eq!(of_kind(r.kind).filter(|o| o.name == r.name).count(), 1);
        assert!(!r.text.is_empty(), "{}", r.path);
        assert!(!r.description().is_empty(), "{} has no description", r.path);
    }
    assert!(find(ResourceKind::Cycle, "fc_si41_emis").is_none());
    assert_eq!(names(ResourceKind::Gearbox), "tx_5spd");
}

#[test]
fn every_shipped_scenario_file_is_embedded() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut on_disk: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let mut embedded: Vec<String> = of_kind(ResourceKind::Scenario)
        .map(|r| r.name.to_string())
        .collect();
    embedded.sort();
    assert_eq!(on_disk, embedded);
}

#[test]
fn messages_name_field_range_and_value() {
    let e = positive("mass_kg", -3.0, "kg").unwrap_err();
    assert_eq!(e.field, "mass_kg");
    assert_eq!(e.message, "must be in (0, inf) kg, got -3");
    assert!(positive("x", f64::NAN, "").is_err());
    assert!(non_negative("x", 0.0, "").is_ok());
    assert!(in_range("x", 1.5, 0.0, 1.0, "").is_err());
    assert!(in_range_open_low("x", 0.0, 0.0, 1.0, "").is_err());
    assert!(finite("x", f64::INFINITY, "m").is_err());
}

#[test]
fn builtin_small_car_matches_design_table_1() {
    let v: Vehicle = serde_yaml::from_str(
        ashev_core::resources::find(ashev_core::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap();
    v.validate().unwrap();
    // docs/MODEL.md §2.3: m = m_s + 4 m_u = 1535.9 kg, wheelbase 2.63 m.
    assert!((v.total_mass_kg() - 1535.9).abs() < 1e-9);
    assert!((v.wheelbase_m() - 2.63).abs() < 1e-12);
    assert_eq!(v.ride.track_width_m, 1.44);
}

#[test]
fn validate_names_the_field_and_range() {
    let mut v: Vehicle = serde_yaml::from_str(
        ashev_core::resources::find(ashev_core::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap();
    v.ride.sprung_mass_kg = -1.0;
    let e = v.validate().unwrap_err();
    assert_eq!(e.field, "ride.sprung_mass_kg");
    assert!(e.message.contains("[50, 100000] kg"), "{}", e.message);
}

#[test]
fn results_keep_item_order_for_every_thread_count() {
    let items: Vec<u64> = (0..50).collect();
    let want: Vec<u64> = items.iter().map(|x| x * x + 1).collect();
    for threads in [1, 2, 3, 8, 100] {
        let got: Vec<u64> = map(&items, threads, |x| x * x + 1)
            .into_iter()
            .map(Result::unwrap)
            .collect();
        assert_eq!(got, want, "{threads} threads");
    }
    assert!(map(&[] as &[u8], 4, |x| *x).is_empty());
}

#[test]
fn no_more_threads_run_than_asked_for() {
    let items: Vec<u32> = (0..64).collect();
    for threads in [1, 2, 3] {
        let seen = Mutex::new(HashSet::new());
        map(&items, threads, |_| {
            seen.lock().unwrap().insert(std::thread::current().id());
            std::thread::sleep(std::time::Duration::from_millis(1));
        });
        let n = seen.into_inner().unwrap().len();
        assert!(n >= 1 && n <= threads, "{threads} threads asked, {n} ran");
    }
    // One thread runs on the caller.
    let me = std::thread::current().id();
    let ids = map(&items, 1, |_| std::thread::current().id());
    assert!(ids.into_iter().all(|id| id.unwrap() == me));
}

#[test]
fn a_panicking_item_is_reported_and_the_others_finish() {
    let items = [1, 2, 3, 4];
    for threads in [1, 4] {
        let got = map(&items, threads, |&x| {
            if x == 3 {
                panic!("item {x} is bad");
            }
            x * 10
        });
        assert_eq!(got[0], Ok(10));
        assert_eq!(got[1], Ok(20));
        assert_eq!(
            got[2],
            Err(Panicked {
                message: "item 3 is bad".into()
            })
        );
        assert_eq!(got[3], Ok(40));
    }
}
