//! `hevis sweep MODEL [FLAGS]`: any model over any design into CSV, MCAP or Parquet, whole or
//! sharded.
//!
//! The flags of a model are made from its table, so every model gets the same interface: one
//! flag per input taking a spec (`0.6`, `lin:A:B:N`, `log:A:B:N`, `list:A,B,C`), its options,
//! and the design, output and sharding flags below. What the flags mean is `hevis_sweep`'s:
//! this module only hands it the texts given.

use crate::flags::{given, input_arg, option_arg, options_given};
use crate::models;
use crate::UsageError;
use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use hevis_model::Model;
use hevis_sweep::{run, Destination, Plan, Points, Request, RunOptions};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The `sweep` subcommand with one sub-subcommand per model.
pub fn command() -> Command {
    let mut sweep = Command::new("sweep")
        .about(
            "Evaluate a model over a design of parameter values; CSV to stdout, or CSV/MCAP/Parquet files",
        )
        .subcommand_required(true)
        .arg_required_else_help(false);
    for model in models::all() {
        sweep = sweep.subcommand(model_command(model.as_ref()));
    }
    sweep
}

fn model_command(model: &dyn Model) -> Command {
    let mut cmd = Command::new(model.name())
        .about(format!(
            "Sweep {} (every flag takes a spec: 0.6, lin:A:B:N, log:A:B:N, list:A,B,C)",
            model.about()
        ))
        .allow_negative_numbers(true)
        .after_help(
            "Allowed values: a quantity with no upper bound in physics (a length, a current, a \
             stiffness, a ratio) has one far beyond any device (10 m, 10 kA, 1e10 N/m, 1e6), \
             which keeps the arithmetic finite; a row whose promised result is still not finite \
             is written failed, naming the column.\n\
             SIGINT, SIGTERM or SIGHUP stops the run at the next block: no partial file is left, \
             one line says what is complete (an --out-dir run resumes when rerun), exit 130, 143 \
             or 129.",
        );
    for input in model.inputs() {
        cmd = cmd.arg(input_arg(input, "SPEC"));
    }
    if !model.options().is_empty() {
        cmd = cmd.next_help_heading("Options (one value for the whole run)");
        for option in model.options() {
            cmd = cmd.arg(option_arg(option));
        }
    }
    cmd.next_help_heading("Design")
        .arg(Arg::new("sample").long("sample").value_name("lhs|halton|sobol").help("draw --samples points instead of the full factorial grid"))
        .arg(Arg::new("samples").long("samples").value_name("N").value_parser(clap::value_parser!(u64)).help("number of sampled points"))
        .arg(Arg::new("seed").long("seed").value_name("S").value_parser(clap::value_parser!(u64)).help("seed of the sampler [default: 0]"))
        .arg(design_arg())
        .next_help_heading("Output")
        .arg(Arg::new("output").short('o').long("output").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help("write to FILE (.csv, .mcap or .parquet) instead of CSV on stdout (- is stdout)"))
        .arg(Arg::new("format").long("format").value_name("csv|mcap|parquet").help("output format when the extension does not say"))
        .arg(Arg::new("columns").long("columns").value_name("A,B,...").help("write only these columns, in this order (hevis columns lists them)"))
        .arg(Arg::new("threads").long("threads").value_name("N").value_parser(clap::value_parser!(usize)).help("worker threads [default: all cores]"))
        .arg(Arg::new("quiet").long("quiet").short('q').action(ArgAction::SetTrue).help("no progress bar and no summary on stderr"))
        .next_help_heading("Sharding")
        .arg(Arg::new("shard").long("shard").value_name("K/N").help("evaluate the K-th (0-based) of N contiguous index ranges; falls back to SLURM_ARRAY_TASK_ID/COUNT or JOB_COMPLETION_INDEX with --shards"))
        .arg(Arg::new("shards").long("shards").value_name("N").value_parser(clap::value_parser!(u64)).help("number of shards (with --out-dir: run all N locally, skipping complete ones)"))
        .arg(Arg::new("out_dir").long("out-dir").value_name("DIR").value_parser(clap::value_parser!(PathBuf)).help("write shard files shard-K-of-N.EXT with manifests into DIR"))
}

/// `--design FILE`, shared by sweep, sensitivity and tolerance.
pub fn design_arg() -> Arg {
    Arg::new("design")
        .long("design")
        .value_name("FILE")
        .value_parser(clap::value_parser!(PathBuf))
        .help("evaluate the points of a CSV or Parquet file whose columns name inputs (flags' units, choices by name), in its order; its columns replace those flags, every other flag must be a constant")
}

/// Runs `hevis sweep NAME` with its matches.
pub fn run_command(
    name: &str,
    m: &ArgMatches,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    run_cancellable(name, m, None, err)
}

/// Runs `hevis sweep NAME` with its matches, stopping at the next block once `cancel` is set
/// (the binary sets it on SIGINT, SIGTERM and SIGHUP).
pub fn run_cancellable(
    name: &str,
    m: &ArgMatches,
    cancel: Option<Arc<AtomicBool>>,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    let model = models::find(name).ok_or_else(|| UsageError(format!("unknown model '{name}'")))?;
    let request = Request {
        specs: given(m, model.inputs()),
        options: options_given(m, model.options()),
        sample: m.get_one::<String>("sample").cloned(),
        samples: m.get_one::<u64>("samples").copied(),
        seed: m.get_one::<u64>("seed").copied(),
        columns: m.get_one::<String>("columns").cloned(),
        points: m.get_one::<PathBuf>("design").cloned().map(Points::File),
    };
    let plan = Plan::new(model, &request)?;
    let output = m.get_one::<PathBuf>("output").cloned();
    let out_dir = m.get_one::<PathBuf>("out_dir").cloned();
    let destination = match (output, out_dir) {
        (Some(_), Some(_)) => {
            return Err(UsageError::new("give -o FILE or --out-dir DIR, not both").into())
        }
        (Some(path), None) if path.as_os_str() == "-" => Destination::Stdout,
        (Some(path), None) => Destination::File(path),
        (None, Some(dir)) => Destination::OutDir(dir),
        (None, None) => Destination::Stdout,
    };
    let quiet = m.get_flag("quiet");
    let options = RunOptions {
        destination,
        format: m.get_one::<String>("format").cloned(),
        shard: m.get_one::<String>("shard").cloned(),
        shards: m.get_one::<u64>("shards").copied(),
        threads: m.get_one::<usize>("threads").copied(),
        progress: !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()),
        quiet,
        cancel,
    };
    run(&plan, &options, &|k| std::env::var(k).ok(), err)?;
    Ok(())
}
