//! The channels as CSV: one header line of names with units, one line per row.

use crate::error::{Error, Result};
use crate::record::Sink;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

/// Streams channel rows into a CSV file whose header names each channel with its unit.
pub struct CsvSink {
    out: BufWriter<File>,
    path: PathBuf,
    buf: String,
    num: ryu::Buffer,
}

impl CsvSink {
    /// Create `path`; the header is written when the run names its channels.
    pub fn create(path: impl Into<PathBuf>) -> Result<Self> {
        let path = path.into();
        let file = File::create(&path).map_err(Error::io(&path))?;
        let out = BufWriter::with_capacity(1 << 16, file);
        Ok(Self {
            out,
            path,
            buf: String::with_capacity(1024),
            num: ryu::Buffer::new(),
        })
    }

    /// Flush and close.
    pub fn finish(mut self) -> Result<()> {
        self.out.flush().map_err(Error::io(&self.path))?;
        self.out.get_ref().sync_all().map_err(Error::io(&self.path))
    }
}

impl Sink for CsvSink {
    fn begin(&mut self, channels: &[&str]) -> Result<()> {
        writeln!(self.out, "{}", channels.join(",")).map_err(Error::io(&self.path))
    }

    fn row(&mut self, values: &[f64]) -> Result<()> {
        self.buf.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.buf.push(',');
            }
            self.buf.push_str(self.num.format(*v));
        }
        self.buf.push('\n');
        self.out
            .write_all(self.buf.as_bytes())
            .map_err(Error::io(&self.path))
    }
}
