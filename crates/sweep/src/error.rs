//! What can go wrong in a sweep, and whose fault it is.

use std::path::PathBuf;
use thiserror::Error;

/// A sweep that cannot be set up or written.
#[derive(Debug, Error)]
pub enum SweepError {
    /// A flag's spec that does not parse or leaves its input's domain.
    #[error("{flag} '{text}': {why}")]
    Spec {
        /// The flag (`--gap-mm`).
        flag: String,
        /// What was given.
        text: String,
        /// Why it is refused.
        why: String,
    },
    /// A design that cannot be made (too many points, a sampler's limits).
    #[error("{0}")]
    Design(String),
    /// A request that contradicts itself or the model (an input its run's methods do not
    /// read, two options setting one input, an unknown column, a format that cannot stream).
    #[error("{0}")]
    Request(String),
    /// A design point that breaks a rule across inputs.
    #[error("design point {index}: {message}")]
    Point {
        /// The design index.
        index: u64,
        /// The model's message, naming the flags.
        message: String,
    },
    /// An output that cannot be created where the user asked for it.
    #[error("{}: {why}", path.display())]
    Destination {
        /// The file.
        path: PathBuf,
        /// Why (`cannot write: ...`, `is a directory`).
        why: String,
    },
    /// Shards that do not make one sweep, or a shard that is not complete.
    #[error("{0}")]
    Shard(String),
    /// Reading or writing failed once the run was under way.
    #[error("{context}: {source}")]
    Io {
        /// What was being done.
        context: String,
        /// The failure.
        source: std::io::Error,
    },
    /// The reader of standard output went away (`| head`): the rows written so far are all it
    /// wanted.
    #[error("standard output closed")]
    BrokenPipe,
    /// A file in a format hevis writes that does not read back (a damaged MCAP shard).
    #[error("{0}")]
    Format(String),
    /// An output another process is writing (it holds the lock).
    #[error("{0}")]
    Locked(String),
    /// The run was cancelled (a signal) before it was complete; its temporary files are gone.
    #[error("{done}")]
    Interrupted {
        /// What is complete: for a file, that none was written; for an output directory, its
        /// shards that are complete and valid (a rerun resumes from them).
        done: String,
    },
}

impl SweepError {
    /// Whether the user's request is at fault (the CLI exits with status 2), as opposed to a
    /// failure of the machine or the file system during the run.
    pub fn is_usage(&self) -> bool {
        !matches!(
            self,
            SweepError::Io { .. }
                | SweepError::BrokenPipe
                | SweepError::Locked(_)
                | SweepError::Interrupted { .. }
        )
    }

    /// An I/O failure with what was being done.
    pub fn io(context: impl Into<String>, source: std::io::Error) -> SweepError {
        if source.kind() == std::io::ErrorKind::BrokenPipe {
            return SweepError::BrokenPipe;
        }
        SweepError::Io {
            context: context.into(),
            source,
        }
    }
}

/// The result of sweep operations.
pub type Result<T, E = SweepError> = std::result::Result<T, E>;
