//! Running a [`Plan`] into a destination: standard output, a file, one shard of a file, or every
//! shard of a sweep in a directory (skipping the shards already complete and valid).
//!
//! Without an explicit shard, a batch scheduler's array index selects one
//! ([`crate::shard::resolve`]: Slurm array tasks, Kubernetes Indexed Jobs); a file written for a
//! scheduler's shard gets the shard's suffix, so an array's tasks do not write one file.

use crate::engine::{self, Run};
use crate::error::{Result, SweepError};
use crate::plan::Plan;
use crate::shard::{self, Manifest, Shard};
use crate::sink::csv::{CsvEncoder, CsvWriter};
use crate::sink::mcap::{McapEncoder, McapWriter, RunInfo};
use crate::sink::parquet::{ParquetEncoder, ParquetWriter};
use crate::sink::series::{mcap_to_stdout, parquet_to_stdout};
use crate::sink::{AtomicFile, Format};
use hevis_model::{Model, Observer};
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Where a sweep's table goes.
#[derive(Clone, Debug, PartialEq)]
pub enum Destination {
    /// CSV on standard output.
    Stdout,
    /// A file (`.csv`, `.mcap` or `.parquet`).
    File(PathBuf),
    /// Shard files `shard-K-of-N.EXT` with manifests in a directory.
    OutDir(PathBuf),
}

/// How a plan is run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Where the table goes.
    pub destination: Destination,
    /// `csv`, `mcap` or `parquet` when the file's extension does not say.
    pub format: Option<String>,
    /// `K/N`: evaluate only the K-th of N contiguous index ranges.
    pub shard: Option<String>,
    /// The number of shards (with [`Destination::OutDir`]: run all of them here).
    pub shards: Option<u64>,
    /// Worker threads (all cores when `None`).
    pub threads: Option<usize>,
    /// Draw a progress bar on stderr.
    pub progress: bool,
    /// Print neither the model's summary nor skipped shards.
    pub quiet: bool,
}

/// Runs `plan` as `options` say; `env` reads the environment (a scheduler's array index), `err`
/// receives the summary and notes.
pub fn run(
    plan: &Plan,
    options: &RunOptions,
    env: &dyn Fn(&str) -> Option<String>,
    err: &mut (dyn Write + Send),
) -> Result<()> {
    let threads = match options.threads {
        Some(0) => {
            return Err(SweepError::Request(
                "--threads 0: need at least one thread".to_string(),
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
    };
    let path = match &options.destination {
        Destination::File(path) => Some(path.as_path()),
        _ => None,
    };
    let format = Format::resolve(options.format.as_deref(), path)?;
    if options.shards == Some(0) {
        return Err(SweepError::Request(
            "--shards 0: need at least one shard".to_string(),
        ));
    }
    let shard = shard::resolve(options.shard.as_deref(), options.shards, env)?;
    let shard_from_env = shard.is_some() && options.shard.is_none();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Request(format!("starting the worker threads: {e}")))?;
    let writer = Writer {
        plan,
        format,
        progress: options.progress,
        quiet: options.quiet,
    };
    pool.install(|| -> Result<()> {
        let total = plan.design.len();
        match (&options.destination, shard) {
            (Destination::OutDir(dir), Some(shard)) => writer.shard_in(dir, shard, err),
            (Destination::OutDir(dir), None) => {
                let count = options.shards.ok_or_else(|| {
                    SweepError::Request(
                        "--out-dir needs --shards N (or a scheduler's array index)".to_string(),
                    )
                })?;
                for index in 0..count {
                    writer.shard_in(dir, Shard { index, count }, err)?;
                }
                Ok(())
            }
            (Destination::File(path), Some(shard)) => {
                let range = shard.range(total);
                let path = if shard_from_env {
                    with_shard_suffix(path, shard, format)
                } else {
                    path.clone()
                };
                writer.file(&path, range.clone(), Some(shard), err, None)?;
                writer.manifest(&path, shard, range)
            }
            (Destination::File(path), None) => writer.file(path, 0..total, None, err, None),
            (Destination::Stdout, Some(shard)) => writer.stdout(shard.range(total), err),
            (Destination::Stdout, None) => writer.stdout(0..total, err),
        }
    })
}

/// `t.csv` for shard 1 of 4 -> `t.shard-0001-of-0004.csv`.
fn with_shard_suffix(path: &Path, shard: Shard, format: Format) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let name = shard.file_name(format);
    path.with_file_name(format!("{stem}.{name}"))
}

/// The MCAP channel topic of a model's sweep.
pub fn topic(model: &dyn Model) -> String {
    format!("/hevis/sweep/{}", model.name())
}

/// The MCAP schema name of a model's rows.
pub fn schema_name(model: &dyn Model) -> String {
    format!("hevis.{}", model.name())
}

/// One plan's way of writing tables.
struct Writer<'p> {
    plan: &'p Plan,
    format: Format,
    progress: bool,
    quiet: bool,
}

impl Writer<'_> {
    fn run(&self, range: Range<u64>) -> Run<'_> {
        Run {
            model: self.plan.model.as_ref(),
            design: &self.plan.design,
            range,
            progress: self.progress,
        }
    }

    /// One shard into `dir`, unless it is already there, complete and valid.
    fn shard_in(&self, dir: &Path, shard: Shard, err: &mut (dyn Write + Send)) -> Result<()> {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir).map_err(|e| SweepError::Destination {
                path: dir.to_path_buf(),
                why: format!("cannot create: {e}"),
            })?;
        }
        let path = dir.join(shard.file_name(self.format));
        let range = shard.range(self.plan.design.len());
        if shard::is_complete(&path, &self.plan.spec_hash, &range) {
            if !self.quiet {
                writeln!(err, "{}: complete, skipped", path.display())
                    .map_err(|e| SweepError::io("writing to standard error", e))?;
            }
            return Ok(());
        }
        self.file(&path, range.clone(), Some(shard), err, None)?;
        self.manifest(&path, shard, range)
    }

    fn manifest(&self, path: &Path, shard: Shard, range: Range<u64>) -> Result<()> {
        let (sha256, bytes) = shard::file_digest(path)?;
        let manifest = Manifest {
            hevis_version: env!("CARGO_PKG_VERSION").to_string(),
            model: self.plan.model.name().to_string(),
            spec_hash: self.plan.spec_hash.clone(),
            spec: self.plan.canonical.clone(),
            format: self.format.extension().to_string(),
            total: self.plan.design.len(),
            shard_index: shard.index,
            shard_count: shard.count,
            start: range.start,
            end: range.end,
            rows: range.end - range.start,
            bytes,
            sha256,
        };
        shard::write_manifest(path, &manifest)
    }

    fn file(
        &self,
        path: &Path,
        range: Range<u64>,
        shard: Option<Shard>,
        err: &mut (dyn Write + Send),
        mut extra: Option<&mut dyn Observer>,
    ) -> Result<()> {
        let run = self.run(range.clone());
        engine::check(&run)?;
        let file = AtomicFile::create(path)?;
        let mut summary = self.plan.model.summary();
        // A caller's observer (a study collecting the rows it writes) replaces the summary.
        if extra.is_some() {
            summary = None;
        }
        let obs: Option<&mut dyn Observer> = match extra.as_mut() {
            Some(o) => Some(&mut **o),
            None => observer(&mut summary),
        };
        let model = self.plan.model.as_ref();
        match self.format {
            Format::Csv => {
                let encoder = CsvEncoder::new(self.plan.layout.clone());
                let writer = CsvWriter::to_file(file, &encoder.header())?;
                engine::execute(&run, &encoder, Box::new(writer), obs)?;
            }
            Format::Mcap => {
                let encoder = McapEncoder::new(self.plan.layout.clone());
                let info = self.info(shard, range);
                let writer = McapWriter::create(
                    file,
                    &topic(model),
                    &schema_name(model),
                    &encoder.schema(model),
                    &info,
                )?;
                engine::execute(&run, &encoder, Box::new(writer), obs)?;
            }
            Format::Parquet => {
                let encoder = ParquetEncoder::new(self.plan.layout.clone());
                let info = self.info(shard, range);
                let writer = ParquetWriter::for_sweep(file, model, &self.plan.layout, &info)?;
                engine::execute(&run, &encoder, Box::new(writer), obs)?;
            }
        }
        self.summary(summary, err)
    }

    fn stdout(&self, range: Range<u64>, err: &mut (dyn Write + Send)) -> Result<()> {
        match self.format {
            Format::Mcap => return Err(mcap_to_stdout()),
            Format::Parquet => return Err(parquet_to_stdout()),
            Format::Csv => {}
        }
        let run = self.run(range);
        engine::check(&run)?;
        let encoder = CsvEncoder::new(self.plan.layout.clone());
        let writer = CsvWriter::to_stdout(&encoder.header())?;
        let mut summary = self.plan.model.summary();
        engine::execute(&run, &encoder, Box::new(writer), observer(&mut summary))?;
        self.summary(summary, err)
    }

    fn summary(
        &self,
        summary: Option<Box<dyn Observer>>,
        err: &mut (dyn Write + Send),
    ) -> Result<()> {
        if let (Some(s), false) = (summary, self.quiet) {
            write!(err, "{}", s.report())
                .map_err(|e| SweepError::io("writing to standard error", e))?;
        }
        Ok(())
    }

    fn info(&self, shard: Option<Shard>, range: Range<u64>) -> RunInfo {
        RunInfo {
            command_line: self.plan.command_line.clone(),
            spec: self.plan.canonical.clone(),
            spec_hash: self.plan.spec_hash.clone(),
            seed: self.plan.seed.clone(),
            shard: shard
                .map(|s| format!("{}/{}", s.index, s.count))
                .unwrap_or_else(|| "whole".to_string()),
            start: range.start,
            end: range.end,
            total: self.plan.design.len(),
        }
    }
}

/// Evaluates the whole of `plan` into the file `path` (the format from `format` or the
/// extension), showing every row, in index order, to `observer`: a study that writes the points
/// it evaluates (`--samples-out`) and keeps what it needs of them. Nothing is printed.
pub fn write_observed(
    plan: &Plan,
    path: &Path,
    format: Option<&str>,
    progress: bool,
    observer: &mut dyn Observer,
) -> Result<()> {
    let writer = Writer {
        plan,
        format: Format::resolve(format, Some(path))?,
        progress,
        quiet: true,
    };
    writer.file(
        path,
        0..plan.design.len(),
        None,
        &mut std::io::sink(),
        Some(observer),
    )
}

/// Reborrows a model's summary observer for one engine run.
fn observer(summary: &mut Option<Box<dyn Observer>>) -> Option<&mut dyn Observer> {
    summary.as_mut().map(|s| s.as_mut() as &mut dyn Observer)
}
