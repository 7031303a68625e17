//! The parallel evaluation loop.
//!
//! A run's index range is cut into blocks of [`BLOCK_ROWS`] design points (or fewer, when the
//! model says its points are slow: [`Model::block_rows`], the smallest over the run). Groups of blocks are
//! evaluated and encoded on the rayon pool (each block by one task: point, model, encoder),
//! then handed to the writer in index order on the calling thread. Nothing a task computes
//! depends on which thread ran it or when, so the bytes written are the same for any thread
//! count.
//!
//! A run may carry a cancellation flag ([`Run::cancel`], set by whoever owns the process: the
//! CLI on a signal). The engine looks at it before each block and between groups: once it is
//! set, no further block is evaluated, nothing more is written, and [`execute`] returns
//! [`SweepError::Interrupted`] without finishing the writer, so a file's temporary copy is
//! removed and the target is not created. The engine itself installs no handler and keeps no
//! process-wide state.

use crate::design::Design;
use crate::error::{Result, SweepError};
use crate::sink::{Block, BlockWriter, Encoder};
use hevis_model::{Model, Observer, BLOCK_ROWS};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// What to run.
pub struct Run<'a> {
    /// The model.
    pub model: &'a dyn Model,
    /// The design.
    pub design: &'a Design,
    /// The design indices to evaluate (a whole sweep or one shard).
    pub range: Range<u64>,
    /// Whether to draw a progress bar on stderr.
    pub progress: bool,
    /// Set to stop the run at the next block (`None`: run to the end).
    pub cancel: Option<&'a AtomicBool>,
}

impl Run<'_> {
    /// Whether the run has been cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// The error of a cancelled run that wrote `written` of its `total` rows; the caller says
/// what that leaves (a file's rows are gone with its temporary copy, a stream's stay).
fn interrupted_after(written: u64, total: u64) -> SweepError {
    SweepError::Interrupted {
        done: format!("the first {written} of {total} rows"),
    }
}

fn interrupted() -> SweepError {
    interrupted_after(0, 0)
}

/// Checks every design point of the run against the model's cross-input rules before anything
/// is written; the first failing point (lowest index) is reported.
pub fn check(run: &Run) -> Result<()> {
    let n_inputs = run.model.inputs().len();
    let failure = (run.range.start..run.range.end)
        .into_par_iter()
        .find_map_first(|index| {
            if run.cancelled() {
                return Some((index, None));
            }
            let mut values = vec![0.0; n_inputs];
            run.design.point(index, &mut values);
            run.model
                .check(&values)
                .err()
                .map(|message| (index, Some(message)))
        });
    if run.cancelled() {
        return Err(interrupted());
    }
    match failure {
        Some((index, Some(message))) => Err(SweepError::Point { index, message }),
        Some((_, None)) => Err(interrupted()),
        None => Ok(()),
    }
}

/// Evaluates the run into `writer` through `encoder`; returns the number of rows written.
pub fn execute<E: Encoder>(
    run: &Run,
    encoder: &E,
    mut writer: Box<dyn BlockWriter<E::Encoded>>,
    mut observer: Option<&mut dyn Observer>,
) -> Result<u64> {
    let n_inputs = run.model.inputs().len();
    let n_outputs = run.model.outputs().len();
    let width = n_inputs + n_outputs;
    let total = run.range.end - run.range.start;
    let bar = run.progress.then(|| progress_bar(total));
    let block_rows = block_rows(run);
    let group = block_rows * 4 * rayon::current_num_threads() as u64;
    let evaluate = |start: u64, end: u64| -> Vec<(Block, E::Encoded)> {
        block_starts(start, end, block_rows)
            .into_par_iter()
            .map(|first| {
                let last = (first + block_rows).min(end);
                let rows = (last - first) as usize;
                let mut block = Block {
                    first_index: first,
                    values: vec![f64::NAN; rows * width],
                    status: Vec::with_capacity(rows),
                };
                // A cancelled run's blocks are never written: skip their work.
                let rows = if run.cancelled() { 0 } else { rows };
                for (r, index) in (first..first + rows as u64).enumerate() {
                    let row = &mut block.values[r * width..(r + 1) * width];
                    let (inputs, outputs) = row.split_at_mut(n_inputs);
                    run.design.point(index, inputs);
                    block.status.push(run.model.evaluate(inputs, outputs));
                }
                let encoded = encoder.encode(&block);
                (block, encoded)
            })
            .collect()
    };
    // One group is written on this thread while the pool evaluates the next, so that the
    // writing (half a gigabyte of CSV for a million points) does not leave the cores idle.
    let mut pending: Vec<(Block, E::Encoded)> = Vec::new();
    let mut start = run.range.start;
    let mut rows_written = 0u64;
    loop {
        let end = (start + group).min(run.range.end);
        let mut next = None;
        let mut written = Ok(());
        let observe_now = observer.as_deref_mut();
        let write_now = writer.as_mut();
        let previous = std::mem::take(&mut pending);
        let previous_rows: u64 = previous.iter().map(|(b, _)| b.rows() as u64).sum();
        rayon::in_place_scope(|scope| {
            if start < end {
                scope.spawn(|_| next = Some(evaluate(start, end)));
            }
            written = write_group(previous, n_inputs, write_now, observe_now);
        });
        written?;
        rows_written += previous_rows;
        if run.cancelled() {
            return Err(interrupted_after(rows_written, total));
        }
        if let Some(bar) = &bar {
            bar.set_position(start - run.range.start);
        }
        match next {
            Some(blocks) => pending = blocks,
            None => break,
        }
        start = end;
    }
    writer.finish()?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Ok(total)
}

/// Hands one group's blocks, in index order, to the observer and the writer.
fn write_group<'o, Encoded>(
    blocks: Vec<(Block, Encoded)>,
    n_inputs: usize,
    writer: &mut dyn BlockWriter<Encoded>,
    mut observer: Option<&mut (dyn Observer + 'o)>,
) -> Result<()> {
    for (block, encoded) in blocks {
        if let Some(obs) = observer.as_deref_mut() {
            let width = block.values.len() / block.rows().max(1);
            for r in 0..block.rows() {
                let row = &block.values[r * width..(r + 1) * width];
                obs.observe(
                    block.first_index + r as u64,
                    &row[..n_inputs],
                    &row[n_inputs..],
                    &block.status[r],
                );
            }
        }
        writer.write(encoded)?;
    }
    Ok(())
}

/// The block size of the run: the model's smallest over its design points (at least 1). A
/// function of the design alone, so the blocks, like the bytes, do not depend on the threads.
fn block_rows(run: &Run) -> u64 {
    let n_inputs = run.model.inputs().len();
    (run.range.start..run.range.end)
        .into_par_iter()
        .map_init(
            || vec![0.0; n_inputs],
            |values, index| {
                if run.cancelled() {
                    return BLOCK_ROWS;
                }
                run.design.point(index, values);
                run.model.block_rows(values)
            },
        )
        .min()
        .unwrap_or(BLOCK_ROWS)
        .clamp(1, BLOCK_ROWS)
}

fn block_starts(start: u64, end: u64, block_rows: u64) -> Vec<u64> {
    (0..(end - start).div_ceil(block_rows))
        .map(|k| start + k * block_rows)
        .collect()
}

fn progress_bar(total: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(total),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} design points  {per_sec}  ETA {eta}",
    ) {
        bar.set_style(style);
    }
    bar
}
