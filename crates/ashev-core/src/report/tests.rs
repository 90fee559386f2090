use std::f64::consts::PI;
use std::fs;
use std::path::{Path, PathBuf};

use super::*;

mod look;
use crate::output::{write_result_with, Format};
use crate::scenario;
use crate::sim::Prepared;

/// A fresh empty folder under the system's temporary directory (a passing test removes it).
pub(super) fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-report-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// The study's bumpy road on both cars, passive and active, cut to 30 s (the first bumps; a spectrum's
/// 20 s segment): written as `ashev run` writes, with its `comparison.json`.
/// Without the HEV's zero-ΔSOC iteration: the first 30 s of ECE-15 (idling, then one acceleration) have
/// no start SOC that ends where it began to the study's 1e-6, and the figures do not need one.
pub(super) fn study_results(name: &str) -> PathBuf {
    let out = scratch(name);
    let mut text = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/bumpy_ece.yaml"),
    )
    .unwrap();
    text = text.replace("  dt_s: 0.001\n", "  dt_s: 0.001\n  duration_s: 30.0\n");
    let balance = "    simulation:\n      soc_balance: {tolerance: 1.0e-6, max_runs: 12}\n";
    assert!(
        text.contains(balance),
        "bumpy_ece balances its HEV variants"
    );
    text = text.replace(balance, "");
    let file = out.join("bumpy_ece.yaml");
    fs::write(&file, text).unwrap();
    let s = scenario::load(&file).unwrap();
    for v in &s.variants {
        let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
        let dir = out.join("results").join(&s.name).join(&v.name);
        write_result_with(&dir, &[Format::Summary, Format::Csv], |sink| p.run(sink)).unwrap();
    }
    let names = s.variants.iter().map(|v| v.name.clone()).collect();
    let c = comparison::Comparison::new(names, &s.compare);
    comparison::write(&out.join("results").join(&s.name), &c).unwrap();
    out.join("results")
}

#[test]
fn welch_psd_of_a_sine_holds_its_power_at_its_frequency() {
    // A = 0.8 at 2.5 Hz sampled at 100 Hz for 200 s, plus 0.3 of a constant: variance A²/2.
    let (dt, a, f0) = (0.01, 0.8, 2.5);
    let y: Vec<f64> = (0..20_000)
        .map(|i| 0.3 + a * (2.0 * PI * f0 * i as f64 * dt).sin())
        .collect();
    let psd = welch_psd(&y, dt, 2048);
    let df = psd[1].0 - psd[0].0;
    let power: f64 = psd.iter().map(|p| p.1).sum::<f64>() * df;
    assert!((power - a * a / 2.0).abs() < 1e-3 * a * a / 2.0, "{power}");
    let peak = psd
        .iter()
        .fold((0.0, 0.0), |m, p| if p.1 > m.1 { *p } else { m });
    assert!((peak.0 - f0).abs() <= df, "peak at {}", peak.0);
}

#[test]
fn welch_psd_of_white_noise_is_flat_at_its_variance_over_nyquist() {
    // Uniform noise on [-1, 1]: variance 1/3, one-sided density 2·dt·σ² = σ² / (fs/2).
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let y: Vec<f64> = (0..200_000)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            2.0 * (state >> 11) as f64 / (1u64 << 53) as f64 - 1.0
        })
        .collect();
    let dt = 0.001;
    let psd = welch_psd(&y, dt, 1024);
    let mid = &psd[10..psd.len() - 10];
    let mean = mid.iter().map(|p| p.1).sum::<f64>() / mid.len() as f64;
    let want = 2.0 * dt / 3.0;
    assert!((mean - want).abs() < 0.02 * want, "{mean} vs {want}");
}

#[test]
fn min_max_envelope_keeps_every_bucket_extreme_and_bounds_the_points() {
    let x: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-3).collect();
    let mut y: Vec<f64> = x.iter().map(|t| (3.0 * t).sin()).collect();
    y[54_321] = 9.0; // a one-sample spike
    y[7] = -4.0;
    let e = min_max_envelope(&x, &y, 500);
    assert!(e.len() <= 1000);
    assert!(e.contains(&(x[54_321], 9.0)) && e.contains(&(x[7], -4.0)));
    assert!(
        e.windows(2).all(|w| w[0].0 < w[1].0),
        "points stay in time order"
    );
    let short = min_max_envelope(&x[..10], &y[..10], 500);
    assert_eq!(short.len(), 10);
}

/// Every text of an SVG document.
pub(super) fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the figure is well-formed XML");
    doc.descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text().map(str::trim).map(str::to_owned))
        .filter(|t| !t.is_empty())
        .collect()
}

#[test]
fn report_of_the_study_has_every_figure_with_labels_and_a_series_per_variant() {
    let results = study_results("study");
    let w = write(&results, None, &FigureStyle::default()).unwrap();
    let s = &read(&results).unwrap()[0];
    let names: Vec<String> = w
        .figures
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "fig07_09_road_and_cycle",
        "fig10_bounce_acceleration",
        "fig11_pitch_acceleration",
        "fig12_13_as_supply_power",
        "fig14_15_engine_operating_points",
        "fig16_17_engine_torque_demand",
        "fig18_19_soc",
        "bounce_acceleration_psd",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {names:?}"
        );
    }
    let hev = s
        .variants
        .iter()
        .filter(|v| v.name.starts_with("hev"))
        .count();
    for f in scenario_figures(s, &FigureStyle::default()).unwrap().0 {
        let on_disk =
            fs::read_to_string(s.dir.join("figures").join(format!("{}.svg", f.name))).unwrap();
        assert_eq!(on_disk, f.svg);
        let t = texts(&f.svg);
        // Axis labels with units, and a legend entry per series.
        assert!(
            t.iter().any(|x| x.contains('(') && x.contains(')')),
            "{}: {t:?}",
            f.name
        );
        // A series per variant and panel (the ride figures: the whole run and the zoom windows).
        let per_panel = match f.name.as_str() {
            "fig18_19_soc" => hev,
            "bounce_acceleration_psd" => 2 * s.variants.len(),
            _ => s.variants.len(),
        };
        assert!(
            f.series >= per_panel && f.series % per_panel == 0,
            "{}: {} series",
            f.name,
            f.series
        );
        for v in &s.variants {
            if f.name != "fig18_19_soc" || v.name.starts_with("hev") {
                assert!(
                    t.iter().any(|x| x == &v.name),
                    "{}: legend lacks {}",
                    f.name,
                    v.name
                );
            }
        }
    }
    let html = fs::read_to_string(&w.html).unwrap();
    assert!(html.contains("<table id=\"table3-bumpy_ece\">"));
    assert_eq!(html.matches("<svg").count(), w.figures.len() / 3);
    // Self-contained: no script, nothing loaded from elsewhere.
    assert!(!html.contains("<script") && !html.contains("src=") && !html.contains("<link"));
    fs::remove_dir_all(results.parent().unwrap()).unwrap();
}

#[test]
fn bad_folders_are_refused_naming_the_file_and_nothing_is_written() {
    // No results at all.
    let empty = scratch("empty");
    let e = write(&empty, None, &FigureStyle::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&empty.display().to_string()) && e.contains("no results"),
        "{e}"
    );
    assert!(!empty.join("report.html").exists());

    // A result without channels, and a corrupt summary.
    let results = study_results("bad");
    let variant = results.join("bumpy_ece/hev_active");
    fs::remove_file(variant.join("channels.csv")).unwrap();
    let e = write(&results, None, &FigureStyle::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("hev_active/channels.csv"), "{e}");
    fs::write(variant.join("channels.csv"), "time_s,x\n0,1\n").unwrap();
    fs::write(variant.join("summary.json"), "{\"run\": {").unwrap();
    let e = write(&results, None, &FigureStyle::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("hev_active/summary.json") && e.contains("line 1"),
        "{e}"
    );
    assert!(!results.join("report.html").exists());
    assert!(!results.join("bumpy_ece/figures").exists());
    let hidden: Vec<_> = fs::read_dir(results.join("bumpy_ece"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "left behind: {hidden:?}");
    fs::remove_dir_all(&empty).unwrap();
    fs::remove_dir_all(results.parent().unwrap()).unwrap();
}

#[test]
fn a_sweep_puts_the_class_on_x_the_speed_in_colour_and_leaves_constant_metrics_out() {
    let out = scratch("sweep");
    let dir = out.join("road_class_sweep");
    fs::create_dir_all(&dir).unwrap();
    // As `ashev run --formats none` writes a sweep: no variant folders, one sweep.csv (a class axis of
    // names and a speed axis of numbers; one run failed; the start SOC the same everywhere).
    let mut csv = String::from(
        "variant,point,road.iso8608.class,cycle.constant.speed_kmh,active_suspension.energy_j,\
         ride.iso2631_wk_rms_m_per_s2,powertrain.soc_start,error\n",
    );
    for (k, class) in ["A", "B", "C"].iter().enumerate() {
        for speed in [40, 80] {
            for v in ["passive", "active"] {
                let e = if v == "active" {
                    100.0 * (k + 1) as f64 * speed as f64
                } else {
                    0.0
                };
                let wk = 0.1 * (k + 1) as f64 * if v == "active" { 0.7 } else { 1.0 };
                csv.push_str(&format!(
                    "{v},class_{class}--speed_kmh_{speed},{class},{speed},{e},{wk},0.65,\n"
                ));
            }
        }
    }
    csv.push_str("active,class_D--speed_kmh_40,D,40,,,,diverged\n");
    fs::write(dir.join("sweep.csv"), csv).unwrap();
    let w = write(&out, None, &FigureStyle::default()).unwrap();
    let s = &read(&out).unwrap()[0];
    let t = s.sweep.as_ref().unwrap();
    assert_eq!(t.keys, ["road.iso8608.class", "cycle.constant.speed_kmh"]);
    assert_eq!(t.rows.len(), 13);
    let (figs, notes) = scenario_figures(s, &FigureStyle::default()).unwrap();
    // Each varying metric against the class, and the Pareto scatter; the constant SOC is listed.
    let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "sweep_energy_j_vs_class",
            "sweep_iso2631_wk_rms_m_per_s2_vs_class",
            "sweep_pareto_comfort_vs_energy"
        ]
    );
    assert_eq!(notes.len(), 1);
    assert!(notes[0].contains("SOC start (-)"), "{notes:?}");
    for f in &figs {
        let t = texts(&f.svg);
        // The variants in the legend, the speed's colour bar with its label and its values.
        assert!(t.iter().any(|x| x == "passive") && t.iter().any(|x| x == "active"));
        assert!(t.iter().any(|x| x == "constant speed (km/h)"), "{t:?}");
        assert!(t.iter().any(|x| x == "40") && t.iter().any(|x| x == "80"));
        // Each speed a colour of its own (viridis at both ends of the bar).
        assert!(
            f.svg.contains("#440154") && f.svg.contains("#FDE725"),
            "{}",
            f.name
        );
    }
    // The class axis shows the classes as categories, not as 0-3 with half-class ticks.
    let class = texts(&figs[0].svg);
    for c in ["A", "B", "C", "D"] {
        assert!(class.iter().any(|x| x == c), "{c} missing: {class:?}");
    }
    assert!(class.iter().any(|x| x == "ISO 8608 road class (A-H)"));
    assert!(!class.iter().any(|x| x == "0.5" || x == "1.5"), "{class:?}");
    assert!(class.iter().any(|x| x == "AS energy (kJ)"), "{class:?}");
    let html = fs::read_to_string(&w.html).unwrap();
    assert_eq!(html.matches("<svg").count(), 3);
    assert!(html.contains("Not drawn, the same in every run of the sweep: SOC start (-)."));
    assert!(
        !html.contains("table3-road_class_sweep"),
        "no Table 3 without variant results"
    );
    fs::remove_dir_all(&out).unwrap();
}

/// The run settings show each variant's scenario.yaml, read from its folder.
#[test]
fn the_page_shows_each_variants_scenario_yaml() {
    let out = scratch("scenario-yaml");
    let text = "version: 1\nname: ride\nvehicle: {base: small_car}\nroad: {bumps: {}}\n\
                cycle: {constant: {speed_kmh: 30, duration_s: 2}}\n";
    let file = out.join("ride.yaml");
    fs::write(&file, text).unwrap();
    let s = scenario::load(&file).unwrap();
    let v = &s.variants[0];
    let yaml = crate::output::scenario_yaml(&s.name, v, &s.base_dir);
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
    let dir = out.join("results").join(&s.name).join(&v.name);
    crate::output::write_result_described(
        &dir,
        &[Format::Summary, Format::Csv],
        (&s.name, &yaml),
        |sink| p.run(sink),
    )
    .unwrap();
    assert_eq!(fs::read_to_string(dir.join("scenario.yaml")).unwrap(), yaml);
    let w = write(&out.join("results"), None, &FigureStyle::default()).unwrap();
    let html = fs::read_to_string(&w.html).unwrap();
    assert!(html.contains("scenario.yaml: the variant as it ran"));
    // The resolved document, defaults filled in (the file did not write `suspension` or `simulation`).
    assert!(html.contains("version: 1\nname: ride\n"), "{html}");
    assert!(html.contains("simulation:\n  dt_s: 0.001"), "{html}");
    // Every row of Table 3 has its one-line explanation: the label's tooltip and the glossary under it.
    let escape = |t: &str| {
        t.replace('&', "&amp;")
            .replace('\'', "&#x27;")
            .replace('"', "&quot;")
            .replace('/', "&#x2f;")
    };
    let mut shown = 0;
    for m in crate::record::headline::HEADLINE_METRICS {
        let label = format!("{} ({})", m.label, m.unit);
        let row = format!(
            "<td title=\"{}\">{}</td>",
            escape(m.meaning),
            escape(&label)
        );
        let entry = format!("<dt>{}</dt><dd>{}</dd>", escape(&label), escape(m.meaning));
        if html.contains(&format!(">{}</td>", escape(&label))) {
            assert!(
                html.contains(&row) && html.contains(&entry),
                "{label}: {html}"
            );
            shown += 1;
        }
    }
    // A ride-only run: the ride's six rows and the active suspension's four.
    assert_eq!(shown, 10, "{html}");
    fs::remove_dir_all(&out).unwrap();
}

/// The report reads only the channels its figures draw: every figure of the study drawn from those is
/// the figure drawn from every channel of the file, so the list leaves nothing out.
#[test]
fn the_figures_from_the_report_channels_are_the_figures_from_all_channels() {
    let dir = study_results("channel-set");
    let kept = read(&dir).unwrap();
    let mut all = read(&dir).unwrap();
    for v in all.iter_mut().flat_map(|s| s.variants.iter_mut()) {
        v.channels =
            channels::read(&v.dir.join("channels.csv"), channels::ChannelSet::All).unwrap();
    }
    let (s_kept, s_all) = (&kept[0], &all[0]);
    assert!(s_all.variants[0].channels.names().len() > channels::REPORT_CHANNELS.len());
    assert!(s_kept.variants[0].channels.names().len() <= channels::REPORT_CHANNELS.len());
    let style = FigureStyle::default();
    let (f_kept, f_all) = (
        scenario_figures(s_kept, &style).unwrap().0,
        scenario_figures(s_all, &style).unwrap().0,
    );
    assert_eq!(f_kept.len(), f_all.len());
    assert!(f_all.len() >= 7, "{} figures", f_all.len());
    for (k, a) in f_kept.iter().zip(&f_all) {
        assert_eq!(k.name, a.name);
        assert!(k.svg == a.svg, "{} differs", k.name);
    }
    fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}
