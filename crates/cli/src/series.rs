//! Time series output for simulations: CSV, or MCAP with the simulated time as `log_time`, so
//! Foxglove plots the signals against simulated time directly.
//!
//! A simulation hands over named columns (the first is the time in seconds, `time_s`) and rows;
//! the writer picks the format from the path's extension (or `--format`), writes atomically,
//! and for MCAP records a `hevis` metadata record with the command line.
//!
//! [`write_mcap`] writes several tables as channels of one MCAP file (an optimiser's front and
//! its hypervolume history, say), each row a JSON message with the `log_time` its caller gives.

use crate::output::format_float;
use crate::sweep::sink::{AtomicFile, Format};
use crate::UsageError;
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Writes a table of samples whose first column is the time in seconds.
///
/// `topic` names the MCAP channel (e.g. `/hevis/simulate/bump`); `info` goes into the metadata
/// record (e.g. `command_line`, `seed`).
pub fn write_series(
    path: &Path,
    format: Option<&str>,
    topic: &str,
    columns: &[&str],
    rows: &[Vec<f64>],
    info: &BTreeMap<String, String>,
) -> Result<()> {
    let format = Format::resolve(format, Some(path))?;
    if columns.first() != Some(&"time_s") {
        return Err(UsageError::new("a time series starts with the column time_s").into());
    }
    let mut file = AtomicFile::create(path)?;
    let target = path.display().to_string();
    match format {
        Format::Csv => {
            writeln!(file.file(), "{}", columns.join(","))
                .with_context(|| format!("writing {target}"))?;
            for row in rows {
                let line: Vec<String> = row
                    .iter()
                    .map(|&x| {
                        if x.is_nan() {
                            String::new()
                        } else {
                            format_float(x)
                        }
                    })
                    .collect();
                writeln!(file.file(), "{}", line.join(","))
                    .with_context(|| format!("writing {target}"))?;
            }
            file.commit()
        }
        Format::Mcap => {
            let mut log_times = Vec::with_capacity(rows.len());
            for row in rows {
                let time = row[0];
                if !(time >= 0.0 && time.is_finite()) {
                    return Err(anyhow::anyhow!("time {time} s cannot be an MCAP log_time"));
                }
                log_times.push((time * 1e9).round() as u64);
            }
            let channel = Channel {
                topic,
                schema_name: "hevis.series",
                columns,
                rows,
                log_times: &log_times,
            };
            write_mcap(file, &[channel], info)
        }
    }
}

/// One table of an MCAP file: a channel with a JSON schema and one message per row.
pub struct Channel<'a> {
    /// The channel's topic (e.g. `/hevis/optimize/suspension/front`).
    pub topic: &'a str,
    /// The schema's name (e.g. `hevis.series`).
    pub schema_name: &'a str,
    /// Column names, one JSON key each.
    pub columns: &'a [&'a str],
    /// Rows; non-finite values are written as null.
    pub rows: &'a [Vec<f64>],
    /// Each row's `log_time` (and `publish_time`) in nanoseconds.
    pub log_times: &'a [u64],
}

/// Writes tables as channels of one MCAP file, with a `hevis` metadata record holding `info`
/// and the version, and commits the file atomically.
pub fn write_mcap(
    file: AtomicFile,
    channels: &[Channel],
    info: &BTreeMap<String, String>,
) -> Result<()> {
    let target = file.target().display().to_string();
    let (inner, pending) = file.into_parts();
    let mut writer = mcap::WriteOptions::new()
        .library(format!("hevis {}", env!("CARGO_PKG_VERSION")))
        .create(inner)
        .with_context(|| format!("writing {target}"))?;
    let mut metadata = info.clone();
    metadata.insert(
        "hevis_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    let mut ids = Vec::with_capacity(channels.len());
    for table in channels {
        let properties: Vec<String> = table
            .columns
            .iter()
            .map(|c| {
                format!(
                    "{}:{{\"type\":[\"number\",\"null\"]}}",
                    serde_json::to_string(c).unwrap_or_default()
                )
            })
            .collect();
        let schema = format!(
            "{{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"type\":\"object\",\"properties\":{{{}}}}}",
            properties.join(",")
        );
        let schema_id = writer
            .add_schema(table.schema_name, "jsonschema", schema.as_bytes())
            .with_context(|| format!("writing {target}"))?;
        let channel = writer
            .add_channel(schema_id, table.topic, "json", &BTreeMap::new())
            .with_context(|| format!("writing {target}"))?;
        ids.push(channel);
    }
    writer
        .write_metadata(&mcap::records::Metadata {
            name: "hevis".to_string(),
            metadata,
        })
        .with_context(|| format!("writing {target}"))?;
    let mut number = ryu::Buffer::new();
    for (table, &channel) in channels.iter().zip(&ids) {
        let keys: Vec<String> = table
            .columns
            .iter()
            .map(|c| serde_json::to_string(c).unwrap_or_default())
            .collect();
        for (sequence, (row, &nanos)) in table.rows.iter().zip(table.log_times).enumerate() {
            let mut data = Vec::with_capacity(24 * row.len());
            data.push(b'{');
            for (c, (key, &value)) in keys.iter().zip(row).enumerate() {
                if c > 0 {
                    data.push(b',');
                }
                data.extend_from_slice(key.as_bytes());
                data.push(b':');
                if value.is_finite() {
                    data.extend_from_slice(number.format_finite(value).as_bytes());
                } else {
                    data.extend_from_slice(b"null");
                }
            }
            data.push(b'}');
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: sequence as u32,
                log_time: nanos,
                publish_time: nanos,
            };
            writer
                .write_to_known_channel(&header, &data)
                .with_context(|| format!("writing {target}"))?;
        }
    }
    writer
        .finish()
        .with_context(|| format!("finishing {target}"))?;
    pending.commit(writer.into_inner())
}
