use super::layer::deep_merge;
use super::locate::*;
use super::path::*;
use serde_yaml::Value;

#[test]
fn paths_round_trip() {
    let p = FieldPath::parse("variants[2].road.bumps.height_m").unwrap();
    assert_eq!(
        p.segments(),
        [
            Segment::Key("variants".into()),
            Segment::Index(2),
            Segment::Key("road".into()),
            Segment::Key("bumps".into()),
            Segment::Key("height_m".into())
        ]
    );
    assert_eq!(p.to_string(), "variants[2].road.bumps.height_m");
    assert_eq!(FieldPath::parse("m[1][0]").unwrap().to_string(), "m[1][0]");
    assert_eq!(FieldPath::root().to_string(), "");
}

#[test]
fn malformed_paths_say_why() {
    for (bad, why) in [
        ("", "it is empty"),
        ("a..b", "every part needs a key name"),
        ("[0]", "every part needs a key name"),
        ("a.[0]", "every part needs a key name"),
        ("a]", "unbalanced `]`"),
        ("a[", "unbalanced `[`"),
        ("a[x]", "a list index must be a non-negative integer"),
        ("a[-1]", "a list index must be a non-negative integer"),
        ("a[0]b", "text after `]` must start"),
    ] {
        let e = FieldPath::parse(bad).unwrap_err();
        assert!(e
            .to_string()
            .starts_with(&format!("malformed field path `{bad}`: ")));
        assert!(e.why.starts_with(why), "{bad:?}: {}", e.why);
    }
}

#[test]
fn paths_get_and_set_values() {
    let mut doc: Value = serde_yaml::from_str("a: {b: [1, {c: 2}]}\nn: ~\n").unwrap();
    let p = |s: &str| FieldPath::parse(s).unwrap();
    assert_eq!(p("a.b[1].c").get(&doc), Some(&Value::from(2)));
    assert_eq!(p("a.b[2]").get(&doc), None);
    assert_eq!(p("a.b[1].x.y").depth_in(&doc), 3);
    p("a.b[1].c").set(&mut doc, Value::from(5)).unwrap();
    p("n.x.y").set(&mut doc, Value::from(true)).unwrap();
    p("new").set(&mut doc, Value::from("v")).unwrap();
    let want: Value =
        serde_yaml::from_str("a: {b: [1, {c: 5}]}\nn: {x: {y: true}}\nnew: v\n").unwrap();
    assert_eq!(doc, want);
    let e = p("a.b[5]").set(&mut doc, Value::Null).unwrap_err();
    assert_eq!(e, "`a.b` has 2 item(s), so there is no [5]");
    let e = p("a.b[0].c").set(&mut doc, Value::Null).unwrap_err();
    assert_eq!(e, "`a.b[0]` is not a mapping, so it has no key `c`");
    let e = p("new[0]").set(&mut doc, Value::Null).unwrap_err();
    assert_eq!(e, "`new` is not a list, so it has no [0]");
    assert!(FieldPath::root().set(&mut doc, Value::Null).is_err());
}

#[test]
fn merge_replaces_a_road_of_another_kind_and_merges_the_rest() {
    let mut base: Value = serde_yaml::from_str(
        "road: {bumps: {height_m: 0.05}}\nsuspension: {mode: passive, c_sky_n_s_per_m: 1}\n",
    )
    .unwrap();
    let over: Value =
        serde_yaml::from_str("road: {flat: {}}\nsuspension: {mode: skyhook}\n").unwrap();
    deep_merge(&mut base, &over, "");
    let want: Value =
        serde_yaml::from_str("road: {flat: {}}\nsuspension: {mode: skyhook, c_sky_n_s_per_m: 1}\n")
            .unwrap();
    assert_eq!(base, want);
}

// ---- locate ------------------------------------------------------------------------------------------
const SCENARIO: &str = "\
# A scenario
name: demo

vehicle:
  # masses
  sprung_mass_kg: 400.0
  unsprung_mass_kg:
    35.0
variants:
  - name: soft
    road: {kind: bumps, bumps: {height_m: 0.05, spacing_m: 10}}
  - name: hard
  - name: active
    road:
      bumps:
        height_m: 0.08
  - 7
";

#[test]
fn nested_mapping_key() {
    assert_eq!(locate(SCENARIO, "name"), Some((2, 1)));
    assert_eq!(locate(SCENARIO, "vehicle"), Some((4, 1)));
    assert_eq!(locate(SCENARIO, "vehicle.sprung_mass_kg"), Some((6, 3)));
}

#[test]
fn reports_the_key_not_the_value() {
    // The value of unsprung_mass_kg is on the next line; the key is reported.
    assert_eq!(locate(SCENARIO, "vehicle.unsprung_mass_kg"), Some((7, 3)));
    // For contrast, serde_yaml's own type errors point at the value.
    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct V {
        m_kg: f64,
    }
    let e = serde_yaml::from_str::<V>("m_kg:\n    heavy\n").unwrap_err();
    let l = e.location().unwrap();
    assert_eq!((l.line(), l.column()), (2, 5));
    assert_eq!(locate("m_kg:\n    heavy\n", "m_kg"), Some((1, 1)));
}

#[test]
fn sequence_of_mappings() {
    assert_eq!(locate(SCENARIO, "variants"), Some((9, 1)));
    assert_eq!(locate(SCENARIO, "variants[1].name"), Some((12, 5)));
    assert_eq!(locate(SCENARIO, "variants[2].road"), Some((14, 5)));
    assert_eq!(
        locate(SCENARIO, "variants[2].road.bumps.height_m"),
        Some((16, 9))
    );
    // An element itself: its first node (after the dash), or the scalar.
    assert_eq!(locate(SCENARIO, "variants[0]"), Some((10, 5)));
    assert_eq!(locate(SCENARIO, "variants[3]"), Some((17, 5)));
    // A top-level sequence.
    let at = |p: FieldPath| locate_path("- a: 1\n- b: 2\n", &p);
    assert_eq!(at(FieldPath::root().index(1).key("b")), Some((2, 3)));
    // Nested sequences.
    assert_eq!(locate("m: [[1, 2], [3, 4]]\n", "m[1][0]"), Some((1, 14)));
}

#[test]
fn flow_style() {
    assert_eq!(locate("{a: 1, b: 2}", "b"), Some((1, 8)));
    assert_eq!(locate(SCENARIO, "variants[0].road.kind"), Some((11, 12)));
    assert_eq!(
        locate(SCENARIO, "variants[0].road.bumps.spacing_m"),
        Some((11, 49))
    );
    assert_eq!(
        locate("v: [{x: 1}, {y: 2, z: 3}]\n", "v[1].z"),
        Some((1, 20))
    );
}

#[test]
fn missing_leaf_locates_deepest_existing_parent() {
    // The field took its default: point at its parent.
    assert_eq!(locate(SCENARIO, "vehicle.wheelbase_m"), Some((4, 1)));
    assert_eq!(
        locate(SCENARIO, "variants[1].road.bumps.height_m"),
        Some((12, 5))
    );
    assert_eq!(
        locate(SCENARIO, "variants[0].road.bumps.depth_m"),
        Some((11, 25))
    );
    // Index past the end: the sequence's key.
    assert_eq!(locate(SCENARIO, "variants[9].name"), Some((9, 1)));
    // A scalar where a mapping would be: the scalar's key.
    assert_eq!(locate(SCENARIO, "name.first"), Some((2, 1)));
    // An index into a mapping, a key into a sequence: the parent.
    assert_eq!(locate(SCENARIO, "vehicle[0]"), Some((4, 1)));
    assert_eq!(locate(SCENARIO, "variants.name"), Some((9, 1)));
}

#[test]
fn comments_and_blank_lines_before_the_key() {
    let y =
        "\n# header\n\n   # indented comment\nroad:\n\n  # about bumps\n\n  bumps: 3 # trailing\n";
    assert_eq!(locate(y, "road.bumps"), Some((9, 3)));
    assert_eq!(locate(y, "road"), Some((5, 1)));
}

#[test]
fn quoted_keys() {
    let y = "\"vehicle\":\n  'sprung_mass_kg': 400\n  \"unsprung_mass_kg\": 35\n";
    // The position of a quoted key is its opening quote.
    assert_eq!(locate(y, "vehicle"), Some((1, 1)));
    assert_eq!(locate(y, "vehicle.sprung_mass_kg"), Some((2, 3)));
    assert_eq!(locate(y, "vehicle.unsprung_mass_kg"), Some((3, 3)));
    // A plain non-string-looking key is matched by its text.
    assert_eq!(
        locate("gears:\n  1: 3.5\n  2: 2.1\n", "gears.2"),
        Some((3, 3))
    );
}

#[test]
fn nonexistent_top_level_key_is_none() {
    assert_eq!(locate(SCENARIO, "driver"), None);
    assert_eq!(locate(SCENARIO, "driver.mass_kg"), None);
    assert_eq!(locate_path("- 1\n- 2\n", &FieldPath::root().index(5)), None);
    assert_eq!(locate("42\n", "a"), None);
}

#[test]
fn not_yaml_or_bad_path_is_none() {
    assert_eq!(locate("", "a"), None);
    // A parse error after the key is still "not YAML".
    assert_eq!(locate("a: 1\nb: [1, 2\nc: 3\n", "a"), None);
    assert_eq!(locate("a: 1\n  b: 2\n", "a"), None);
    assert_eq!(locate("a: 1\n---\na: 2\n", "a"), None);
    for bad in [
        "", ".", "a..b", "a[", "a[x]", "a[-1]", "a[0]b", "a.[0]", "[0]x",
    ] {
        assert_eq!(locate(SCENARIO, bad), None, "{bad:?}");
    }
}

#[test]
fn columns_count_characters() {
    // libyaml counts columns in characters, not bytes (`b` is byte 11).
    assert_eq!(locate("{äö: 1, b: 2}", "b"), Some((1, 9)));
    assert_eq!(locate("ä:\n  ü: 1\n", "ä.ü"), Some((2, 3)));
}

#[test]
fn anchors_and_tags() {
    // An alias is followed to the anchored node, so the position is the anchor's.
    let y = "base: &b\n  m_kg: 1\nvehicle: *b\n";
    assert_eq!(locate(y, "vehicle.m_kg"), Some((2, 3)));
    // A node with a core tag is looked into; a text with any other tag is refused by the YAML gate,
    // so nothing in it is located.
    assert_eq!(
        locate("road: !!map\n  height_m: 1\n", "road.height_m"),
        Some((2, 3))
    );
    assert_eq!(
        locate("road: !bumps\n  height_m: 1\n", "road.height_m"),
        None
    );
}

const RIDE: &str = "version: 1\nvehicle: {base: small_car}\nroad: {bumps: {height_m: 0.05}}\n\
                    cycle: {constant: {speed_kmh: 40, duration_s: 1}}\n";

/// The variants of `RIDE` with `suspension` (a flow mapping) in the base and `variant` (a flow mapping)
/// as the one variant's suspension.
fn layered(base: &str, variant: &str) -> crate::error::Result<super::Scenario> {
    let text =
        format!("{RIDE}suspension: {base}\nvariants:\n  - name: v\n    suspension: {variant}\n");
    super::load_str(&text, std::path::Path::new("l.yaml"))
}

#[test]
fn a_variants_mode_over_a_bases_control_and_the_reverse_mean_what_the_merged_file_says() {
    use crate::ride::{ControlSpec, Shorthand};
    // `mode: skyhook` over a base's law, or a law over a base's `mode: skyhook`: the law given twice.
    for (base, variant) in [
        ("{control: {lqr: {}}}", "{mode: skyhook}"),
        (
            "{mode: skyhook}",
            "{control: {groundhook: {c_gnd_n_s_per_m: 1000}}}",
        ),
    ] {
        let e = layered(base, variant).unwrap_err().to_string();
        assert!(
            e.contains("a law is given twice"),
            "{base} + {variant}: {e}"
        );
        assert!(e.contains("suspension.control"), "{base} + {variant}: {e}");
    }
    // `mode: passive` over a base's law keeps the law; over a base's shorthand it is passive.
    let sc = layered("{control: {lqr: {}}}", "{mode: passive}").unwrap();
    assert!(matches!(
        sc.variants[0].spec.suspension.control,
        Some(ControlSpec::Lqr(_))
    ));
    let sc = layered("{mode: skyhook, c_sky_n_s_per_m: 3000}", "{mode: passive}").unwrap();
    let s = &sc.variants[0].spec.suspension;
    assert_eq!(s.control, None);
    assert_eq!(s.c_sky_as_written(), 3000.0);
    // A gain over a base's shorthand is the shorthand law's gain.
    let sc = layered("{mode: skyhook}", "{c_sky_n_s_per_m: 1200}").unwrap();
    let s = &sc.variants[0].spec.suspension;
    assert_eq!(s.shorthand, Shorthand::Skyhook);
    assert!(
        matches!(&s.control, Some(ControlSpec::Skyhook(k)) if k.c_sky_n_s_per_m == 1200.0),
        "{s:?}"
    );
}

#[test]
fn a_sweep_of_the_shorthands_gain_over_a_law_under_control_names_the_laws_key() {
    let text = format!(
        "{RIDE}suspension: {{control: {{skyhook: {{c_sky_n_s_per_m: 2500}}}}}}\n\
         sweep:\n  axes:\n    suspension.c_sky_n_s_per_m: [1000, 2000]\n"
    );
    let e = super::load_str(&text, std::path::Path::new("s.yaml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("s.yaml:8:5: sweep.axes.suspension.c_sky_n_s_per_m: "),
        "{e}"
    );
    assert!(
        e.contains("its law's own key is `suspension.control.skyhook.c_sky_n_s_per_m`: sweep that"),
        "{e}"
    );
    // That key sweeps.
    let text = text.replace(
        "suspension.c_sky_n_s_per_m:",
        "suspension.control.skyhook.c_sky_n_s_per_m:",
    );
    let sc = super::load_str(&text, std::path::Path::new("s.yaml")).unwrap();
    assert_eq!(sc.variants.len(), 2);
}
