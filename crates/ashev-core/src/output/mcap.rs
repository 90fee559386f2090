//! The channels as MCAP: one JSON-encoded topic per subsystem.

use crate::error::{Error, Result};
use crate::record::{channel_unit, Sink, TIME_COLUMN};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// A number as JSON: shortest round-trip digits; a non-finite value (never produced by a healthy run)
/// as `null` so the message stays valid JSON.
fn push_json_number(buf: &mut String, num: &mut ryu::Buffer, v: f64) {
    if v.is_finite() {
        buf.push_str(num.format_finite(v));
    } else {
        buf.push_str("null");
    }
}

/// Streams channel rows into an MCAP file: one JSON-encoded topic per subsystem (`/ride`, `/powertrain`),
/// each with a JSON Schema naming its fields, log time = simulated time. Readable by Foxglove and the
/// `mcap` tools and libraries.
pub struct McapSink {
    writer: mcap::Writer<BufWriter<File>>,
    path: PathBuf,
    groups: Vec<(String, std::ops::Range<usize>)>,
    channels: Vec<u16>,
    names: Vec<String>,
    sequence: u32,
    buf: String,
    num: ryu::Buffer,
}

fn mcap_err(path: &Path) -> impl Fn(mcap::McapError) -> Error + '_ {
    move |e| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl McapSink {
    /// Create `path` (uncompressed, chunked, with summary and indexes).
    pub fn create(path: impl Into<PathBuf>) -> Result<Self> {
        let path = path.into();
        let file = File::create(&path).map_err(Error::io(&path))?;
        let writer = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .library(concat!("ashev ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::with_capacity(1 << 16, file))
            .map_err(mcap_err(&path))?;
        Ok(Self {
            writer,
            path,
            groups: Vec::new(),
            channels: Vec::new(),
            names: Vec::new(),
            sequence: 0,
            buf: String::with_capacity(2048),
            num: ryu::Buffer::new(),
        })
    }

    /// Write the summary section and close.
    pub fn finish(mut self) -> Result<()> {
        self.writer.finish().map_err(mcap_err(&self.path))?;
        Ok(())
    }
}

impl Sink for McapSink {
    fn groups(&mut self, groups: &[(&str, std::ops::Range<usize>)]) -> Result<()> {
        self.groups = groups
            .iter()
            .map(|(t, r)| (t.to_string(), r.clone()))
            .collect();
        Ok(())
    }

    fn begin(&mut self, channels: &[&str]) -> Result<()> {
        self.names = channels.iter().map(|c| c.to_string()).collect();
        if self.groups.is_empty() {
            self.groups = vec![("/channels".to_string(), 1..channels.len())];
        }
        for (topic, range) in &self.groups {
            let mut props = serde_json::Map::new();
            for name in std::iter::once(channels[TIME_COLUMN])
                .chain(channels[range.clone()].iter().copied())
            {
                props.insert(
                    name.to_string(),
                    serde_json::json!({"type": "number", "description": channel_unit(name)}),
                );
            }
            let schema = serde_json::json!({"type": "object", "title": topic.trim_start_matches('/'), "properties": props});
            let schema_id = self
                .writer
                .add_schema(
                    &format!("ashev{}", topic.replace('/', ".")),
                    "jsonschema",
                    schema.to_string().as_bytes(),
                )
                .map_err(mcap_err(&self.path))?;
            let id = self
                .writer
                .add_channel(schema_id, topic, "json", &Default::default())
                .map_err(mcap_err(&self.path))?;
            self.channels.push(id);
        }
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> Result<()> {
        let t_ns = (values[TIME_COLUMN] * 1e9).round().max(0.0) as u64;
        for (k, (_, range)) in self.groups.iter().enumerate() {
            self.buf.clear();
            self.buf.push_str("{\"");
            self.buf.push_str(&self.names[TIME_COLUMN]);
            self.buf.push_str("\":");
            push_json_number(&mut self.buf, &mut self.num, values[TIME_COLUMN]);
            for i in range.clone() {
                self.buf.push_str(",\"");
                self.buf.push_str(&self.names[i]);
                self.buf.push_str("\":");
                push_json_number(&mut self.buf, &mut self.num, values[i]);
            }
            self.buf.push('}');
            self.writer
                .write_to_known_channel(
                    &mcap::records::MessageHeader {
                        channel_id: self.channels[k],
                        sequence: self.sequence,
                        log_time: t_ns,
                        publish_time: t_ns,
                    },
                    self.buf.as_bytes(),
                )
                .map_err(mcap_err(&self.path))?;
        }
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }
}
