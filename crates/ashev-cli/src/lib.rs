//! `ashev`: run, check and list simultaneous ride / powertrain scenarios. The program is this library's
//! [`main_from`]: the cargo binary (`src/main.rs`) calls it with the process's arguments, and the Python
//! wheel's `ashev` command (`ashev._cli:main`, through the extension module `ashev._ashev`) calls the
//! same function, so both are one program: the same subcommands, output and exit codes.

mod files;
mod interrupt;
mod stdout;

use ashev_core::batch;
use ashev_core::output::{self, write_result_described, Format};
use ashev_core::record::{NullSink, Summary};
use ashev_core::scenario::{self, shadow, Scenario, Variant};
use ashev_core::sim::Prepared;
use clap::{Parser, Subcommand};
use files::{load_all, EXIT_BAD_INPUT, EXIT_RUN_FAILED};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use stdout::say;

mod modes;
mod perf;
mod report_cmd;
mod road_cmd;
mod run_cmd;
mod schema;
mod sweep_table;
mod table;
mod validate;

#[derive(Parser)]
#[command(
    name = "ashev",
    version,
    about = "Simultaneous simulation of active suspension and (hybrid) powertrain"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every variant of every scenario file, print a comparison table and write the results.
    Run {
        /// Scenario files (YAML), or `builtin:NAME` for a shipped scenario (`ashev list`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output folder; each variant writes `OUT/<scenario>/<variant>/`, a sweep also
        /// `OUT/<scenario>/sweep.csv` (with `--formats none`, only that file).
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Write every n-th step, and the last, to the channel files (overrides the scenario's output_decimation).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        decimate: Option<u64>,
        /// Channel formats to write beside summary.json (comma-separated; `none` for summary only).
        #[arg(long, value_delimiter = ',', default_value = "csv,mcap")]
        formats: Vec<ChannelFormat>,
        /// Worker threads (default: all cores).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        threads: Option<u64>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Then write the report of the output folder (`OUT/report.html`, `OUT/<scenario>/figures/`);
        /// needs the CSV channels, except for a sweep (its figures need only `sweep.csv`).
        #[arg(long)]
        report: bool,
        /// The report's figure style: a YAML file of width_mm, panel_height_mm, font_family, font_pt,
        /// title_pt, line_pt, palette (default: a journal's single column, 85 mm, 7.5 pt).
        #[arg(long, value_name = "FILE", requires = "report")]
        figure_style: Option<PathBuf>,
        /// The step budget of every run (overrides `simulation.max_steps`; default 2e8).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        max_steps: Option<u64>,
        /// Form of the comparison table on standard output (csv and json: full precision; the
        /// "results written" line then goes to standard error).
        #[arg(long, value_enum, default_value = "text")]
        table: table::TableForm,
    },
    /// Write the report of an output folder: `figures/*.svg`, `.pdf` and `.png` (300 dpi) beside each
    /// scenario's variants and one HTML page (Table 3, the figures, the run settings).
    Report {
        /// The output folder of `ashev run` (`OUT/<scenario>/<variant>/summary.json, channels.csv`).
        results: PathBuf,
        /// The HTML page to write (default `RESULTS/report.html`).
        #[arg(long, short)]
        output: Option<PathBuf>,
        /// The figure style: a YAML file of width_mm, panel_height_mm, font_family, font_pt,
        /// title_pt, line_pt, palette (default: a journal's single column, 85 mm, 7.5 pt).
        #[arg(long, value_name = "FILE")]
        figure_style: Option<PathBuf>,
    },
    /// Vehicle performance (PNGV): full-load 0-60, 40-60, 0-85 mph, maximum speed and the grade held
    /// at 55 mph of every variant with a powertrain; a table and `OUT/<scenario>/<variant>.performance.json`.
    Perf {
        /// Scenario files (YAML).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Check scenario files without running them.
    Validate {
        /// Scenario files (YAML), or `builtin:NAME`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The step budget of every run (overrides `simulation.max_steps`; default 2e8).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        max_steps: Option<u64>,
    },
    /// List what is built in: drive cycles, vehicles, component maps, fuzzy rule bases, shipped scenarios
    /// (`builtin:NAME`) and the kinds of road.
    List,
    /// Write the JSON Schema of scenario files to standard output (for editors: yaml-language-server).
    Schema,
    /// The ISO 8608 class of a road: a road CSV, or each road of a scenario file. Per track the
    /// displacement PSD (Welch), the fitted G_d(n0) and waviness, and the class.
    Road {
        /// A road CSV (`distance_m`, `height_m` or `left_m`, `right_m`) or a scenario file (YAML).
        file: PathBuf,
        /// Sampling step of the profile, m.
        #[arg(long, default_value_t = 0.05)]
        spacing_m: f64,
        /// Length of a synthetic road sampled (from 25 m on), m; a measured one is sampled over its points.
        #[arg(long, default_value_t = 3000.0)]
        length_m: f64,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Print each variant's ride modes: natural and damped frequency, damping ratio, shape.
    Modes {
        /// Scenario files (YAML), or `builtin:NAME`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// A channel file format.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ChannelFormat {
    /// `channels.csv`, one column per channel, units in the header.
    Csv,
    /// `channels.mcap`, CDR topics per subsystem, zstd chunks (Foxglove, `mcap` tools).
    Mcap,
    /// No channel file.
    None,
}

/// Run the command line `args` (the program's name first, as `std::env::args_os` gives it) and return
/// its exit code (0, 1: a run failed, 2: bad input, 130/143/129: interrupted). A `--help`, `--version`
/// or a usage error prints and exits the process there, as clap does (0 or 2).
pub fn main_from<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::parse_from(args);
    match cli.command {
        Command::Run {
            files,
            out,
            decimate,
            formats,
            threads,
            quiet,
            report,
            figure_style,
            max_steps,
            table,
        } => {
            let style = match report_cmd::load_style(figure_style.as_deref()) {
                Ok(s) => s,
                Err(code) => return code,
            };
            interrupt::clean_up_on_signal(&out);
            let options = run_cmd::RunOptions {
                decimate,
                formats: &formats,
                threads,
                quiet,
                max_steps,
                table,
                report,
            };
            let code = run_cmd::run(&files, &out, &options);
            if report && code == ExitCode::SUCCESS {
                report_cmd::write_report(&out, None, quiet, &style)
            } else {
                code
            }
        }
        Command::Report {
            results,
            output,
            figure_style,
        } => match report_cmd::load_style(figure_style.as_deref()) {
            Ok(style) => report_cmd::write_report(&results, output.as_deref(), false, &style),
            Err(code) => code,
        },
        Command::Perf { files, out, quiet } => perf::perf(&files, &out, quiet),
        Command::Validate { files, max_steps } => validate::validate(&files, max_steps),
        Command::List => {
            list();
            ExitCode::SUCCESS
        }
        Command::Schema => {
            say!("{}", (schema::render()).trim_end_matches('\n'));
            ExitCode::SUCCESS
        }
        Command::Road {
            file,
            spacing_m,
            length_m,
            json,
        } => road_cmd::road(&file, spacing_m, length_m, json),
        Command::Modes { files } => match load_all(&files, None) {
            Ok(scenarios) => {
                for s in &scenarios {
                    match modes::render(s) {
                        Ok(text) => say!("{}", text.trim_end_matches('\n')),
                        Err(e) => {
                            eprintln!("error: {e}");
                            return ExitCode::from(EXIT_BAD_INPUT);
                        }
                    }
                }
                ExitCode::SUCCESS
            }
            Err(code) => code,
        },
    }
}

fn list() {
    use ashev_core::resources::{of_kind, ResourceKind as K};
    let sections = [
        (K::Cycle, "Drive cycles (cycle: {builtin: NAME}):"),
        (K::Vehicle, "Vehicles (vehicle: {base: NAME}):"),
        (
            K::Engine,
            "Component maps (powertrain: {conventional|parallel_hev: {engine: NAME, ...}}):",
        ),
        (
            K::RuleBase,
            "Fuzzy rule bases (strategy: {fuzzy: {rule_base: NAME}}):",
        ),
        (
            K::Scenario,
            "Shipped scenarios (builtin:NAME or scenarios/NAME.yaml):",
        ),
    ];
    let maps = [K::Engine, K::Catalyst, K::Motor, K::Battery, K::Gearbox];
    for (kind, title) in sections {
        say!("{title}");
        let kinds: &[K] = if kind == K::Engine { &maps } else { &[kind] };
        for r in kinds.iter().flat_map(|k| of_kind(*k)) {
            if kinds.len() > 1 {
                say!("  {:<9} {:<16} {}", r.kind.name(), r.name, r.description());
            } else {
                say!("  {:<16} {}", r.name, r.description());
            }
        }
    }
    say!("Roads (road: {{KIND: {{...}}}}): flat, bumps, sine, iso8608 (classes A-H), csv, samples");
}
