//! `hevis optimize MODEL [FLAGS]`: NSGA-II over any sweep model.
//!
//! The flags of a model are its sweep flags: an input given a range (`lin:A:B:N`, `log:A:B:N`,
//! `list:..`) is a decision variable, any other a constant. Objectives, constraints, the
//! algorithm's settings, checkpoints and the output are the flags below; what they mean is
//! `hevis_sweep::optimize`'s, and this module only hands it the texts given.

use crate::flags::{given, input_arg, option_arg, options_given};
use crate::models;
use crate::UsageError;
use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use hevis_model::{Model, Sense};
use hevis_optimize::Nsga2Config;
use hevis_sweep::optimize::{
    run, OptimizeDestination, OptimizeOptions, OptimizePlan, OptimizeRequest, Selection,
};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// The `optimize` subcommand with one sub-subcommand per model.
pub fn command() -> Command {
    let mut optimize = Command::new("optimize")
        .about("Multi-objective design optimisation (NSGA-II) of any model: the final front with every column, CSV to stdout, or CSV/MCAP/Parquet files")
        .subcommand_required(true);
    for model in models::all() {
        optimize = optimize.subcommand(model_command(model.as_ref()));
    }
    optimize
}

fn model_command(model: &dyn Model) -> Command {
    let defaults = model.optimization();
    let config = Nsga2Config::default();
    let objectives = |sense: Sense| {
        let list: Vec<&str> = defaults
            .objectives
            .iter()
            .filter(|o| o.sense == sense)
            .map(|o| o.column)
            .collect();
        if defaults.objectives.is_empty() {
            String::new()
        } else if list.is_empty() {
            " [default: none]".to_string()
        } else {
            format!(" [default: {}]", list.join(","))
        }
    };
    let mut cmd = Command::new(model.name())
        .about(format!(
            "Optimise {} (a flag given lin:A:B:N, log:A:B:N or list:.. is a decision variable; N is ignored)",
            model.about()
        ))
        .allow_negative_numbers(true);
    for input in model.inputs() {
        let mut arg = input_arg(input, "SPEC");
        if let Some((_, range)) = defaults.search.iter().find(|(n, _)| *n == input.name) {
            arg = arg.help(format!("{} [default: {range}]", input.help));
        }
        cmd = cmd.arg(arg);
    }
    if !model.options().is_empty() {
        cmd = cmd.next_help_heading("Options (one value for the whole run)");
        for option in model.options() {
            cmd = cmd.arg(option_arg(option));
        }
    }
    cmd.next_help_heading("Objectives and constraints")
        .arg(Arg::new("minimize").long("minimize").value_name("COL,..").action(ArgAction::Append).help(format!("columns to minimise{}", objectives(Sense::Minimize))))
        .arg(Arg::new("maximize").long("maximize").value_name("COL,..").action(ArgAction::Append).help(format!("columns to maximise{}", objectives(Sense::Maximize))))
        .arg(Arg::new("constraint").long("constraint").value_name("COL>=V").action(ArgAction::Append).help("a bound on a column, COL>=VALUE or COL<=VALUE (repeatable); Deb's constrained domination"))
        .arg(Arg::new("hv_reference").long("hv-reference").value_name("V,..").allow_hyphen_values(true).help(if defaults.hypervolume_reference.is_empty() {
            "hypervolume reference point, one value per objective in its column's values [default: the initial population's nadir plus a tenth of its range]".to_string()
        } else {
            format!("hypervolume reference point, one value per objective in its column's values [default: {} for the default objectives, else the initial population's nadir plus a tenth of its range]", defaults.hypervolume_reference.iter().map(|v| hevis_model::format_float(*v)).collect::<Vec<_>>().join(","))
        }))
        .next_help_heading("Algorithm")
        .arg(Arg::new("population").long("population").value_name("N").value_parser(clap::value_parser!(usize)).default_value(config.population.to_string()).help("population size (at least 4; any size)"))
        .arg(Arg::new("generations").long("generations").value_name("G").value_parser(clap::value_parser!(usize)).default_value(config.generations.to_string()).help("generations after the initial population"))
        .arg(Arg::new("seed").long("seed").value_name("S").value_parser(clap::value_parser!(u64)).default_value(config.seed.to_string()).help("seed of the random stream; the same seed gives the same bytes for any --threads"))
        .arg(Arg::new("threads").long("threads").value_name("N").value_parser(clap::value_parser!(usize)).help("worker threads for the evaluations [default: all cores]"))
        .arg(Arg::new("checkpoint").long("checkpoint").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help("write the run's whole state to FILE (atomically) every --checkpoint-every generations and after the last"))
        .arg(Arg::new("checkpoint_every").long("checkpoint-every").value_name("K").value_parser(clap::value_parser!(usize)).default_value("10").help("generations between checkpoints"))
        .arg(Arg::new("resume").long("resume").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help("continue the run whose checkpoint FILE is (same problem; --generations may grow): the same bytes as a run that never stopped"))
        .next_help_heading("Output")
        .arg(Arg::new("output").short('o').long("output").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help("write the designs to FILE (.csv or .parquet, with the hypervolume history in FILE_STEM.hypervolume.csv or .parquet; or .mcap, both as channels) instead of CSV on stdout (- is stdout)"))
        .arg(Arg::new("format").long("format").value_name("csv|mcap|parquet").help("output format when the extension does not say"))
        .arg(Arg::new("all").long("all").action(ArgAction::SetTrue).conflicts_with("archive").help("write the whole final population (every rank), not only its first front"))
        .arg(Arg::new("archive").long("archive").action(ArgAction::SetTrue).help("write the non-dominated set of every design the run evaluated"))
        .arg(Arg::new("quiet").long("quiet").short('q').action(ArgAction::SetTrue).help("no summary on stderr"))
        .arg(Arg::new("lb").long("lb").hide(true).allow_hyphen_values(true))
        .arg(Arg::new("ub").long("ub").hide(true).allow_hyphen_values(true))
}

fn all(m: &ArgMatches, id: &str) -> Vec<String> {
    m.get_many::<String>(id)
        .map(|v| v.cloned().collect())
        .unwrap_or_default()
}

fn number<T: Copy + Send + Sync + 'static>(m: &ArgMatches, id: &str) -> Result<T, UsageError> {
    m.get_one::<T>(id)
        .copied()
        .ok_or_else(|| UsageError(format!("--{id} has no value")))
}

/// Runs `hevis optimize NAME` with its matches; setting `stop` ends the run between
/// generations (the checkpoint, if one is asked for, written first).
pub fn run_command(
    name: &str,
    m: &ArgMatches,
    stop: Option<&AtomicBool>,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    let model = models::find(name).ok_or_else(|| UsageError(format!("unknown model '{name}'")))?;
    if m.contains_id("lb") && m.get_one::<String>("lb").is_some()
        || m.get_one::<String>("ub").is_some()
    {
        return Err(UsageError(format!(
            "--lb/--ub are gone: give each decision variable a range on its own flag, e.g. hevis optimize {name} --ks lin:4000:30000:2 --cs lin:100:3000:2"
        ))
        .into());
    }
    let selection = if m.get_flag("all") {
        Selection::All
    } else if m.get_flag("archive") {
        Selection::Archive
    } else {
        Selection::Front
    };
    let request = OptimizeRequest {
        specs: given(m, model.inputs()),
        options: options_given(m, model.options()),
        minimize: all(m, "minimize"),
        maximize: all(m, "maximize"),
        constraints: all(m, "constraint"),
        population: number(m, "population")?,
        generations: number(m, "generations")?,
        seed: number(m, "seed")?,
        hypervolume_reference: m.get_one::<String>("hv_reference").cloned(),
        selection,
    };
    let plan = OptimizePlan::new(model, &request)?;
    let destination = match m.get_one::<PathBuf>("output") {
        Some(path) if path.as_os_str() != "-" => OptimizeDestination::File(path.clone()),
        _ => OptimizeDestination::Stdout,
    };
    let options = OptimizeOptions {
        destination,
        format: m.get_one::<String>("format").cloned(),
        threads: m.get_one::<usize>("threads").copied(),
        checkpoint: m.get_one::<PathBuf>("checkpoint").cloned(),
        checkpoint_every: number(m, "checkpoint_every")?,
        resume: m.get_one::<PathBuf>("resume").cloned(),
        quiet: m.get_flag("quiet"),
    };
    run(&plan, &options, stop, err)?;
    Ok(())
}
