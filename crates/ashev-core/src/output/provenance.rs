//! What made a result: `scenario.yaml` (the one variant that ran, as a self-contained scenario file) and
//! `provenance.json` (the ashev version, the git commit it was built from, the platform), written into
//! every result folder beside `summary.json`.

use crate::cycle::CycleKind;
use crate::map_file::file_of;
use crate::powertrain::strategy::spec::StrategySpec;
use crate::powertrain::PowertrainSpec;
use crate::resources::{self, ResourceKind};
use crate::road::RoadSpec;
use crate::scenario::Variant;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// The file name of the resolved scenario in a result folder.
pub const SCENARIO_FILE: &str = "scenario.yaml";
/// The file name of the build and platform record in a result folder.
pub const PROVENANCE_FILE: &str = "provenance.json";

/// The git commit this ashev was built from (`build.rs`: `git rev-parse HEAD`), or "unknown".
pub const GIT_COMMIT: &str = env!("ASHEV_GIT_COMMIT");

/// Variant `v` of scenario `scenario` (loaded from a file in `base_dir`) as a scenario file of its own:
/// its layered, checked spec with every default filled in, `name: scenario`, one variant named as `v`
/// (so the result lands in the same `<scenario>/<variant>/` folder) and every data file it names (vehicle,
/// road or cycle CSV, component maps, rule base) as an absolute path, so that `ashev run` of this text,
/// from anywhere, runs exactly what ran. (A road or cycle read from a CSV file is then described in
/// `summary.json`'s `run` by that absolute path.)
pub fn scenario_yaml(scenario: &str, v: &Variant, base_dir: &Path) -> String {
    let mut spec = v.spec.clone();
    spec.name = Some(scenario.to_string());
    absolute_paths(&mut spec, base_dir);
    let mut doc = match serde_yaml::to_value(&spec) {
        Ok(Value::Mapping(m)) => m,
        _ => Mapping::new(),
    };
    let mut variant = Mapping::new();
    variant.insert("name".into(), v.name.clone().into());
    doc.insert(
        "variants".into(),
        Value::Sequence(vec![Value::Mapping(variant)]),
    );
    let body = serde_yaml::to_string(&Value::Mapping(doc)).unwrap_or_default();
    format!(
        "# The scenario `{scenario}`, variant `{}`, as it ran (ashev {}): every default filled in.\n\
         # `ashev run` of this file writes the same summary.json.\n{body}",
        v.name,
        env!("CARGO_PKG_VERSION")
    )
}

/// Make every data path of `spec` that is relative to `base_dir` absolute.
fn absolute_paths(spec: &mut crate::scenario::ScenarioSpec, base_dir: &Path) {
    let abs = |p: &Path| -> PathBuf {
        let joined = base_dir.join(p);
        std::path::absolute(&joined).unwrap_or(joined)
    };
    let base = &spec.vehicle.base;
    if resources::find(ResourceKind::Vehicle, base).is_none() {
        spec.vehicle.base = abs(Path::new(base)).display().to_string();
    }
    if let Some(RoadSpec::Csv(c)) = &mut spec.road {
        c.path = abs(&c.path);
    }
    if let CycleKind::Csv { path } = &mut spec.cycle.kind {
        *path = abs(path);
    }
    let map = |kind: ResourceKind, name: &mut String| {
        if let Some(p) = file_of(kind, name, base_dir) {
            *name = abs(&p).display().to_string();
        }
    };
    let side = match &mut spec.powertrain {
        None => return,
        Some(PowertrainSpec::Conventional(c)) => &mut c.engine_side,
        Some(PowertrainSpec::ParallelHev(h)) => {
            map(ResourceKind::Motor, &mut h.motor);
            map(ResourceKind::Battery, &mut h.battery);
            if let StrategySpec::Fuzzy(f) = &mut h.strategy {
                map(ResourceKind::RuleBase, &mut f.rule_base);
            }
            &mut h.engine_side
        }
    };
    map(ResourceKind::Engine, &mut side.engine);
    map(ResourceKind::Catalyst, &mut side.catalyst);
    map(ResourceKind::Gearbox, &mut side.gearbox);
}

/// `provenance.json`'s text: `ashev_version`, `git_commit` (or "unknown"), `os`, `arch` and `family`
/// (Rust's names for the platform the binary was built for).
pub fn provenance_json() -> String {
    let v = serde_json::json!({
        "ashev_version": env!("CARGO_PKG_VERSION"),
        "git_commit": GIT_COMMIT,
        "platform": {
            "os": std::env::consts::OS,
            "arch": std::env::consts::ARCH,
            "family": std::env::consts::FAMILY,
        },
    });
    let mut t = serde_json::to_string_pretty(&v).unwrap_or_default();
    t.push('\n');
    t
}
