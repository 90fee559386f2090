//! What the commands share below `main`: their exit codes and loading the scenario files they are given
//! (`builtin:NAME` too), every error printed.

use ashev_core::scenario::{self, Scenario};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit code for input that cannot be run.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code when some variants failed while running.
pub const EXIT_RUN_FAILED: u8 = 1;

/// Load every file with the step budget `max_steps` (None: each file's), printing each error (a
/// variant refused at load included); the scenarios, or exit code 2 if anything was refused.
pub fn load_all(files: &[PathBuf], max_steps: Option<u64>) -> Result<Vec<Scenario>, ExitCode> {
    let mut out = Vec::new();
    let mut ok = true;
    for f in files {
        match scenario::load_any_lenient_with(f, max_steps) {
            Ok((s, failed)) => {
                for (name, e) in &failed {
                    eprintln!("error: variant `{name}` of {}: {e}", f.display());
                }
                ok &= failed.is_empty();
                out.push(s);
            }
            Err(e) => {
                eprintln!("error: {e}");
                ok = false;
            }
        }
    }
    if ok {
        Ok(out)
    } else {
        Err(ExitCode::from(EXIT_BAD_INPUT))
    }
}
