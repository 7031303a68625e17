//! The hevis command line as a library: argument definitions, body specs, and one module per
//! command. Every model, study and sink lives in the library crates; a command maps its flags
//! onto library calls and writes what they return. The binary (`main.rs`) only parses and
//! dispatches, so every command is testable without spawning a process.
//!
//! Exit status: 0 on success (also when a reader of standard output stops reading, `| head`),
//! 2 for usage errors (malformed flags or specs, invalid geometry, unreadable inputs), 1 for
//! anything else (an output that cannot be written); a sweep stopped by SIGINT, SIGTERM or
//! SIGHUP exits with 130, 143 or 129 after one line on what is complete ([`signals`]).
#![deny(missing_docs)]

pub mod args;
pub mod commands;
pub mod error;
pub mod flags;
pub mod fuzzing;
pub mod models;
pub mod signals;
pub mod spec;

pub use error::UsageError;
