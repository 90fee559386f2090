use super::iso8608::MAX_GRID;
use super::profile::Profile;
use super::*;
use crate::error::{Error, Result};
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn yaml(s: &str) -> Result<RoadSpec, serde_yaml::Error> {
    serde_yaml::from_str(s)
}

fn build(s: &str, length_m: f64) -> Road {
    Road::build(&yaml(s).unwrap(), length_m, Path::new(".")).unwrap()
}

fn iso(class: &str, seed: u64, tracks: &str, length_m: f64) -> Road {
    build(
        &format!("iso8608: {{class: {class}, seed: {seed}, tracks: {tracks}}}"),
        length_m,
    )
}

/// A CSV file under the temp dir with a name unique to this test and process.
fn temp_csv(name: &str, text: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("ashev-road-{}-{name}.csv", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

fn build_csv(path: &str, base_dir: &Path) -> Road {
    let spec = RoadSpec::Csv(CsvRoadSpec::at(path));
    Road::build(&spec, 1.0, base_dir).unwrap()
}

/// One-sided PSD by Welch's method: Hann window, 50 % overlap, mean removed per segment.
fn welch(z: &[f64], dx_m: f64, nseg: usize) -> Vec<(f64, f64)> {
    let w: Vec<f64> = (0..nseg)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / nseg as f64).cos())
        .collect();
    let u: f64 = w.iter().map(|v| v * v).sum();
    let fft = FftPlanner::new().plan_fft_forward(nseg);
    let mut acc = vec![0.0; nseg / 2 + 1];
    let mut count = 0;
    for start in (0..=z.len() - nseg).step_by(nseg / 2) {
        let seg = &z[start..start + nseg];
        let mean = seg.iter().sum::<f64>() / nseg as f64;
        let mut buf: Vec<Complex<f64>> = seg
            .iter()
            .zip(&w)
            .map(|(v, wi)| Complex::new((v - mean) * wi, 0.0))
            .collect();
        fft.process(&mut buf);
        acc.iter_mut()
            .zip(&buf)
            .for_each(|(a, c)| *a += c.norm_sqr());
        count += 1;
    }
    let df = 1.0 / (nseg as f64 * dx_m);
    acc.iter()
        .enumerate()
        .map(|(j, a)| (j as f64 * df, 2.0 * a * dx_m / (u * count as f64)))
        .collect()
}

#[test]
fn iso8608_psd_matches_class_formula() {
    // 4 km of class C after the fade-in, sampled at 0.037 m (not a multiple of the 0.05 m grid).
    let road = iso("C", 7, "independent", 4100.0);
    let dx = 0.037;
    let z: Vec<f64> = (0..108_000)
        .map(|i| road.height_m(Side::Left, 25.0 + i as f64 * dx))
        .collect();
    let g = |n: f64| 256e-6 * (n / 0.1f64).powi(-2);
    let psd = welch(&z, dx, 4096);
    let in_band = |lo: f64, hi: f64| psd.iter().filter(move |(n, _)| *n >= lo && *n < hi);
    let ratios: Vec<f64> = in_band(0.05, 2.0).map(|&(n, s)| s / g(n)).collect();
    let mean_ratio = ratios.iter().sum::<f64>() / ratios.len() as f64;
    assert!(
        (mean_ratio - 1.0).abs() < 0.15,
        "mean PSD ratio {mean_ratio}"
    );
    for (lo, hi) in [(0.05, 0.2), (0.2, 0.5), (0.5, 1.0), (1.0, 2.0)] {
        let (est, formula): (f64, f64) =
            in_band(lo, hi).fold((0.0, 0.0), |(e, f), &(n, s)| (e + s, f + g(n)));
        assert!(
            (est / formula - 1.0).abs() < 0.15,
            "band {lo}-{hi}: ratio {}",
            est / formula
        );
    }
    // Class D has 4x the PSD of class C: same phases, twice the amplitude.
    let d = iso("D", 7, "independent", 4100.0);
    for x in [0.3, 19.0, 123.456, 3000.0] {
        let (c, dd) = (road.height_m(Side::Right, x), d.height_m(Side::Right, x));
        assert!(
            (dd - 2.0 * c).abs() <= 1e-12 * c.abs().max(1e-3),
            "x {x}: {dd} vs 2 x {c}"
        );
    }
    assert_eq!(IsoClass::D.g_d_n0_m3(), 4.0 * IsoClass::C.g_d_n0_m3());
    assert_eq!(IsoClass::A.g_d_n0_m3(), 16e-6);
    assert!((IsoClass::H.g_d_n0_m3() - 262_144e-6).abs() < 1e-15);
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let dot = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(x, y)| x * y).sum::<f64>();
    dot(a, b) / (dot(a, a) * dot(b, b)).sqrt()
}

#[test]
fn iso8608_long_roads_repeat_one_bounded_tile() {
    // 800 km (a 10 h run at 80 km/h) is built as the largest tile, repeated: bounded memory, and the
    // same road as any other length in the top bracket.
    let long = iso("C", 5, "independent", 800e3);
    let Profile::Grid(g) = &long.profile else {
        panic!("not a grid")
    };
    assert_eq!(g.left.len(), MAX_GRID);
    let period = g.period_m;
    assert!((period - MAX_GRID as f64 * 0.05).abs() < 1e-6);
    let bracket = iso("C", 5, "independent", 0.75 * period);
    for x in [30.0, 1234.5, 40_000.0] {
        for side in [Side::Left, Side::Right] {
            assert_eq!(long.height_m(side, x), bracket.height_m(side, x));
            let again = long.height_m(side, x + 7.0 * period);
            assert!(
                (again - long.height_m(side, x)).abs() < 1e-12,
                "{x}: {again}"
            );
        }
    }
}

#[test]
fn iso8608_tracks_and_seeds() {
    let xs: Vec<f64> = (0..60_000).map(|i| 20.0 + i as f64 * 0.05).collect();
    let sample = |r: &Road, side| {
        xs.iter()
            .map(|&x| r.height_m(side, x))
            .collect::<Vec<f64>>()
    };
    let slope = |z: &[f64]| z.windows(2).map(|w| w[1] - w[0]).collect::<Vec<f64>>();
    let ind = iso("C", 3, "independent", 3000.0);
    let (l, r) = (sample(&ind, Side::Left), sample(&ind, Side::Right));
    // Slopes have a white spectrum, so their sample correlation is tight around 0 for independent tracks.
    let rho = correlation(&slope(&l), &slope(&r));
    assert!(rho.abs() < 0.05, "slope correlation {rho}");
    assert!(correlation(&l, &r).abs() < 0.3);
    let same = iso("C", 3, "identical", 3000.0);
    assert_eq!(sample(&same, Side::Left), sample(&same, Side::Right));
    assert_eq!(
        sample(&same, Side::Left),
        l,
        "identical tracks are the left stream"
    );
    assert_eq!(sample(&iso("C", 3, "independent", 3000.0), Side::Right), r);
    let other = sample(&iso("C", 4, "independent", 3000.0), Side::Left);
    let max_diff = l
        .iter()
        .zip(&other)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        max_diff > 0.005,
        "seeds 3 and 4 differ by at most {max_diff} m"
    );
}

#[test]
fn zero_at_and_before_start_for_every_kind() {
    let csv = temp_csv("start", "distance_m,height_m\n-5,0.1\n0,0\n10,0.02\n");
    let kinds = [
        "flat: {}".to_string(),
        "bumps: {first_at_m: 0.0}".into(),
        "sine: {amplitude_m: 0.01, wavelength_m: 10.0, phase_right_rad: 1.0}".into(),
        "iso8608: {class: H}".into(),
        format!("csv: {{path: {}}}", csv.display()),
    ];
    for k in &kinds {
        let road = build(k, 500.0);
        for side in [Side::Left, Side::Right] {
            for x in [0.0, -0.0, -1e-12, -2.7, -1e9, f64::NEG_INFINITY] {
                assert_eq!(road.height_m(side, x), 0.0, "{k} at {x}");
            }
            assert!(road.height_m(side, 1e-6).abs() < 1e-8, "{k} jumps at 0+");
        }
    }
    std::fs::remove_file(csv).ok();
}

#[test]
fn bumps_have_analytic_shape_and_count() {
    let road = build("bumps: {height_m: 0.08, length_m: 4.0, spacing_m: 30.0, first_at_m: 10.0, count: 3, tracks: left}", 500.0);
    let z = |x| road.height_m(Side::Left, x);
    for i in 0..3 {
        let start = 10.0 + 30.0 * i as f64;
        assert!((z(start + 2.0) - 0.08).abs() < 1e-15, "peak of bump {i}");
        assert!((z(start + 1.0) - 0.04).abs() < 1e-15, "quarter of bump {i}");
        assert!(z(start + 1.99) < z(start + 2.0) && z(start + 2.01) < z(start + 2.0));
        assert_eq!(z(start + 4.5), 0.0);
        assert_eq!(z(start - 0.5), 0.0);
        assert_eq!(
            road.height_m(Side::Right, start + 2.0),
            0.0,
            "right track is flat"
        );
    }
    assert_eq!(z(100.0 + 2.0), 0.0, "a 4th bump despite count 3");
    let endless = build("bumps: {}", 1e5);
    assert!((endless.height_m(Side::Right, 25.0 + 25.0 * 3000.0 + 2.5) - 0.05).abs() < 1e-12);
    let single = build("bumps: {count: 1}", 1e3);
    assert!((single.height_m(Side::Left, 27.5) - 0.05).abs() < 1e-15);
    assert_eq!(single.height_m(Side::Left, 52.5), 0.0);
}

#[test]
fn sine_values() {
    let road = build(
        "sine: {amplitude_m: 0.01, wavelength_m: 8.0, phase_right_rad: 1.5707963267948966}",
        500.0,
    );
    assert!((road.height_m(Side::Left, 8.0 * 10.25) - 0.01).abs() < 1e-15);
    assert!((road.height_m(Side::Left, 8.0 * 10.75) + 0.01).abs() < 1e-15);
    assert!((road.height_m(Side::Right, 8.0 * 30.0) - 0.01).abs() < 1e-15);
    // Inside the ramp-in wavelength: w(λ/4) = (1 - cos π/4)/2.
    let w = 0.5 * (1.0 - (PI / 4.0).cos());
    assert!((road.height_m(Side::Left, 2.0) - 0.01 * w).abs() < 1e-15);
}

#[test]
fn yaml_kinds_round_trip_and_errors() {
    let examples = [
        "flat: {}",
        "bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 20.0, count: 3, tracks: both}",
        "sine: {amplitude_m: 0.01, wavelength_m: 10.0}",
        "iso8608: {class: C, seed: 1, tracks: independent}",
        "iso8608: {g_d_n0_m3: 3.0e-4, tracks: identical, spacing_m: 0.1, n_max_cycles_per_m: 5.0}",
        "csv: {path: profile.csv}",
    ];
    for e in examples {
        let spec = yaml(e).unwrap_or_else(|err| panic!("{e}: {err}"));
        spec.validate().unwrap();
        let text = serde_yaml::to_string(&spec).unwrap();
        assert_eq!(yaml(&text).unwrap(), spec, "round trip of {e} via\n{text}");
    }
    assert_eq!(yaml("flat: {}").unwrap(), RoadSpec::Flat);
    let RoadSpec::Bumps(b) = yaml("bumps: {}").unwrap() else {
        panic!()
    };
    assert_eq!(
        (b.height_m, b.length_m, b.spacing_m, b.first_at_m, b.count),
        (0.05, 5.0, 25.0, 25.0, None)
    );
    assert_eq!(
        yaml("bumps: {count: 3}").unwrap().describe(),
        "3 bumps 0.05 m / 5 m every 25 m"
    );
    assert_eq!(yaml("iso8608: {}").unwrap().describe(), "ISO 8608 class C");
    let msg = |s: &str| yaml(s).unwrap_err().to_string();
    assert!(msg("bumps: {hieght_m: 0.1}").contains("hieght_m"));
    assert!(msg("gravel: {}").contains("gravel"));
    assert!(msg("flat: {extra: 1}").contains("extra"));
    assert!(
        msg("iso8608: {class: Z}").contains("Z"),
        "{}",
        msg("iso8608: {class: Z}")
    );
    for two in [
        "{flat: {}, sine: {amplitude_m: 0.01, wavelength_m: 10.0}}",
        "{}",
    ] {
        assert!(
            msg(two).contains("one of: flat, bumps, sine, iso8608, csv, samples;"),
            "{}",
            msg(two)
        );
        // Every kind name is a key of the raw form (and no other key is).
        for kind in ROAD_KINDS {
            serde_yaml::from_str::<RawRoadSpec>(&format!("{kind}: ~")).unwrap();
        }
        assert!(serde_yaml::from_str::<RawRoadSpec>("hills: ~").is_err());
        assert!(msg(two).ends_with(if two == "{}" {
            "none"
        } else {
            "got flat, sine"
        }));
    }
    let field = |s: &str| yaml(s).unwrap().validate().unwrap_err().field;
    assert_eq!(field("bumps: {height_m: -0.05}"), "bumps.height_m");
    assert_eq!(field("bumps: {spacing_m: 0.0}"), "bumps.spacing_m");
    assert_eq!(field("bumps: {count: 0}"), "bumps.count");
    assert_eq!(field("bumps: {length_m: 30.0}"), "bumps.length_m");
    assert_eq!(
        field("sine: {amplitude_m: 0.01, wavelength_m: 0.0}"),
        "sine.wavelength_m"
    );
    assert_eq!(
        field("iso8608: {class: A, g_d_n0_m3: 1e-5}"),
        "iso8608.class"
    );
    assert_eq!(field("iso8608: {spacing_m: 0.0}"), "iso8608.spacing_m");
    assert_eq!(
        field("iso8608: {spacing_m: 0.2}"),
        "iso8608.n_max_cycles_per_m"
    );
    let err = Road::build(
        &yaml("bumps: {height_m: -1.0}").unwrap(),
        10.0,
        Path::new("."),
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::Argument { ref name, .. } if name == "road.bumps.height_m"),
        "{err}"
    );
}

#[test]
fn csv_profiles_read_interpolate_and_report_rows() {
    let text = "# measured test profile\nright_m, distance_m, left_m\n0, 0, 0\n# a comment row\n0.02, 10, 0.01\n0.02, 20, -0.01\n";
    let path = temp_csv("good", text);
    let dir = path.parent().unwrap();
    let name = path.file_name().unwrap().to_str().unwrap();
    let road = build(&format!("csv: {{path: {}}}", path.display()), 1.0);
    assert!((road.height_m(Side::Left, 5.0) - 0.005).abs() < 1e-15);
    assert!((road.height_m(Side::Right, 15.0) - 0.02).abs() < 1e-15);
    assert!((road.height_m(Side::Left, 12.5) - 0.005).abs() < 1e-15);
    assert_eq!(
        road.height_m(Side::Left, 1e6),
        -0.01,
        "holds the last value"
    );
    // Relative path resolved against base_dir.
    let rel = build_csv(name, dir);
    assert_eq!(
        rel.height_m(Side::Left, 12.5),
        road.height_m(Side::Left, 12.5)
    );
    std::fs::remove_file(&path).ok();

    let cases = [
        (
            "dup",
            "distance_m,height_m\n0,0\n5,0.01\n# c\n5,0.02\n",
            "line 5, column distance_m",
            "strictly increasing",
        ),
        (
            "nan",
            "distance_m,height_m\n0,0\n5,abc\n",
            "line 3, column height_m",
            "abc",
        ),
        ("cols", "distance_m,left_m\n0,0\n", "header", "height_m"),
        ("short", "distance_m,height_m\n0,0\n", "rows", "2 data rows"),
    ];
    for (tag, text, want_field, want_msg) in cases {
        let path = temp_csv(tag, text);
        let spec = RoadSpec::Csv(CsvRoadSpec::at(path.clone()));
        match Road::build(&spec, 1.0, Path::new("/nonexistent")) {
            Err(Error::Data {
                file,
                field,
                message,
            }) => {
                assert_eq!(file, path.display().to_string());
                assert_eq!(field, want_field, "{tag}: {message}");
                assert!(message.contains(want_msg), "{tag}: {message}");
            }
            other => panic!("{tag}: expected a data error, got {other:?}"),
        }
        std::fs::remove_file(path).ok();
    }
    // The shipped example: a 75 mm speed table with 1.5 m ramps from 30 m.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/roads");
    let example = build_csv("speed_table.csv", &dir);
    assert_eq!(example.height_m(Side::Left, 33.0), 0.075);
    assert!((example.height_m(Side::Right, 30.75) - 0.0375).abs() < 1e-15);
    let missing = RoadSpec::Csv(CsvRoadSpec::at("no-such-road.csv"));
    assert!(matches!(
        Road::build(&missing, 1.0, &dir),
        Err(Error::Io { .. })
    ));
}

/// The shared CSV reader reports the file's own line numbers whatever it skips: a byte-order mark,
/// comment lines (indented or not), blank lines and lines of blanks, LF or CRLF line ends.
#[test]
fn csv_reader_counts_every_line_it_skips() {
    for nl in ["\n", "\r\n"] {
        let text = [
            "\u{feff}# title",
            "",
            "distance_m, height_m",
            "0, 0",
            "   ",
            "  # an indented comment",
            "# a comment",
            "5, 0.01",
            "",
            "7, x",
        ]
        .join(nl);
        let t = crate::csv_table::CsvTable::parse(&text, "f.csv").unwrap();
        assert_eq!(t.header().collect::<Vec<_>>(), ["distance_m", "height_m"]);
        assert_eq!(t.len(), 3);
        assert_eq!(t.number(1, 1, "height_m").unwrap(), 0.01);
        match t.number(2, 1, "height_m") {
            Err(Error::Data {
                file,
                field,
                message,
            }) => {
                assert_eq!(file, "f.csv");
                assert_eq!(field, "line 10, column height_m", "{nl:?}");
                assert!(message.contains("'x'"), "{message}");
            }
            other => panic!("expected a data error, got {other:?}"),
        }
        let bad = text.replace("5, 0.01", "5, 0.01, 3");
        match crate::csv_table::CsvTable::parse(&bad, "f.csv") {
            Err(Error::Data { field, .. }) => assert_eq!(field, "line 8", "{nl:?}"),
            other => panic!("expected a data error, got {other:?}"),
        }
    }
    match crate::csv_table::CsvTable::parse("# only a comment\n\n", "e.csv") {
        Err(Error::Data { field, .. }) => assert_eq!(field, "header"),
        other => panic!("expected a data error, got {other:?}"),
    }
}

/// Past its last point a measured road is what `past_end` says: the profile again from its first
/// point (repeat), its last height (hold, and without the option) or 0 m (flat).
#[test]
fn past_end_repeats_holds_or_flattens_a_measured_road() {
    let road = |past: &str| {
        build(
            &format!("samples: {{distance_m: [2, 4, 6], height_m: [0.0, 0.02, 0.01]{past}}}"),
            20.0,
        )
    };
    let (repeat, hold, flat, none) = (
        road(", past_end: repeat"),
        road(", past_end: hold"),
        road(", past_end: flat"),
        road(""),
    );
    // Inside the profile all four are the same; 0 m before its first point.
    for x in [1.0, 2.0, 3.0, 4.5, 5.9] {
        let h = none.height_m(Side::Left, x);
        for r in [&repeat, &hold, &flat] {
            assert_eq!(r.height_m(Side::Left, x), h, "x = {x}");
        }
    }
    assert_eq!(none.height_m(Side::Left, 1.0), 0.0);
    // Period 4 m from x0 = 2 m: 7 m is 3 m, 11.5 m is 3.5 m (half-way up to 0.02 m: 0.015 m).
    assert_eq!(repeat.height_m(Side::Left, 6.0), 0.0);
    assert!((repeat.height_m(Side::Left, 7.0) - 0.01).abs() < 1e-15);
    assert!((repeat.height_m(Side::Left, 11.5) - 0.015).abs() < 1e-15);
    assert_eq!(hold.height_m(Side::Left, 50.0), 0.01);
    assert_eq!(none.height_m(Side::Left, 50.0), 0.01);
    assert_eq!(flat.height_m(Side::Left, 6.0), 0.0);
    assert_eq!(flat.height_m(Side::Left, 50.0), 0.0);
    assert_eq!(repeat.end_m(), Some(6.0));
    assert_eq!(build("flat: {}", 10.0).end_m(), None);
}

/// A separator that is a letter, digit, quote, '#', '.', '-', '+' or line break would split numbers or
/// comments: refused, naming the field.
#[test]
fn a_separator_that_would_split_numbers_is_refused() {
    for bad in ["'.'", "'-'", "'#'", "'e'", "'7'", "'\"'"] {
        let spec = yaml(&format!("csv: {{path: a.csv, separator: {bad}}}")).unwrap();
        let e = spec.validate().unwrap_err();
        assert_eq!(e.field, "csv.separator", "{bad}");
    }
    for good in ["';'", "\"\\t\"", "'|'", "','", "' '"] {
        let spec = yaml(&format!("csv: {{path: a.csv, separator: {good}}}")).unwrap();
        assert!(spec.validate().is_ok(), "{good}");
    }
}

/// ISO 8608 roads made by ashev classify as the class they were made as, for every class A-H and 20
/// seeds each, with the fitted G_d(n0) within 10 % of the class's value and a waviness near 2 (the
/// synthesis's slope): the profile sampled at its grid's points over 3 km past the fade-in.
#[test]
fn synthetic_iso_roads_classify_as_their_own_class() {
    let classes = [
        IsoClass::A,
        IsoClass::B,
        IsoClass::C,
        IsoClass::D,
        IsoClass::E,
        IsoClass::F,
        IsoClass::G,
        IsoClass::H,
    ];
    let mut worst = 0.0f64;
    for class in classes {
        for seed in 1..=20 {
            let road = iso(&format!("{class:?}"), seed, "identical", 3020.0);
            let z: Vec<f64> = (400..60_400)
                .map(|j| road.height_m(Side::Left, j as f64 * 0.05))
                .collect();
            let c = classify(&z, 0.05).unwrap();
            let err = c.g_d_n0_m3 / class.g_d_n0_m3() - 1.0;
            worst = worst.max(err.abs());
            assert_eq!(c.class, class, "class {class:?} seed {seed}: {c:?}");
            assert!(
                err.abs() < 0.10,
                "class {class:?} seed {seed}: G_d(n0) off by {err}"
            );
            assert!(
                (c.waviness - 2.0).abs() < 0.1,
                "class {class:?} seed {seed}: w = {}",
                c.waviness
            );
        }
    }
    eprintln!(
        "largest |G_d(n0) error| over 160 roads: {:.2} %",
        100.0 * worst
    );
}

/// The class ranges: each class's geometric mean lies in it, and its bounds (factor 2 either side) are
/// the next class's.
#[test]
fn class_ranges_are_a_factor_4_wide_around_the_means() {
    assert_eq!(class_of(16e-6), IsoClass::A);
    assert_eq!(class_of(1e-9), IsoClass::A);
    assert_eq!(class_of(31.9e-6), IsoClass::A);
    assert_eq!(class_of(32e-6), IsoClass::B);
    assert_eq!(class_of(256e-6), IsoClass::C);
    assert_eq!(class_of(511e-6), IsoClass::C);
    assert_eq!(class_of(512e-6), IsoClass::D);
    assert_eq!(class_of(262_144e-6), IsoClass::H);
    assert_eq!(class_of(1.0), IsoClass::H);
}

/// A profile too short to classify is refused with its length, not classified.
#[test]
fn a_short_profile_is_not_classified() {
    let e = classify(&[0.0; 500], 0.05).unwrap_err();
    assert_eq!(e.field, "profile");
    assert!(
        e.message.contains("needs at least 1024 points"),
        "{}",
        e.message
    );
    assert_eq!(classify(&[0.0; 5000], 0.0).unwrap_err().field, "spacing_m");
}
