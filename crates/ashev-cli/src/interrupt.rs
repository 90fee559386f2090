//! Interrupts during `ashev run`: on SIGINT, SIGTERM or SIGHUP the staging folders this process was
//! writing (`OUT/<scenario>/.<variant>.partial-PID`, see `ashev_core::output::StagedDir`) are removed
//! and the process exits with 128 + the signal's number (130, 143, 129), as a shell reports a signal.
//! Finished results are left as they are. (A SIGKILL cannot be caught: the next run into the same
//! folder removes what a dead process left.)

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;
use std::path::{Path, PathBuf};

/// Watch for the signals on a thread of its own for the rest of the run into `out`.
pub fn clean_up_on_signal(out: &Path) {
    let Ok(mut signals) = Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        // Without the handler the signal's default applies; the next run clears the leftovers.
        return;
    };
    let out = out.to_path_buf();
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            remove_staging(&out);
            std::process::exit(128 + signal);
        }
    });
}

/// Remove every `.NAME.partial-PID` of this process one and two levels below `out` (a variant's
/// folder, and a sweep's or report's files beside it).
fn remove_staging(out: &Path) {
    let mine = format!(".partial-{}", std::process::id());
    let mut dirs: Vec<PathBuf> = vec![out.to_path_buf()];
    if let Ok(entries) = std::fs::read_dir(out) {
        dirs.extend(entries.flatten().map(|e| e.path()).filter(|p| p.is_dir()));
    }
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().ends_with(&mine) {
                let p = e.path();
                let _ = if p.is_dir() {
                    std::fs::remove_dir_all(&p)
                } else {
                    std::fs::remove_file(&p)
                };
            }
        }
    }
}
