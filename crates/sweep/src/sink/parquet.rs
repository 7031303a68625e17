//! Parquet: typed columns, zstd-compressed, for the tools that read tables fastest (pyarrow,
//! polars, DuckDB, Spark).
//!
//! - Number inputs are `double` columns without nulls; outputs are nullable `double` columns, an
//!   output that does not apply (empty in CSV, null in MCAP) being a null, never a NaN; choice
//!   inputs are dictionary-encoded strings (Arrow `dictionary<int32, utf8>`, so pyarrow reads
//!   them as dictionaries and polars as categoricals); `status` is a string column.
//! - Each column carries its help text as the field metadata `description`, as the MCAP schema
//!   does; the file's key-value metadata carries what the MCAP `hevis` record carries
//!   (`hevis_version`, `command_line`, `spec`, `spec_hash`, `seed`, `shard`, `range_start`,
//!   `range_end`, `total`) beside the Arrow schema.
//! - Compression is zstd at level 3 for every column; dictionary encoding is on (it makes a
//!   design's repeated inputs nearly free).
//! - Row groups hold [`ROW_GROUP_ROWS`] rows (the last one the rest), counted from the file's
//!   first row, and each row group is written as one record batch. The bytes therefore depend
//!   only on the rows, not on the engine's blocks, the thread count or where shards were cut:
//!   `hevis merge` decodes the shards and writes their rows again with the same chunking, and
//!   gets the unsharded file byte for byte (tested for boundaries on and off row groups). The
//!   writer's `created_by` is the parquet crate's version and there is no timestamp, so a
//!   build of hevis always writes the same bytes for the same table.

use super::field::Field;
use super::mcap::RunInfo;
use super::{AtomicFile, Block, BlockWriter, Encoder, Layout, PendingRename, Source};
use crate::error::{Result, SweepError};
use arrow_array::types::Int32Type;
use arrow_array::{
    ArrayRef, DictionaryArray, Float64Array, Int32Array, Int64Array, RecordBatch, StringArray,
};
use arrow_buffer::NullBuffer;
use arrow_schema::{DataType, Field as ArrowField, Schema, SchemaRef};
use hevis_model::{InputKind, Model};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::sync::Arc;

/// Rows per row group (and per record batch), counted from the file's first row: 64 blocks of
/// the engine's 1024 rows, about 30 MB of a 55-column table before compression.
pub const ROW_GROUP_ROWS: usize = 65_536;

/// zstd level: 3 is zstd's own default, about as small as 9 for full-precision doubles and
/// several times faster.
const ZSTD_LEVEL: i32 = 3;

/// A parquet library error with what was being done.
pub(crate) fn parquet_error(
    context: impl Into<String>,
    error: parquet::errors::ParquetError,
) -> SweepError {
    match error {
        parquet::errors::ParquetError::External(e) => match e.downcast::<std::io::Error>() {
            Ok(io) => SweepError::io(context, *io),
            Err(other) => SweepError::Format(format!("{}: {other}", context.into())),
        },
        other => SweepError::Format(format!("{}: {other}", context.into())),
    }
}

/// An Arrow library error with what was being done.
pub(crate) fn arrow_error(
    context: impl Into<String>,
    error: arrow_schema::ArrowError,
) -> SweepError {
    match error {
        arrow_schema::ArrowError::IoError(_, e) => SweepError::io(context, e),
        other => SweepError::Format(format!("{}: {other}", context.into())),
    }
}

/// The type of a column of a table that is not a sweep (a front, a series, a summary).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// A nullable double (NaN and [`Field::Empty`] are null).
    Float,
    /// A nullable 64-bit integer (counts: a rank, a generation).
    Whole,
    /// A nullable string.
    Text,
    /// A dictionary-encoded nullable string (a name repeated on many rows).
    Category,
}

/// The Arrow schema of a sweep's layout.
pub fn sweep_schema(model: &dyn Model, layout: &Layout) -> SchemaRef {
    let fields: Vec<ArrowField> = layout
        .names
        .iter()
        .zip(&layout.sources)
        .map(|(name, source)| {
            let (data_type, nullable, help) = match *source {
                Source::Input(i, InputKind::Choice(_)) => {
                    (dictionary(), false, model.inputs()[i].help)
                }
                Source::Input(i, InputKind::Number(_)) => {
                    (DataType::Float64, false, model.inputs()[i].help)
                }
                Source::Output(j) => (DataType::Float64, true, model.outputs()[j].help),
                Source::Status => (
                    DataType::Utf8,
                    false,
                    "ok, a note on a legitimate empty output, or why the point failed",
                ),
                Source::Extra(k) => {
                    let extra = &layout.extras[k];
                    let data_type = if extra.whole {
                        DataType::Int64
                    } else {
                        DataType::Float64
                    };
                    (data_type, true, extra.help)
                }
            };
            let field = ArrowField::new(*name, data_type, nullable);
            if help.is_empty() {
                field
            } else {
                field.with_metadata([("description", help)])
            }
        })
        .collect();
    Arc::new(Schema::new(fields))
}

fn dictionary() -> DataType {
    DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8))
}

/// One column's rows of a block, as the encoder hands them to the writer.
pub enum Chunk {
    /// Doubles; `valid` is `None` for a column without nulls.
    Float(Vec<f64>, Option<Vec<bool>>),
    /// Integers with their validity.
    Whole(Vec<i64>, Vec<bool>),
    /// Indices into the column's fixed dictionary (a choice's names).
    Keys(Vec<i32>),
    /// Strings (`None` is null), for a text column or a dictionary column to intern.
    Text(Vec<Option<String>>),
}

/// Turns a block of rows into one [`Chunk`] per column, in parallel with the other blocks.
pub struct ParquetEncoder {
    layout: Layout,
}

impl ParquetEncoder {
    /// An encoder for `layout`.
    pub fn new(layout: Layout) -> ParquetEncoder {
        ParquetEncoder { layout }
    }
}

impl Encoder for ParquetEncoder {
    type Encoded = Vec<Chunk>;

    fn encode(&self, block: &Block) -> Vec<Chunk> {
        let rows = block.rows();
        let width = self.layout.width();
        let value = |r: usize, k: usize| block.values[r * width + k];
        self.layout
            .sources
            .iter()
            .map(|source| match *source {
                Source::Input(i, InputKind::Choice(_)) => {
                    Chunk::Keys((0..rows).map(|r| value(r, i) as i32).collect())
                }
                Source::Input(i, InputKind::Number(_)) => {
                    Chunk::Float((0..rows).map(|r| value(r, i)).collect(), None)
                }
                Source::Output(j) => {
                    let k = self.layout.inputs + j;
                    let valid: Vec<bool> = (0..rows).map(|r| !value(r, k).is_nan()).collect();
                    let values = (0..rows)
                        .map(|r| if valid[r] { value(r, k) } else { 0.0 })
                        .collect();
                    Chunk::Float(values, Some(valid))
                }
                Source::Status => Chunk::Text(
                    block
                        .status
                        .iter()
                        .map(|s| Some(s.as_text().to_string()))
                        .collect(),
                ),
                Source::Extra(e) => {
                    let k = self.layout.inputs + self.layout.outputs + e;
                    let valid: Vec<bool> = (0..rows).map(|r| !value(r, k).is_nan()).collect();
                    if self.layout.extras[e].whole {
                        // A count is a whole number; the driver stores it as a double.
                        let values = (0..rows)
                            .map(|r| if valid[r] { value(r, k) as i64 } else { 0 })
                            .collect();
                        Chunk::Whole(values, valid)
                    } else {
                        let values = (0..rows)
                            .map(|r| if valid[r] { value(r, k) } else { 0.0 })
                            .collect();
                        Chunk::Float(values, Some(valid))
                    }
                }
            })
            .collect()
    }
}

/// The rows of one column waiting for their row group.
enum Column {
    Float {
        values: Vec<f64>,
        valid: Option<Vec<bool>>,
    },
    Whole {
        values: Vec<i64>,
        valid: Vec<bool>,
    },
    Dictionary {
        keys: Vec<i32>,
        valid: Vec<bool>,
        names: Vec<String>,
        index: HashMap<String, i32>,
    },
    Text {
        values: Vec<Option<String>>,
    },
}

impl Column {
    /// An empty column for a field of `schema`; a dictionary column starts with `names`.
    fn for_field(field: &ArrowField, names: &[&str]) -> Result<Column> {
        Ok(match field.data_type() {
            DataType::Float64 => Column::Float {
                values: Vec::new(),
                valid: field.is_nullable().then(Vec::new),
            },
            DataType::Int64 => Column::Whole {
                values: Vec::new(),
                valid: Vec::new(),
            },
            DataType::Utf8 => Column::Text { values: Vec::new() },
            DataType::Dictionary(key, value)
                if **key == DataType::Int32 && **value == DataType::Utf8 =>
            {
                let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
                let index = names
                    .iter()
                    .enumerate()
                    .map(|(k, n)| (n.clone(), k as i32))
                    .collect();
                Column::Dictionary {
                    keys: Vec::new(),
                    valid: Vec::new(),
                    names,
                    index,
                }
            }
            other => {
                return Err(SweepError::Format(format!(
                    "column {}: hevis writes no Parquet column of type {other}",
                    field.name()
                )))
            }
        })
    }

    fn len(&self) -> usize {
        match self {
            Column::Float { values, .. } => values.len(),
            Column::Whole { values, .. } => values.len(),
            Column::Dictionary { keys, .. } => keys.len(),
            Column::Text { values } => values.len(),
        }
    }

    fn append(&mut self, chunk: Chunk, name: &str) -> Result<()> {
        let mismatch = || SweepError::Format(format!("column {name}: rows of the wrong type"));
        match (self, chunk) {
            (Column::Float { values, valid }, Chunk::Float(v, ok)) => {
                match (valid, ok) {
                    (Some(valid), Some(ok)) => valid.extend(ok),
                    (Some(valid), None) => valid.extend(std::iter::repeat_n(true, v.len())),
                    (None, None) => {}
                    (None, Some(ok)) => {
                        if ok.iter().any(|o| !o) {
                            return Err(SweepError::Format(format!(
                                "column {name}: a null in a column without nulls"
                            )));
                        }
                    }
                }
                values.extend(v);
            }
            (Column::Whole { values, valid }, Chunk::Whole(v, ok)) => {
                values.extend(v);
                valid.extend(ok);
            }
            (Column::Dictionary { keys, valid, .. }, Chunk::Keys(k)) => {
                valid.extend(std::iter::repeat_n(true, k.len()));
                keys.extend(k);
            }
            (
                Column::Dictionary {
                    keys,
                    valid,
                    names,
                    index,
                },
                Chunk::Text(texts),
            ) => {
                for text in texts {
                    match text {
                        Some(t) => {
                            let next = names.len() as i32;
                            let key = *index.entry(t.clone()).or_insert_with(|| {
                                names.push(t);
                                next
                            });
                            keys.push(key);
                            valid.push(true);
                        }
                        None => {
                            keys.push(0);
                            valid.push(false);
                        }
                    }
                }
            }
            (Column::Text { values }, Chunk::Text(texts)) => values.extend(texts),
            _ => return Err(mismatch()),
        }
        Ok(())
    }

    /// The first `n` rows as an Arrow array, removed from the buffer.
    fn take(&mut self, n: usize, nullable: bool) -> ArrayRef {
        let nulls = |valid: Vec<bool>| nullable.then(|| NullBuffer::from(valid));
        match self {
            Column::Float { values, valid } => {
                let v: Vec<f64> = values.drain(..n).collect();
                let ok = valid
                    .as_mut()
                    .map(|valid| valid.drain(..n).collect::<Vec<bool>>());
                Arc::new(Float64Array::new(v.into(), ok.and_then(nulls)))
            }
            Column::Whole { values, valid } => {
                let v: Vec<i64> = values.drain(..n).collect();
                let ok: Vec<bool> = valid.drain(..n).collect();
                Arc::new(Int64Array::new(v.into(), nulls(ok)))
            }
            Column::Dictionary {
                keys, valid, names, ..
            } => {
                let k: Vec<i32> = keys.drain(..n).collect();
                let ok: Vec<bool> = valid.drain(..n).collect();
                let keys = Int32Array::new(k.into(), nulls(ok));
                let values: ArrayRef = Arc::new(StringArray::from_iter_values(names.iter()));
                Arc::new(
                    DictionaryArray::<Int32Type>::try_new(keys, values)
                        .expect("every key indexes the column's names"),
                )
            }
            Column::Text { values } => {
                let v: Vec<Option<String>> = values.drain(..n).collect();
                Arc::new(StringArray::from(v))
            }
        }
    }
}

/// Writes a Parquet file of a fixed schema, row group by row group of [`ROW_GROUP_ROWS`] rows,
/// atomically.
pub struct ParquetWriter {
    writer: ArrowWriter<BufWriter<File>>,
    pending: PendingRename,
    schema: SchemaRef,
    columns: Vec<Column>,
}

impl ParquetWriter {
    /// Starts `file` with `schema`, its dictionary columns' fixed names (`names[c]`, empty for a
    /// column that interns its strings) and the key-value metadata `metadata`.
    pub fn create(
        file: AtomicFile,
        schema: SchemaRef,
        names: &[Vec<&str>],
        metadata: &BTreeMap<String, String>,
    ) -> Result<ParquetWriter> {
        let (inner, pending) = file.into_parts();
        let target = pending.target().display().to_string();
        let columns = schema
            .fields()
            .iter()
            .enumerate()
            .map(|(c, f)| Column::for_field(f, names.get(c).map(Vec::as_slice).unwrap_or(&[])))
            .collect::<Result<Vec<_>>>()?;
        let props = WriterProperties::builder()
            .set_compression(Compression::ZSTD(
                ZstdLevel::try_new(ZSTD_LEVEL).expect("a valid zstd level"),
            ))
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_key_value_metadata(Some(
                metadata
                    .iter()
                    .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
                    .collect(),
            ))
            .build();
        let writer = ArrowWriter::try_new(inner, schema.clone(), Some(props))
            .map_err(|e| parquet_error(format!("writing {target}"), e))?;
        Ok(ParquetWriter {
            writer,
            pending,
            schema,
            columns,
        })
    }

    /// A writer for a sweep's rows: the layout's schema, the choices' names as dictionaries and
    /// the run's metadata.
    pub fn for_sweep(
        file: AtomicFile,
        model: &dyn Model,
        layout: &Layout,
        info: &RunInfo,
    ) -> Result<ParquetWriter> {
        ParquetWriter::for_layout(file, model, layout, &info.metadata())
    }

    /// A writer for rows of `layout` (a sweep's, or an optimiser's with its extra columns) with
    /// the key-value metadata `metadata`.
    pub fn for_layout(
        file: AtomicFile,
        model: &dyn Model,
        layout: &Layout,
        metadata: &BTreeMap<String, String>,
    ) -> Result<ParquetWriter> {
        let names: Vec<Vec<&str>> = layout
            .sources
            .iter()
            .map(|s| match *s {
                Source::Input(_, InputKind::Choice(names)) => names.to_vec(),
                _ => Vec::new(),
            })
            .collect();
        ParquetWriter::create(file, sweep_schema(model, layout), &names, metadata)
    }

    /// Appends rows, one chunk per column, writing every row group that is complete.
    pub fn append(&mut self, chunks: Vec<Chunk>) -> Result<()> {
        if chunks.len() != self.columns.len() {
            return Err(SweepError::Format(format!(
                "{} columns of rows for a table of {}",
                chunks.len(),
                self.columns.len()
            )));
        }
        for (c, chunk) in chunks.into_iter().enumerate() {
            self.columns[c].append(chunk, self.schema.field(c).name())?;
        }
        let rows = self.columns.first().map_or(0, Column::len);
        if self.columns.iter().any(|c| c.len() != rows) {
            return Err(SweepError::Format(
                "columns of different lengths".to_string(),
            ));
        }
        while self.buffered() >= ROW_GROUP_ROWS {
            self.write_group(ROW_GROUP_ROWS)?;
        }
        Ok(())
    }

    fn buffered(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    fn write_group(&mut self, rows: usize) -> Result<()> {
        let target = self.pending.target().display().to_string();
        let arrays: Vec<ArrayRef> = self
            .columns
            .iter_mut()
            .zip(self.schema.fields())
            .map(|(c, f)| c.take(rows, f.is_nullable()))
            .collect();
        let batch = RecordBatch::try_new(self.schema.clone(), arrays)
            .map_err(|e| arrow_error(format!("writing {target}"), e))?;
        self.writer
            .write(&batch)
            .map_err(|e| parquet_error(format!("writing {target}"), e))?;
        self.writer
            .flush()
            .map_err(|e| parquet_error(format!("writing {target}"), e))
    }

    /// Writes the last row group and the footer, and renames the file into place.
    pub fn close(mut self) -> Result<()> {
        let rest = self.buffered();
        if rest > 0 {
            self.write_group(rest)?;
        }
        let target = self.pending.target().display().to_string();
        let file = self
            .writer
            .into_inner()
            .map_err(|e| parquet_error(format!("finishing {target}"), e))?;
        self.pending.commit(file)
    }
}

impl BlockWriter<Vec<Chunk>> for ParquetWriter {
    fn write(&mut self, encoded: Vec<Chunk>) -> Result<()> {
        self.append(encoded)
    }

    fn finish(self: Box<Self>) -> Result<()> {
        (*self).close()
    }
}

/// Writes a small table (a front, a series, a summary) of typed columns to `file`, with the
/// key-value metadata `info` and the version, atomically. A [`Field::Number`] that is NaN, or a
/// [`Field::Empty`], is a null; a whole-number column takes numbers or decimal text.
pub fn write_fields(
    file: AtomicFile,
    columns: &[(&str, ColumnKind)],
    rows: &[Vec<Field>],
    info: &BTreeMap<String, String>,
) -> Result<()> {
    let target = file.target().display().to_string();
    let fields: Vec<ArrowField> = columns
        .iter()
        .map(|(name, kind)| {
            let data_type = match kind {
                ColumnKind::Float => DataType::Float64,
                ColumnKind::Whole => DataType::Int64,
                ColumnKind::Text => DataType::Utf8,
                ColumnKind::Category => dictionary(),
            };
            ArrowField::new(*name, data_type, true)
        })
        .collect();
    let mut metadata = info.clone();
    metadata.insert(
        "hevis_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    let mut writer = ParquetWriter::create(file, Arc::new(Schema::new(fields)), &[], &metadata)?;
    for start in (0..rows.len()).step_by(ROW_GROUP_ROWS) {
        let part = &rows[start..(start + ROW_GROUP_ROWS).min(rows.len())];
        let mut chunks = Vec::with_capacity(columns.len());
        for (c, (name, kind)) in columns.iter().enumerate() {
            let cells = part.iter().map(|row| row.get(c).unwrap_or(&Field::Empty));
            let bad = |what: &str| {
                SweepError::Format(format!(
                    "{target}: column {name}: {what} in a {kind:?} column"
                ))
            };
            chunks.push(match kind {
                ColumnKind::Float => {
                    let mut values = Vec::with_capacity(part.len());
                    let mut valid = Vec::with_capacity(part.len());
                    for cell in cells {
                        match cell {
                            Field::Number(x) if !x.is_nan() => {
                                values.push(*x);
                                valid.push(true);
                            }
                            Field::Number(_) | Field::Empty => {
                                values.push(0.0);
                                valid.push(false);
                            }
                            Field::Text(_) => return Err(bad("text")),
                        }
                    }
                    Chunk::Float(values, Some(valid))
                }
                ColumnKind::Whole => {
                    let mut values = Vec::with_capacity(part.len());
                    let mut valid = Vec::with_capacity(part.len());
                    for cell in cells {
                        let value = match cell {
                            Field::Number(x) if x.is_finite() && x.fract() == 0.0 => {
                                Some(*x as i64)
                            }
                            Field::Number(x) if x.is_nan() => None,
                            Field::Text(t) => {
                                Some(t.parse::<i64>().map_err(|_| bad("non-integer text"))?)
                            }
                            Field::Empty => None,
                            Field::Number(_) => return Err(bad("a fraction")),
                        };
                        values.push(value.unwrap_or(0));
                        valid.push(value.is_some());
                    }
                    Chunk::Whole(values, valid)
                }
                ColumnKind::Text | ColumnKind::Category => Chunk::Text(
                    cells
                        .map(|cell| match cell {
                            Field::Text(t) => Some(t.clone()),
                            Field::Number(x) => Some(hevis_model::format_float(*x)),
                            Field::Empty => None,
                        })
                        .collect(),
                ),
            });
        }
        writer.append(chunks)?;
    }
    writer.close()
}
