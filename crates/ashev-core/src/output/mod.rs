//! Writers: `summary.json`, the channel files (CSV in `csv`, MCAP in `mcap`) and what made the result
//! (`scenario.yaml`, `provenance.json`: `provenance`), into an output folder that appears only when
//! complete.
//!
//! A variant's files are written into a hidden staging folder beside the target (`.NAME.partial-PID`) and
//! moved into place by renames once everything is written, so a reader never sees a half-written result
//! and an existing result is replaced whole or not at all. A staging folder left by an interrupted run is
//! plainly marked as partial.

mod csv;
mod mcap;
mod provenance;
mod sweep;

pub use csv::CsvSink;
pub use mcap::McapSink;
pub use provenance::{provenance_json, scenario_yaml, GIT_COMMIT, PROVENANCE_FILE, SCENARIO_FILE};
pub use sweep::{metric_values, sweep_header, write_sweep_csv};

use crate::error::{Error, Result};
use crate::record::{MemorySink, Sink, Summary};
use std::fs;
use std::path::{Path, PathBuf};

/// An [`Error::Io`] at `path`.
/// A folder being written; it becomes `final_path` on [`StagedDir::commit`] and vanishes if dropped.
pub struct StagedDir {
    final_path: PathBuf,
    tmp_path: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Start writing the folder `final_path` (its parent is created if needed).
    pub fn new(final_path: impl Into<PathBuf>) -> Result<Self> {
        let final_path = final_path.into();
        let parent = final_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        fs::create_dir_all(&parent).map_err(Error::io(&parent))?;
        let name = final_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if let Ok(meta) = fs::symlink_metadata(&final_path) {
            if !meta.is_dir() {
                return Err(Error::Io {
                    path: final_path,
                    source: std::io::Error::new(
                        std::io::ErrorKind::AlreadyExists,
                        "is in the way: a file, not a result folder, is where the result goes; move it away",
                    ),
                });
            }
        }
        recover_stale(&parent, &name, &final_path)?;
        let tmp_path = parent.join(format!(".{name}.partial-{}", process_tag()));
        if tmp_path.exists() {
            fs::remove_dir_all(&tmp_path).map_err(Error::io(&tmp_path))?;
        }
        fs::create_dir(&tmp_path).map_err(Error::io(&tmp_path))?;
        Ok(Self {
            final_path,
            tmp_path,
            committed: false,
        })
    }

    /// Where to write the files now.
    pub fn path(&self) -> &Path {
        &self.tmp_path
    }

    /// Move the finished folder into place, replacing a previous result whole. On Linux the two are
    /// swapped in one step (`renameat2(RENAME_EXCHANGE)`), so a crash at any moment leaves either the
    /// old result or the new one at the path, and the old one then goes with the staging folder; where
    /// the file system cannot swap, the old result is moved aside first and put back by the next run if
    /// the process dies before the new one is in (see `recover_stale`).
    pub fn commit(mut self) -> Result<PathBuf> {
        if self.final_path.is_dir() && exchange(&self.tmp_path, &self.final_path) {
            self.committed = true;
            // The staging path now holds the previous result. The new one is in: a failure to remove
            // the old one does not fail the run (the next run into this folder clears it).
            let _ = fs::remove_dir_all(&self.tmp_path);
            return Ok(self.final_path.clone());
        }
        let old = self.tmp_path.with_file_name(format!(
            ".{}.old-{}",
            self.final_path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            process_tag()
        ));
        let had_old = self.final_path.exists();
        if had_old {
            fs::rename(&self.final_path, &old).map_err(Error::io(&self.final_path))?;
        }
        if let Err(e) = fs::rename(&self.tmp_path, &self.final_path) {
            if had_old {
                // Put the previous result back: nothing the user had is lost.
                let _ = fs::rename(&old, &self.final_path);
            }
            return Err(Error::Io {
                path: self.final_path.clone(),
                source: e,
            });
        }
        self.committed = true;
        if had_old {
            fs::remove_dir_all(&old).map_err(Error::io(&old))?;
        }
        Ok(self.final_path.clone())
    }
}

/// Swap the folders `a` and `b` atomically; `false` where that cannot be done (not Linux, or a file
/// system without `RENAME_EXCHANGE`), nothing then having moved.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> bool {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let (Ok(ca), Ok(cb)) = (
        CString::new(a.as_os_str().as_bytes()),
        CString::new(b.as_os_str().as_bytes()),
    ) else {
        return false;
    };
    // SAFETY: both pointers are NUL-terminated strings that live across the call; renameat2 only
    // reads them.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    rc == 0
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> bool {
    false
}

/// This process's tag in the names of its staging files: `PID-START`, START being the process's start
/// time in clock ticks after boot (`/proc/self/stat`, field 22), so a staging folder left by a dead
/// process is recognised even when its PID has been given to another one; `PID` alone where the start
/// time is not known.
pub fn process_tag() -> &'static str {
    static TAG: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TAG.get_or_init(|| {
        let pid = std::process::id();
        match start_ticks(pid) {
            Some(t) => format!("{pid}-{t}"),
            None => pid.to_string(),
        }
    })
}

/// The state and start time (clock ticks after boot) of process `pid` from `/proc/PID/stat`: the state
/// follows the command name in parentheses (`PID (comm) S ...`), the start time is field 22.
fn proc_stat(pid: u32) -> Option<(char, Option<u64>)> {
    let stat = fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let (_, rest) = stat.rsplit_once(')')?;
    let mut fields = rest.split_whitespace();
    let state = fields.next()?.chars().next()?;
    // `rest` starts at field 3 (the state): field 22 is 19 further on.
    let start = fields.nth(18).and_then(|f| f.parse().ok());
    Some((state, start))
}

fn start_ticks(pid: u32) -> Option<u64> {
    if !cfg!(target_os = "linux") {
        return None;
    }
    proc_stat(pid)?.1
}

/// Whether the process that tagged a staging file `pid` (and, when the tag has it, `start` ticks) is
/// gone (Linux: no `/proc/PID`, a zombie waiting to be reaped, or a process of that PID started at
/// another time; elsewhere nothing is known to be gone).
fn process_gone(pid: u32, start: Option<u64>) -> bool {
    if !cfg!(target_os = "linux") || !Path::new("/proc/self").exists() {
        return false;
    }
    match proc_stat(pid) {
        Some((state, now)) => {
            state == 'Z' || state == 'X' || matches!((start, now), (Some(a), Some(b)) if a != b)
        }
        None => true,
    }
}

/// Clear what a run that died (killed, or the machine stopped) left beside `final_path` (named `name`
/// in `parent`): its staging folder `.NAME.partial-TAG` is removed; its `.NAME.old-TAG` (the previous
/// result, moved aside just before the new one was to come in) is put back if no result came in, else
/// removed. TAG is [`process_tag`]'s `PID-START` (or an older run's `PID`). Folders of processes still
/// alive are left to them.
fn recover_stale(parent: &Path, name: &str, final_path: &Path) -> Result<()> {
    let Ok(entries) = fs::read_dir(parent) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(rest) = file_name
            .to_str()
            .and_then(|f| f.strip_prefix(&format!(".{name}.")))
        else {
            continue;
        };
        let (is_old, tag) = match (rest.strip_prefix("partial-"), rest.strip_prefix("old-")) {
            (Some(tag), _) => (false, tag),
            (_, Some(tag)) => (true, tag),
            _ => continue,
        };
        if tag == process_tag() {
            continue;
        }
        let (pid, start) = match tag.split_once('-') {
            Some((p, s)) => (p, s.parse::<u64>().ok()),
            None => (tag, None),
        };
        let Ok(pid) = pid.parse::<u32>() else {
            continue;
        };
        if !process_gone(pid, start) {
            continue;
        }
        let stale = entry.path();
        if is_old && !final_path.exists() {
            fs::rename(&stale, final_path).map_err(Error::io(&stale))?;
        } else {
            fs::remove_dir_all(&stale).map_err(Error::io(&stale))?;
        }
    }
    Ok(())
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.tmp_path);
        }
    }
}

/// Write `text` to `path` through a temporary file beside it (`.NAME.partial-PID`), renamed into place:
/// the file appears only complete, replacing a previous one whole (its folder is created if needed).
pub fn write_file_atomic(path: &Path, text: &str) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial-{}", process_tag()));
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(parent).map_err(Error::io(parent))?;
    }
    fs::write(&tmp, text).map_err(Error::io(&tmp))?;
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        Error::Io {
            path: path.to_path_buf(),
            source: e,
        }
    })
}

/// The summary as the JSON text of `summary.json` (stable key order, shortest round-trip numbers).
pub fn summary_json(s: &Summary) -> String {
    let mut t = serde_json::to_string_pretty(s).unwrap_or_default();
    t.push('\n');
    t
}

/// Write `summary.json` into `dir`.
pub fn write_summary(dir: &Path, s: &Summary) -> Result<()> {
    let p = dir.join("summary.json");
    fs::write(&p, summary_json(s)).map_err(Error::io(&p))
}

/// Output formats of a variant's folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `summary.json`.
    Summary,
    /// `channels.csv`.
    Csv,
    /// `channels.mcap`.
    Mcap,
}

/// Several sinks fed the same rows (e.g. CSV and MCAP at once).
pub struct TeeSink<'a>(pub Vec<&'a mut dyn Sink>);

impl Sink for TeeSink<'_> {
    fn groups(&mut self, groups: &[(&str, std::ops::Range<usize>)]) -> Result<()> {
        self.0.iter_mut().try_for_each(|s| s.groups(groups))
    }
    fn begin(&mut self, channels: &[&str]) -> Result<()> {
        self.0.iter_mut().try_for_each(|s| s.begin(channels))
    }
    fn row(&mut self, values: &[f64]) -> Result<()> {
        self.0.iter_mut().try_for_each(|s| s.row(values))
    }
}

/// Feed rows kept in memory to another sink, as the run fed them.
pub fn replay(ch: &MemorySink, sink: &mut dyn Sink) -> Result<()> {
    let groups: Vec<(&str, std::ops::Range<usize>)> = ch
        .groups
        .iter()
        .map(|(t, r)| (t.as_str(), r.clone()))
        .collect();
    sink.groups(&groups)?;
    let names: Vec<&str> = ch.names.iter().map(String::as_str).collect();
    sink.begin(&names)?;
    let n = ch.columns.first().map_or(0, Vec::len);
    let mut row = vec![0.0; names.len()];
    for i in 0..n {
        for (r, c) in row.iter_mut().zip(&ch.columns) {
            *r = c[i];
        }
        sink.row(&row)?;
    }
    Ok(())
}

/// Write one result folder atomically (it appears only complete, replacing a previous one only then):
/// the channel files among `formats` are opened as one sink for `fill` (a run streaming into them, or a
/// replay), then `summary.json` of the summary `fill` returns if [`Format::Summary`] is among `formats`.
/// Returns the summary and the folder.
pub fn write_result_with(
    dir: &Path,
    formats: &[Format],
    fill: impl FnOnce(&mut dyn Sink) -> Result<Summary>,
) -> Result<(Summary, PathBuf)> {
    write_staged(dir, formats, None, fill, summary_json)
}

/// [`write_result_with`], the folder also holding `scenario.yaml` (`text`, the variant as it ran:
/// [`scenario_yaml`]) and the channels.mcap a `scenario` metadata record (the scenario's `name` and
/// `text`).
pub fn write_result_described(
    dir: &Path,
    formats: &[Format],
    scenario: (&str, &str),
    fill: impl FnOnce(&mut dyn Sink) -> Result<Summary>,
) -> Result<(Summary, PathBuf)> {
    write_staged(dir, formats, Some(scenario), fill, summary_json)
}

/// [`write_result_with`] for any result `T` of `fill` whose `summary.json` text is `json(&T)`.
fn write_staged<T>(
    dir: &Path,
    formats: &[Format],
    scenario: Option<(&str, &str)>,
    fill: impl FnOnce(&mut dyn Sink) -> Result<T>,
    json: impl FnOnce(&T) -> String,
) -> Result<(T, PathBuf)> {
    let staged = StagedDir::new(dir)?;
    let mut csv = match formats.contains(&Format::Csv) {
        true => Some(CsvSink::create(staged.path().join("channels.csv"))?),
        false => None,
    };
    let mut mcap = match formats.contains(&Format::Mcap) {
        true => Some(McapSink::create(staged.path().join("channels.mcap"))?),
        false => None,
    };
    if let (Some(m), Some((name, text))) = (mcap.as_mut(), scenario) {
        m.set_scenario(name, text);
    }
    let mut sinks: Vec<&mut dyn Sink> = Vec::new();
    if let Some(c) = csv.as_mut() {
        sinks.push(c);
    }
    if let Some(m) = mcap.as_mut() {
        sinks.push(m);
    }
    let result = fill(&mut TeeSink(sinks))?;
    if let Some(c) = csv {
        c.finish()?;
    }
    if let Some(m) = mcap {
        m.finish()?;
    }
    if formats.contains(&Format::Summary) {
        let p = staged.path().join("summary.json");
        fs::write(&p, json(&result)).map_err(Error::io(&p))?;
    }
    if let Some((_, text)) = scenario {
        let p = staged.path().join(SCENARIO_FILE);
        fs::write(&p, text).map_err(Error::io(&p))?;
    }
    let p = staged.path().join(PROVENANCE_FILE);
    fs::write(&p, provenance_json()).map_err(Error::io(&p))?;
    Ok((result, staged.commit()?))
}

/// The `formats` that can be written: without channels in memory there are no channel files.
fn writable(formats: &[Format], channels: Option<&MemorySink>) -> Vec<Format> {
    match channels {
        Some(_) => formats.to_vec(),
        None => formats
            .iter()
            .copied()
            .filter(|f| *f == Format::Summary)
            .collect(),
    }
}

/// As [`write_result`], for a summary kept as its `summary.json` text (a result that came back from
/// another process, where only the text travelled); `scenario` as in [`write_result_described`].
pub fn write_result_text(
    dir: &Path,
    summary_json: &str,
    channels: Option<&MemorySink>,
    formats: &[Format],
    scenario: Option<(&str, &str)>,
) -> Result<PathBuf> {
    let formats = writable(formats, channels);
    let fill = |sink: &mut dyn Sink| {
        if let Some(ch) = channels {
            replay(ch, sink)?;
        }
        Ok(())
    };
    let (_, path) = write_staged(dir, &formats, scenario, fill, |_| summary_json.to_string())?;
    Ok(path)
}

/// Write a finished result (summary and, if given, channels kept in memory) into `dir` atomically, in
/// the formats asked for; returns the folder.
pub fn write_result(
    dir: &Path,
    summary: &Summary,
    channels: Option<&MemorySink>,
    formats: &[Format],
) -> Result<PathBuf> {
    let formats = writable(formats, channels);
    let (_, path) = write_result_with(dir, &formats, |sink| {
        if let Some(ch) = channels {
            replay(ch, sink)?;
        }
        Ok(summary.clone())
    })?;
    Ok(path)
}

#[cfg(test)]
mod tests;
