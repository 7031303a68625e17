//! Time series output for simulations: CSV, or MCAP with the simulated time as `log_time`, so
//! Foxglove plots the signals against simulated time directly.
//!
//! A simulation hands over named columns (the first is the time in seconds, `time_s`) and rows;
//! the writer picks the format from the path's extension (or `--format`), writes atomically,
//! and for MCAP records a `hevis` metadata record with the command line.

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
            let (inner, pending) = file.into_parts();
            let mut writer = mcap::WriteOptions::new()
                .library(format!("hevis {}", env!("CARGO_PKG_VERSION")))
                .create(inner)
                .with_context(|| format!("writing {target}"))?;
            let properties: Vec<String> = columns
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
                .add_schema("hevis.series", "jsonschema", schema.as_bytes())
                .with_context(|| format!("writing {target}"))?;
            let channel = writer
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .with_context(|| format!("writing {target}"))?;
            let mut metadata = info.clone();
            metadata.insert(
                "hevis_version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            );
            writer
                .write_metadata(&mcap::records::Metadata {
                    name: "hevis".to_string(),
                    metadata,
                })
                .with_context(|| format!("writing {target}"))?;
            let mut number = ryu::Buffer::new();
            for (sequence, row) in rows.iter().enumerate() {
                let time = row[0];
                if !(time >= 0.0 && time.is_finite()) {
                    return Err(anyhow::anyhow!("time {time} s cannot be an MCAP log_time"));
                }
                let nanos = (time * 1e9).round() as u64;
                let mut data = Vec::with_capacity(24 * row.len());
                data.push(b'{');
                for (c, (&name, &value)) in columns.iter().zip(row).enumerate() {
                    if c > 0 {
                        data.push(b',');
                    }
                    data.extend_from_slice(
                        serde_json::to_string(name).unwrap_or_default().as_bytes(),
                    );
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
            writer
                .finish()
                .with_context(|| format!("finishing {target}"))?;
            pending.commit(writer.into_inner())
        }
    }
}
