//! Designs as tables of points: read from a CSV or Parquet file (`--design FILE`), or made by a
//! study (the Saltelli samples of a sensitivity study, the builds of a tolerance study).
//!
//! A design file's columns name model inputs (the flags' names with `_`, as in a sweep's
//! table), its values are in the flags' units, and choice inputs hold names. Its rows are the
//! design points, in the file's order; every other input takes its flag's value, which must be
//! a constant (`plan` checks that). Each value is checked against its input's domain before
//! anything runs; an error names the file, the row (1 for the first row of data) and the
//! column. A CSV file has one header line; a Parquet file's number columns may be of any
//! integer or floating type, a choice column a string or dictionary column, and no cell may be
//! null.

use crate::error::{Result, SweepError};
use crate::sink::parquet_read::{numbers, read_table, strings};
use hevis_model::{Input, InputKind};
use sha2::{Digest, Sha256};
use std::path::Path;

/// A design given point by point: some inputs' values on every row.
#[derive(Clone, Debug, PartialEq)]
pub struct PointTable {
    /// Where the points come from, for messages and the command line (`design.csv`).
    pub source: String,
    /// The input (index into the model's inputs) of each column.
    pub columns: Vec<usize>,
    /// Number of rows.
    pub rows: usize,
    /// `rows × columns` values, row after row, in the flags' units (a choice's index).
    pub values: Vec<f64>,
    /// SHA-256 of the columns' names and every value's bits: the table's identity in a run's
    /// canonical spec, so shards of different tables never merge.
    pub digest: String,
}

impl PointTable {
    /// A table of `values` (row after row) for the inputs `columns`, each value checked
    /// against its input's domain; `row` names a row in messages (`row`, `sampled build`).
    pub fn new(
        source: impl Into<String>,
        row: &str,
        inputs: &[Input],
        columns: Vec<usize>,
        values: Vec<f64>,
    ) -> Result<PointTable> {
        let source = source.into();
        let width = columns.len();
        if width == 0 || values.is_empty() {
            return Err(SweepError::Design(format!("{source}: no design points")));
        }
        let rows = values.len() / width;
        for (k, &v) in values.iter().enumerate() {
            let input = &inputs[columns[k % width]];
            let at = || format!("{source}, {row} {}, column {}", k / width + 1, input.name);
            match input.kind {
                InputKind::Number(domain) if !domain.contains(v) => {
                    return Err(SweepError::Design(format!(
                        "{}: {v} is out of range: {} must be {}",
                        at(),
                        input.name,
                        domain.describe()
                    )))
                }
                InputKind::Choice(names) if !(v >= 0.0 && (v as usize) < names.len()) => {
                    return Err(SweepError::Design(format!("{}: no such choice", at())))
                }
                _ => {}
            }
        }
        let mut hasher = Sha256::new();
        for &c in &columns {
            hasher.update(inputs[c].name.as_bytes());
            hasher.update([0]);
        }
        for v in &values {
            hasher.update(v.to_bits().to_le_bytes());
        }
        let digest = hasher
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        Ok(PointTable {
            source,
            columns,
            rows,
            values,
            digest,
        })
    }

    /// The value of column `c` on row `r`.
    pub fn value(&self, r: usize, c: usize) -> f64 {
        self.values[r * self.columns.len() + c]
    }

    /// The column of input `i`, if the table has one.
    pub fn column_of(&self, i: usize) -> Option<usize> {
        self.columns.iter().position(|&c| c == i)
    }
}

/// Reads a design file (`.csv` or `.parquet`) for a model with `inputs`.
pub fn read(path: &Path, model: &str, inputs: &[Input]) -> Result<PointTable> {
    let source = path.display().to_string();
    let (names, cells) = match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => read_csv(path, &source)?,
        Some("parquet") => read_parquet(path, &source)?,
        _ => {
            return Err(SweepError::Request(format!(
                "--design {source}: expected a .csv or .parquet file"
            )))
        }
    };
    let mut columns = Vec::with_capacity(names.len());
    for name in &names {
        let i = inputs.iter().position(|i| i.name == name).ok_or_else(|| {
            SweepError::Design(format!(
                "{source}: unknown column '{name}': the {model} model's inputs are {}",
                inputs.iter().map(|i| i.name).collect::<Vec<_>>().join(", ")
            ))
        })?;
        if columns.contains(&i) {
            return Err(SweepError::Design(format!(
                "{source}: column '{name}' given twice"
            )));
        }
        columns.push(i);
    }
    let width = names.len();
    let mut values = Vec::with_capacity(cells.len());
    for (k, cell) in cells.into_iter().enumerate() {
        let input = &inputs[columns[k % width]];
        let at = || format!("{source}, row {}, column {}", k / width + 1, input.name);
        let value = match (cell, input.kind) {
            (Cell::Empty, _) => return Err(SweepError::Design(format!("{}: empty", at()))),
            (Cell::Number(v), InputKind::Number(_)) => v,
            (Cell::Text(t), InputKind::Number(_)) => match t.trim().parse::<f64>() {
                Ok(v) if !v.is_nan() => v,
                _ => {
                    return Err(SweepError::Design(format!(
                        "{}: '{t}' is not a number",
                        at()
                    )))
                }
            },
            (Cell::Text(t), InputKind::Choice(choices)) => {
                match choices.iter().position(|c| *c == t.trim()) {
                    Some(k) => k as f64,
                    None => {
                        return Err(SweepError::Design(format!(
                            "{}: unknown value '{t}' (expected one of {})",
                            at(),
                            choices.join(", ")
                        )))
                    }
                }
            }
            (Cell::Number(v), InputKind::Choice(choices)) => {
                return Err(SweepError::Design(format!(
                    "{}: {v} is not a name (expected one of {})",
                    at(),
                    choices.join(", ")
                )))
            }
        };
        values.push(value);
    }
    PointTable::new(source, "row", inputs, columns, values)
}

/// A cell as read, before it meets its input.
enum Cell {
    Number(f64),
    Text(String),
    Empty,
}

fn read_csv(path: &Path, source: &str) -> Result<(Vec<String>, Vec<Cell>)> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .map_err(|e| csv_error(source, e))?;
    let names: Vec<String> = reader
        .headers()
        .map_err(|e| csv_error(source, e))?
        .iter()
        .map(|n| n.trim().to_string())
        .collect();
    if names.iter().all(String::is_empty) {
        return Err(SweepError::Design(format!("{source}: no header line")));
    }
    let mut cells = Vec::new();
    for (r, record) in reader.records().enumerate() {
        let record = record.map_err(|e| csv_error(source, e))?;
        if record.len() != names.len() {
            return Err(SweepError::Design(format!(
                "{source}, row {}: {} fields, the header has {}",
                r + 1,
                record.len(),
                names.len()
            )));
        }
        cells.extend(record.iter().map(|t| {
            if t.trim().is_empty() {
                Cell::Empty
            } else {
                Cell::Text(t.to_string())
            }
        }));
    }
    Ok((names, cells))
}

fn csv_error(source: &str, error: csv::Error) -> SweepError {
    match error.into_kind() {
        csv::ErrorKind::Io(e) if e.kind() == std::io::ErrorKind::NotFound => {
            SweepError::Request(format!("--design {source}: no such file"))
        }
        csv::ErrorKind::Io(e) => SweepError::io(format!("reading {source}"), e),
        other => SweepError::Design(format!("{source}: {other:?}")),
    }
}

fn read_parquet(path: &Path, source: &str) -> Result<(Vec<String>, Vec<Cell>)> {
    if !path.exists() {
        return Err(SweepError::Request(format!(
            "--design {source}: no such file"
        )));
    }
    let table = read_table(path).map_err(|e| match e {
        SweepError::Format(why) => SweepError::Design(why),
        other => other,
    })?;
    let names: Vec<String> = table
        .schema
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    let mut columns: Vec<Vec<Cell>> = (0..names.len()).map(|_| Vec::new()).collect();
    for batch in &table.batches {
        for (c, array) in batch.columns().iter().enumerate() {
            let name = &names[c];
            let cells: Vec<Cell> = match numbers(array.as_ref(), name) {
                Ok(values) => values
                    .into_iter()
                    .map(|v| v.map_or(Cell::Empty, Cell::Number))
                    .collect(),
                Err(_) => strings(array.as_ref(), name)
                    .map_err(|_| {
                        SweepError::Design(format!(
                            "{source}, column {name}: a {} column holds neither numbers nor names",
                            array.data_type()
                        ))
                    })?
                    .into_iter()
                    .map(|t| t.map_or(Cell::Empty, Cell::Text))
                    .collect(),
            };
            columns[c].extend(cells);
        }
    }
    let mut cells = Vec::with_capacity(table.rows * names.len());
    let mut iters: Vec<_> = columns.into_iter().map(Vec::into_iter).collect();
    for _ in 0..table.rows {
        for it in iters.iter_mut() {
            cells.push(it.next().unwrap_or(Cell::Empty));
        }
    }
    Ok((names, cells))
}
