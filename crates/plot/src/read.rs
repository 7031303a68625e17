//! The other files hevis writes read into a [`Table`]: Parquet (through hevis-sweep's reader)
//! and MCAP (one JSON message per row on the table's channel). Numbers become `f64`, nulls NaN,
//! strings and dictionary columns text; the columns keep the file's order, and the title is the
//! command line of the file's metadata when it carries one.

use crate::table::{Column, Table};
use crate::Error;
use arrow_schema::DataType;
use serde::de::{Deserializer, MapAccess, Visitor};
use serde_json::Value;
use std::path::Path;

/// The metadata key both sinks write the reproducing command line under.
const COMMAND_LINE: &str = "command_line";

/// A table's file format, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// `.csv` (and any other extension): a header line, one row per design.
    Csv,
    /// `.parquet`.
    Parquet,
    /// `.mcap`.
    Mcap,
}

impl Source {
    /// The format of `path` by its extension; anything but `.parquet` and `.mcap` is CSV.
    pub fn from_path(path: &Path) -> Source {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("parquet") => Source::Parquet,
            Some("mcap") => Source::Mcap,
            _ => Source::Csv,
        }
    }
}

impl Table {
    /// Reads `path` as CSV, Parquet or MCAP by its extension ([`Source::from_path`]).
    pub fn read(path: &Path) -> Result<Table, Error> {
        match Source::from_path(path) {
            Source::Csv => Table::read_csv(path),
            Source::Parquet => Table::read_parquet(path),
            Source::Mcap => Table::read_mcap(path),
        }
    }

    /// Reads a Parquet file written by hevis; the title is its `command_line` metadata.
    pub fn read_parquet(path: &Path) -> Result<Table, Error> {
        use hevis_sweep::sink::parquet_read::{numbers, read_table, strings};
        let bad = |e: hevis_sweep::SweepError| Error::Read(one_line(&e.to_string()));
        let file = read_table(path).map_err(bad)?;
        let mut names = Vec::new();
        let mut columns = Vec::new();
        for (c, field) in file.schema.fields().iter().enumerate() {
            let name = field.name();
            let text = matches!(
                field.data_type(),
                DataType::Utf8
                    | DataType::LargeUtf8
                    | DataType::Utf8View
                    | DataType::Dictionary(..)
            );
            let column = if text {
                let mut cells = Vec::with_capacity(file.rows);
                for batch in &file.batches {
                    let part = strings(batch.column(c).as_ref(), name).map_err(bad)?;
                    cells.extend(part.into_iter().map(Option::unwrap_or_default));
                }
                Column::Text(cells)
            } else {
                let mut cells = Vec::with_capacity(file.rows);
                for batch in &file.batches {
                    let part = numbers(batch.column(c).as_ref(), name).map_err(|e| {
                        Error::Read(format!("{}: {}", path.display(), one_line(&e.to_string())))
                    })?;
                    cells.extend(part.into_iter().map(|v| v.unwrap_or(f64::NAN)));
                }
                Column::Numeric(cells)
            };
            names.push(name.clone());
            columns.push(column);
        }
        if names.is_empty() {
            return Err(Error::Read(format!("{}: no columns", path.display())));
        }
        let mut table = Table::new(names, columns)?;
        table.title = file.metadata.get(COMMAND_LINE).cloned();
        Ok(table)
    }

    /// Reads an MCAP file written by hevis: the messages on the channel of its first message
    /// (an optimisation's hypervolume history, on a channel of its own, is left out), the
    /// columns in the order of the first message's keys; the title is the `command_line` of
    /// the `hevis` metadata record.
    pub fn read_mcap(path: &Path) -> Result<Table, Error> {
        let bytes = std::fs::read(path)
            .map_err(|e| Error::Read(format!("cannot read {}: {e}", path.display())))?;
        let bad = |e: mcap::McapError| {
            Error::Read(format!(
                "{}: not an MCAP file hevis wrote ({})",
                path.display(),
                one_line(&e.to_string())
            ))
        };
        hevis_sweep::sink::mcap::check_chunk_sizes(&bytes)
            .map_err(|e| Error::Read(format!("{}: {e}", path.display())))?;
        let mut title = None;
        for record in mcap::read::LinearReader::new(&bytes).map_err(bad)? {
            if let mcap::records::Record::Metadata(m) = record.map_err(bad)? {
                if m.name == "hevis" {
                    title = m.metadata.get(COMMAND_LINE).cloned();
                }
            }
        }
        let mut names: Vec<String> = Vec::new();
        let mut cells: Vec<Vec<Value>> = Vec::new();
        let mut channel = None;
        for (row, message) in mcap::MessageStream::new(&bytes).map_err(bad)?.enumerate() {
            let message = message.map_err(bad)?;
            let id = *channel.get_or_insert(message.channel.id);
            if message.channel.id != id {
                continue;
            }
            let Ordered(pairs) = serde_json::from_slice(&message.data).map_err(|e| {
                Error::Read(format!(
                    "{}: message {row} is not a JSON object ({e})",
                    path.display()
                ))
            })?;
            if names.is_empty() {
                names = pairs.iter().map(|(k, _)| k.clone()).collect();
                cells = vec![Vec::new(); names.len()];
            }
            let n = cells[0].len();
            for (k, (key, value)) in pairs.into_iter().enumerate() {
                let c = if names.get(k) == Some(&key) {
                    k
                } else {
                    names.iter().position(|n| *n == key).ok_or_else(|| {
                        Error::Read(format!(
                            "{}: message {row} has a key '{key}' the first message has not",
                            path.display()
                        ))
                    })?
                };
                cells[c].push(value);
            }
            if let Some(c) = cells.iter().position(|col| col.len() != n + 1) {
                return Err(Error::Read(format!(
                    "{}: message {row} lacks '{}' or repeats a key",
                    path.display(),
                    names[c]
                )));
            }
        }
        if names.is_empty() {
            return Err(Error::Read(format!("{}: no messages", path.display())));
        }
        let columns = cells.into_iter().map(json_column).collect();
        let mut table = Table::new(names, columns)?;
        table.title = title;
        Ok(table)
    }
}

/// A column of JSON values: numbers when every value is a number or null (null is NaN), else
/// text (null is an empty cell, a number its JSON text).
fn json_column(values: Vec<Value>) -> Column {
    let number = |v: &Value| match v {
        Value::Null => Some(f64::NAN),
        Value::Number(x) => x.as_f64(),
        _ => None,
    };
    if let Some(v) = values.iter().map(number).collect::<Option<Vec<f64>>>() {
        return Column::Numeric(v);
    }
    Column::Text(
        values
            .into_iter()
            .map(|v| match v {
                Value::Null => String::new(),
                Value::String(s) => s,
                other => other.to_string(),
            })
            .collect(),
    )
}

/// An error message on one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A JSON object's members in the order they are written (serde_json's map sorts its keys).
struct Ordered(Vec<(String, Value)>);

impl<'de> serde::Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Members;
        impl<'de> Visitor<'de> for Members {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Ordered, A::Error> {
                let mut pairs = Vec::with_capacity(map.size_hint().unwrap_or(16));
                while let Some(pair) = map.next_entry::<String, Value>()? {
                    pairs.push(pair);
                }
                Ok(Ordered(pairs))
            }
        }
        d.deserialize_map(Members)
    }
}
