//! `builtin:NAME`: a shipped scenario (`scenarios/NAME.yaml`, embedded in [`crate::resources`]) named
//! where a scenario file's path is expected, so the CLI and Python run it from any folder.
//!
//! The scenario keeps `builtin:NAME` as its path: messages name it, and a relative path inside it (the
//! shipped ones have none) would resolve against the working folder.

use super::load::{load, load_lenient_with, load_str, load_str_lenient_with};
use super::spec::Scenario;
use crate::error::{Error, Result};
use crate::resources::{self, ResourceKind};
use std::path::Path;

/// The prefix that names a shipped scenario instead of a file.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The text of the shipped scenario `path` names, if it is `builtin:NAME`: `None` for a file path,
/// an error naming the built-ins for an unknown name.
pub fn builtin_text(path: &Path) -> Option<Result<&'static str>> {
    let name = path.to_str()?.strip_prefix(BUILTIN_PREFIX)?;
    Some(
        resources::find(ResourceKind::Scenario, name)
            .map(|r| r.text)
            .ok_or_else(|| Error::Scenario {
                path: path.to_path_buf(),
                line: None,
                column: None,
                field: String::new(),
                message: format!(
                    "no built-in scenario `{name}`; built-in scenarios: {}",
                    resources::names(ResourceKind::Scenario)
                ),
            }),
    )
}

/// The scenario's text: the shipped one for `builtin:NAME`, else the file's.
pub fn read_text(path: &Path) -> Result<String> {
    match builtin_text(path) {
        Some(text) => text.map(str::to_string),
        None => crate::input::read_text(path, crate::input::FileKind::Scenario),
    }
}

/// [`load`], taking `builtin:NAME` too.
pub fn load_any(path: impl AsRef<Path>) -> Result<Scenario> {
    let path = path.as_ref();
    match builtin_text(path) {
        Some(text) => load_str(text?, path),
        None => load(path),
    }
}

/// [`load_lenient_with`] (the step budget set to `max_steps`), taking `builtin:NAME` too.
pub fn load_any_lenient_with(
    path: impl AsRef<Path>,
    max_steps: Option<u64>,
) -> Result<(Scenario, Vec<(String, Error)>)> {
    let path = path.as_ref();
    match builtin_text(path) {
        Some(text) => load_str_lenient_with(text?, path, max_steps),
        None => load_lenient_with(path, max_steps),
    }
}

/// [`super::load_lenient`], taking `builtin:NAME` too.
pub fn load_any_lenient(path: impl AsRef<Path>) -> Result<(Scenario, Vec<(String, Error)>)> {
    load_any_lenient_with(path, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_builtin_loads_as_its_file_does() {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/bumpy_ece.yaml");
        let a = load_any("builtin:bumpy_ece").unwrap();
        let b = load_any(&file).unwrap();
        assert_eq!(a.name, b.name);
        let names = |s: &Scenario| {
            s.variants
                .iter()
                .map(|v| v.name.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(names(&a), names(&b));
        assert_eq!(a.path, Path::new("builtin:bumpy_ece"));
        assert_eq!(
            read_text(Path::new("builtin:bumpy_ece")).unwrap(),
            std::fs::read_to_string(&file).unwrap()
        );
    }

    #[test]
    fn an_unknown_builtin_names_the_builtins() {
        let e = load_any("builtin:nope").unwrap_err().to_string();
        assert!(e.contains("builtin:nope"), "{e}");
        assert!(e.contains("no built-in scenario `nope`"), "{e}");
        assert!(e.contains("bumpy_ece"), "{e}");
    }
}
