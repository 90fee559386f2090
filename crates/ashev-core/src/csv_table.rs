//! CSV tables, as road profiles, drive cycles and a run's channels and sweep table are written, read by
//! one reader ([`CsvTable`]).
//!
//! The format: `#` comment lines and blank lines anywhere, a header row naming the columns, then one
//! row of numbers per line; fields are trimmed and a UTF-8 byte-order mark is ignored. Errors are
//! [`Error::Data`] naming the file and `line N, column NAME` with N the line in the file (comments and
//! blank lines counted: the `csv` crate's [`csv::Position`] counts every line it reads, skipped or not).

use crate::error::{Error, Result};
use std::path::Path;

/// A CSV file's header and data rows, each row with its line in the file.
#[derive(Debug)]
pub(crate) struct CsvTable {
    file: String,
    /// The field separator the file was split at (one ASCII byte).
    separator: u8,
    header: csv::StringRecord,
    rows: Vec<(u64, csv::StringRecord)>,
}

impl CsvTable {
    /// Read and split the file at `path` (named by its display form in errors); [`Error::Io`] if it
    /// cannot be read.
    pub(crate) fn read(path: &Path) -> Result<CsvTable> {
        CsvTable::read_with(path, b',')
    }

    /// [`CsvTable::read`] with fields separated by `separator` (one ASCII byte) instead of `,`.
    pub(crate) fn read_with(path: &Path, separator: u8) -> Result<CsvTable> {
        let text = crate::input::read_text(path, crate::input::FileKind::Csv)?;
        CsvTable::parse_with(&text, &path.display().to_string(), separator)
    }

    /// Split `text`, which came from `file`. Every data row must have as many fields as the header.
    pub(crate) fn parse(text: &str, file: &str) -> Result<CsvTable> {
        CsvTable::parse_with(text, file, b',')
    }

    /// [`CsvTable::parse`] with fields separated by `separator` (one ASCII byte) instead of `,`.
    pub(crate) fn parse_with(text: &str, file: &str, separator: u8) -> Result<CsvTable> {
        let err = |field: String, message: String| Error::Data {
            file: file.to_string(),
            field,
            message,
        };
        let text = text.trim_start_matches('\u{feff}');
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .delimiter(separator)
            .trim(csv::Trim::All)
            .flexible(true)
            .has_headers(false)
            .from_reader(text.as_bytes());
        // A record's own position is where the reader started looking for it, before the comment and
        // blank lines it skipped; its line is that of its last byte, from the reader's position after it.
        let mut lines = LineCounter::default();
        let mut header = None;
        let mut rows = Vec::new();
        let mut rec = csv::StringRecord::new();
        loop {
            match rdr.read_record(&mut rec) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => {
                    let field = e
                        .position()
                        .map_or_else(|| "row".to_string(), |p| format!("line {}", p.line()));
                    return Err(err(field, format!("malformed CSV row: {e}")));
                }
            }
            // An indented comment or a line of blanks is skipped as a comment or a blank line is.
            if rec.iter().all(str::is_empty) || rec.get(0).is_some_and(|f| f.starts_with('#')) {
                continue;
            }
            let line = lines.line_before(text, rdr.position().byte() as usize);
            match &header {
                None => header = Some(rec.clone()),
                Some(h) if rec.len() != h.len() => {
                    return Err(err(
                        format!("line {line}"),
                        format!(
                            "malformed CSV row: {} fields, but the header has {}",
                            rec.len(),
                            h.len()
                        ),
                    ))
                }
                Some(_) => rows.push((line, rec.clone())),
            }
        }
        let header = header.ok_or_else(|| {
            err(
                "header".into(),
                "cannot read the header row: the file has none".into(),
            )
        })?;
        Ok(CsvTable {
            file: file.to_string(),
            separator,
            header,
            rows,
        })
    }

    /// The column names, in file order.
    pub(crate) fn header(&self) -> impl Iterator<Item = &str> {
        self.header.iter()
    }

    /// The index of column `name`, if there is one.
    pub(crate) fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The column names joined for a message; a first line that is not a list of column names (a
    /// file of another kind, perhaps reached through a link) is not echoed.
    pub(crate) fn columns_listed(&self) -> String {
        if self.header.len() <= 16 && self.header.iter().all(name_like) {
            self.header.iter().collect::<Vec<_>>().join(", ")
        } else {
            format!(
                "a first line of {} field(s) that are not column names (letters, digits, '_'; not shown)",
                self.header.len()
            )
        }
    }

    /// Why a header may not hold the columns looked for, if it reads as another separator's: one field
    /// that splits at one of [`SEPARATORS`] (not the one in use) into several. The message names the
    /// separator found and the fields it gives (if they read as column names), e.g. "the header is one
    /// field that splits at ';' into 2 (time_s, speed_kmh): the file looks separated by ';', not ','";
    /// with it, the separator as written in a scenario (`';'`), for the caller's advice.
    pub(crate) fn separator_hint(&self) -> Option<(String, &'static str)> {
        if self.header.len() != 1 {
            return None;
        }
        let field = self.header.get(0)?;
        SEPARATORS
            .iter()
            .filter(|&&(c, _)| c != self.separator)
            .find_map(|&(c, written)| {
                let parts: Vec<&str> = field.split(c as char).map(str::trim).collect();
                if parts.len() < 2 {
                    return None;
                }
                let shown = if parts.len() <= 16 && parts.iter().all(|p| name_like(p)) {
                    format!(" ({})", parts.join(", "))
                } else {
                    String::new()
                };
                let used = (self.separator as char).escape_default();
                let message = format!(
                    "the header is one field that splits at {written} into {}{shown}: the file looks \
                     separated by {written}, not '{used}'",
                    parts.len()
                );
                Some((message, written))
            })
    }

    /// The number of data rows.
    pub(crate) fn len(&self) -> usize {
        self.rows.len()
    }

    /// An [`Error::Data`] about this file.
    pub(crate) fn error(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Data {
            file: self.file.clone(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// An error about row `row`'s value in column `name` (field `line N, column NAME`).
    pub(crate) fn cell_error(&self, row: usize, name: &str, message: impl Into<String>) -> Error {
        let line = self.rows.get(row).map_or(0, |r| r.0);
        self.error(format!("line {line}, column {name}"), message)
    }

    /// Row `row`'s text in column `col` (empty where the row has none).
    pub(crate) fn text(&self, row: usize, col: usize) -> &str {
        self.rows.get(row).and_then(|r| r.1.get(col)).unwrap_or("")
    }

    /// Row `row`'s value in column `col` (named `name` in errors), a finite number.
    pub(crate) fn number(&self, row: usize, col: usize, name: &str) -> Result<f64> {
        let text = self.text(row, col);
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.cell_error(row, name, format!("must be a finite number, got '{text}'"))),
        }
    }
}

/// The separators a header is tried with when it does not split at the one in use, each as written in
/// a scenario (YAML): `;`, a tab, `|`, `,`.
const SEPARATORS: [(u8, &str); 4] = [
    (b';', "';'"),
    (b'\t', "\"\\t\""),
    (b'|', "'|'"),
    (b',', "','"),
];

/// Whether a header field reads as a column name (echoed in messages; anything else is not).
fn name_like(h: &str) -> bool {
    !h.is_empty() && h.len() <= 40 && h.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A header field for a message: quoted if it is a column name, else described, not echoed.
pub(crate) fn shown(h: &str) -> String {
    match name_like(h) {
        true => format!("'{h}'"),
        false => "(a field that is not a column name; not shown)".to_string(),
    }
}

/// Line numbers of byte offsets in a text read front to back.
#[derive(Debug)]
struct LineCounter {
    /// Bytes counted so far.
    byte: usize,
    /// The 1-based line at `byte`.
    line: u64,
}

impl Default for LineCounter {
    fn default() -> Self {
        Self { byte: 0, line: 1 }
    }
}

impl LineCounter {
    /// The line of the last byte before `end` that is not a line break (`end` never decreases).
    fn line_before(&mut self, text: &str, end: usize) -> u64 {
        let content = text
            .get(..end.min(text.len()))
            .unwrap_or(text)
            .trim_end_matches(['\r', '\n']);
        if let Some(new) = content.get(self.byte..) {
            self.line += new.bytes().filter(|&b| b == b'\n').count() as u64;
            self.byte = content.len();
        }
        self.line
    }
}
