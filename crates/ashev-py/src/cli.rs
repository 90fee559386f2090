//! The wheel's `ashev` command: `ashev._cli:main` (the console script `pip install` makes) hands its
//! arguments to [`_cli_main`], which runs the command-line program itself, `ashev_cli::main_from`, the
//! function the cargo binary runs, and ends the process with its exit code. One program, two ways in:
//! the subcommands, their output and their exit codes are the binary's by construction.

use pyo3::prelude::*;
use std::ffi::OsString;

/// Run the `ashev` command line `args` (the program's name first) in this process and exit it with the
/// command's code; it never returns. Not public API: the `ashev` console script calls it.
#[pyfunction]
pub fn _cli_main(py: Python<'_>, args: Vec<OsString>) -> PyResult<()> {
    // Without the GIL: the program runs Rust threads only, and a Python thread may still run meanwhile.
    let code = py.detach(|| ashev_cli::main_from(args));
    // `ExitCode` shows its number only to the process's exit: find it among the 256 a process can have.
    let number = (0..=255u8)
        .find(|n| std::process::ExitCode::from(*n) == code)
        .unwrap_or(1);
    std::process::exit(i32::from(number))
}
