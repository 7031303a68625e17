//! The hevis command line as a library: argument definitions, body specs, output writing, and
//! one module per command. The binary (`main.rs`) only parses and dispatches, so every command
//! is testable without spawning a process.
//!
//! Exit status: 0 on success, 2 for usage errors (malformed flags or specs, invalid geometry,
//! unreadable inputs), 1 for anything else (an output that cannot be written).
#![deny(missing_docs)]

pub mod args;
pub mod commands;
pub mod error;
pub mod models;
pub mod output;
pub mod series;
pub mod spec;
pub mod sweep;

pub use error::UsageError;
