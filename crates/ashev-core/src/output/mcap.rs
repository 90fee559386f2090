//! The channels as MCAP: one topic per subsystem, each message the row's values as a ROS 2 message in
//! CDR (a `ros2msg` schema of `float64` fields named with their units), in zstd-compressed chunks, with
//! metadata records naming the writer and, when given, the scenario.

use crate::error::{Error, Result};
use crate::record::{channel_unit, Sink, TIME_COLUMN};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The CDR encapsulation header: plain CDR, little-endian, no options.
const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// The ROS 2 message type of a topic: `/ride` is `ashev_msgs/msg/Ride`.
fn message_type(topic: &str) -> String {
    let name: String = topic
        .trim_start_matches('/')
        .split(['_', '/'])
        .map(|w| {
            let mut c = w.chars();
            c.next().map_or(String::new(), |f| {
                f.to_ascii_uppercase().to_string() + c.as_str()
            })
        })
        .collect();
    format!("ashev_msgs/msg/{name}")
}

/// The ROS 2 message definition of the fields `names`: one `float64` line each, its unit as a comment.
fn message_definition<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names
        .map(|n| format!("float64 {n} # {}\n", channel_unit(n)))
        .collect()
}

/// Streams channel rows into an MCAP file: one CDR-encoded topic per subsystem (`/vehicle`, `/ride`,
/// `/powertrain`), each message `[time_s, the subsystem's channels]` as `float64` fields in the order of
/// its `ros2msg` schema, log time = simulated time; chunks compressed with zstd, a summary with indexes
/// and statistics; metadata `ashev` (`version`) and, if [`McapSink::set_scenario`] was called,
/// `scenario` (`name`, `text`). Readable by Foxglove and the `mcap` tools and libraries.
pub struct McapSink {
    writer: mcap::Writer<BufWriter<File>>,
    path: PathBuf,
    groups: Vec<(String, std::ops::Range<usize>)>,
    channels: Vec<u16>,
    sequence: u32,
    buf: Vec<u8>,
    scenario: Option<(String, String)>,
}

fn mcap_err(path: &Path) -> impl Fn(mcap::McapError) -> Error + '_ {
    move |e| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl McapSink {
    /// Create `path` (zstd-compressed chunks, with summary and indexes).
    pub fn create(path: impl Into<PathBuf>) -> Result<Self> {
        let path = path.into();
        let file = File::create(&path).map_err(Error::io(&path))?;
        let writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("")
            .library(concat!("ashev ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::with_capacity(1 << 16, file))
            .map_err(mcap_err(&path))?;
        Ok(Self {
            writer,
            path,
            groups: Vec::new(),
            channels: Vec::new(),
            sequence: 0,
            buf: Vec::with_capacity(2048),
            scenario: None,
        })
    }

    /// Record the scenario the run came from (its name and a text: the variant as a scenario file of its
    /// own, [`super::scenario_yaml`], as in `scenario.yaml`) as the `scenario` metadata record.
    pub fn set_scenario(&mut self, name: &str, text: &str) {
        self.scenario = Some((name.to_string(), text.to_string()));
    }

    /// Write the metadata, the summary section and close.
    pub fn finish(mut self) -> Result<()> {
        let err = mcap_err(&self.path);
        let ashev =
            BTreeMap::from([("version".to_string(), env!("CARGO_PKG_VERSION").to_string())]);
        self.writer
            .write_metadata(&mcap::records::Metadata {
                name: "ashev".into(),
                metadata: ashev,
            })
            .map_err(&err)?;
        if let Some((name, text)) = self.scenario.take() {
            let scenario = BTreeMap::from([("name".to_string(), name), ("text".to_string(), text)]);
            self.writer
                .write_metadata(&mcap::records::Metadata {
                    name: "scenario".into(),
                    metadata: scenario,
                })
                .map_err(&err)?;
        }
        self.writer.finish().map_err(&err)?;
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
        if self.groups.is_empty() {
            self.groups = vec![("/channels".to_string(), 1..channels.len())];
        }
        for (topic, range) in &self.groups {
            let fields = std::iter::once(channels[TIME_COLUMN])
                .chain(channels[range.clone()].iter().copied());
            let schema_id = self
                .writer
                .add_schema(
                    &message_type(topic),
                    "ros2msg",
                    message_definition(fields).as_bytes(),
                )
                .map_err(mcap_err(&self.path))?;
            let id = self
                .writer
                .add_channel(schema_id, topic, "cdr", &Default::default())
                .map_err(mcap_err(&self.path))?;
            self.channels.push(id);
        }
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> Result<()> {
        let t_ns = (values[TIME_COLUMN] * 1e9).round().max(0.0) as u64;
        for (k, (_, range)) in self.groups.iter().enumerate() {
            // CDR: the header, then each float64 at its 8-byte alignment (every field is one, so
            // they follow each other without padding).
            self.buf.clear();
            self.buf.extend_from_slice(&CDR_LE);
            self.buf
                .extend_from_slice(&values[TIME_COLUMN].to_le_bytes());
            for v in &values[range.clone()] {
                self.buf.extend_from_slice(&v.to_le_bytes());
            }
            self.writer
                .write_to_known_channel(
                    &mcap::records::MessageHeader {
                        channel_id: self.channels[k],
                        sequence: self.sequence,
                        log_time: t_ns,
                        publish_time: t_ns,
                    },
                    &self.buf,
                )
                .map_err(mcap_err(&self.path))?;
        }
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{BASE_CHANNELS, RIDE_CHANNELS};

    /// Every field name is a valid ROS 2 field name (lower case, digits, single underscores, starting
    /// with a letter, not ending with an underscore), or the `mcap` ROS 2 readers refuse the schema.
    #[test]
    fn channel_names_are_ros2_field_names() {
        let valid = |n: &str| {
            n.starts_with(|c: char| c.is_ascii_lowercase())
                && n.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                && !n.ends_with('_')
                && !n.contains("__")
        };
        let base = BASE_CHANNELS.iter().map(|(n, _)| *n);
        for name in base.chain(RIDE_CHANNELS.iter().map(|(n, _)| *n)) {
            assert!(valid(name), "{name}");
        }
        assert_eq!(message_type("/powertrain"), "ashev_msgs/msg/Powertrain");
        assert_eq!(
            message_definition(["time_s", "soc"].into_iter()),
            "float64 time_s # s\nfloat64 soc # 1\n"
        );
    }

    /// A round trip through the `mcap` crate's reader: the chunks are zstd, every message is the CDR
    /// header and the row's values as little-endian f64 in schema order, the metadata records are there.
    #[test]
    fn rows_round_trip_as_cdr_in_zstd_chunks_with_metadata() {
        let dir = std::env::temp_dir().join(format!("ashev-mcap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("channels.mcap");
        let mut sink = McapSink::create(&path).unwrap();
        sink.set_scenario("demo", "version: 1\n");
        sink.groups(&[("/a", 1..3), ("/b", 3..4)]).unwrap();
        sink.begin(&["time_s", "x_m", "y_w", "soc"]).unwrap();
        let rows = [
            [0.0, 1.5, -2.0, 0.6],
            [0.01, f64::MIN_POSITIVE, 1e300, 0.55],
        ];
        for r in &rows {
            sink.row(r).unwrap();
        }
        sink.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let mut got: Vec<(String, Vec<f64>)> = Vec::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(
                (
                    schema.encoding.as_str(),
                    m.channel.message_encoding.as_str()
                ),
                ("ros2msg", "cdr")
            );
            assert_eq!(&m.data[..4], &CDR_LE);
            let values = m.data[4..]
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
                .collect();
            got.push((m.channel.topic.clone(), values));
        }
        let want: Vec<(String, Vec<f64>)> = rows
            .iter()
            .flat_map(|r| {
                [
                    ("/a".to_string(), r[..3].to_vec()),
                    ("/b".to_string(), vec![r[0], r[3]]),
                ]
            })
            .collect();
        assert_eq!(got, want);
        let (mut compressions, mut metadata) = (Vec::new(), BTreeMap::new());
        for rec in mcap::read::LinearReader::new(&bytes).unwrap() {
            match rec.unwrap() {
                mcap::records::Record::Chunk { header, .. } => {
                    compressions.push(header.compression)
                }
                mcap::records::Record::Metadata(m) => {
                    metadata.insert(m.name, m.metadata);
                }
                _ => {}
            }
        }
        assert!(!compressions.is_empty() && compressions.iter().all(|c| c == "zstd"));
        assert_eq!(metadata["ashev"]["version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(metadata["scenario"]["text"], "version: 1\n");
        std::fs::remove_dir_all(&dir).ok();
    }
}
