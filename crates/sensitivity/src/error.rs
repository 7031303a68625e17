//! What can go wrong in a sensitivity or tolerance study, and whose fault it is.

use hevis_sweep::SweepError;
use thiserror::Error;

/// A study that cannot be set up or run.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The request is at fault: a factor, a tolerance, a requirement, a sample size, a design
    /// file that is not what the study needs.
    #[error("{0}")]
    Usage(String),
    /// The sweep beneath the study failed (a spec, a design file, a point, an output file).
    #[error(transparent)]
    Sweep(#[from] SweepError),
}

impl StudyError {
    /// Whether the user's request is at fault (the CLI exits with status 2).
    pub fn is_usage(&self) -> bool {
        match self {
            StudyError::Usage(_) => true,
            StudyError::Sweep(e) => e.is_usage(),
        }
    }
}

/// The result of a study.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;
