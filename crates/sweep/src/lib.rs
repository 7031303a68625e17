//! The sweep engine: any [`Model`] over any design, in parallel, into any sink.
//!
//! A model (`hevis-model`) declares its inputs (each a flag and a column) and unit-carrying
//! outputs once, and evaluates one design point as a pure function. This crate
//! - turns each input's spec (`0.6`, `lin:A:B:N`, `log:A:B:N`, `list:A,B,C`) into values
//!   ([`param`]), and the specs into a design with random access by index: the full factorial
//!   grid, or `lhs`/`halton`/`sobol` samples drawn from each swept input's range with a seed
//!   ([`design`]), or the rows of a table: a CSV or Parquet design file, or the points a study
//!   makes ([`design_file`]);
//! - resolves what a run is from the specs the user gave by input name ([`plan`]): defaults,
//!   presets and shorthands, the methods the run uses and so the columns it writes, the
//!   canonical spec and its hash;
//! - evaluates the index range of a run (the whole sweep, or one shard of it) on a rayon pool,
//!   block by block, encoding each block's rows in parallel and writing them in index order, so
//!   the output is byte-identical whatever the thread count ([`engine`]);
//! - writes CSV, MCAP or Parquet through one encoder/writer interface, to a temporary file renamed only
//!   when complete, or CSV to standard output ([`sink`]), and time series and small tables for
//!   the commands that are not sweeps ([`sink::series`]);
//! - optimises any model over the same flags with NSGA-II, against any of its columns and under
//!   constraints on them, with checkpoints ([`optimize`]);
//! - splits a sweep into contiguous shards with manifests, and merges or resumes them
//!   ([`shard`], [`merge`]), one writer per shard of a directory ([`lock`]); [`run`] puts it
//!   together for a destination, stops at a block when cancelled, and removes the temporary
//!   files of dead runs ([`sink::stale`]).
//!
//! A model never sees flags, files or threads; a sink never sees a model. The crate knows no
//! command-line parser: its errors ([`SweepError`]) say which flag was wrong, and whether the
//! user or the machine is at fault.
#![deny(missing_docs)]

pub mod design;
pub mod design_file;
pub mod engine;
pub mod error;
pub mod lock;
pub mod merge;
pub mod optimize;
pub mod param;
pub mod plan;
pub mod run;
pub mod shard;
pub mod sink;

pub use error::{Result, SweepError};
pub use hevis_model::{
    format_float, Domain, Input, InputKind, Model, ModelOption, Observer, OptionRole, Output,
    Status, BLOCK_ROWS,
};
pub use plan::{Plan, Points, Request};
pub use run::{run, Destination, RunOptions};
