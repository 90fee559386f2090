//! Interrupts during `ashev run`: on SIGINT, SIGTERM or SIGHUP the staging folders this process was
//! writing (`OUT/<scenario>/.<variant>.partial-PID`, see `ashev_core::output::StagedDir`) are removed
//! and the process exits with 128 + the signal's number (130, 143, 129), as a shell reports a signal.
//! Finished results are left as they are. (A SIGKILL cannot be caught: the next run into the same
//! folder removes what a dead process left.)
//!
//! A signal that was ignored when the process started (`nohup ashev run ...` ignores SIGHUP; a shell
//! script's `ashev run ... &` ignores SIGINT) stays ignored: the caller chose that. SIGXFSZ (a file
//! grew past `ulimit -f`) is ignored, so the write that hit the limit fails with an error like any
//! failed write: the run reports it, exits 1, and its staging folder goes while earlier results stay.

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;
use std::path::{Path, PathBuf};

/// Watch for the signals on a thread of its own for the rest of the run into `out`.
pub fn clean_up_on_signal(out: &Path) {
    ignore_file_size_signal();
    let watched: Vec<i32> = [SIGINT, SIGTERM, SIGHUP]
        .into_iter()
        .filter(|s| !ignored_on_entry(*s))
        .collect();
    let Ok(mut signals) = Signals::new(watched) else {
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

/// Whether `signal` was set to be ignored when this process started.
#[cfg(unix)]
fn ignored_on_entry(signal: i32) -> bool {
    // SAFETY: a zeroed sigaction is a valid value to be written over; with a null new action,
    // sigaction(2) only reads the current disposition into `old`.
    let mut old: libc::sigaction = unsafe { std::mem::zeroed() };
    let read = unsafe { libc::sigaction(signal, std::ptr::null(), &mut old) };
    read == 0 && old.sa_sigaction == libc::SIG_IGN
}

#[cfg(not(unix))]
fn ignored_on_entry(_signal: i32) -> bool {
    false
}

/// A write past the file-size limit then fails with EFBIG instead of ending the process.
#[cfg(unix)]
fn ignore_file_size_signal() {
    // SAFETY: setting a standard signal's disposition to SIG_IGN installs no handler code.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

#[cfg(not(unix))]
fn ignore_file_size_signal() {}

/// Remove every `.NAME.partial-TAG` of this process ([`ashev_core::output::process_tag`]) one and two levels below `out` (a variant's
/// folder, and a sweep's or report's files beside it).
fn remove_staging(out: &Path) {
    let mine = format!(".partial-{}", ashev_core::output::process_tag());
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
