//! Output sinks: a column layout, encoders that turn blocks of rows into bytes (in parallel),
//! and writers that put encoded blocks into a file or stream (in index order), or into columns
//! in memory ([`columns`], for the bindings).
//!
//! Files are written to a temporary name in the target directory and renamed over the target
//! only when complete ([`AtomicFile`]): an interrupted or failed run leaves no file under the
//! requested name, and its temporary file is removed ([`stale`] removes those of runs killed
//! outright). A target that exists and is not a regular file (a device such as `/dev/null` or
//! `/dev/full`, a named pipe) is written directly: it cannot be replaced by a rename, and a
//! failure to write it is reported all the same.

pub mod columns;
pub mod csv;
pub mod field;
pub mod mcap;
pub mod parquet;
pub mod parquet_read;
pub mod records;
pub mod series;
pub mod stale;

use crate::error::{Result, SweepError};
use hevis_model::{InputKind, Model, Status};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Where a column's value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// Input `i` (a number, or a choice written by name).
    Input(usize, InputKind),
    /// Output `j`.
    Output(usize),
    /// The status text.
    Status,
    /// Extra column `k` of a driver other than a sweep (an optimiser's rank), stored after
    /// the outputs.
    Extra(usize),
}

/// A column a driver adds after a model's own (an optimiser's `rank`, `crowding`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtraColumn {
    /// Column name.
    pub name: &'static str,
    /// One-line description (MCAP schema).
    pub help: &'static str,
    /// Whether the values are counts, written without a decimal point.
    pub whole: bool,
}

/// The columns a run writes, in order.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Column names.
    pub names: Vec<&'static str>,
    /// Their sources.
    pub sources: Vec<Source>,
    /// Number of model inputs (the row values hold inputs, then outputs).
    pub inputs: usize,
    /// Number of model outputs.
    pub outputs: usize,
    /// Columns a driver adds, stored after the outputs (none for a sweep).
    pub extras: Vec<ExtraColumn>,
}

impl Layout {
    /// Every column a run of `model` writes when it uses `methods` (names of the model's method
    /// choice; empty for a model without methods): the inputs those methods read, the outputs
    /// they give, the status.
    pub fn full(model: &dyn Model, methods: &[&str]) -> Layout {
        let used =
            |read: &dyn Fn(&str) -> bool| methods.is_empty() || methods.iter().any(|m| read(m));
        let mut names = Vec::new();
        let mut sources = Vec::new();
        for (i, input) in model.inputs().iter().enumerate() {
            if used(&|m| input.read_by(m)) {
                names.push(input.name);
                sources.push(Source::Input(i, input.kind));
            }
        }
        for (j, output) in model.outputs().iter().enumerate() {
            if used(&|m| output.given_by(m)) {
                names.push(output.name);
                sources.push(Source::Output(j));
            }
        }
        names.push("status");
        sources.push(Source::Status);
        Layout {
            names,
            sources,
            inputs: model.inputs().len(),
            outputs: model.outputs().len(),
            extras: Vec::new(),
        }
    }

    /// The same columns followed by `extras`, whose values follow the outputs in each row.
    pub fn with_extras(mut self, extras: &[ExtraColumn]) -> Layout {
        for (k, extra) in extras.iter().enumerate() {
            self.names.push(extra.name);
            self.sources.push(Source::Extra(k));
        }
        self.extras.extend_from_slice(extras);
        self
    }

    /// Numbers per row of a [`Block`]: inputs, outputs, extras.
    pub fn width(&self) -> usize {
        self.inputs + self.outputs + self.extras.len()
    }

    /// The columns named in `selection` (comma-separated), in that order, among those of
    /// [`Layout::full`].
    pub fn select(model: &dyn Model, methods: &[&str], selection: &str) -> Result<Layout> {
        let full = Layout::full(model, methods);
        let mut names = Vec::new();
        let mut sources = Vec::new();
        for name in selection.split(',').map(str::trim) {
            let at = full.names.iter().position(|n| *n == name).ok_or_else(|| {
                SweepError::Request(format!(
                    "--columns: unknown column '{name}' for model {} (available: {})",
                    model.name(),
                    full.names.join(",")
                ))
            })?;
            if names.contains(&full.names[at]) {
                return Err(SweepError::Request(format!(
                    "--columns: column '{name}' given twice"
                )));
            }
            names.push(full.names[at]);
            sources.push(full.sources[at]);
        }
        Ok(Layout {
            names,
            sources,
            ..full
        })
    }
}

/// A block of evaluated rows: `values` holds `rows × (inputs + outputs + extras)` numbers.
pub struct Block {
    /// Design index of the first row.
    pub first_index: u64,
    /// Inputs then outputs, row after row.
    pub values: Vec<f64>,
    /// One status per row.
    pub status: Vec<Status>,
}

impl Block {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.status.len()
    }
}

/// A value of one cell, as every sink sees it.
pub enum Cell<'a> {
    /// A number (finite).
    Number(f64),
    /// Text (a choice name or the status).
    Text(&'a str),
    /// Not applicable (a NaN output).
    Empty,
    /// A count (an extra column's whole value).
    Whole(u64),
}

/// The cell of row `r`, column `c`.
pub fn cell<'a>(layout: &Layout, block: &'a Block, r: usize, c: usize) -> Cell<'a> {
    let width = layout.width();
    let row = &block.values[r * width..(r + 1) * width];
    match layout.sources[c] {
        Source::Input(i, InputKind::Choice(names)) => Cell::Text(names[row[i] as usize]),
        Source::Input(i, InputKind::Number(_)) => Cell::Number(row[i]),
        Source::Output(j) => {
            let v = row[layout.inputs + j];
            if v.is_nan() {
                Cell::Empty
            } else {
                Cell::Number(v)
            }
        }
        Source::Status => Cell::Text(block.status[r].as_text()),
        Source::Extra(k) => {
            let v = row[layout.inputs + layout.outputs + k];
            if v.is_nan() {
                Cell::Empty
            } else if layout.extras[k].whole && v >= 0.0 && v.fract() == 0.0 {
                Cell::Whole(v as u64)
            } else {
                Cell::Number(v)
            }
        }
    }
}

/// Turns a block of rows into bytes; pure, so blocks are encoded in parallel.
pub trait Encoder: Sync {
    /// The encoded form of a block.
    type Encoded: Send;
    /// Encodes one block.
    fn encode(&self, block: &Block) -> Self::Encoded;
}

/// Receives encoded blocks in index order.
pub trait BlockWriter<E> {
    /// Writes one encoded block.
    fn write(&mut self, encoded: E) -> Result<()>;
    /// Completes the output (for files: renames the temporary file over the target).
    fn finish(self: Box<Self>) -> Result<()>;
}

/// The table formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values.
    Csv,
    /// MCAP with a JSON schema, one message per design point.
    Mcap,
    /// Parquet: typed, zstd-compressed columns ([`parquet`]).
    Parquet,
}

impl Format {
    /// The format named by `--format`, or implied by a file's extension.
    pub fn resolve(explicit: Option<&str>, path: Option<&Path>) -> Result<Format> {
        match explicit {
            Some("csv") => Ok(Format::Csv),
            Some("mcap") => Ok(Format::Mcap),
            Some("parquet") => Ok(Format::Parquet),
            Some(other) => Err(SweepError::Spec {
                flag: "--format".to_string(),
                text: other.to_string(),
                why: "expected csv, mcap or parquet".to_string(),
            }),
            None => match path.and_then(|p| p.extension()).and_then(|e| e.to_str()) {
                None | Some("csv") => Ok(Format::Csv),
                Some("mcap") => Ok(Format::Mcap),
                Some("parquet") => Ok(Format::Parquet),
                Some(ext) => Err(SweepError::Request(format!(
                    "-o {}: unknown extension '.{ext}' (use .csv, .mcap or .parquet, or --format)",
                    path.map(|p| p.display().to_string()).unwrap_or_default()
                ))),
            },
        }
    }

    /// The file extension.
    pub fn extension(&self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Mcap => "mcap",
            Format::Parquet => "parquet",
        }
    }
}

/// A file written under a temporary name and renamed over its target when committed; dropped
/// uncommitted, it removes itself.
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    file: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file next to `target`; an unwritable location is a usage error.
    pub fn create(target: &Path) -> Result<AtomicFile> {
        let name = target.file_name().ok_or_else(|| SweepError::Destination {
            path: target.to_path_buf(),
            why: "not a file name".to_string(),
        })?;
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if target.is_dir() {
            return Err(SweepError::Destination {
                path: target.to_path_buf(),
                why: "is a directory".to_string(),
            });
        }
        let cannot = |e: std::io::Error| SweepError::Destination {
            path: target.to_path_buf(),
            why: format!("cannot write: {e}"),
        };
        if std::fs::metadata(target).is_ok_and(|m| !m.is_file()) {
            // A device or a pipe: written in place (an empty temporary name says so).
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(target)
                .map_err(cannot)?;
            return Ok(AtomicFile {
                target: target.to_path_buf(),
                temporary: PathBuf::new(),
                file: Some(BufWriter::with_capacity(1 << 20, file)),
            });
        }
        let temporary = dir.join(stale::temporary_name(&name.to_string_lossy()));
        let file = File::create(&temporary).map_err(cannot)?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temporary,
            file: Some(BufWriter::with_capacity(1 << 20, file)),
        })
    }

    /// The open file.
    pub fn file(&mut self) -> &mut BufWriter<File> {
        self.file
            .as_mut()
            .expect("an uncommitted AtomicFile has its file")
    }

    /// Flushes, syncs and renames the file over its target.
    pub fn commit(self) -> Result<()> {
        let (file, pending) = self.into_parts();
        pending.commit(file)
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Splits off the open file, keeping the guard that renames or removes it.
    pub fn into_parts(mut self) -> (BufWriter<File>, PendingRename) {
        let file = self
            .file
            .take()
            .expect("an uncommitted AtomicFile has its file");
        let pending = PendingRename {
            target: self.target.clone(),
            temporary: self.temporary.clone(),
            done: false,
        };
        (file, pending)
    }
}

/// The rename half of an [`AtomicFile`] whose file was handed to another writer.
pub struct PendingRename {
    target: PathBuf,
    temporary: PathBuf,
    done: bool,
}

impl PendingRename {
    /// Flushes and syncs `file`, then renames it over the target.
    pub fn commit(mut self, mut file: BufWriter<File>) -> Result<()> {
        let target = self.target.display().to_string();
        file.flush()
            .map_err(|e| SweepError::io(format!("writing {target}"), e))?;
        let file = file
            .into_inner()
            .map_err(|e| SweepError::io(format!("writing {target}"), e.into_error()))?;
        if self.temporary.as_os_str().is_empty() {
            // Written in place: a device or a pipe has nothing to sync or rename.
            self.done = true;
            return Ok(());
        }
        file.sync_all()
            .map_err(|e| SweepError::io(format!("syncing {target}"), e))?;
        drop(file);
        std::fs::rename(&self.temporary, &self.target)
            .map_err(|e| SweepError::io(format!("renaming into {target}"), e))?;
        self.done = true;
        Ok(())
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }
}

impl Drop for PendingRename {
    fn drop(&mut self) {
        if !self.done && !self.temporary.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() && !self.temporary.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}
