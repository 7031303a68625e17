//! What `hevis sensitivity` and `hevis tolerance` share: one subcommand per model with the
//! model's flags, the output flags, the request of specs, and the report of a study's errors.

use super::sweep::design_arg;
use crate::flags::{given, input_arg, option_arg, options_given};
use crate::models;
use crate::UsageError;
use clap::{Arg, ArgAction, ArgMatches, Command};
use hevis_model::Model;
use hevis_sensitivity::StudyError;
use hevis_sweep::sink::series::SeriesTarget;
use hevis_sweep::{Request, SweepError};
use std::path::{Path, PathBuf};

/// A study's command with one subcommand per model, each with the model's flags and `extra`.
pub fn command(
    name: &'static str,
    about: &'static str,
    per_model: fn(&dyn Model) -> Command,
) -> Command {
    let mut cmd = Command::new(name).about(about).subcommand_required(true);
    for model in models::all() {
        cmd = cmd.subcommand(per_model(model.as_ref()));
    }
    cmd
}

/// A model's subcommand: one flag per input (`value_name`), its options, the design file.
pub fn model_command(model: &dyn Model, about: String, value_name: &'static str) -> Command {
    let mut cmd = Command::new(model.name())
        .about(about)
        .allow_negative_numbers(true);
    for input in model.inputs() {
        cmd = cmd.arg(input_arg(input, value_name));
    }
    if !model.options().is_empty() {
        cmd = cmd.next_help_heading("Options (one value for the whole run)");
        for option in model.options() {
            cmd = cmd.arg(option_arg(option));
        }
    }
    cmd.next_help_heading("Study").arg(design_arg())
}

/// The output flags of a study.
pub fn output_args(cmd: Command, what: &'static str) -> Command {
    cmd.next_help_heading("Output")
        .arg(Arg::new("output").short('o').long("output").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help(what))
        .arg(Arg::new("format").long("format").value_name("csv|mcap|parquet").help("output format when the extension does not say"))
        .arg(Arg::new("samples_out").long("samples-out").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help("also write every evaluated point to FILE (.csv, .mcap or .parquet), as hevis sweep --design writes them"))
        .arg(Arg::new("threads").long("threads").value_name("N").value_parser(clap::value_parser!(usize)).help("worker threads [default: all cores]"))
        .arg(Arg::new("quiet").long("quiet").short('q').action(ArgAction::SetTrue).help("no progress bar and no summary on stderr"))
}

/// The model called `name` and the sweep request its flags make.
pub fn request(name: &str, m: &ArgMatches) -> Result<(Box<dyn Model>, Request), UsageError> {
    let model = models::find(name).ok_or_else(|| UsageError(format!("unknown model '{name}'")))?;
    let request = Request {
        specs: given(m, model.inputs()),
        options: options_given(m, model.options()),
        ..Request::default()
    };
    Ok((model, request))
}

/// Where `-o` sends the table.
pub fn target(m: &ArgMatches) -> SeriesTarget<'_> {
    match m.get_one::<PathBuf>("output") {
        Some(path) if path.as_os_str() != "-" => SeriesTarget::File(path.as_path()),
        _ => SeriesTarget::Stdout,
    }
}

/// `FILE.csv` -> `FILE.NAME.csv`.
pub fn sidecar(path: &Path, name: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "csv".to_string());
    path.with_file_name(format!("{stem}.{name}.{ext}"))
}

/// A study's error as the CLI reports it (usage errors exit 2).
pub fn report(e: StudyError) -> anyhow::Error {
    if let StudyError::Sweep(SweepError::Interrupted { done }) = e {
        // Kept a SweepError, for the binary's exit status 128 + signal.
        return SweepError::Interrupted {
            done: format!(
                "the study was stopped before it was complete ({done}); nothing written: rerun it"
            ),
        }
        .into();
    }
    if e.is_usage() {
        UsageError(e.to_string()).into()
    } else {
        anyhow::anyhow!(e)
    }
}

/// The command line as run, the program named `hevis`.
pub fn command_line() -> String {
    std::iter::once("hevis".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A number for a summary line: 4 significant digits.
pub fn short(x: f64) -> String {
    if x.is_nan() {
        return "-".to_string();
    }
    let s = format!("{x:.4}");
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:.4e}")
    } else {
        s
    }
}
