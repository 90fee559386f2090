//! A result's `channels.csv` read back in one streamed pass: the file goes through a buffered reader
//! record by record into one column of numbers per kept channel, so what is held is those numbers, never
//! the file's text (a run of hours writes hundreds of megabytes of it). The report keeps only the
//! channels its figures draw ([`REPORT_CHANNELS`]); every field is still checked. The file is ashev's own output: a
//! header of channel names, then rows of finite numbers; anything else is an [`Error::Data`] naming the
//! file, the line and the column.

use super::results::Channels;
use crate::error::{Error, Result};
use crate::input::{open_regular, FileKind};
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;

/// The channels the report's figures draw (the figures of `figures.rs` and `engine_figure.rs` ask
/// for nothing else; a test draws a report from all channels and from these and compares).
pub(super) const REPORT_CHANNELS: [&str; 11] = [
    "time_s",
    "road_fl_m",
    "speed_m_per_s",
    "bounce_acc_m_per_s2",
    "pitch_acc_rad_per_s2",
    "as_supply_power_w",
    "engine_torque_demand_n_m",
    "soc",
    "engine_speed_rad_per_s",
    "engine_torque_n_m",
    "engine_on",
];

/// Which channels a read keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelSet {
    /// Every column of the file.
    All,
    /// [`REPORT_CHANNELS`] only.
    Report,
}

impl ChannelSet {
    fn keeps(self, name: &str) -> bool {
        self == ChannelSet::All || REPORT_CHANNELS.contains(&name)
    }
}

/// Read `path` (a result's `channels.csv`), keeping the columns of `set`.
pub(super) fn read(path: &Path, set: ChannelSet) -> Result<Channels> {
    let mut file = open_regular(path, FileKind::Channels)?;
    let shown = path.display().to_string();
    let err = |field: String, message: String| Error::Data {
        file: shown.clone(),
        field,
        message,
    };
    // ashev ends every row with a line break: a file that does not end with one was cut, perhaps
    // in the middle of a number that still parses.
    let mut last = [0u8; 1];
    let cut = file.seek(SeekFrom::End(-1)).is_ok()
        && file.read_exact(&mut last).is_ok()
        && last[0] != b'\n';
    if cut {
        return Err(err(
            String::new(),
            "the file does not end with a line break: it was cut short (an interrupted copy or \
             write?); run the scenario again"
                .into(),
        ));
    }
    let file_len = file.seek(SeekFrom::End(0)).map_err(Error::io(path))?;
    file.seek(SeekFrom::Start(0)).map_err(Error::io(path))?;
    let reader = BufReader::with_capacity(1 << 16, file).take(FileKind::Channels.cap_bytes());
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(reader);
    let mut rec = csv::StringRecord::new();
    let line_of = |rec: &csv::StringRecord| rec.position().map_or(0, |p| p.line());
    let read = |rdr: &mut csv::Reader<_>, rec: &mut csv::StringRecord| {
        rdr.read_record(rec).map_err(|e| {
            let field = e
                .position()
                .map_or_else(|| "row".to_string(), |p| format!("line {}", p.line()));
            err(field, format!("malformed CSV row: {e}"))
        })
    };
    if !read(&mut rdr, &mut rec)? {
        return Err(err(
            "header".into(),
            "cannot read the header row: the file is empty".into(),
        ));
    }
    let names: Vec<String> = rec
        .iter()
        .map(|h| h.trim_start_matches('\u{feff}').to_string())
        .collect();
    let kept: Vec<bool> = names.iter().map(|n| set.keeps(n)).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut rows_read = 0usize;
    while read(&mut rdr, &mut rec)? {
        let line = line_of(&rec);
        rows_read += 1;
        if rows_read == 1 {
            // Room for the whole file at the first row's length (rows differ by a few characters), so
            // the columns do not grow by doubling past what they hold.
            let row_bytes = rec.as_slice().len() as u64 + rec.len() as u64;
            let rows = (file_len / row_bytes.max(1)) as usize;
            for (c, &k) in columns.iter_mut().zip(&kept) {
                if k {
                    c.reserve(rows + rows / 8 + 16);
                }
            }
        }
        if rec.len() != names.len() {
            return Err(err(
                format!("line {line}"),
                format!(
                    "malformed CSV row: {} fields, but the header has {} (a file cut short?)",
                    rec.len(),
                    names.len()
                ),
            ));
        }
        for (((text, column), name), &k) in
            rec.iter().zip(columns.iter_mut()).zip(&names).zip(&kept)
        {
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => {
                    if k {
                        column.push(v)
                    }
                }
                _ => {
                    return Err(err(
                        format!("line {line}, column {name}"),
                        format!("must be a finite number, got '{text}' (a file cut short?)"),
                    ))
                }
            }
        }
    }
    if rows_read == 0 {
        return Err(err(String::new(), "no rows".into()));
    }
    let (names, columns) = names
        .into_iter()
        .zip(columns)
        .zip(kept)
        .filter_map(|(nc, k)| k.then_some(nc))
        .unzip();
    Ok(Channels::new(names, columns))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("ashev-channels-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A channels.csv over the 64 MiB cap meant for a user's road or cycle (11 minutes of a ride +
    /// powertrain run at the default decimation) is read: the cap of a result's channels is its own.
    #[test]
    fn a_channels_file_larger_than_a_user_csv_is_read() {
        let d = dir("big");
        let path = d.join("channels.csv");
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        let names: Vec<String> = (0..24).map(|i| format!("c{i}_m")).collect();
        writeln!(f, "{}", names.join(",")).unwrap();
        let row: Vec<String> = (0..24)
            .map(|i| format!("{:.15e}", 1.0 + i as f64 / 3.0))
            .collect();
        let row = row.join(",");
        let rows = (FileKind::Csv.cap_bytes() as usize) / (row.len() + 1) + 10;
        for _ in 0..rows {
            writeln!(f, "{row}").unwrap();
        }
        drop(f);
        assert!(std::fs::metadata(&path).unwrap().len() > FileKind::Csv.cap_bytes());
        let c = read(&path, ChannelSet::All).unwrap();
        assert_eq!(c.len(), rows);
        assert_eq!(c.get("c3_m").unwrap()[rows - 1], 2.0);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A file cut in the middle of a row (or of a number that still parses) is refused, not plotted.
    #[test]
    fn a_channels_file_cut_short_is_refused() {
        let d = dir("cut");
        let path = d.join("channels.csv");
        std::fs::write(&path, "time_s,x_m\n0,1.25\n0.01,1.2").unwrap();
        let e = read(&path, ChannelSet::All).unwrap_err().to_string();
        assert!(e.contains("does not end with a line break"), "{e}");
        std::fs::write(&path, "time_s,x_m\n0,1.25\n0.01\n").unwrap();
        let e = read(&path, ChannelSet::All).unwrap_err().to_string();
        assert!(
            e.contains("line 3") && e.contains("1 fields, but the header has 2"),
            "{e}"
        );
        std::fs::write(&path, "time_s,x_m\n0,1.25\n").unwrap();
        assert_eq!(
            read(&path, ChannelSet::All).unwrap().get("x_m").unwrap(),
            &[1.25]
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A summary.json of 6 GB (sparse) is refused by its size before a byte is read.
    #[test]
    fn a_huge_summary_is_refused_by_its_size() {
        let d = dir("summary");
        let path = d.join("summary.json");
        let f = std::fs::File::create(&path).unwrap();
        f.set_len(6 << 30).unwrap();
        let e = crate::input::read_text(&path, FileKind::Summary)
            .unwrap_err()
            .to_string();
        assert!(e.contains("file too large: 6442450944 bytes"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
