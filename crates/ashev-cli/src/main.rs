//! The `ashev` binary: the program of the `ashev_cli` library with this process's arguments.

fn main() -> std::process::ExitCode {
    ashev_cli::main_from(std::env::args_os())
}
