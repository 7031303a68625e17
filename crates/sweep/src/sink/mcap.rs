//! MCAP: one JSON message per design point on one channel, the JSON schema embedded, and a
//! metadata record `hevis` carrying the version, the command line, the canonical spec, the
//! seed and the shard.
//!
//! `log_time` (and `publish_time`) of design point `i` is `(i + 1)` milliseconds: strictly
//! positive and increasing with the index, so a shard's messages keep their place in the
//! whole sweep and Foxglove plots the table against the index. Time series (simulations) use
//! their simulated time instead.

use super::{cell, AtomicFile, Block, BlockWriter, Cell, Encoder, Layout, PendingRename, Source};
use crate::error::{Result, SweepError};
use hevis_model::{InputKind, Model};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;

/// Nanoseconds of synthetic time per design index.
pub const NANOS_PER_INDEX: u64 = 1_000_000;

/// Largest uncompressed chunk an MCAP reader of hevis accepts. hevis writes chunks of about
/// 768 KiB; other writers' defaults are of the same order.
pub const MAX_CHUNK_BYTES: u64 = 1 << 30;

/// Refuses an MCAP file whose chunks claim more than they hold: a chunk header claiming more
/// than [`MAX_CHUNK_BYTES`] uncompressed, a chunk that does not decompress to its claimed
/// size, or a record inside a chunk longer than the rest of the chunk. The `mcap` crate's
/// message stream reserves such claimed sizes before reading them, so a damaged file
/// (`merge` fuzzing found chunks and records claiming 8e18 bytes) aborts the process on the
/// failed allocation instead of returning an error; every MCAP reader of hevis calls this
/// first. Chunks are uncompressed or zstd, as hevis writes them; another compression is
/// refused.
pub fn check_chunk_sizes(bytes: &[u8]) -> std::result::Result<(), String> {
    for record in mcap::read::LinearReader::new(bytes).map_err(|e| e.to_string())? {
        let mcap::records::Record::Chunk { header, data } = record.map_err(|e| e.to_string())?
        else {
            continue;
        };
        let claimed = header.uncompressed_size;
        if claimed > MAX_CHUNK_BYTES {
            return Err(format!(
                "a chunk claims {claimed} bytes uncompressed, more than {MAX_CHUNK_BYTES}: a damaged file"
            ));
        }
        let content = match header.compression.as_str() {
            "" => data,
            "zstd" => std::borrow::Cow::Owned(
                zstd::bulk::decompress(&data, claimed as usize)
                    .map_err(|e| format!("a chunk does not decompress ({e}): a damaged file"))?,
            ),
            other => {
                return Err(format!(
                    "a chunk compressed with '{other}', which hevis does not write"
                ))
            }
        };
        if content.len() as u64 != claimed {
            return Err(format!(
                "a chunk holds {} bytes, its header says {claimed}: a damaged file",
                content.len()
            ));
        }
        // Each record: opcode (1 byte), length (u64, little-endian), body.
        let mut rest: &[u8] = &content;
        while !rest.is_empty() {
            let Some(length) = rest.get(1..9) else {
                return Err("a record inside a chunk is cut short: a damaged file".to_string());
            };
            let mut le = [0u8; 8];
            le.copy_from_slice(length);
            let length = u64::from_le_bytes(le);
            let body = (rest.len() - 9) as u64;
            if length > body {
                return Err(format!(
                    "a record inside a chunk claims {length} bytes, {body} remain: a damaged file"
                ));
            }
            rest = &rest[9 + length as usize..];
        }
    }
    Ok(())
}

/// Encodes rows as JSON objects, one message each.
pub struct McapEncoder {
    layout: Layout,
    /// `"name":` prefixes, pre-escaped.
    keys: Vec<String>,
}

impl McapEncoder {
    /// An encoder for `layout`.
    pub fn new(layout: Layout) -> McapEncoder {
        let keys = layout
            .names
            .iter()
            .map(|n| format!("{}:", json_string(n)))
            .collect();
        McapEncoder { layout, keys }
    }

    /// The JSON schema of a message.
    pub fn schema(&self, model: &dyn Model) -> String {
        let mut properties = Vec::new();
        for (c, name) in self.layout.names.iter().enumerate() {
            let (kind, help) = match self.layout.sources[c] {
                Source::Input(i, InputKind::Choice(_)) => ("\"string\"", model.inputs()[i].help),
                // JSON has no infinity: an input that admits it is written as null there.
                Source::Input(i, InputKind::Number(domain)) if domain.admits_infinity() => {
                    ("[\"number\", \"null\"]", model.inputs()[i].help)
                }
                Source::Input(i, InputKind::Number(_)) => ("\"number\"", model.inputs()[i].help),
                Source::Output(j) => ("[\"number\", \"null\"]", model.outputs()[j].help),
                Source::Status => (
                    "\"string\"",
                    "ok, a note on a legitimate empty output, or why the point failed",
                ),
                Source::Extra(k) => ("[\"number\", \"null\"]", self.layout.extras[k].help),
            };
            properties.push(format!(
                "{}:{{\"type\":{kind},\"description\":{}}}",
                json_string(name),
                json_string(help)
            ));
        }
        format!(
            "{{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"title\":{},\"type\":\"object\",\"properties\":{{{}}}}}",
            json_string(&format!("hevis.{}", model.name())),
            properties.join(",")
        )
    }
}

/// An MCAP library error with what was being done: an I/O failure, or a file that does not
/// read back.
pub(crate) fn mcap_error(context: impl Into<String>, error: mcap::McapError) -> SweepError {
    match error {
        mcap::McapError::Io(e) => SweepError::io(context, e),
        other => SweepError::Format(format!("{}: {other}", context.into())),
    }
}

/// A JSON string literal.
fn json_string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".to_string())
}

impl Encoder for McapEncoder {
    type Encoded = (u64, Vec<Vec<u8>>);

    fn encode(&self, block: &Block) -> (u64, Vec<Vec<u8>>) {
        let mut number = ryu::Buffer::new();
        let mut messages = Vec::with_capacity(block.rows());
        for r in 0..block.rows() {
            let mut m = Vec::with_capacity(32 * self.keys.len());
            m.push(b'{');
            for c in 0..self.keys.len() {
                if c > 0 {
                    m.push(b',');
                }
                m.extend_from_slice(self.keys[c].as_bytes());
                match cell(&self.layout, block, r, c) {
                    Cell::Number(x) if x.is_finite() => {
                        m.extend_from_slice(number.format_finite(x).as_bytes())
                    }
                    Cell::Number(_) | Cell::Empty => m.extend_from_slice(b"null"),
                    Cell::Whole(n) => m.extend_from_slice(n.to_string().as_bytes()),
                    Cell::Text(t) => m.extend_from_slice(json_string(t).as_bytes()),
                }
            }
            m.push(b'}');
            messages.push(m);
        }
        (block.first_index, messages)
    }
}

/// What the metadata record says about a run.
#[derive(Clone, Debug)]
pub struct RunInfo {
    /// The canonical command line that reproduces the table.
    pub command_line: String,
    /// The canonical spec.
    pub spec: String,
    /// Its hash.
    pub spec_hash: String,
    /// The seed (empty for a factorial design).
    pub seed: String,
    /// `whole`, or `K/N`.
    pub shard: String,
    /// First design index.
    pub start: u64,
    /// One past the last design index.
    pub end: u64,
    /// Number of design points in the whole sweep.
    pub total: u64,
}

impl RunInfo {
    /// The key-value map of the metadata record.
    pub fn metadata(&self) -> BTreeMap<String, String> {
        BTreeMap::from([
            (
                "hevis_version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            ("command_line".to_string(), self.command_line.clone()),
            ("spec".to_string(), self.spec.clone()),
            ("spec_hash".to_string(), self.spec_hash.clone()),
            ("seed".to_string(), self.seed.clone()),
            ("shard".to_string(), self.shard.clone()),
            ("range_start".to_string(), self.start.to_string()),
            ("range_end".to_string(), self.end.to_string()),
            ("total".to_string(), self.total.to_string()),
        ])
    }
}

/// Writes design-point messages into an MCAP file, atomically.
pub struct McapWriter {
    writer: mcap::Writer<BufWriter<File>>,
    pending: PendingRename,
    channel: u16,
}

impl McapWriter {
    /// Starts the file: header, schema, channel and the metadata record of a sweep.
    pub fn create(
        file: AtomicFile,
        topic: &str,
        schema_name: &str,
        schema: &str,
        info: &RunInfo,
    ) -> Result<McapWriter> {
        Self::with_metadata(file, topic, schema_name, schema, info.metadata())
    }

    /// Starts the file with any `hevis` metadata record (an optimisation's settings, say).
    pub fn with_metadata(
        file: AtomicFile,
        topic: &str,
        schema_name: &str,
        schema: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<McapWriter> {
        let (file, pending) = file.into_parts();
        let target = pending.target().display().to_string();
        let mut writer = mcap::WriteOptions::new()
            .library(format!("hevis {}", env!("CARGO_PKG_VERSION")))
            .create(file)
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        let schema_id = writer
            .add_schema(schema_name, "jsonschema", schema.as_bytes())
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        let channel = writer
            .add_channel(schema_id, topic, "json", &BTreeMap::new())
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        writer
            .write_metadata(&mcap::records::Metadata {
                name: "hevis".to_string(),
                metadata,
            })
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        Ok(McapWriter {
            writer,
            pending,
            channel,
        })
    }

    /// Writes one message for design index `index`.
    pub fn message(&mut self, index: u64, data: &[u8]) -> Result<()> {
        let time = (index + 1) * NANOS_PER_INDEX;
        let header = mcap::records::MessageHeader {
            channel_id: self.channel,
            sequence: index as u32,
            log_time: time,
            publish_time: time,
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| mcap_error("writing an MCAP message", e))
    }

    /// Adds another channel (a table beside the rows: an optimiser's hypervolume history) with
    /// a JSON schema; returns its id for [`McapWriter::message_on`].
    pub fn add_channel(&mut self, topic: &str, schema_name: &str, schema: &str) -> Result<u16> {
        let target = self.pending.target().display().to_string();
        let schema_id = self
            .writer
            .add_schema(schema_name, "jsonschema", schema.as_bytes())
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        self.writer
            .add_channel(schema_id, topic, "json", &BTreeMap::new())
            .map_err(|e| mcap_error(format!("writing {target}"), e))
    }

    /// Writes one message on `channel` with the given sequence number and time.
    pub fn message_on(
        &mut self,
        channel: u16,
        sequence: u32,
        nanos: u64,
        data: &[u8],
    ) -> Result<()> {
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence,
            log_time: nanos,
            publish_time: nanos,
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| mcap_error("writing an MCAP message", e))
    }

    /// Finishes the summary and renames the file into place.
    pub fn close(mut self) -> Result<()> {
        self.writer
            .finish()
            .map_err(|e| mcap_error("finishing the MCAP file", e))?;
        let file = self.writer.into_inner();
        self.pending.commit(file)
    }
}

impl BlockWriter<(u64, Vec<Vec<u8>>)> for McapWriter {
    fn write(&mut self, (first, messages): (u64, Vec<Vec<u8>>)) -> Result<()> {
        for (k, m) in messages.iter().enumerate() {
            self.message(first + k as u64, m)?;
        }
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<()> {
        (*self).close()
    }
}
