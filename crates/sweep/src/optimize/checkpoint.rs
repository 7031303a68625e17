//! Checkpoints: the whole state of a run ([`Nsga2State`]) in a JSON file with the problem it
//! belongs to, written atomically (temporary file, then rename), so an interrupted run leaves
//! the last complete checkpoint and never half of one.
//!
//! A checkpoint resumes only into the same problem: the same model, specs, objectives,
//! constraints, reference point, population, seed and archive setting (the
//! [`OptimizePlan::problem_spec`], compared by its hash). The number of generations may grow.

use super::plan::OptimizePlan;
use crate::error::{Result, SweepError};
use crate::sink::AtomicFile;
use hevis_optimize::Nsga2State;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// The format tag of a checkpoint file.
pub const FORMAT: &str = "hevis-optimize-checkpoint/1";

#[derive(Serialize, Deserialize)]
struct Checkpoint {
    format: String,
    hevis_version: String,
    problem_hash: String,
    problem: String,
    state: Nsga2State,
}

/// Writes `state` of `plan`'s run to `path`, atomically.
pub fn write(path: &Path, plan: &OptimizePlan, state: &Nsga2State) -> Result<()> {
    let checkpoint = Checkpoint {
        format: FORMAT.to_string(),
        hevis_version: env!("CARGO_PKG_VERSION").to_string(),
        problem_hash: plan.problem_hash.clone(),
        problem: plan.problem_spec.clone(),
        state: state.clone(),
    };
    let mut file = AtomicFile::create(path)?;
    let context = || format!("writing checkpoint {}", path.display());
    serde_json::to_writer(file.file(), &checkpoint)
        .map_err(|e| SweepError::io(context(), e.into()))?;
    file.file()
        .write_all(b"\n")
        .map_err(|e| SweepError::io(context(), e))?;
    file.commit()
}

/// Reads the state in `path`, refusing a file that is not a checkpoint or belongs to another
/// problem.
pub fn read(path: &Path, plan: &OptimizePlan) -> Result<Nsga2State> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SweepError::Request(format!("--resume {shown}: cannot read: {e}")))?;
    let checkpoint: Checkpoint = serde_json::from_str(&text).map_err(|e| {
        SweepError::Request(format!(
            "--resume {shown}: not a hevis optimize checkpoint ({e})"
        ))
    })?;
    if checkpoint.format != FORMAT {
        return Err(SweepError::Request(format!(
            "--resume {shown}: checkpoint format '{}', this hevis reads '{FORMAT}'",
            checkpoint.format
        )));
    }
    if checkpoint.problem_hash != plan.problem_hash {
        return Err(SweepError::Request(format!(
            "--resume {shown}: a checkpoint of another problem ({}); this run is {}",
            checkpoint.problem, plan.problem_spec
        )));
    }
    if checkpoint.state.generation > plan.config.generations {
        return Err(SweepError::Request(format!(
            "--resume {shown}: the checkpoint is at generation {}, beyond --generations {}",
            checkpoint.state.generation, plan.config.generations
        )));
    }
    Ok(checkpoint.state)
}
