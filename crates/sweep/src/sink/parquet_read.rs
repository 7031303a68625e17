//! Reading Parquet back: a table's schema, key-value metadata and rows, for `hevis merge`, for
//! design files (`--design FILE.parquet`) and for the tests.

use super::parquet::{parquet_error, Chunk};
use crate::error::{Result, SweepError};
use arrow_array::cast::AsArray;
use arrow_array::{Array, Float64Array, Int64Array, RecordBatch};
use arrow_schema::{DataType, Schema, SchemaRef};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// A Parquet file read whole.
pub struct ParquetTable {
    /// The Arrow schema of the columns (the file's key-value metadata is not repeated in it).
    pub schema: SchemaRef,
    /// The file's key-value metadata, without the embedded Arrow schema.
    pub metadata: BTreeMap<String, String>,
    /// The rows, in record batches of at most one row group each.
    pub batches: Vec<RecordBatch>,
    /// Number of rows.
    pub rows: usize,
    /// Rows per row group, in order.
    pub row_groups: Vec<usize>,
}

/// Reads `path` whole; a file that is not Parquet is a [`SweepError::Format`] naming it.
pub fn read_table(path: &Path) -> Result<ParquetTable> {
    let reading = || format!("reading {}", path.display());
    let file = std::fs::File::open(path).map_err(|e| SweepError::io(reading(), e))?;
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| parquet_error(reading(), e))?;
    let file_metadata = builder.metadata().file_metadata();
    let metadata: BTreeMap<String, String> = file_metadata
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .filter(|kv| kv.key != "ARROW:schema")
                .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let row_groups: Vec<usize> = builder
        .metadata()
        .row_groups()
        .iter()
        .map(|g| g.num_rows() as usize)
        .collect();
    let schema = Arc::new(Schema::new(builder.schema().fields().clone()));
    let reader = builder
        .with_batch_size(super::parquet::ROW_GROUP_ROWS)
        .build()
        .map_err(|e| parquet_error(reading(), e))?;
    let mut batches = Vec::new();
    let mut rows = 0;
    for batch in reader {
        let batch = batch.map_err(|e| super::parquet::arrow_error(reading(), e))?;
        rows += batch.num_rows();
        batches.push(batch);
    }
    Ok(ParquetTable {
        schema,
        metadata,
        batches,
        rows,
        row_groups,
    })
}

/// The cells of a string or dictionary-of-strings column (`None` for a null).
pub fn strings(array: &dyn Array, name: &str) -> Result<Vec<Option<String>>> {
    let text = |values: &dyn Array| -> Result<Vec<Option<String>>> {
        match values.data_type() {
            DataType::Utf8 => {
                let a = values.as_string::<i32>();
                Ok((0..a.len())
                    .map(|r| a.is_valid(r).then(|| a.value(r).to_string()))
                    .collect())
            }
            DataType::LargeUtf8 => {
                let a = values.as_string::<i64>();
                Ok((0..a.len())
                    .map(|r| a.is_valid(r).then(|| a.value(r).to_string()))
                    .collect())
            }
            DataType::Utf8View => {
                let a = values.as_string_view();
                Ok((0..a.len())
                    .map(|r| a.is_valid(r).then(|| a.value(r).to_string()))
                    .collect())
            }
            other => Err(SweepError::Format(format!(
                "column {name}: {other} is not text"
            ))),
        }
    };
    match array.data_type() {
        DataType::Dictionary(..) => {
            let dictionary = array.as_any_dictionary();
            let values = text(dictionary.values().as_ref())?;
            let keys = dictionary.normalized_keys();
            Ok((0..array.len())
                .map(|r| {
                    if array.is_valid(r) {
                        values.get(keys[r]).cloned().flatten()
                    } else {
                        None
                    }
                })
                .collect())
        }
        _ => text(array),
    }
}

/// The cells of a numeric column as doubles (`None` for a null); integers are converted.
pub fn numbers(array: &dyn Array, name: &str) -> Result<Vec<Option<f64>>> {
    use arrow_array::types::{
        Float32Type, Float64Type, Int16Type, Int32Type, Int64Type, Int8Type, UInt16Type,
        UInt32Type, UInt64Type, UInt8Type,
    };
    macro_rules! convert {
        ($t:ty) => {{
            let a = array.as_primitive::<$t>();
            Ok((0..a.len())
                .map(|r| a.is_valid(r).then(|| a.value(r) as f64))
                .collect())
        }};
    }
    match array.data_type() {
        DataType::Float64 => convert!(Float64Type),
        DataType::Float32 => convert!(Float32Type),
        DataType::Int8 => convert!(Int8Type),
        DataType::Int16 => convert!(Int16Type),
        DataType::Int32 => convert!(Int32Type),
        DataType::Int64 => convert!(Int64Type),
        DataType::UInt8 => convert!(UInt8Type),
        DataType::UInt16 => convert!(UInt16Type),
        DataType::UInt32 => convert!(UInt32Type),
        DataType::UInt64 => convert!(UInt64Type),
        other => Err(SweepError::Format(format!(
            "column {name}: {other} is not a number"
        ))),
    }
}

/// The rows of a read [`RecordBatch`] column as a [`Chunk`] for a writer of the same schema.
pub(crate) fn chunk_of(array: &dyn Array, name: &str) -> Result<Chunk> {
    let valid = |array: &dyn Array| {
        (0..array.len())
            .map(|r| array.is_valid(r))
            .collect::<Vec<bool>>()
    };
    let unexpected = || {
        SweepError::Format(format!(
            "column {name}: type {} is not one hevis writes",
            array.data_type()
        ))
    };
    Ok(match array.data_type() {
        DataType::Float64 => {
            let a = array
                .as_any()
                .downcast_ref::<Float64Array>()
                .ok_or_else(unexpected)?;
            let ok = valid(a);
            let values = (0..a.len())
                .map(|r| if ok[r] { a.value(r) } else { 0.0 })
                .collect();
            Chunk::Float(values, Some(ok))
        }
        DataType::Int64 => {
            let a = array
                .as_any()
                .downcast_ref::<Int64Array>()
                .ok_or_else(unexpected)?;
            let ok = valid(a);
            let values = (0..a.len())
                .map(|r| if ok[r] { a.value(r) } else { 0 })
                .collect();
            Chunk::Whole(values, ok)
        }
        DataType::Utf8 | DataType::Dictionary(..) => Chunk::Text(strings(array, name)?),
        _ => return Err(unexpected()),
    })
}
