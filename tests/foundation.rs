//! The foundation rooms of the core, through their public API: the registry of embedded files
//! ([`ashev_core::resources`]) and the range checks ([`ashev_core::check`]).

use ashev_core::check::*;
use ashev_core::resources::*;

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
