//! `hevis sweep MODEL [FLAGS]`: any model over any design into CSV or MCAP, whole or sharded.
//!
//! The flags of a model are built from its input list, so every model gets the same interface:
//! one flag per input taking a spec (`0.6`, `lin:A:B:N`, `log:A:B:N`, `list:A,B,C`), plus the
//! design, output and sharding flags below. With every input constant the command prints one row.
//! A model's options (presets, shorthands such as `--band-rad-s LO:HI`) supply specs for some of
//! its inputs: an input's own flag overrides a preset and conflicts with a shorthand. The specs
//! so resolved, not the options, are what the canonical spec and command line record.

use crate::models;
use crate::sweep::design::{Design, DesignKind, Sampler};
use crate::sweep::engine::{self, Observer, Run};
use crate::sweep::param::ParamSpec;
use crate::sweep::shard::{self, Manifest, Shard};
use crate::sweep::sink::csv::{CsvEncoder, CsvWriter};
use crate::sweep::sink::mcap::{McapEncoder, McapWriter, RunInfo};
use crate::sweep::sink::{AtomicFile, Format, Layout};
use crate::sweep::{Model, OptionRole};
use crate::UsageError;
use anyhow::{Context, Result};
use clap::{Arg, ArgAction, ArgMatches, Command};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The `sweep` subcommand with one sub-subcommand per model.
pub fn command() -> Command {
    let mut sweep = Command::new("sweep")
        .about(
            "Evaluate a model over a design of parameter values; CSV to stdout, or CSV/MCAP files",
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
            "Sweep the {} model (every flag takes a spec: 0.6, lin:A:B:N, log:A:B:N, list:A,B,C)",
            model.name()
        ))
        .allow_negative_numbers(true);
    for input in model.inputs() {
        let flag = input.flag();
        let id: &'static str = input.name;
        let mut arg = Arg::new(id)
            .long(flag.trim_start_matches("--").to_string())
            .value_name("SPEC")
            .allow_hyphen_values(true)
            .help(format!("{} [default: {}]", input.help, input.default));
        for &(name, alias) in model.flag_aliases() {
            if name == input.name {
                arg = arg.visible_alias(alias);
            }
        }
        cmd = cmd.arg(arg);
    }
    if !model.options().is_empty() {
        cmd = cmd.next_help_heading("Options (one value for the whole run)");
        for option in model.options() {
            let flag = option.flag();
            cmd = cmd.arg(
                Arg::new(option.name)
                    .long(flag.trim_start_matches("--").to_string())
                    .value_name(option.value_name)
                    .allow_hyphen_values(true)
                    .help(option.help),
            );
        }
    }
    cmd.next_help_heading("Design")
        .arg(Arg::new("sample").long("sample").value_name("lhs|halton|sobol").help("draw --samples points instead of the full factorial grid"))
        .arg(Arg::new("samples").long("samples").value_name("N").value_parser(clap::value_parser!(u64)).help("number of sampled points"))
        .arg(Arg::new("seed").long("seed").value_name("S").value_parser(clap::value_parser!(u64)).help("seed of the sampler [default: 0]"))
        .next_help_heading("Output")
        .arg(Arg::new("output").short('o').long("output").value_name("FILE").value_parser(clap::value_parser!(PathBuf)).help("write to FILE (.csv or .mcap) instead of CSV on stdout"))
        .arg(Arg::new("format").long("format").value_name("csv|mcap").help("output format when the extension does not say"))
        .arg(Arg::new("columns").long("columns").value_name("A,B,...").help("write only these columns, in this order"))
        .arg(Arg::new("threads").long("threads").value_name("N").value_parser(clap::value_parser!(usize)).help("worker threads [default: all cores]"))
        .arg(Arg::new("quiet").long("quiet").short('q').action(ArgAction::SetTrue).help("no progress bar and no summary on stderr"))
        .next_help_heading("Sharding")
        .arg(Arg::new("shard").long("shard").value_name("K/N").help("evaluate the K-th (0-based) of N contiguous index ranges; falls back to SLURM_ARRAY_TASK_ID/COUNT or JOB_COMPLETION_INDEX with --shards"))
        .arg(Arg::new("shards").long("shards").value_name("N").value_parser(clap::value_parser!(u64)).help("number of shards (with --out-dir: run all N locally, skipping complete ones)"))
        .arg(Arg::new("out_dir").long("out-dir").value_name("DIR").value_parser(clap::value_parser!(PathBuf)).help("write shard files shard-K-of-N.EXT with manifests into DIR"))
}

/// Everything a sweep needs, resolved from the flags.
struct Plan {
    model: Box<dyn Model>,
    design: Design,
    layout: Layout,
    canonical: String,
    command_line: String,
    spec_hash: String,
    seed: String,
}

fn plan(name: &str, m: &ArgMatches) -> Result<Plan, UsageError> {
    let model = models::find(name).ok_or_else(|| UsageError(format!("unknown model '{name}'")))?;
    let mut specs = Vec::new();
    let mut command_line = format!("hevis sweep {name}");
    let mut canonical = format!("hevis {};model={name}", env!("CARGO_PKG_VERSION"));
    let from_options = option_specs(model.as_ref(), m)?;
    for input in model.inputs() {
        let text = match (
            m.get_one::<String>(input.name),
            from_options.get(input.name),
        ) {
            (Some(_), Some((OptionRole::Shorthand, option, _))) => {
                return Err(UsageError(format!(
                    "{option} and {} both set {}; give one of them",
                    input.flag(),
                    input.name
                )))
            }
            (Some(text), _) => text.as_str(),
            (None, Some((_, _, text))) => text.as_str(),
            (None, None) => input.default,
        };
        let spec = ParamSpec::parse(input, text)?;
        let c = spec.canonical(input);
        command_line.push_str(&format!(" {} {c}", input.flag()));
        canonical.push_str(&format!(";{}={c}", input.name));
        specs.push(spec);
    }
    let sample = m.get_one::<String>("sample");
    let samples = m.get_one::<u64>("samples").copied();
    let seed = m.get_one::<u64>("seed").copied();
    let kind = match sample {
        Some(method) => {
            let method = Sampler::parse(method)?;
            let samples = samples.ok_or_else(|| UsageError::new("--sample needs --samples N"))?;
            DesignKind::Sampled {
                method,
                samples,
                seed: seed.unwrap_or(0),
            }
        }
        None => {
            if samples.is_some() || seed.is_some() {
                return Err(UsageError::new(
                    "--samples and --seed go with --sample lhs|halton|sobol",
                ));
            }
            DesignKind::Factorial
        }
    };
    let design = Design::new(model.inputs(), specs, kind)?;
    let layout = match m.get_one::<String>("columns") {
        Some(selection) => Layout::select(model.as_ref(), selection)?,
        None => Layout::full(model.as_ref()),
    };
    if let DesignKind::Sampled {
        method,
        samples,
        seed,
    } = design.kind()
    {
        command_line.push_str(&format!(
            " --sample {} --samples {samples} --seed {seed}",
            method.name()
        ));
    }
    if let Some(selection) = m.get_one::<String>("columns") {
        command_line.push_str(&format!(" --columns {selection}"));
    }
    canonical.push_str(&format!(
        ";design={};columns={}",
        design.canonical(),
        layout.names.join(",")
    ));
    let spec_hash = shard::text_digest(&canonical);
    let seed = match design.kind() {
        DesignKind::Sampled { seed, .. } => seed.to_string(),
        DesignKind::Factorial => String::new(),
    };
    Ok(Plan {
        model,
        design,
        layout,
        canonical,
        command_line,
        spec_hash,
        seed,
    })
}

/// The input specs the model's options supply, by input name, with the role and flag of the
/// option that set each. Shorthands override presets; two shorthands setting one input, or an
/// option naming an input the model does not have, are usage errors.
fn option_specs(
    model: &dyn Model,
    m: &ArgMatches,
) -> Result<BTreeMap<&'static str, (OptionRole, String, String)>, UsageError> {
    let mut specs: BTreeMap<&'static str, (OptionRole, String, String)> = BTreeMap::new();
    for role in [OptionRole::Defaults, OptionRole::Shorthand] {
        for option in model.options().iter().filter(|o| o.role == role) {
            let Some(value) = m.get_one::<String>(option.name) else {
                continue;
            };
            let flag = option.flag();
            let expanded = (option.expand)(value)
                .map_err(|why| UsageError(format!("{flag} '{value}': {why}")))?;
            for (input, spec) in expanded {
                if !model.inputs().iter().any(|i| i.name == input) {
                    return Err(UsageError(format!(
                        "{flag}: the {} model has no input '{input}'",
                        model.name()
                    )));
                }
                if let Some((OptionRole::Shorthand, other, _)) = specs.get(input) {
                    return Err(UsageError(format!(
                        "{other} and {flag} both set {input}; give one of them"
                    )));
                }
                specs.insert(input, (role, flag.clone(), spec));
            }
        }
    }
    Ok(specs)
}

/// Runs `hevis sweep NAME` with its matches.
pub fn run(name: &str, m: &ArgMatches, err: &mut (dyn std::io::Write + Send)) -> Result<()> {
    let plan = plan(name, m)?;
    let threads = match m.get_one::<usize>("threads").copied() {
        Some(0) => return Err(UsageError::new("--threads 0: need at least one thread").into()),
        Some(n) => n,
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
    };
    let quiet = m.get_flag("quiet");
    let progress = !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr());
    let output = m.get_one::<PathBuf>("output").cloned();
    let out_dir = m.get_one::<PathBuf>("out_dir").cloned();
    if output.is_some() && out_dir.is_some() {
        return Err(UsageError::new("give -o FILE or --out-dir DIR, not both").into());
    }
    let format = Format::resolve(
        m.get_one::<String>("format").map(String::as_str),
        output.as_deref(),
    )?;
    let shards = m.get_one::<u64>("shards").copied();
    if shards == Some(0) {
        return Err(UsageError::new("--shards 0: need at least one shard").into());
    }
    let from_flag = m.get_one::<String>("shard").map(String::as_str);
    let shard = shard::resolve(from_flag, shards, &|k| std::env::var(k).ok())?;
    let shard_from_env = shard.is_some() && from_flag.is_none();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;
    pool.install(|| -> Result<()> {
        let total = plan.design.len();
        match (&out_dir, shard) {
            (Some(dir), Some(shard)) => {
                run_shard(&plan, dir, shard, format, progress, quiet, err)?;
            }
            (Some(dir), None) => {
                let count = shards.ok_or_else(|| {
                    UsageError::new("--out-dir needs --shards N (or a scheduler's array index)")
                })?;
                for index in 0..count {
                    run_shard(
                        &plan,
                        dir,
                        Shard { index, count },
                        format,
                        progress,
                        quiet,
                        err,
                    )?;
                }
            }
            (None, Some(shard)) => {
                let range = shard.range(total);
                match &output {
                    Some(path) => {
                        let path = if shard_from_env {
                            with_shard_suffix(path, shard, format)
                        } else {
                            path.clone()
                        };
                        write_file(
                            &plan,
                            &path,
                            range.clone(),
                            Some(shard),
                            format,
                            progress,
                            quiet,
                            err,
                        )?;
                        write_shard_manifest(&plan, &path, shard, range, format)?;
                    }
                    None => write_stdout(&plan, range, format, progress, quiet, err)?,
                }
            }
            (None, None) => match &output {
                Some(path) => {
                    write_file(&plan, path, 0..total, None, format, progress, quiet, err)?
                }
                None => write_stdout(&plan, 0..total, format, progress, quiet, err)?,
            },
        }
        Ok(())
    })
}

fn with_shard_suffix(path: &Path, shard: Shard, format: Format) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let name = shard.file_name(format);
    path.with_file_name(format!("{stem}.{name}"))
}

fn run_shard(
    plan: &Plan,
    dir: &Path,
    shard: Shard,
    format: Format,
    progress: bool,
    quiet: bool,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    if !dir.is_dir() {
        std::fs::create_dir_all(dir)
            .map_err(|e| UsageError(format!("--out-dir {}: cannot create: {e}", dir.display())))?;
    }
    let path = dir.join(shard.file_name(format));
    let range = shard.range(plan.design.len());
    if shard::is_complete(&path, &plan.spec_hash, &range) {
        if !quiet {
            writeln!(err, "{}: complete, skipped", path.display())?;
        }
        return Ok(());
    }
    write_file(
        plan,
        &path,
        range.clone(),
        Some(shard),
        format,
        progress,
        quiet,
        err,
    )?;
    write_shard_manifest(plan, &path, shard, range, format)
}

fn write_shard_manifest(
    plan: &Plan,
    path: &Path,
    shard: Shard,
    range: std::ops::Range<u64>,
    format: Format,
) -> Result<()> {
    let (sha256, bytes) = shard::file_digest(path)?;
    let manifest = Manifest {
        hevis_version: env!("CARGO_PKG_VERSION").to_string(),
        model: plan.model.name().to_string(),
        spec_hash: plan.spec_hash.clone(),
        spec: plan.canonical.clone(),
        format: format.extension().to_string(),
        total: plan.design.len(),
        shard_index: shard.index,
        shard_count: shard.count,
        start: range.start,
        end: range.end,
        rows: range.end - range.start,
        bytes,
        sha256,
    };
    shard::write_manifest(path, &manifest)
}

fn finish_summary(
    summary: Option<Box<dyn Observer>>,
    quiet: bool,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    if let (Some(s), false) = (summary, quiet) {
        write!(err, "{}", s.report())?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn write_file(
    plan: &Plan,
    path: &Path,
    range: std::ops::Range<u64>,
    shard: Option<Shard>,
    format: Format,
    progress: bool,
    quiet: bool,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    let run = Run {
        model: plan.model.as_ref(),
        design: &plan.design,
        range: range.clone(),
        progress,
    };
    engine::check(&run)?;
    let file = AtomicFile::create(path)?;
    let mut summary = plan.model.summary();
    match format {
        Format::Csv => {
            let encoder = CsvEncoder::new(plan.layout.clone());
            let writer = CsvWriter::to_file(file, &encoder.header())?;
            engine::execute(&run, &encoder, Box::new(writer), observer(&mut summary))?;
        }
        Format::Mcap => {
            let encoder = McapEncoder::new(plan.layout.clone());
            let info = run_info(plan, shard, range);
            let writer = McapWriter::create(
                file,
                &topic(plan.model.as_ref()),
                &schema_name(plan.model.as_ref()),
                &encoder.schema(plan.model.as_ref()),
                &info,
            )?;
            engine::execute(&run, &encoder, Box::new(writer), observer(&mut summary))?;
        }
    }
    finish_summary(summary, quiet, err)
}

fn write_stdout(
    plan: &Plan,
    range: std::ops::Range<u64>,
    format: Format,
    progress: bool,
    quiet: bool,
    err: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    if format == Format::Mcap {
        return Err(UsageError::new(
            "--format mcap needs -o FILE.mcap (MCAP cannot stream to stdout)",
        )
        .into());
    }
    let run = Run {
        model: plan.model.as_ref(),
        design: &plan.design,
        range,
        progress,
    };
    engine::check(&run)?;
    let encoder = CsvEncoder::new(plan.layout.clone());
    let writer = CsvWriter::to_stdout(&encoder.header())?;
    let mut summary = plan.model.summary();
    engine::execute(&run, &encoder, Box::new(writer), observer(&mut summary))?;
    finish_summary(summary, quiet, err)
}

/// Reborrows a model's summary observer for one engine run.
fn observer(summary: &mut Option<Box<dyn Observer>>) -> Option<&mut dyn Observer> {
    summary.as_mut().map(|s| s.as_mut() as &mut dyn Observer)
}

/// The MCAP channel topic of a model's sweep.
pub fn topic(model: &dyn Model) -> String {
    format!("/hevis/sweep/{}", model.name())
}

/// The MCAP schema name of a model's rows.
pub fn schema_name(model: &dyn Model) -> String {
    format!("hevis.{}", model.name())
}

fn run_info(plan: &Plan, shard: Option<Shard>, range: std::ops::Range<u64>) -> RunInfo {
    RunInfo {
        command_line: plan.command_line.clone(),
        spec: plan.canonical.clone(),
        spec_hash: plan.spec_hash.clone(),
        seed: plan.seed.clone(),
        shard: shard
            .map(|s| format!("{}/{}", s.index, s.count))
            .unwrap_or_else(|| "whole".to_string()),
        start: range.start,
        end: range.end,
        total: plan.design.len(),
    }
}
