//! Scenario files: what the user wrote, layered, strictly deserialised and checked.
//!
//! A scenario is YAML with `version: 1`. Unknown keys are errors. It may declare `variants:`, a list of
//! mappings each with a `name` and any overrides of the base scenario (merged key by key; a `road` or
//! `cycle` of another kind replaces the base's). The `vehicle:` mapping names a `base` (a built-in vehicle
//! or a vehicle file relative to the scenario) and may override any of its `ride` / `road_load` values.
//!
//! Every mistake becomes [`Error::Scenario`](crate::error::Error::Scenario) naming the file, the dotted field path, the line and column
//! of the field (in the scenario, or in the vehicle file when the value came from there) and the allowed
//! values. Loading builds nothing physical: the checks that need the model, the cycle, the road or a
//! component map's contents are the build's (`sim::Prepared`), which hands back a field path
//! (`Refused`) that the variant's kept `Origin` locates in the file as a load-time
//! refusal is. A scenario that loads and builds is one that can run.
//!
//! `spec.rs` holds the types, `load.rs` reads a file and its variant list, `layer.rs` merges a variant
//! over the base and resolves its vehicle, `source.rs` points an error at its line and column (with
//! `locate.rs`), `origin.rs` keeps where each variant came from and `refused.rs` is why one is refused,
//! `path.rs` is the one dotted field path, `builtin.rs` reads `builtin:NAME` (a shipped scenario),
//! `shadow.rs` finds settings that take no effect, `schema.rs` is the JSON Schema of the files
//! (schemars), `sweep.rs` reads a `sweep:` section and applies its points to the variants (`axes.rs`:
//! the axes and how they combine into points), `builder.rs` makes a scenario from Rust values
//! through the same checks and `edit.rs` changes one setting of a loaded scenario in place.

mod axes;
mod builder;
mod builtin;
pub mod compare;
mod edit;
mod layer;
mod load;
pub mod locate;
mod named_files;
mod origin;
pub mod path;
mod refused;
pub mod schema;
pub mod shadow;
mod source;
mod spec;
pub mod sweep;

pub use builder::ScenarioBuilder;
pub use builtin::{
    builtin_text, load_any, load_any_lenient, load_any_lenient_with, read_text, BUILTIN_PREFIX,
};
pub use compare::{Compare, CompareSpec};
pub use edit::Edited;
pub use load::{
    load, load_lenient, load_lenient_with, load_str, load_str_lenient, load_str_lenient_with,
};
pub(crate) use refused::{Refused, StepLimit};
pub use spec::{
    Integrator, OnJump, Scenario, ScenarioSpec, SimulationSpec, SocBalanceSpec, Variant,
    VehicleSelection, DEFAULT_MAX_STEPS, SCENARIO_VERSION,
};

#[cfg(test)]
mod tests;
