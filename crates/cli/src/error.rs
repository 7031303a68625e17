//! The error that marks a usage problem (exit status 2) as opposed to a runtime failure.

use thiserror::Error;

/// A problem with what the user asked for: a malformed flag or spec, an invalid geometry, an
/// unreadable input. The CLI reports it on one line and exits with status 2.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct UsageError(pub String);

impl UsageError {
    /// A usage error with the given message.
    pub fn new(message: impl Into<String>) -> Self {
        UsageError(message.into())
    }
}

/// Wraps a library geometry error as a usage error, prefixed with what it was about.
pub fn geometry(context: &str, err: hevis_magnetics::GeometryError) -> anyhow::Error {
    UsageError(format!("{context}: {err}")).into()
}
