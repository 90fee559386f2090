//! The component maps and the fuzzy rule base a variant names exist (a built-in, or a file relative to
//! the scenario), checked when the variant is loaded: an unknown name is refused at its line and column,
//! as a bad value is, not later when the variant is built. Reading and checking their contents is left
//! to the builders, which name the map's own file, line and column; the one exception is the gearbox's
//! gear count, which decides whether the shift schedule fits it, so that a schedule with the wrong
//! number of upshift speeds is refused at its own line too.

use super::path::FieldPath;
use super::refused::Refused;
use super::spec::ScenarioSpec;
use crate::map_file::{self, check_named};
use crate::powertrain::cars::EngineSideSpec;
use crate::powertrain::gearbox::Gearbox;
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
    shift_fits_gearbox(side, &at("shift"), base_dir)
}

/// The shift schedule has one upshift speed per gear change of the gearbox it names (or a default for
/// it), refused at `shift` (`shift.upshift_kmh` where the file gives it). A gearbox map that cannot be
/// read is left to the builder, which names the map's file, line and column.
fn shift_fits_gearbox(
    side: &EngineSideSpec,
    shift: &FieldPath,
    base_dir: &Path,
) -> Result<(), Refused> {
    let Ok(gearbox) = map_file::load::<Gearbox>(&side.gearbox, base_dir) else {
        return Ok(());
    };
    match side.shift.upshift_for(gearbox.gear_count()) {
        Ok(_) => Ok(()),
        Err(inv) => Err(Refused::At(
            shift.clone().key(&inv.field),
            format!("{} (gearbox {})", inv.message, side.gearbox),
        )),
    }
}

/// The maps of the engine side: (key, kind, name).
fn engine_side(side: &EngineSideSpec) -> [(&'static str, ResourceKind, &str); 3] {
    [
        ("engine", ResourceKind::Engine, &side.engine),
        ("catalyst", ResourceKind::Catalyst, &side.catalyst),
        ("gearbox", ResourceKind::Gearbox, &side.gearbox),
    ]
}
