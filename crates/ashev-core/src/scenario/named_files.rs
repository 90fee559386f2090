//! The component maps and the fuzzy rule base a variant names exist (a built-in, or a file relative to
//! the scenario), checked when the variant is loaded: an unknown name is refused at its line and column,
//! as a bad value is, not later when the variant is built. Reading and checking their contents is left
//! to the build (`sim/build.rs`), which names the map's own file, line and column (and refuses a shift
//! schedule that does not fit the gearbox at the schedule's line).

use super::path::FieldPath;
use super::refused::Refused;
use super::spec::ScenarioSpec;
use crate::map_file::check_named;
use crate::powertrain::cars::EngineSideSpec;
use crate::powertrain::spec::PowertrainSpec;
use crate::powertrain::strategy::spec::StrategySpec;
use crate::resources::ResourceKind;
use std::path::Path;

/// Every map and rule base `spec` names can be found from `base_dir`, or the first field that cannot.
pub(super) fn check(spec: &ScenarioSpec, base_dir: &Path) -> Result<(), Refused> {
    let Some(pt) = &spec.powertrain else {
        return Ok(());
    };
    let (car, side) = match pt {
        PowertrainSpec::Conventional(c) => ("conventional", &c.engine_side),
        PowertrainSpec::ParallelHev(h) => ("parallel_hev", &h.engine_side),
    };
    let at = |key: &str| FieldPath::root().key("powertrain").key(car).key(key);
    let mut named: Vec<(FieldPath, ResourceKind, &str)> = engine_side(side)
        .into_iter()
        .map(|(key, kind, name)| (at(key), kind, name))
        .collect();
    if let PowertrainSpec::ParallelHev(h) = pt {
        named.push((at("motor"), ResourceKind::Motor, &h.motor));
        named.push((at("battery"), ResourceKind::Battery, &h.battery));
        if let StrategySpec::Fuzzy(f) = &h.strategy {
            let field = at("strategy").key("fuzzy").key("rule_base");
            named.push((field, ResourceKind::RuleBase, &f.rule_base));
        }
    }
    for (field, kind, name) in named {
        check_named(kind, name, base_dir).map_err(|msg| Refused::At(field, msg))?;
    }
    Ok(())
}

/// The maps of the engine side: (key, kind, name).
fn engine_side(side: &EngineSideSpec) -> [(&'static str, ResourceKind, &str); 3] {
    [
        ("engine", ResourceKind::Engine, &side.engine),
        ("catalyst", ResourceKind::Catalyst, &side.catalyst),
        ("gearbox", ResourceKind::Gearbox, &side.gearbox),
    ]
}
