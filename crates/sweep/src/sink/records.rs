//! Small result tables of mixed text and number columns (a sensitivity study's indices, a
//! tolerance study's statistics) in any format: CSV on standard output or in a file, MCAP (one
//! JSON message per row on one channel, `log_time` the row index + 1 ms, the `hevis` metadata
//! record), or Parquet (typed columns, the metadata as key-value pairs).

use super::field::Field;
use super::mcap::{mcap_error, NANOS_PER_INDEX};
use super::parquet::{write_fields, ColumnKind};
use super::series::{mcap_to_stdout, parquet_to_stdout, SeriesTarget, Table};
use super::{AtomicFile, Format};
use crate::error::{Result, SweepError};
use std::collections::BTreeMap;
use std::io::Write;

/// A table to write: named, typed columns and rows of fields.
pub struct Records<'a> {
    /// The MCAP channel's topic (`/hevis/sensitivity/stack`).
    pub topic: &'a str,
    /// The MCAP schema's name (`hevis.sensitivity`).
    pub schema_name: &'a str,
    /// Column names and types.
    pub columns: &'a [(&'a str, ColumnKind)],
    /// The rows.
    pub rows: &'a [Vec<Field>],
    /// Metadata (command line, seed, ...); the version is added.
    pub info: &'a BTreeMap<String, String>,
}

/// Writes `records` to `target` in `format` (or the format the file's extension implies).
pub fn write_records(target: SeriesTarget, format: Option<&str>, records: &Records) -> Result<()> {
    let path = match target {
        SeriesTarget::Stdout => {
            match Format::resolve(format, None)? {
                Format::Mcap => return Err(mcap_to_stdout()),
                Format::Parquet => return Err(parquet_to_stdout()),
                Format::Csv => {}
            }
            let stdout = std::io::stdout();
            let mut out = stdout.lock();
            write_csv(&mut out, records)?;
            return out
                .flush()
                .map_err(|e| SweepError::io("writing to standard output", e));
        }
        SeriesTarget::File(path) => path,
    };
    let format = Format::resolve(format, Some(path))?;
    let mut file = AtomicFile::create(path)?;
    match format {
        Format::Csv => {
            write_csv(file.file(), records)?;
            file.commit()
        }
        Format::Parquet => write_fields(file, records.columns, records.rows, records.info),
        Format::Mcap => write_mcap(file, records),
    }
}

/// The rows as CSV with a header.
pub fn write_csv(out: &mut dyn Write, records: &Records) -> Result<()> {
    let names: Vec<&str> = records.columns.iter().map(|(n, _)| *n).collect();
    let mut table = Table::new(out, &names)?;
    for row in records.rows {
        let fields: Vec<Field> = row
            .iter()
            .zip(records.columns)
            .map(|(f, (_, kind))| match f {
                Field::Number(x) if x.is_nan() => Field::Empty,
                // a count is written as the whole number it is (`20000`, not `20000.0`)
                Field::Number(x)
                    if *kind == ColumnKind::Whole && x.fract() == 0.0 && x.abs() < 9.0e15 =>
                {
                    Field::Text(format!("{}", *x as i64))
                }
                Field::Number(x) => Field::Number(*x),
                Field::Text(t) => Field::Text(t.clone()),
                Field::Empty => Field::Empty,
            })
            .collect();
        table.row(&fields)?;
    }
    table.finish()?;
    Ok(())
}

fn json(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".to_string())
}

fn write_mcap(file: AtomicFile, records: &Records) -> Result<()> {
    let target = file.target().display().to_string();
    let (inner, pending) = file.into_parts();
    let context = || format!("writing {target}");
    let mut writer = mcap::WriteOptions::new()
        .library(format!("hevis {}", env!("CARGO_PKG_VERSION")))
        .create(inner)
        .map_err(|e| mcap_error(context(), e))?;
    let properties: Vec<String> = records
        .columns
        .iter()
        .map(|(name, kind)| {
            let kind = match kind {
                ColumnKind::Float | ColumnKind::Whole => "[\"number\",\"null\"]",
                ColumnKind::Text | ColumnKind::Category => "[\"string\",\"null\"]",
            };
            format!("{}:{{\"type\":{kind}}}", json(name))
        })
        .collect();
    let schema = format!(
        "{{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"type\":\"object\",\"properties\":{{{}}}}}",
        properties.join(",")
    );
    let schema_id = writer
        .add_schema(records.schema_name, "jsonschema", schema.as_bytes())
        .map_err(|e| mcap_error(context(), e))?;
    let channel = writer
        .add_channel(schema_id, records.topic, "json", &BTreeMap::new())
        .map_err(|e| mcap_error(context(), e))?;
    let mut metadata = records.info.clone();
    metadata.insert(
        "hevis_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    writer
        .write_metadata(&mcap::records::Metadata {
            name: "hevis".to_string(),
            metadata,
        })
        .map_err(|e| mcap_error(context(), e))?;
    let keys: Vec<String> = records.columns.iter().map(|(n, _)| json(n)).collect();
    let mut number = ryu::Buffer::new();
    for (r, row) in records.rows.iter().enumerate() {
        let mut data = Vec::with_capacity(24 * row.len());
        data.push(b'{');
        for (c, key) in keys.iter().enumerate() {
            if c > 0 {
                data.push(b',');
            }
            data.extend_from_slice(key.as_bytes());
            data.push(b':');
            match row.get(c).unwrap_or(&Field::Empty) {
                Field::Number(x) if x.is_finite() => {
                    data.extend_from_slice(number.format_finite(*x).as_bytes())
                }
                Field::Number(_) | Field::Empty => data.extend_from_slice(b"null"),
                Field::Text(t) => data.extend_from_slice(json(t).as_bytes()),
            }
        }
        data.push(b'}');
        let time = (r as u64 + 1) * NANOS_PER_INDEX;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: r as u32,
            log_time: time,
            publish_time: time,
        };
        writer
            .write_to_known_channel(&header, &data)
            .map_err(|e| mcap_error(context(), e))?;
    }
    writer
        .finish()
        .map_err(|e| mcap_error(format!("finishing {target}"), e))?;
    pending.commit(writer.into_inner())
}
