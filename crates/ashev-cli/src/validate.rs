//! `ashev validate FILE...`: each file loaded, checked and every variant built (maps, rule bases, road
//! and cycle files) without running; one line per file, `ok` or its errors, and under a good file the
//! settings that take no effect (`ashev_core::scenario::shadow`).
use ashev_core::scenario::{self, shadow, Scenario};
use ashev_core::sim::Prepared;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Check one file: the scenario, or every error (printed by the caller).
fn check(f: &Path) -> Result<Scenario, Vec<String>> {
    let s = scenario::load_any(f).map_err(|e| vec![e.to_string()])?;
    let errors: Vec<String> = s
        .variants
        .iter()
        .filter_map(|v| {
            Prepared::new(&s.name, v, &s.base_dir)
                .err()
                .map(|e| format!("variant `{}` of {}: {e}", v.name, s.path.display()))
        })
        .collect();
    if errors.is_empty() {
        Ok(s)
    } else {
        Err(errors)
    }
}

/// Validate every file; exit code 2 if any is bad (the good ones are still reported `ok`).
pub fn validate(files: &[PathBuf]) -> ExitCode {
    let mut ok = true;
    for f in files {
        match check(f) {
            Ok(s) => {
                let names: Vec<_> = s.variants.iter().map(|v| v.name.as_str()).collect();
                println!(
                    "{}: ok ({} variant(s): {})",
                    s.path.display(),
                    names.len(),
                    names.join(", ")
                );
                match shadow::shadowed_in_file(&s) {
                    Ok(found) => {
                        for sh in found {
                            println!("  warning: `{}` takes no effect: {}", sh.path, sh.reason);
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
        ExitCode::from(crate::EXIT_BAD_INPUT)
    }
}
