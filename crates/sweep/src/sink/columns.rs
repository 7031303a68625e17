//! Columns in memory: a run's table as one vector per column, for the bindings (the Python
//! package's `hevis.sweep`) and for Rust callers that want the table without a file.
//!
//! A number column holds the very doubles the CSV sink formats (an empty cell is NaN, so a CSV
//! read back with a correctly rounding parser gives the same bits; a driver's extra column, such
//! as an optimiser's rank, holds its counts as whole doubles); a text column (a choice input,
//! the status) holds one code per row into its list of distinct texts, in order of first
//! appearance for the status and in the choice's own order for a choice. Blocks are encoded in
//! parallel like every sink's and appended in index order, so the columns do not depend on the
//! thread count either.
//!
//! A run can be stopped between blocks ([`ColumnWriter::stop_flag`]): the next block handed to
//! the writer after the flag is set ends the run with [`interrupted`], which the caller that
//! set the flag recognises with [`is_interrupted`].

use super::{Block, BlockWriter, Encoder, Layout, Source};
use crate::engine::{self, Run};
use crate::error::{Result, SweepError};
use hevis_model::InputKind;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// One column of a table in memory.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Numbers: an input in its flag's unit, an output in its column's unit (NaN when empty).
    Numbers(Vec<f64>),
    /// Texts: `codes[row]` indexes `texts`.
    Text {
        /// One code per row.
        codes: Vec<u32>,
        /// The distinct texts.
        texts: Vec<String>,
    },
}

impl Column {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::Numbers(v) => v.len(),
            Column::Text { codes, .. } => codes.len(),
        }
    }

    /// Whether the column has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The text of row `r` (`None` for a number column).
    pub fn text(&self, r: usize) -> Option<&str> {
        match self {
            Column::Numbers(_) => None,
            Column::Text { codes, texts } => Some(texts[codes[r] as usize].as_str()),
        }
    }
}

/// A table in memory: the run's columns, in layout order.
#[derive(Clone, Debug, PartialEq)]
pub struct Columns {
    /// Column names.
    pub names: Vec<&'static str>,
    /// Their values.
    pub columns: Vec<Column>,
}

impl Columns {
    /// An empty table with the columns of `layout`, room reserved for `rows`.
    fn new(layout: &Layout, rows: usize) -> Columns {
        let columns = layout
            .sources
            .iter()
            .map(|source| match source {
                Source::Input(_, InputKind::Choice(names)) => Column::Text {
                    codes: Vec::with_capacity(rows),
                    texts: names.iter().map(|n| n.to_string()).collect(),
                },
                Source::Input(_, InputKind::Number(_)) | Source::Output(_) | Source::Extra(_) => {
                    Column::Numbers(Vec::with_capacity(rows))
                }
                Source::Status => Column::Text {
                    codes: Vec::with_capacity(rows),
                    texts: Vec::new(),
                },
            })
            .collect();
        Columns {
            names: layout.names.clone(),
            columns,
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// The column called `name`.
    pub fn get(&self, name: &str) -> Option<&Column> {
        self.names
            .iter()
            .position(|n| *n == name)
            .map(|k| &self.columns[k])
    }
}

/// One block's part of a column.
pub enum Chunk {
    /// Numbers.
    Numbers(Vec<f64>),
    /// Codes of a choice (its own indices).
    Choice(Vec<u32>),
    /// The status: codes into the block's own distinct texts.
    Status {
        /// One code per row.
        codes: Vec<u32>,
        /// The block's distinct texts, in order of first appearance.
        texts: Vec<String>,
    },
}

/// Encodes blocks as column chunks.
pub struct ColumnEncoder {
    layout: Layout,
}

impl ColumnEncoder {
    /// An encoder for `layout`.
    pub fn new(layout: Layout) -> ColumnEncoder {
        ColumnEncoder { layout }
    }
}

impl Encoder for ColumnEncoder {
    type Encoded = Vec<Chunk>;

    fn encode(&self, block: &Block) -> Vec<Chunk> {
        let width = self.layout.width();
        let rows = block.rows();
        let column =
            |k: usize| -> Vec<f64> { (0..rows).map(|r| block.values[r * width + k]).collect() };
        self.layout
            .sources
            .iter()
            .map(|source| match *source {
                Source::Input(i, InputKind::Number(_)) => Chunk::Numbers(column(i)),
                Source::Input(i, InputKind::Choice(_)) => {
                    Chunk::Choice(column(i).into_iter().map(|v| v as u32).collect())
                }
                Source::Output(j) => Chunk::Numbers(column(self.layout.inputs + j)),
                Source::Extra(k) => {
                    Chunk::Numbers(column(self.layout.inputs + self.layout.outputs + k))
                }
                Source::Status => {
                    let mut texts: Vec<String> = Vec::new();
                    let codes = block
                        .status
                        .iter()
                        .map(|status| {
                            let text = status.as_text();
                            match texts.iter().position(|t| t == text) {
                                Some(k) => k as u32,
                                None => {
                                    texts.push(text.to_string());
                                    (texts.len() - 1) as u32
                                }
                            }
                        })
                        .collect();
                    Chunk::Status { codes, texts }
                }
            })
            .collect()
    }
}

/// The error that ends a run stopped through its flag.
pub fn interrupted() -> SweepError {
    SweepError::io(
        "the sweep was interrupted",
        std::io::Error::new(std::io::ErrorKind::Interrupted, "stopped between blocks"),
    )
}

/// Whether `error` is the one [`interrupted`] makes.
pub fn is_interrupted(error: &SweepError) -> bool {
    matches!(error, SweepError::Io { source, .. } if source.kind() == std::io::ErrorKind::Interrupted)
}

/// Appends encoded blocks to a shared [`Columns`].
pub struct ColumnWriter {
    table: Arc<Mutex<Columns>>,
    /// For each status column, the code of each text in the table.
    dictionary: HashMap<String, u32>,
    stop: Arc<AtomicBool>,
}

impl ColumnWriter {
    /// A writer for `layout` with room for `rows`, and the table it fills.
    pub fn new(layout: &Layout, rows: usize) -> (ColumnWriter, Arc<Mutex<Columns>>) {
        let table = Arc::new(Mutex::new(Columns::new(layout, rows)));
        let writer = ColumnWriter {
            table: Arc::clone(&table),
            dictionary: HashMap::new(),
            stop: Arc::new(AtomicBool::new(false)),
        };
        (writer, table)
    }

    /// The flag that stops the run at the next block written.
    pub fn stop_flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.stop)
    }
}

impl BlockWriter<Vec<Chunk>> for ColumnWriter {
    fn write(&mut self, chunks: Vec<Chunk>) -> Result<()> {
        if self.stop.load(Ordering::Relaxed) {
            return Err(interrupted());
        }
        let mut table = self
            .table
            .lock()
            .map_err(|_| SweepError::Format("a column table's lock was poisoned".to_string()))?;
        for (column, chunk) in table.columns.iter_mut().zip(chunks) {
            match (column, chunk) {
                (Column::Numbers(values), Chunk::Numbers(chunk)) => values.extend(chunk),
                (Column::Text { codes, .. }, Chunk::Choice(chunk)) => codes.extend(chunk),
                (
                    Column::Text { codes, texts },
                    Chunk::Status {
                        codes: local,
                        texts: names,
                    },
                ) => {
                    let global: Vec<u32> = names
                        .into_iter()
                        .map(|name| {
                            *self.dictionary.entry(name.clone()).or_insert_with(|| {
                                texts.push(name);
                                (texts.len() - 1) as u32
                            })
                        })
                        .collect();
                    codes.extend(local.into_iter().map(|c| global[c as usize]));
                }
                _ => unreachable!("a chunk of another kind than its column"),
            }
        }
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<()> {
        Ok(())
    }
}

/// One block of rows (an optimiser's chosen designs) as columns of `layout`.
pub fn of_block(layout: &Layout, block: &Block) -> Result<Columns> {
    let (writer, table) = ColumnWriter::new(layout, block.rows());
    let mut writer = Box::new(writer);
    writer.write(ColumnEncoder::new(layout.clone()).encode(block))?;
    drop(writer);
    owned(table)
}

/// The table once its writer is gone.
fn owned(table: Arc<Mutex<Columns>>) -> Result<Columns> {
    let poisoned = || SweepError::Format("a column table's lock was poisoned".to_string());
    match Arc::try_unwrap(table) {
        Ok(mutex) => mutex.into_inner().map_err(|_| poisoned()),
        Err(shared) => Ok(shared.lock().map_err(|_| poisoned())?.clone()),
    }
}

/// A run's table in memory, with the model's summary of it.
#[derive(Clone, Debug)]
pub struct Collected {
    /// The columns.
    pub columns: Columns,
    /// What the model's summary says of the run (the best designs), if it has one.
    pub summary: Option<String>,
}

/// Checks every point of `run` (as a file run does, before anything is kept), then evaluates it
/// into columns of `layout`. Setting `stop` ends the run at the next block with [`interrupted`].
pub fn collect(run: &Run, layout: &Layout, stop: Option<Arc<AtomicBool>>) -> Result<Collected> {
    engine::check(run)?;
    let rows = usize::try_from(run.range.end - run.range.start)
        .map_err(|_| SweepError::Design("the run has too many rows for memory".to_string()))?;
    let (mut writer, table) = ColumnWriter::new(layout, rows);
    if let Some(stop) = stop {
        writer.stop = stop;
    }
    let encoder = ColumnEncoder::new(layout.clone());
    let mut summary = run.model.summary();
    engine::execute(
        run,
        &encoder,
        Box::new(writer),
        summary
            .as_mut()
            .map(|s| s.as_mut() as &mut dyn hevis_model::Observer),
    )?;
    // The engine has dropped the writer, so the table is ours alone.
    let columns = owned(table)?;
    Ok(Collected {
        columns,
        summary: summary.map(|s| s.report()),
    })
}
