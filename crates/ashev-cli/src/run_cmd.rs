//! `ashev run`: the jobs of the scenarios named, run on the pool, their results written and the table
//! printed, with progress.

use super::*;

struct Job {
    scenario: String,
    /// Index of the scenario in the list of loaded files.
    file: usize,
    /// Whether the variant writes its folder (a sweep's runs with `--formats none` do not).
    writes_folder: bool,
    variant: String,
    /// The variant as a scenario file of its own (`scenario.yaml`, the MCAP's `scenario` record).
    spec_yaml: String,
    prepared: Prepared,
    dir: PathBuf,
    /// Steps finished so far (read by the progress display).
    progress: AtomicU64,
}

/// How `ashev run` runs and reports (its command-line options).
pub(crate) struct RunOptions<'a> {
    pub(crate) decimate: Option<u64>,
    pub(crate) formats: &'a [ChannelFormat],
    pub(crate) threads: Option<u64>,
    pub(crate) quiet: bool,
    pub(crate) max_steps: Option<u64>,
    pub(crate) table: table::TableForm,
    /// A report follows: every scenario that is not a sweep needs its CSV channels.
    pub(crate) report: bool,
}

pub(crate) fn run(files: &[PathBuf], out: &std::path::Path, options: &RunOptions<'_>) -> ExitCode {
    let &RunOptions {
        decimate,
        formats,
        threads,
        quiet,
        max_steps,
        table,
        report,
    } = options;
    // A file that cannot be read or whose base is wrong stops everything before anything is written; a
    // variant whose own overrides are wrong is reported and the others still run.
    let mut scenarios = Vec::new();
    let mut bad_variants = 0;
    let mut bad_file = false;
    for f in files {
        match scenario::load_any_lenient_with(f, max_steps) {
            Ok((s, failed)) => {
                for (name, e) in failed {
                    eprintln!("error: variant `{name}` of {}: {e}", f.display());
                    bad_variants += 1;
                }
                // What `validate` lists, said once per setting here too: a value written that no run
                // reads is a mistake the user should hear of before reading the results.
                if let Ok(found) = shadow::shadowed_in_file(&s) {
                    for sh in found {
                        eprintln!(
                            "warning: {}: `{}` takes no effect: {}",
                            s.path.display(),
                            sh.path,
                            sh.reason
                        );
                    }
                }
                scenarios.push(s);
            }
            Err(e) => {
                eprintln!("error: {e}");
                bad_file = true;
            }
        }
    }
    if bad_file {
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    if report && !formats.contains(&ChannelFormat::Csv) {
        if let Some(s) = scenarios.iter().find(|s| s.sweep.is_none()) {
            eprintln!(
                "error: --report needs the CSV channels of `{}` (not a sweep): add csv to --formats",
                s.name
            );
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    }
    let n_threads = threads
        .map(|t| t as usize)
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .max(1);
    // Build every variant (in parallel: an ISO 8608 road or a map build is not free) before writing
    // anything. A variant that cannot be built is reported and the others still run, as one refused at
    // load; a scenario none of whose variants can be built, or a sweep with a point that cannot, stops
    // the run with nothing written.
    let todo: Vec<(usize, &Scenario, &Variant)> = scenarios
        .iter()
        .enumerate()
        .flat_map(|(i, s)| s.variants.iter().map(move |v| (i, s, v)))
        .collect();
    let built: Vec<Result<Prepared, String>> = batch::map(&todo, n_threads, |(_, s, v)| {
        Prepared::new(&s.name, v, &s.base_dir)
    })
    .into_iter()
    .map(|slot| match slot {
        Ok(Ok(p)) => Ok(p),
        Ok(Err(e)) => Err(e.to_string()),
        Err(_) => Err("building the variant did not finish".to_string()),
    })
    .collect();
    let mut stop = false;
    for (i, s) in scenarios.iter().enumerate() {
        let mine: Vec<(&Variant, &Result<Prepared, String>)> = todo
            .iter()
            .zip(&built)
            .filter(|((file, _, _), _)| *file == i)
            .map(|((_, _, v), p)| (*v, p))
            .collect();
        let failed: Vec<(&Variant, &String)> = mine
            .iter()
            .filter_map(|(v, p)| p.as_ref().err().map(|e| (*v, e)))
            .collect();
        match failed.first() {
            None => {}
            Some((_, e)) if s.sweep.is_some() || failed.len() == mine.len() => {
                eprintln!("error: {e}");
                stop = true;
            }
            Some(_) => {
                for (v, e) in failed {
                    eprintln!("error: variant `{}` of {}: {e}", v.name, s.path.display());
                    bad_variants += 1;
                }
            }
        }
    }
    if stop {
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let no_channels = formats.iter().all(|f| *f == ChannelFormat::None);
    let mut jobs = Vec::new();
    for ((file, s, v), p) in todo.iter().zip(built) {
        let Ok(mut p) = p else { continue };
        if let Some(n) = decimate {
            p.set_decimation(n);
        }
        jobs.push(Job {
            scenario: s.name.clone(),
            file: *file,
            writes_folder: !(s.sweep.is_some() && no_channels),
            variant: v.name.clone(),
            spec_yaml: output::scenario_yaml(&s.name, v, &s.base_dir),
            prepared: p,
            dir: out.join(&s.name).join(&v.name),
            progress: AtomicU64::new(0),
        });
    }
    // Two jobs writing one folder would overwrite each other: refuse before anything runs.
    let mut first_by_dir: std::collections::HashMap<&std::path::Path, &Job> =
        std::collections::HashMap::new();
    for a in &jobs {
        if let Some(b) = first_by_dir.insert(a.dir.as_path(), a) {
            eprintln!(
                "error: scenario `{}` variant `{}` is given twice (two files with the same `name:`, or one file \
                 twice); both would write {}",
                b.scenario,
                b.variant,
                a.dir.display()
            );
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    }
    let show_progress = !quiet && std::io::stderr().is_terminal();
    let all_done = std::sync::atomic::AtomicBool::new(false);
    let results = std::thread::scope(|scope| {
        if show_progress {
            scope.spawn(|| draw_progress(&jobs, &all_done));
        }
        let r = batch::map(&jobs, n_threads, |job| {
            run_job(job, formats).map_err(|e| e.to_string())
        });
        all_done.store(true, Ordering::Relaxed);
        r
    });
    let mut failed = bad_variants;
    let outcomes: Vec<Result<Summary, String>> = results
        .into_iter()
        .map(|slot| match slot {
            Ok(r) => r,
            Err(_) => Err("the run did not finish".to_string()),
        })
        .collect();
    let mut done = Vec::new();
    for (job, o) in jobs.iter().zip(&outcomes) {
        match o {
            Ok(s) => done.push((job, s.clone())),
            Err(e) => {
                failed += 1;
                eprintln!("error: {} / {}: {e}", job.scenario, job.variant);
            }
        }
    }
    let mut sweep_blocks: Vec<String> = Vec::new();
    for (i, s) in scenarios.iter().enumerate() {
        let Some(sweep) = &s.sweep else { continue };
        let rows: Vec<Result<&Summary, String>> = jobs
            .iter()
            .zip(&outcomes)
            .filter(|(j, _)| j.file == i)
            .map(|(_, o)| o.as_ref().map_err(String::clone))
            .collect();
        match output::write_sweep_csv(&out.join(&s.name), sweep, &rows) {
            Ok(p) if !quiet => {
                say!(
                    "sweep of {} points x {} variant(s) written to {}",
                    sweep.points.len(),
                    sweep.runs.len() / sweep.points.len().max(1),
                    p.display()
                );
                // A sweep's runs in the text and Markdown tables would be one column each: their
                // summary per metric instead (the csv and json forms, data, keep every run).
                if matches!(table, table::TableForm::Text | table::TableForm::Markdown) {
                    sweep_blocks.push(sweep_table::render(&s.name, sweep, &rows, &p, table));
                }
            }
            Ok(_) => {}
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    let ran: Vec<(&str, &str)> = done
        .iter()
        .map(|(j, _)| (j.scenario.as_str(), j.variant.as_str()))
        .collect();
    failed += report_cmd::write_comparisons(&scenarios, &ran, out);
    if !quiet && !done.is_empty() {
        let summarised = |j: &Job| {
            scenarios[j.file].sweep.is_some()
                && matches!(table, table::TableForm::Text | table::TableForm::Markdown)
        };
        let rows: Vec<(&str, &str, Summary)> = done
            .iter()
            .filter(|(j, _)| !summarised(j))
            .map(|(j, s)| (j.scenario.as_str(), j.variant.as_str(), s.clone()))
            .collect();
        let compares: Vec<(&str, &scenario::Compare)> = scenarios
            .iter()
            .filter(|s| s.sweep.is_none())
            .map(|s| (s.name.as_str(), &s.compare))
            .collect();
        let mut printed = table::render(&rows, table, &compares);
        for block in &sweep_blocks {
            if !printed.is_empty() {
                printed.push('\n');
            }
            printed.push_str(block);
        }
        say!("{}", printed.trim_end_matches('\n'));
        // Only the text table is followed by this line on standard output: the other forms are data
        // (a Markdown table pasted into a document, csv and json read by programs).
        if matches!(table, table::TableForm::Text) {
            say!("results written to {}", out.display());
        } else {
            eprintln!("results written to {}", out.display());
        }
    }
    if failed > 0 {
        eprintln!(
            "{failed} of {} variant(s) failed",
            jobs.len() + bad_variants
        );
        ExitCode::from(EXIT_RUN_FAILED)
    } else {
        ExitCode::SUCCESS
    }
}

fn run_job(job: &Job, formats: &[ChannelFormat]) -> ashev_core::Result<Summary> {
    let mut files = vec![Format::Summary];
    files.extend(formats.iter().filter_map(|f| match f {
        ChannelFormat::Csv => Some(Format::Csv),
        ChannelFormat::Mcap => Some(Format::Mcap),
        ChannelFormat::None => None,
    }));
    if !job.writes_folder {
        return job
            .prepared
            .run_observed(&mut NullSink, Some(&job.progress));
    }
    let scenario = (job.scenario.as_str(), job.spec_yaml.as_str());
    let (summary, _) = write_result_described(&job.dir, &files, scenario, |sink| {
        job.prepared.run_observed(sink, Some(&job.progress))
    })?;
    Ok(summary)
}

/// One progress bar per variant on the terminal, until every worker has finished.
fn draw_progress(jobs: &[Job], all_done: &std::sync::atomic::AtomicBool) {
    let multi = MultiProgress::new();
    let style =
        ProgressStyle::with_template("{prefix:<32} {bar:30} {percent:>3}% {elapsed_precise} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    let bars: Vec<ProgressBar> = jobs
        .iter()
        .map(|j| {
            let b = multi.add(ProgressBar::new(j.prepared.progress_steps().max(1)));
            b.set_style(style.clone());
            b.set_prefix(format!("{} / {}", j.scenario, j.variant));
            b
        })
        .collect();
    while !all_done.load(Ordering::Relaxed) {
        for (b, j) in bars.iter().zip(jobs) {
            let done = j.progress.load(Ordering::Relaxed);
            b.set_position(done);
            // A balanced HEV run counts the steps of all its runs: say which run it is in.
            let (steps, total) = (j.prepared.steps().max(1), j.prepared.progress_steps());
            if total > steps {
                b.set_message(format!(
                    "balance run {} of at most {}",
                    (done / steps + 1).min(total / steps),
                    total / steps
                ));
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    for b in &bars {
        b.finish_and_clear();
    }
}
