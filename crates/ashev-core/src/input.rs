//! The one bounded file reader: every file the core reads for a user (scenario, vehicle, road and cycle
//! CSV, component map, rule base) comes through [`read_text`], which takes regular files only (a FIFO,
//! a device or a directory is refused at once, before it is opened, so a read never blocks or runs
//! without end) and at most a size cap per kind of file, named in the message. YAML files then pass
//! [`crate::yaml_gate`] before serde_yaml reads them.

use crate::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// What kind of file is read: it sets the size cap and names the file in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A scenario file, or a vehicle file it names (YAML).
    Scenario,
    /// A component map or fuzzy rule base (YAML).
    Map,
    /// A road profile or drive cycle (CSV).
    Csv,
    /// A result's `summary.json` (or a report's `comparison.json`), read back by `ashev report`.
    Summary,
    /// A result's `channels.csv`, read back by `ashev report` in one streamed pass ([`open_regular`]).
    Channels,
}

impl FileKind {
    /// The largest file of this kind that is read, bytes.
    pub const fn cap_bytes(self) -> u64 {
        match self {
            // The shipped scenarios are a few KB; a sweep of a thousand variants stays well below.
            FileKind::Scenario => 4 << 20,
            // The largest shipped map is some 30 KB.
            FileKind::Map => 4 << 20,
            // A road sampled every 5 cm over 100 km, or a cycle at 10 Hz over 100 h, in some 64 MiB.
            FileKind::Csv => 64 << 20,
            // A summary is some 10 KB.
            FileKind::Summary => 16 << 20,
            // A ride + powertrain row is about 1 KB, 100 rows a simulated second at the default
            // decimation: 16 GiB is some 45 h of simulated time.
            FileKind::Channels => 16 << 30,
        }
    }

    fn label(self) -> &'static str {
        match self {
            FileKind::Scenario => "a scenario or vehicle file",
            FileKind::Map => "a map or rule-base file",
            FileKind::Csv => "a CSV file",
            FileKind::Summary => "a result's summary",
            FileKind::Channels => "a result's channels.csv",
        }
    }
}

/// The cap as a short text, e.g. `4 MiB`.
fn mib(bytes: u64) -> String {
    format!("{} MiB", bytes >> 20)
}

/// An [`Error::Io`] at `path` with `message` as the reason.
fn refused(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, message),
    }
}

/// Read the UTF-8 text of the regular file at `path` (symbolic links followed), at most
/// `kind.cap_bytes()` bytes; anything else is an [`Error::Io`] naming the file and why.
pub fn read_text(path: &Path, kind: FileKind) -> Result<String> {
    if path.as_os_str().is_empty() {
        return Err(refused(
            path,
            format!("the path is empty; name {}", kind.label()),
        ));
    }
    let meta = std::fs::metadata(path).map_err(Error::io(path))?;
    check_meta(path, &meta, kind)?;
    let file = std::fs::File::open(path).map_err(Error::io(path))?;
    // The file may have been replaced between the two looks: check what was opened, too.
    check_meta(path, &file.metadata().map_err(Error::io(path))?, kind)?;
    let cap = kind.cap_bytes();
    let mut bytes = Vec::new();
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(Error::io(path))?;
    if bytes.len() as u64 > cap {
        return Err(too_large(path, kind, None));
    }
    String::from_utf8(bytes).map_err(|e| {
        refused(
            path,
            format!(
                "not UTF-8 text (invalid byte at offset {}); {} must be UTF-8",
                e.utf8_error().valid_up_to(),
                kind.label()
            ),
        )
    })
}

/// Open the regular file at `path` for a streamed read of at most `kind.cap_bytes()` bytes (checked
/// on the path and on what was opened, as [`read_text`] does); the caller reads it through
/// `Read::take(kind.cap_bytes())`.
pub fn open_regular(path: &Path, kind: FileKind) -> Result<std::fs::File> {
    let meta = std::fs::metadata(path).map_err(Error::io(path))?;
    check_meta(path, &meta, kind)?;
    let file = std::fs::File::open(path).map_err(Error::io(path))?;
    check_meta(path, &file.metadata().map_err(Error::io(path))?, kind)?;
    Ok(file)
}

fn check_meta(path: &Path, meta: &std::fs::Metadata, kind: FileKind) -> Result<()> {
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        return Err(refused(
            path,
            format!("{what}; {} must be a regular file", kind.label()),
        ));
    }
    if meta.len() > kind.cap_bytes() {
        return Err(too_large(path, kind, Some(meta.len())));
    }
    Ok(())
}

fn too_large(path: &Path, kind: FileKind, len: Option<u64>) -> Error {
    let has = len.map_or_else(|| "more".to_string(), |l| format!("{l} bytes"));
    refused(
        path,
        format!(
            "file too large: {has}, the limit for {} is {} ({} bytes)",
            kind.label(),
            mib(kind.cap_bytes()),
            kind.cap_bytes()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fifo_and_a_device_are_refused_without_reading() {
        let dir = std::env::temp_dir().join(format!("ashev-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("pipe.yaml");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = read_text(&fifo, FileKind::Scenario)
                .unwrap_err()
                .to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
        let e = read_text(Path::new("/dev/zero"), FileKind::Csv)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("/dev/zero: not a regular file"), "{e}");
        let e = read_text(&dir, FileKind::Map).unwrap_err().to_string();
        assert!(e.contains("a directory"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_over_the_cap_is_refused_naming_the_cap() {
        let dir = std::env::temp_dir().join(format!("ashev-input-cap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.yaml");
        // A sparse file: its length is over the cap without writing the bytes.
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(FileKind::Scenario.cap_bytes() + 1).unwrap();
        let e = read_text(&big, FileKind::Scenario).unwrap_err().to_string();
        assert!(
            e.contains(
                "file too large: 4194305 bytes, the limit for a scenario or vehicle file is 4 MiB"
            ),
            "{e}"
        );
        let ok = dir.join("ok.yaml");
        std::fs::write(&ok, "version: 1\n").unwrap();
        assert_eq!(read_text(&ok, FileKind::Scenario).unwrap(), "version: 1\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
