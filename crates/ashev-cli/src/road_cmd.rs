//! `ashev road FILE`: the ISO 8608 class of a road: a road CSV (`distance_m` with `height_m`, or
//! `left_m`, `right_m`), or every distinct road of a scenario file. Per track: the fitted G_d(n0), the
//! waviness and the class (`ashev_core::road::classify`, docs/MODEL.md §5.7).
use crate::stdout::say;
use ashev_core::road::{classify_road, CsvRoadSpec, Road, RoadSpec, Side};
use std::path::Path;
use std::process::ExitCode;

/// Where a synthetic road is sampled from, m: past the ISO road's default 20 m fade-in and the first
/// bump's default start.
const SYNTHETIC_FROM_M: f64 = 25.0;

/// Classify the road(s) of `file`, sampled every `spacing_m`; a synthetic road over `length_m`, a
/// measured one over its points. Exit 2 on bad input, one line on standard error.
pub fn road(file: &Path, spacing_m: f64, length_m: f64, json: bool) -> ExitCode {
    match classify_file(file, spacing_m, length_m) {
        Ok(rows) => {
            if json {
                let v: Vec<_> = rows
                    .iter()
                    .map(|(label, side, c)| {
                        serde_json::json!({
                            "road": label,
                            "track": side,
                            "class": format!("{:?}", c.class),
                            "g_d_n0_m3": c.g_d_n0_m3,
                            "waviness": c.waviness,
                            "band_cycles_per_m": [c.band_cycles_per_m.0, c.band_cycles_per_m.1],
                        })
                    })
                    .collect();
                say!("{}", serde_json::Value::Array(v));
            } else {
                for (label, side, c) in &rows {
                    say!(
                        "{label} [{side}]: ISO 8608 class {:?}, G_d(n0 = 0.1 cycle/m) = {:.4e} m^3, waviness w = {:.3}, fitted over {:.3}-{:.3} cycle/m",
                        c.class,
                        c.g_d_n0_m3,
                        c.waviness,
                        c.band_cycles_per_m.0,
                        c.band_cycles_per_m.1
                    );
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(crate::files::EXIT_BAD_INPUT)
        }
    }
}

type Row = (String, &'static str, ashev_core::road::Classification);

fn classify_file(file: &Path, spacing_m: f64, length_m: f64) -> Result<Vec<Row>, String> {
    let is_csv = file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let roads: Vec<(String, RoadSpec, std::path::PathBuf)> = if is_csv {
        let spec = RoadSpec::Csv(CsvRoadSpec::at(file));
        vec![(file.display().to_string(), spec, ".".into())]
    } else {
        let s = ashev_core::scenario::load_any(file).map_err(|e| e.to_string())?;
        let mut seen: Vec<RoadSpec> = Vec::new();
        let mut out = Vec::new();
        for v in &s.variants {
            if let Some(r) = &v.spec.road {
                if !seen.contains(r) {
                    seen.push(r.clone());
                    out.push((
                        format!("{} ({})", v.name, r.describe()),
                        r.clone(),
                        s.base_dir.clone(),
                    ));
                }
            }
        }
        if out.is_empty() {
            return Err(format!("{}: no variant has a road", file.display()));
        }
        out
    };
    let mut rows = Vec::new();
    for (label, spec, base) in roads {
        let road = Road::build(&spec, length_m, &base).map_err(|e| e.to_string())?;
        let (from, to) = match road.end_m() {
            Some(end) => (0.0, end),
            None => (SYNTHETIC_FROM_M, length_m),
        };
        let sides: &[(Side, &str)] = if road.same_tracks() {
            &[(Side::Left, "both")]
        } else {
            &[(Side::Left, "left"), (Side::Right, "right")]
        };
        for &(side, name) in sides {
            let c = classify_road(&road, side, from, to, spacing_m)
                .map_err(|inv| format!("{label}: {}: {}", inv.field, inv.message))?;
            rows.push((label.clone(), name, c));
        }
    }
    Ok(rows)
}
