//! `ashev validate FILE...`: each file loaded, checked and every variant built (maps, rule bases, road
//! and cycle files) without running; one line per file, `ok` or its errors, and under a good file the
//! settings that take no effect (`ashev_core::scenario::shadow`).
use crate::stdout::say;
use ashev_core::scenario::{self, shadow, Scenario};
use ashev_core::sim::Prepared;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Check one file with the step budget `max_steps` (None: the file's): the scenario, or every error
/// (printed by the caller): variants refused at load and variants that cannot be built.
fn check(f: &Path, max_steps: Option<u64>) -> Result<Scenario, Vec<String>> {
    let (s, failed) =
        scenario::load_any_lenient_with(f, max_steps).map_err(|e| vec![e.to_string()])?;
    let mut errors: Vec<String> = failed
        .iter()
        .map(|(name, e)| format!("variant `{name}` of {}: {e}", f.display()))
        .collect();
    errors.extend(s.variants.iter().filter_map(|v| {
        Prepared::new(&s.name, v, &s.base_dir)
            .err()
            .map(|e| format!("variant `{}` of {}: {e}", v.name, s.path.display()))
    }));
    if errors.is_empty() {
        Ok(s)
    } else {
        Err(errors)
    }
}

/// Validate every file; exit code 2 if any is bad (the good ones are still reported `ok`).
pub fn validate(files: &[PathBuf], max_steps: Option<u64>) -> ExitCode {
    let mut ok = true;
    for f in files {
        match check(f, max_steps) {
            Ok(s) => {
                // The first names only: a sweep of thousands of points is one line, not a page.
                const SHOWN: usize = 12;
                let n = s.variants.len();
                let mut names: Vec<_> = s
                    .variants
                    .iter()
                    .take(SHOWN)
                    .map(|v| v.name.clone())
                    .collect();
                if n > SHOWN {
                    names.push(format!("... and {} more", n - SHOWN));
                }
                say!(
                    "{}: ok ({n} variant(s): {})",
                    s.path.display(),
                    names.join(", ")
                );
                match shadow::shadowed_in_file(&s) {
                    Ok(found) => {
                        for sh in found {
                            say!("  warning: `{}` takes no effect: {}", sh.path, sh.reason);
                        }
                    }
                    Err(e) => eprintln!("warning: {e}"),
                }
            }
            Err(errors) => {
                ok = false;
                for e in errors {
                    eprintln!("error: {e}");
                }
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(crate::files::EXIT_BAD_INPUT)
    }
}
