//! Running a study's points through the sweep engine and keeping what the study needs of each
//! row: in memory only, or also into a file of every point (`--samples-out`), which is the
//! table `hevis sweep` writes for the same design.

use crate::error::Result;
use hevis_model::{Observer, Status};
use hevis_sweep::engine::{self, Run};
use hevis_sweep::run::write_observed;
use hevis_sweep::sink::{Block, BlockWriter, Encoder};
use hevis_sweep::{Plan, SweepError};
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Where the points go besides the study.
#[derive(Clone, Debug, Default)]
pub struct Evaluation<'a> {
    /// Worker threads (all cores when `None`).
    pub threads: Option<usize>,
    /// Draw a progress bar on stderr.
    pub progress: bool,
    /// Write every point to this file too, in this format (`csv`, `mcap`, `parquet`, or from
    /// the extension).
    pub samples_out: Option<(&'a Path, Option<&'a str>)>,
    /// Set (by a signal handler, say) to stop at the next block with
    /// [`hevis_sweep::SweepError::Interrupted`]; `None`: run to the end.
    pub cancel: Option<&'a AtomicBool>,
}

/// The rows as a study keeps them: the inputs and outputs of every row, and its status.
pub struct Rows {
    /// Number of inputs per row.
    pub inputs: usize,
    /// Number of outputs per row.
    pub outputs: usize,
    /// Inputs then outputs (NaN for an empty output), row after row.
    pub values: Vec<f64>,
    /// Whether each row's evaluation failed, and the first failure's message.
    pub failed: Vec<bool>,
    /// The first failure, by row.
    pub first_failure: Option<(u64, String)>,
}

impl Rows {
    /// Output `j` of row `r`.
    pub fn output(&self, r: usize, j: usize) -> f64 {
        self.values[r * (self.inputs + self.outputs) + self.inputs + j]
    }

    /// Input `i` of row `r`.
    pub fn input(&self, r: usize, i: usize) -> f64 {
        self.values[r * (self.inputs + self.outputs) + i]
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.failed.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.failed.is_empty()
    }
}

impl Observer for Rows {
    fn observe(&mut self, index: u64, inputs: &[f64], outputs: &[f64], status: &Status) {
        self.values.extend_from_slice(inputs);
        self.values.extend_from_slice(outputs);
        let failed = matches!(status, Status::Failed(_));
        if failed && self.first_failure.is_none() {
            self.first_failure = Some((index, status.as_text().to_string()));
        }
        self.failed.push(failed);
    }

    fn report(&self) -> String {
        String::new()
    }
}

struct Nothing;

impl Encoder for Nothing {
    type Encoded = ();
    fn encode(&self, _: &Block) {}
}

impl BlockWriter<()> for Nothing {
    fn write(&mut self, _: ()) -> hevis_sweep::Result<()> {
        Ok(())
    }
    fn finish(self: Box<Self>) -> hevis_sweep::Result<()> {
        Ok(())
    }
}

/// Evaluates every point of `plan`, checking them all first, and returns the rows.
pub fn evaluate(plan: &Plan, how: &Evaluation) -> Result<Rows> {
    let mut rows = Rows {
        inputs: plan.model.inputs().len(),
        outputs: plan.model.outputs().len(),
        values: Vec::with_capacity(
            plan.design.len() as usize * (plan.model.inputs().len() + plan.model.outputs().len()),
        ),
        failed: Vec::with_capacity(plan.design.len() as usize),
        first_failure: None,
    };
    let threads = match how.threads {
        Some(0) => {
            return Err(
                SweepError::Request("--threads 0: need at least one thread".to_string()).into(),
            )
        }
        Some(n) => n,
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Request(format!("starting the worker threads: {e}")))?;
    pool.install(|| -> Result<()> {
        match how.samples_out {
            Some((path, format)) => {
                write_observed(plan, path, format, how.progress, how.cancel, &mut rows)?
            }
            None => {
                let run = Run {
                    model: plan.model.as_ref(),
                    design: &plan.design,
                    range: 0..plan.design.len(),
                    progress: how.progress,
                    cancel: how.cancel,
                };
                engine::check(&run)?;
                engine::execute(&run, &Nothing, Box::new(Nothing), Some(&mut rows))?;
            }
        }
        Ok(())
    })?;
    Ok(rows)
}
