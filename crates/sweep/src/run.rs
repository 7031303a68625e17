//! Running a [`Plan`] into a destination: standard output, a file, one shard of a file, or every
//! shard of a sweep in a directory (skipping the shards already complete and valid).
//!
//! Without an explicit shard, a batch scheduler's array index selects one
//! ([`crate::shard::resolve`]: Slurm array tasks, Kubernetes Indexed Jobs); a file written for a
//! scheduler's shard gets the shard's suffix, so an array's tasks do not write one file.
//!
//! What a week-long run needs besides:
//! - **Cancellation**: [`RunOptions::cancel`], once set, stops the run at the next block; the
//!   temporary file goes, and the error ([`SweepError::Interrupted`]) says what is complete:
//!   for an output directory, which shards are complete and valid, so a rerun resumes.
//! - **Stale temporary files**: a run removes those that a dead process of this host left in
//!   its output directory, and, holding a shard's lock, any left for that shard, and says so
//!   ([`crate::sink::stale`]).
//! - **Concurrent runs on one directory**: each shard is written under its lock
//!   ([`crate::lock`]). A run of every shard skips those another process holds, does the rest,
//!   then waits for the skipped ones and writes any that their holder left incomplete; a run
//!   of one shard (a scheduler's task) refuses a shard another process holds.

use crate::engine::{self, Run};
use crate::error::{Result, SweepError};
use crate::lock::{self, Attempt};
use crate::plan::Plan;
use crate::shard::{self, Manifest, Shard};
use crate::sink::csv::{CsvEncoder, CsvWriter};
use crate::sink::mcap::{McapEncoder, McapWriter, RunInfo};
use crate::sink::parquet::{ParquetEncoder, ParquetWriter};
use crate::sink::series::{mcap_to_stdout, parquet_to_stdout};
use crate::sink::{stale, AtomicFile, Format};
use hevis_model::{Model, Observer};
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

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
    /// Set (by a signal handler, say) to stop the run at the next block; `None`: run to the
    /// end. The engine only reads it.
    pub cancel: Option<Arc<AtomicBool>>,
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
        cancel: options.cancel.as_deref(),
    };
    pool.install(|| -> Result<()> {
        let total = plan.design.len();
        match (&options.destination, shard) {
            (Destination::OutDir(dir), Some(shard)) => {
                writer.prepare_dir(dir, err)?;
                match writer.shard_in(dir, shard, err) {
                    Ok(Written::Busy(holder)) => Err(SweepError::Locked(format!(
                        "{}: being written by {holder}; not writing it twice (rerun once that run ends)",
                        dir.join(shard.file_name(format)).display()
                    ))),
                    Ok(Written::Done) => Ok(()),
                    Err(e) => Err(writer.what_is_complete(e, dir, shard.count)),
                }
            }
            (Destination::OutDir(dir), None) => {
                let count = options.shards.ok_or_else(|| {
                    SweepError::Request(
                        "--out-dir needs --shards N (or a scheduler's array index)".to_string(),
                    )
                })?;
                writer.prepare_dir(dir, err)?;
                writer
                    .every_shard(dir, count, err)
                    .map_err(|e| writer.what_is_complete(e, dir, count))
            }
            (Destination::File(path), Some(shard)) => {
                let range = shard.range(total);
                let path = if shard_from_env {
                    with_shard_suffix(path, shard, format)
                } else {
                    path.clone()
                };
                writer.note_stale(&stale::remove_dead(parent(&path)), err)?;
                writer
                    .file(&path, range.clone(), Some(shard), err, None)
                    .map_err(|e| not_written(e, &path))?;
                writer.manifest(&path, shard, range)
            }
            (Destination::File(path), None) => {
                writer.note_stale(&stale::remove_dead(parent(path)), err)?;
                writer
                    .file(path, 0..total, None, err, None)
                    .map_err(|e| not_written(e, path))
            }
            (Destination::Stdout, Some(shard)) => writer.stdout(shard.range(total), err),
            (Destination::Stdout, None) => writer.stdout(0..total, err),
        }
    })
}

/// The directory a file is written in.
fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// An interrupted run of one file: says that the file was not written.
fn not_written(e: SweepError, path: &Path) -> SweepError {
    match e {
        SweepError::Interrupted { .. } => SweepError::Interrupted {
            done: format!(
                "{} not written (no partial file left; rerun to make it)",
                path.display()
            ),
        },
        other => other,
    }
}

/// `0-2,5,7-9`: indices as ranges.
fn ranges(indices: &[u64]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut k = 0;
    while k < indices.len() {
        let start = indices[k];
        let mut end = start;
        while k + 1 < indices.len() && indices[k + 1] == end + 1 {
            k += 1;
            end = indices[k];
        }
        parts.push(if start == end {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        k += 1;
    }
    parts.join(",")
}

/// What became of one shard of an output directory.
enum Written {
    /// Written now, or found complete and valid.
    Done,
    /// Another process holds its lock (described).
    Busy(String),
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

/// How long a run waiting for another's shard sleeps between tries of its lock.
const LOCK_POLL: std::time::Duration = std::time::Duration::from_millis(200);

/// One plan's way of writing tables.
struct Writer<'p> {
    plan: &'p Plan,
    format: Format,
    progress: bool,
    quiet: bool,
    cancel: Option<&'p AtomicBool>,
}

impl Writer<'_> {
    fn run(&self, range: Range<u64>) -> Run<'_> {
        Run {
            model: self.plan.model.as_ref(),
            design: &self.plan.design,
            range,
            progress: self.progress,
            cancel: self.cancel,
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel
            .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
    }

    fn note(&self, err: &mut (dyn Write + Send), text: &str) -> Result<()> {
        writeln!(err, "{text}").map_err(|e| SweepError::io("writing to standard error", e))
    }

    /// Notes removed stale temporary files (even with `--quiet`: they were the user's files).
    fn note_stale(&self, removed: &[stale::Removed], err: &mut (dyn Write + Send)) -> Result<()> {
        for r in removed {
            self.note(err, &r.to_string())?;
        }
        Ok(())
    }

    /// Makes the output directory and removes the temporary files dead runs left there.
    fn prepare_dir(&self, dir: &Path, err: &mut (dyn Write + Send)) -> Result<()> {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir).map_err(|e| SweepError::Destination {
                path: dir.to_path_buf(),
                why: format!("cannot create: {e}"),
            })?;
        }
        self.note_stale(&stale::remove_dead(dir), err)
    }

    /// Every shard of `dir`: those no other process holds, then, waiting for them, the others.
    fn every_shard(&self, dir: &Path, count: u64, err: &mut (dyn Write + Send)) -> Result<()> {
        let mut busy = Vec::new();
        for index in 0..count {
            let shard = Shard { index, count };
            if let Written::Busy(holder) = self.shard_in(dir, shard, err)? {
                if !self.quiet {
                    let path = dir.join(shard.file_name(self.format));
                    self.note(
                        err,
                        &format!(
                            "{}: being written by {holder}, left to it for now",
                            path.display()
                        ),
                    )?;
                }
                busy.push(shard);
            }
        }
        for shard in busy {
            while let Written::Busy(_) = self.shard_in(dir, shard, err)? {
                if self.cancelled() {
                    return Err(SweepError::Interrupted {
                        done: String::new(),
                    });
                }
                std::thread::sleep(LOCK_POLL);
            }
        }
        Ok(())
    }

    /// An interrupted run of an output directory: says which of its shards are complete and
    /// valid; other errors pass.
    fn what_is_complete(&self, e: SweepError, dir: &Path, count: u64) -> SweepError {
        if !matches!(e, SweepError::Interrupted { .. }) {
            return e;
        }
        let total = self.plan.design.len();
        let complete: Vec<u64> = (0..count)
            .filter(|&index| {
                let shard = Shard { index, count };
                let path = dir.join(shard.file_name(self.format));
                shard::is_complete(&path, &self.plan.spec_hash, &shard.range(total))
            })
            .collect();
        let which = if complete.is_empty() {
            String::new()
        } else {
            format!(" (shards {})", ranges(&complete))
        };
        SweepError::Interrupted {
            done: format!(
                "{} of {count} shards in {} complete and valid{which}; no partial file left; rerun the same command to resume",
                complete.len(),
                dir.display()
            ),
        }
    }

    /// One shard into `dir` under its lock, unless it is already there, complete and valid.
    fn shard_in(&self, dir: &Path, shard: Shard, err: &mut (dyn Write + Send)) -> Result<Written> {
        let path = dir.join(shard.file_name(self.format));
        let _lock = match lock::try_lock(&path)? {
            Attempt::Busy(holder) => return Ok(Written::Busy(holder)),
            Attempt::Held(lock, why) => {
                if let Some(why) = why {
                    self.note(err, &why)?;
                }
                lock
            }
        };
        let name = shard.file_name(self.format);
        let manifest = format!("{name}.manifest.json");
        let mut removed = stale::remove_for(dir, &name);
        removed.extend(stale::remove_for(dir, &manifest));
        self.note_stale(&removed, err)?;
        let range = shard.range(self.plan.design.len());
        if shard::is_complete(&path, &self.plan.spec_hash, &range) {
            if !self.quiet {
                self.note(err, &format!("{}: complete, skipped", path.display()))?;
            }
            return Ok(Written::Done);
        }
        self.file(&path, range.clone(), Some(shard), err, None)?;
        self.manifest(&path, shard, range)?;
        Ok(Written::Done)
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
        engine::execute(&run, &encoder, Box::new(writer), observer(&mut summary)).map_err(|e| {
            match e {
                SweepError::Interrupted { done } => SweepError::Interrupted {
                    done: format!("standard output holds the header and {done}"),
                },
                other => other,
            }
        })?;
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
/// it evaluates (`--samples-out`) and keeps what it needs of them. Nothing is printed. Setting
/// `cancel` stops it at the next block with [`SweepError::Interrupted`], the file not written.
pub fn write_observed(
    plan: &Plan,
    path: &Path,
    format: Option<&str>,
    progress: bool,
    cancel: Option<&AtomicBool>,
    observer: &mut dyn Observer,
) -> Result<()> {
    let writer = Writer {
        plan,
        format: Format::resolve(format, Some(path))?,
        progress,
        quiet: true,
        cancel,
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
