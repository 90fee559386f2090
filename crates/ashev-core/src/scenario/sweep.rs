//! The `sweep:` section: axes over dotted scenario keys, expanded into points, each point applied to
//! every variant as the last layer (over what the variant sets itself).
//!
//! ```yaml
//! sweep:
//!   axes:                                   # in this order: the columns of sweep.csv
//!     suspension.c_sky_n_s_per_m: {linspace: {start: 500, stop: 4000, num: 8}}
//!     suspension.active_spring_scale: {values: [0.5, 0.75, 1.0]}
//!     road.iso8608.class: [A, B, C]         # a plain list is `values:`
//!   combine: grid                           # grid (product, default) | zip | {latin_hypercube: {n, seed}}
//!   metrics: [ride.iso2631_wk_rms_m_per_s2] # summary paths for sweep.csv (default: the headline metrics)
//!   variants: [active]                      # the declared variants to sweep (default: all)
//! ```
//!
//! An axis is `values: [...]`, `linspace: {start, stop, num}` (num evenly spaced values, both ends
//! included), `logspace: {start, stop, num}` (start and stop are the values, not their exponents, both
//! positive) or, under `latin_hypercube`, `range: [low, high]`: n points, one in each of n equal strata of
//! every axis, the strata paired by seeded random permutations (ChaCha8, so a seed gives the same
//! sample everywhere). A point is named from its values (`c_sky_n_s_per_m_500--active_spring_scale_0p5`:
//! the last key segment, `_`, the value with `.` as `p` and `-` as `m`), and the run of variant V at
//! point P is the variant `V--P` (`P` alone when the file declares no variants).
//!
//! Each key must be a setting the variant uses: its parent must exist in the variant's layered spec
//! (defaults filled in; for `vehicle.ride.*` and `vehicle.road_load.*`, in the resolved vehicle), and a
//! suspension field must be read by the variant's suspension ([`SuspensionSpec::unused_fields`]; the
//! shorthand's `c_sky_n_s_per_m` over a law written under `control:` is refused naming that law's own
//! key); otherwise the sweep is refused, pointing at the axis. Every point of every variant is checked as a variant
//! is; a value the checks refuse is reported at its axis with the point's name.
//!
//! [`SuspensionSpec::unused_fields`]: crate::ride::SuspensionSpec::unused_fields

use super::axes::{
    at, grid, latin_hypercube, point_name, read_axis, read_combine, short_names, zip, RawCombine,
};
use super::layer::{build_variant, deep_merge};
use super::origin::Place;
use super::path::{FieldPath, Segment};
use super::source::{serde_failure, short, Source};
use super::spec::Variant;
use crate::error::Result;
use crate::record::headline::HEADLINE_METRICS;
use serde::Deserialize;
use serde_yaml::{Mapping, Value};
use std::path::Path;
use std::sync::Arc;

/// The summary values `sweep.csv` holds when the section names no `metrics:`: the
/// [headline metrics](crate::record::headline) (the study's Table 3 and the SOC at both ends).
pub fn default_metrics() -> Vec<String> {
    HEADLINE_METRICS
        .iter()
        .map(|m| m.path.to_string())
        .collect()
}

/// The sections of a summary a metric can name.
const SUMMARY_SECTIONS: [&str; 4] = ["run", "ride", "active_suspension", "powertrain"];

pub use super::axes::MAX_POINTS;

pub use super::spec::{Point, Sweep, SweepRun};

#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSweep {
    #[schemars(with = "std::collections::BTreeMap<String, serde_json::Value>")]
    axes: Mapping,
    #[serde(default)]
    #[schemars(with = "Option<serde_json::Value>")]
    combine: Option<Value>,
    #[serde(default)]
    metrics: Option<Vec<String>>,
    #[serde(default)]
    variants: Option<Vec<String>>,
}

/// The `sweep:` section read and expanded, not yet applied to the variants.
pub(super) struct Expanded {
    pub(super) keys: Vec<String>,
    pub(super) points: Vec<Point>,
    pub(super) metrics: Vec<String>,
    /// The declared variants to sweep (None: all).
    pub(super) variants: Option<Vec<String>>,
}

/// Read and expand the `sweep:` section `raw` (without applying it).
pub(super) fn expand(src: &Source<'_>, raw: &Value) -> Result<Expanded> {
    let sweep: RawSweep = serde_path_to_error::deserialize(raw.clone()).map_err(|e| {
        let (segs, msg) = serde_failure(e);
        src.error(None, &FieldPath::root().key("sweep").join(&segs), msg)
    })?;
    let combine = match &sweep.combine {
        Some(v) => read_combine(src, v)?,
        None => RawCombine::Grid,
    };
    if sweep.axes.is_empty() {
        return Err(src.error(None, &at(&["axes"]), "must name at least one key".into()));
    }
    let lhs = matches!(combine, RawCombine::LatinHypercube(_));
    let mut keys = Vec::new();
    let mut axes = Vec::new();
    for (k, v) in &sweep.axes {
        let Some(key) = k.as_str() else {
            return Err(src.error(
                None,
                &at(&["axes"]),
                format!(
                    "an axis key must be a dotted scenario key, got {}",
                    short(k)
                ),
            ));
        };
        let here = at(&["axes", key]);
        let path = FieldPath::parse(key).map_err(|e| src.error(None, &here, e.to_string()))?;
        if super::shadow::NOT_SETTINGS
            .iter()
            .any(|top| path.starts_with_key(top))
        {
            return Err(src.error(
                None,
                &here,
                format!(
                    "`{key}` cannot be swept: it is not a setting of a run (sweep the settings of \
                     the scenario, not its identity: {} are not settings)",
                    super::shadow::NOT_SETTINGS.join(", ")
                ),
            ));
        }
        if path
            .segments()
            .iter()
            .any(|s| matches!(s, super::path::Segment::Index(_)))
        {
            return Err(src.error(
                None,
                &here,
                format!(
                    "`{key}` names one element of a list: indexed keys cannot be swept; sweep the \
                     whole list instead (its values are lists)"
                ),
            ));
        }
        keys.push(key.to_string());
        axes.push(read_axis(src, &here, v, lhs)?);
    }
    let points = match &combine {
        RawCombine::Grid => grid(src, &keys, &axes)?,
        RawCombine::Zip => zip(src, &keys, &axes)?,
        RawCombine::LatinHypercube(l) => latin_hypercube(src, &axes, l)?,
    };
    let names = short_names(&keys);
    let points: Vec<Point> = points
        .into_iter()
        .map(|values| Point {
            name: point_name(&names, &values),
            values,
        })
        .collect();
    let mut seen = std::collections::HashSet::new();
    for p in &points {
        if !seen.insert(p.name.as_str()) {
            return Err(src.error(None, &at(&["axes"]), format!("two points have the name `{}` (an axis lists a value twice, or two values print alike)", p.name)));
        }
    }
    let metrics = match sweep.metrics {
        None => default_metrics(),
        Some(list) => {
            if list.is_empty() {
                return Err(src.error(
                    None,
                    &at(&["metrics"]),
                    "must name at least one summary value (or leave `metrics` out for Table 3's)"
                        .into(),
                ));
            }
            let known = crate::record::summary_paths();
            for (i, m) in list.iter().enumerate() {
                let here = at(&["metrics"]).index(i);
                let ok = FieldPath::parse(m).ok().filter(|p| {
                    p.len() >= 2 && SUMMARY_SECTIONS.iter().any(|s| p.starts_with_key(s))
                });
                if ok.is_none() {
                    return Err(src.error(None, &here, format!("`{m}` is not a summary value: write a dotted path into summary.json starting with one of {}, e.g. ride.iso2631_wk_rms_m_per_s2", SUMMARY_SECTIONS.join(", "))));
                }
                if !known.iter().any(|k| k == m) {
                    let section = m.split('.').next().unwrap_or_default();
                    let names: Vec<&str> = known
                        .iter()
                        .filter_map(|k| k.strip_prefix(section)?.strip_prefix('.'))
                        .collect();
                    return Err(src.error(None, &here, format!("`{m}` is not a summary value: summary.json has no such key; the `{section}` section's values are {}", crate::check::listed(&names))));
                }
            }
            list
        }
    };
    if let Some(list) = &sweep.variants {
        if list.is_empty() {
            return Err(src.error(
                None,
                &at(&["variants"]),
                "must name at least one variant (or leave `variants` out to sweep them all)".into(),
            ));
        }
    }
    Ok(Expanded {
        keys,
        points,
        metrics,
        variants: sweep.variants,
    })
}

/// The declared variants a sweep runs: those `names` lists (each must exist), else all.
pub(super) fn pick(
    src: &Source<'_>,
    declared: Vec<Variant>,
    names: Option<&[String]>,
) -> Result<Vec<Variant>> {
    let Some(names) = names else {
        return Ok(declared);
    };
    let known: std::collections::HashSet<&str> = declared.iter().map(|v| v.name.as_str()).collect();
    for (i, n) in names.iter().enumerate() {
        if !known.contains(n.as_str()) {
            let all: Vec<&str> = declared.iter().map(|v| v.name.as_str()).collect();
            return Err(src.error(
                None,
                &at(&["variants"]).index(i),
                format!("no variant named `{n}` (variants: {})", all.join(", ")),
            ));
        }
    }
    let wanted: std::collections::HashSet<&str> = names.iter().map(String::as_str).collect();
    Ok(declared
        .into_iter()
        .filter(|v| wanted.contains(v.name.as_str()))
        .collect())
}

/// The runs of `declared` (the variants as the file declares them, checked) at every point: point
/// major. `has_variants` says whether the file declares variants (run names `V--P`, else `P`).
pub(super) fn apply(
    src: &Source<'_>,
    keys: &[String],
    points: &[Point],
    declared: &[Variant],
    has_variants: bool,
    base_dir: &Path,
) -> Result<(Vec<Variant>, Vec<SweepRun>)> {
    let paths: Vec<FieldPath> = keys
        .iter()
        .filter_map(|k| FieldPath::parse(k).ok())
        .collect();
    let mut layered = Vec::with_capacity(declared.len());
    for v in declared {
        let doc = serde_yaml::to_value(&v.spec).map_err(|e| {
            src.error(
                None,
                &at(&["axes"]),
                format!("variant `{}` cannot be written back: {e}", v.name),
            )
        })?;
        let vehicle = serde_yaml::to_value(&v.vehicle).unwrap_or(Value::Null);
        for (k, p) in keys.iter().zip(&paths) {
            if let Some(Unused { why, key }) = unused(v, p, &doc, &vehicle) {
                let fix = match key {
                    Some(key) => format!("its law's own key is `{key}`: sweep that"),
                    None => {
                        "sweep a key every variant uses, or move the variant to its own scenario"
                            .to_string()
                    }
                };
                return Err(src.error(
                    None,
                    &at(&["axes", k]),
                    format!("variant `{}` does not use `{k}`: {why}; {fix}", v.name),
                ));
            }
        }
        layered.push(doc);
    }
    let swept: Arc<[String]> = keys.into();
    let mut variants = Vec::with_capacity(points.len() * declared.len());
    let mut runs = Vec::with_capacity(variants.capacity());
    for (pi, point) in points.iter().enumerate() {
        for (v, doc) in declared.iter().zip(&layered) {
            let mut doc = doc.clone();
            let mut over = Value::Mapping(Mapping::new());
            for (p, x) in paths.iter().zip(&point.values) {
                // `set` only fails where a parent is not a mapping, which `unused` has ruled out.
                let _ = p.set(&mut over, x.clone());
            }
            deep_merge(&mut doc, &over, "");
            let name = match has_variants {
                true => format!("{}--{}", v.name, point.name),
                false => point.name.clone(),
            };
            if name.len() > super::source::NAME_MAX_BYTES {
                return Err(src.error(
                    None,
                    &at(&["axes"]),
                    format!(
                        "the run name `{}` would be longer than a file name ({} bytes; at most {}): \
                         sweep fewer keys at once, or give the variant a shorter name",
                        super::source::abbreviated(&name),
                        name.len(),
                        super::source::NAME_MAX_BYTES
                    ),
                ));
            }
            let place = Place::SweepRun {
                variant: v.name.clone(),
                point: point.name.clone(),
                keys: swept.clone(),
            };
            let built = build_variant(src, place, doc, &name, base_dir)?;
            variants.push(built);
            runs.push(SweepRun {
                variant: v.name.clone(),
                point: pi,
            });
        }
    }
    Ok((variants, runs))
}

/// Why a variant does not use a swept setting.
struct Unused {
    /// Why, for the message.
    why: String,
    /// The key that sets what the swept key means for this variant, if it has one (the skyhook gain of
    /// a law written under `control:`).
    key: Option<String>,
}

/// Why variant `v` does not use the setting at `p` (None: it does).
fn unused(v: &Variant, p: &FieldPath, doc: &Value, vehicle: &Value) -> Option<Unused> {
    let because = |why: String| Unused { why, key: None };
    let segs = p.segments();
    let parent = p.prefix(segs.len().saturating_sub(1));
    let in_vehicle = p.starts_with_key("vehicle")
        && matches!(segs.get(1), Some(Segment::Key(k)) if k == "ride" || k == "road_load");
    let exists = match in_vehicle {
        true => FieldPath::from(segs[1..segs.len() - 1].to_vec())
            .get(vehicle)
            .is_some(),
        false => parent.get(doc).is_some(),
    };
    if !exists {
        return Some(because(format!("it has no `{parent}`")));
    }
    if p.starts_with_key("suspension") && segs.len() == 2 {
        if v.spec.road.is_none() {
            return Some(because("it simulates no ride (no road)".into()));
        }
        if let Segment::Key(field) = &segs[1] {
            let s = &v.spec.suspension;
            if s.unused_fields().contains(&field.as_str()) {
                return Some(Unused {
                    why: format!("its suspension ({}) does not read it", s.describe()),
                    key: s.law_key_for(field).map(|k| format!("suspension.{k}")),
                });
            }
        }
    }
    None
}
