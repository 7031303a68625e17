//! Time series and small tables for the commands that are not sweeps: CSV, MCAP with the
//! simulated time as `log_time`, so Foxglove plots the signals against simulated time directly,
//! or Parquet (nullable double columns, NaN as null; the topic and `info` as key-value
//! metadata).
//!
//! A simulation hands over named columns (the first is the time in seconds, `time_s`) and rows;
//! [`write_series`] writes them to a file (format from the extension or `--format`,
//! atomically; MCAP with a `hevis` metadata record) or as CSV to standard output.
//! [`write_mcap`] writes several tables as channels of one MCAP file (an optimiser's front and
//! its hypervolume history, say), each row a JSON message with the `log_time` its caller gives.
//! [`Table`] writes a one-off CSV table (a simulation's summary row) to any stream.

pub use super::field::Field;
use super::mcap::mcap_error;
use super::parquet::{write_fields, ColumnKind};
use super::{AtomicFile, Format};
use crate::error::{Result, SweepError};
use hevis_model::format_float;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Where a series goes.
#[derive(Clone, Copy, Debug)]
pub enum SeriesTarget<'a> {
    /// A file (`-o FILE`).
    File(&'a Path),
    /// CSV on standard output (`-o -`).
    Stdout,
}

/// Writes a table of samples whose first column is the time in seconds.
///
/// `topic` names the MCAP channel (e.g. `/hevis/simulate/bump`); `info` goes into the metadata
/// record (e.g. `command_line`, `seed`).
pub fn write_series(
    target: SeriesTarget,
    format: Option<&str>,
    topic: &str,
    columns: &[&str],
    rows: &[Vec<f64>],
    info: &BTreeMap<String, String>,
) -> Result<()> {
    if columns.first() != Some(&"time_s") {
        return Err(SweepError::Request(
            "a time series starts with the column time_s".to_string(),
        ));
    }
    let path = match target {
        SeriesTarget::File(path) => path,
        SeriesTarget::Stdout => {
            match Format::resolve(format, None)? {
                Format::Mcap => return Err(mcap_to_stdout()),
                Format::Parquet => return Err(parquet_to_stdout()),
                Format::Csv => {}
            }
            let stdout = std::io::stdout();
            return write_csv_rows(&mut stdout.lock(), columns, rows)
                .map_err(|e| SweepError::io("writing to standard output", e));
        }
    };
    let format = Format::resolve(format, Some(path))?;
    let mut file = AtomicFile::create(path)?;
    match format {
        Format::Csv => {
            write_csv_rows(file.file(), columns, rows)
                .map_err(|e| SweepError::io(format!("writing {}", path.display()), e))?;
            file.commit()
        }
        Format::Mcap => {
            let mut log_times = Vec::with_capacity(rows.len());
            for row in rows {
                let time = row[0];
                if !(time >= 0.0 && time.is_finite()) {
                    return Err(SweepError::Request(format!(
                        "time {time} s cannot be an MCAP log_time"
                    )));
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
        Format::Parquet => {
            let kinds: Vec<(&str, ColumnKind)> =
                columns.iter().map(|c| (*c, ColumnKind::Float)).collect();
            let fields: Vec<Vec<Field>> = rows
                .iter()
                .map(|row| row.iter().map(|&x| Field::Number(x)).collect())
                .collect();
            let mut info = info.clone();
            info.insert("topic".to_string(), topic.to_string());
            write_fields(file, &kinds, &fields, &info)
        }
    }
}

/// The error for MCAP asked of standard output.
pub fn mcap_to_stdout() -> SweepError {
    SweepError::Request(
        "--format mcap needs -o FILE.mcap (MCAP cannot stream to stdout)".to_string(),
    )
}

/// The error for Parquet asked of standard output.
pub fn parquet_to_stdout() -> SweepError {
    SweepError::Request(
        "--format parquet needs -o FILE.parquet (Parquet cannot stream to stdout)".to_string(),
    )
}

/// Rows as CSV lines with a header; NaN as an empty field.
fn write_csv_rows(out: &mut dyn Write, columns: &[&str], rows: &[Vec<f64>]) -> std::io::Result<()> {
    writeln!(out, "{}", columns.join(","))?;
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
        writeln!(out, "{}", line.join(","))?;
    }
    out.flush()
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
        .map_err(|e| mcap_error(format!("writing {target}"), e))?;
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
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        let channel = writer
            .add_channel(schema_id, table.topic, "json", &BTreeMap::new())
            .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        ids.push(channel);
    }
    writer
        .write_metadata(&mcap::records::Metadata {
            name: "hevis".to_string(),
            metadata,
        })
        .map_err(|e| mcap_error(format!("writing {target}"), e))?;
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
                .map_err(|e| mcap_error(format!("writing {target}"), e))?;
        }
    }
    writer
        .finish()
        .map_err(|e| mcap_error(format!("finishing {target}"), e))?;
    pending.commit(writer.into_inner())
}

/// A CSV table writer on any output stream: one header row, shortest-round-trip floats.
pub struct Table<W: Write> {
    writer: csv::Writer<W>,
}

impl<W: Write> Table<W> {
    /// Starts a table with the given header.
    pub fn new(out: W, header: &[&str]) -> Result<Self> {
        let mut writer = csv::WriterBuilder::new().from_writer(out);
        writer.write_record(header).map_err(table_error)?;
        Ok(Table { writer })
    }

    /// Writes one row of fields; floats are formatted shortest-round-trip.
    pub fn row(&mut self, fields: &[Field]) -> Result<()> {
        for field in fields {
            match field {
                Field::Number(x) => self.writer.write_field(format_float(*x)),
                Field::Text(s) => self.writer.write_field(s),
                Field::Empty => self.writer.write_field(""),
            }
            .map_err(table_error)?;
        }
        self.writer
            .write_record(None::<&[u8]>)
            .map_err(table_error)?;
        Ok(())
    }

    /// Flushes the table and returns the underlying stream.
    pub fn finish(self) -> Result<W> {
        self.writer
            .into_inner()
            .map_err(|e| SweepError::io("writing a table", e.into_error()))
    }
}

fn table_error(error: csv::Error) -> SweepError {
    match error.into_kind() {
        csv::ErrorKind::Io(e) => SweepError::io("writing a table", e),
        other => SweepError::Format(format!("writing a table: {other:?}")),
    }
}
