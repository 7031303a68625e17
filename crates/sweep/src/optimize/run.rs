//! Running an [`OptimizePlan`]: NSGA-II generation by generation (checkpointing as asked), then
//! the chosen designs re-evaluated and written with every column of the model and `rank`,
//! `crowding`, `violation`, and the hypervolume history beside them.
//!
//! Destinations: CSV on standard output (the designs only); `-o FILE.csv` (the designs) with
//! `FILE.hypervolume.csv` beside it; `-o FILE.mcap` with both as the channels
//! `/hevis/optimize/MODEL/front` (log_time: row + 1 ms) and `/hevis/optimize/MODEL/hypervolume`
//! (log_time: generation + 1 ms) and the run's settings in the `hevis` metadata record;
//! `-o FILE.parquet` (the designs, typed as a sweep's Parquet with `rank` an integer column)
//! with `FILE.hypervolume.parquet` beside it, both carrying the run's settings as key-value
//! metadata.

use super::checkpoint;
use super::plan::{OptimizePlan, Selection};
use super::problem::ModelProblem;
use crate::error::{Result, SweepError};
use crate::sink::csv::{CsvEncoder, CsvWriter};
use crate::sink::mcap::{McapEncoder, McapWriter, NANOS_PER_INDEX};
use crate::sink::parquet::{write_fields, ColumnKind, ParquetEncoder, ParquetWriter};
use crate::sink::series::{mcap_to_stdout, parquet_to_stdout, Field, Table};
use crate::sink::{AtomicFile, Block, BlockWriter, Encoder, ExtraColumn, Format};
use hevis_model::{format_float, Status};
use hevis_optimize::{
    constrained_non_dominated_sort, crowding_distance, Nsga2, Nsga2Result, Nsga2State,
    OptimizeError,
};
use rayon::prelude::*;
use std::collections::{BTreeMap, HashSet};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The columns an optimisation adds after the model's.
pub const EXTRA_COLUMNS: [ExtraColumn; 3] = [
    ExtraColumn {
        name: "rank",
        help: "non-domination rank under constrained domination (0: the front)",
        whole: true,
    },
    ExtraColumn {
        name: "crowding",
        help: "crowding distance within its front (null at a front's extremes; 0 when infeasible)",
        whole: false,
    },
    ExtraColumn {
        name: "violation",
        help: "total constraint violation, each relative to its bound (0: feasible; null: the model could not evaluate the design, see status)",
        whole: false,
    },
];

/// The columns of the hypervolume history.
pub const HYPERVOLUME_COLUMNS: [&str; 3] = ["generation", "evaluations", "hypervolume"];

/// Where the designs go.
#[derive(Clone, Debug, PartialEq)]
pub enum OptimizeDestination {
    /// CSV on standard output.
    Stdout,
    /// A `.csv`, `.mcap` or `.parquet` file.
    File(PathBuf),
}

/// How a plan is run.
#[derive(Clone, Debug)]
pub struct OptimizeOptions {
    /// Where the designs go.
    pub destination: OptimizeDestination,
    /// `csv`, `mcap` or `parquet` when the extension does not say.
    pub format: Option<String>,
    /// Worker threads (all cores when `None`).
    pub threads: Option<usize>,
    /// Write the state here every `checkpoint_every` generations and after the last.
    pub checkpoint: Option<PathBuf>,
    /// Generations between checkpoints (at least 1).
    pub checkpoint_every: usize,
    /// Continue the run whose checkpoint this is.
    pub resume: Option<PathBuf>,
    /// No summary on stderr.
    pub quiet: bool,
}

/// What a run came to.
#[derive(Clone, Debug)]
pub struct OptimizeOutcome {
    /// Objective evaluations over the whole run (resumed ones included).
    pub evaluations: usize,
    /// Designs written.
    pub written: usize,
    /// Feasible designs among them.
    pub feasible: usize,
    /// The last recorded hypervolume (NaN if none).
    pub hypervolume: f64,
    /// The reference point, in the objectives' column values.
    pub reference: Option<Vec<f64>>,
}

/// A solved plan: the chosen designs re-evaluated, before anything is written.
pub struct Solved {
    /// The designs, one row each: the model's inputs and outputs, then `rank`, `crowding`,
    /// `violation` ([`EXTRA_COLUMNS`]), in writing order.
    pub designs: Block,
    /// `(generation, evaluations, hypervolume)` after every generation.
    pub history: Vec<[f64; 3]>,
    /// What the run came to.
    pub outcome: OptimizeOutcome,
    /// The worker threads used.
    pub threads: usize,
    /// Seconds spent in NSGA-II.
    pub seconds: f64,
    /// The generation a resumed run started from.
    pub resumed_at: Option<usize>,
}

/// Runs NSGA-II on `plan` (checkpointing and resuming as `options` say; their destination and
/// format are not looked at) and re-evaluates the chosen designs. Setting `stop` ends the run
/// between generations with [`SweepError::Interrupted`], after writing the checkpoint if
/// `options` asks for one, so that `--resume` continues from the last whole generation.
pub fn solve(
    plan: &OptimizePlan,
    options: &OptimizeOptions,
    stop: Option<&AtomicBool>,
) -> Result<Solved> {
    let threads = match options.threads {
        Some(0) => {
            return Err(SweepError::Request(
                "--threads 0: need at least one thread".to_string(),
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
    };
    if options.checkpoint_every == 0 {
        return Err(SweepError::Request(
            "--checkpoint-every 0: must be at least 1".to_string(),
        ));
    }
    let resumed = match &options.resume {
        Some(path) => Some(checkpoint::read(path, plan)?),
        None => None,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Request(format!("starting the worker threads: {e}")))?;
    let problem = ModelProblem::new(plan);
    let start = Instant::now();
    let resumed_at = resumed.as_ref().map(|s| s.generation);
    let result = pool.install(|| -> Result<Nsga2Result> {
        let mut nsga = match resumed {
            Some(state) => Nsga2::resume(&problem, &plan.config, state),
            None => Nsga2::start(&problem, &plan.config),
        }
        .map_err(optimize_error)?;
        while !nsga.is_done() {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return Err(stopped(plan, options, nsga.state())?);
            }
            nsga.step().map_err(optimize_error)?;
            if let Some(path) = &options.checkpoint {
                if nsga.generation() % options.checkpoint_every == 0 || nsga.is_done() {
                    checkpoint::write(path, plan, nsga.state())?;
                }
            }
        }
        if let (Some(path), true) = (&options.checkpoint, plan.config.generations == 0) {
            checkpoint::write(path, plan, nsga.state())?;
        }
        Ok(nsga.finish())
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let designs = pool.install(|| block(plan, &problem, &result))?;
    let history = history(plan, &result);
    let outcome = OptimizeOutcome {
        evaluations: result.evaluations,
        written: designs.rows(),
        feasible: designs
            .values
            .chunks(plan.layout.width() + EXTRA_COLUMNS.len())
            .filter(|row| row[row.len() - 1] == 0.0)
            .count(),
        hypervolume: result
            .hypervolume_history
            .last()
            .copied()
            .unwrap_or(f64::NAN),
        reference: result
            .hypervolume_reference
            .as_ref()
            .map(|r| plan.reference_in_columns(r)),
    };
    Ok(Solved {
        designs,
        history,
        outcome,
        threads,
        seconds,
        resumed_at,
    })
}

/// The error of a run stopped between generations, the checkpoint written first if asked for.
fn stopped(
    plan: &OptimizePlan,
    options: &OptimizeOptions,
    state: &Nsga2State,
) -> Result<SweepError> {
    let at = format!(
        "stopped after generation {} of {}",
        state.generation, plan.config.generations
    );
    Ok(SweepError::Interrupted {
        done: match &options.checkpoint {
            Some(path) => {
                checkpoint::write(path, plan, state)?;
                format!(
                    "{at}; no designs written; the checkpoint {} holds the run: rerun with --resume {0}",
                    path.display()
                )
            }
            None => format!("{at}; nothing written (--checkpoint FILE keeps a run's progress)"),
        },
    })
}

/// Runs `plan`; the summary goes to `err`. Setting `stop` ends the run as [`solve`] says,
/// nothing written but the checkpoint.
pub fn run(
    plan: &OptimizePlan,
    options: &OptimizeOptions,
    stop: Option<&AtomicBool>,
    err: &mut (dyn Write + Send),
) -> Result<OptimizeOutcome> {
    let format = match &options.destination {
        OptimizeDestination::File(path) => Format::resolve(options.format.as_deref(), Some(path))?,
        OptimizeDestination::Stdout => match Format::resolve(options.format.as_deref(), None)? {
            Format::Csv => Format::Csv,
            Format::Mcap => return Err(mcap_to_stdout()),
            Format::Parquet => return Err(parquet_to_stdout()),
        },
    };
    let Solved {
        designs,
        history,
        outcome,
        threads,
        seconds,
        resumed_at,
    } = solve(plan, options, stop)?;
    match (&options.destination, format) {
        (OptimizeDestination::File(path), Format::Mcap) => {
            write_mcap(path, plan, &designs, &history, &outcome)?
        }
        (OptimizeDestination::File(path), Format::Parquet) => {
            write_parquet(path, plan, &designs, &history, &outcome)?
        }
        (OptimizeDestination::File(path), Format::Csv) => {
            let sidecar = hypervolume_path(path);
            let mut history_file = AtomicFile::create(&sidecar)?;
            write_history_csv(history_file.file(), &history)
                .map_err(|e| SweepError::io(format!("writing {}", sidecar.display()), e))?;
            let encoder = CsvEncoder::new(plan.layout.clone().with_extras(&EXTRA_COLUMNS));
            let mut writer = Box::new(CsvWriter::to_file(
                AtomicFile::create(path)?,
                &encoder.header(),
            )?);
            writer.write(encoder.encode(&designs))?;
            history_file.commit()?;
            writer.finish()?;
        }
        (OptimizeDestination::Stdout, _) => {
            let encoder = CsvEncoder::new(plan.layout.clone().with_extras(&EXTRA_COLUMNS));
            let mut writer = Box::new(CsvWriter::to_stdout(&encoder.header())?);
            writer.write(encoder.encode(&designs))?;
            writer.finish()?;
        }
    }
    if !options.quiet {
        summary(plan, threads, seconds, resumed_at, &outcome, &designs, err)
            .map_err(|e| SweepError::io("writing to standard error", e))?;
    }
    Ok(outcome)
}

/// The optimiser's errors as a sweep's: settings and checkpoints that do not fit are the
/// user's; nothing else can happen to a model problem, whose evaluations never fail.
fn optimize_error(e: OptimizeError<std::convert::Infallible>) -> SweepError {
    SweepError::Request(format!("optimize: {e}"))
}

/// `front.csv` -> `front.hypervolume.csv`.
pub fn hypervolume_path(front: &Path) -> PathBuf {
    let stem = front
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    front.with_file_name(format!("{stem}.hypervolume.csv"))
}

/// The designs to write: `(genome, rank, crowding, violation)`, in writing order.
fn selected(plan: &OptimizePlan, result: &Nsga2Result) -> Vec<(Vec<f64>, usize, f64, f64)> {
    match plan.selection {
        Selection::Front | Selection::All => result
            .population
            .iter()
            .filter(|i| plan.selection == Selection::All || i.rank == 0)
            .map(|i| (i.x.clone(), i.rank, i.crowding, i.violation))
            .collect(),
        Selection::Archive => {
            let Some(archive) = &result.archive else {
                return Vec::new();
            };
            let (n, m) = (plan.variables.len(), plan.objectives.len());
            let first = constrained_non_dominated_sort(&archive.f, m, &archive.violation)
                .into_iter()
                .next()
                .unwrap_or_default();
            // A design evaluated twice (in different generations) is one row.
            let mut seen = HashSet::new();
            let unique: Vec<usize> = first
                .into_iter()
                .filter(|&i| {
                    seen.insert(
                        archive.x[i * n..(i + 1) * n]
                            .iter()
                            .map(|v| v.to_bits())
                            .collect::<Vec<_>>(),
                    )
                })
                .collect();
            let feasible = unique.first().is_some_and(|&i| archive.violation[i] == 0.0);
            let crowding = if feasible {
                crowding_distance(&archive.f, m, &unique)
            } else {
                vec![0.0; unique.len()]
            };
            let mut order: Vec<usize> = (0..unique.len()).collect();
            order.sort_by(|&a, &b| crowding[b].total_cmp(&crowding[a]).then(a.cmp(&b)));
            order
                .into_iter()
                .map(|k| {
                    let i = unique[k];
                    (
                        archive.x[i * n..(i + 1) * n].to_vec(),
                        0,
                        crowding[k],
                        archive.violation[i],
                    )
                })
                .collect()
        }
    }
}

/// The chosen designs re-evaluated as a sweep evaluates them, as one block of rows.
fn block(plan: &OptimizePlan, problem: &ModelProblem, result: &Nsga2Result) -> Result<Block> {
    let chosen = selected(plan, result);
    let rows: Vec<(Vec<f64>, Status)> = chosen
        .par_iter()
        .map(|(x, rank, crowding, violation)| {
            let row = problem.evaluate_row(x);
            let mut values = row.inputs;
            values.extend_from_slice(&row.outputs);
            // An infinite violation (the design could not be evaluated) is written empty.
            let violation = if violation.is_finite() {
                *violation
            } else {
                f64::NAN
            };
            values.extend_from_slice(&[*rank as f64, *crowding, violation]);
            (values, row.status)
        })
        .collect();
    let mut values = Vec::with_capacity(rows.len() * (plan.layout.width() + EXTRA_COLUMNS.len()));
    let mut status = Vec::with_capacity(rows.len());
    for (v, s) in rows {
        values.extend_from_slice(&v);
        status.push(s);
    }
    Ok(Block {
        first_index: 0,
        values,
        status,
    })
}

/// `(generation, evaluations, hypervolume)` rows.
fn history(plan: &OptimizePlan, result: &Nsga2Result) -> Vec<[f64; 3]> {
    let population = plan.config.population;
    result
        .hypervolume_history
        .iter()
        .enumerate()
        .map(|(g, &hv)| [g as f64, (population * (g + 1)) as f64, hv])
        .collect()
}

fn write_history_csv(out: impl Write, history: &[[f64; 3]]) -> std::io::Result<()> {
    let mut table = Table::new(out, &HYPERVOLUME_COLUMNS).map_err(std::io::Error::other)?;
    for row in history {
        table
            .row(&[
                Field::Text(format!("{}", row[0] as u64)),
                Field::Text(format!("{}", row[1] as u64)),
                if row[2].is_nan() {
                    Field::Empty
                } else {
                    Field::Number(row[2])
                },
            ])
            .map_err(std::io::Error::other)?;
    }
    table.finish().map_err(std::io::Error::other)?;
    Ok(())
}

fn join(values: &[f64]) -> String {
    values
        .iter()
        .map(|&v| format_float(v))
        .collect::<Vec<_>>()
        .join(",")
}

/// The run's settings, as the MCAP `hevis` record and the Parquet key-value metadata carry them.
pub fn metadata(plan: &OptimizePlan, outcome: &OptimizeOutcome) -> BTreeMap<String, String> {
    let objectives: Vec<String> = plan
        .objectives
        .iter()
        .map(|o| {
            format!(
                "{} {}",
                match o.sense {
                    hevis_model::Sense::Minimize => "minimize",
                    hevis_model::Sense::Maximize => "maximize",
                },
                o.column
            )
        })
        .collect();
    BTreeMap::from([
        (
            "hevis_version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        ("command_line".to_string(), plan.command_line.clone()),
        ("spec".to_string(), plan.problem_spec.clone()),
        ("spec_hash".to_string(), plan.problem_hash.clone()),
        ("seed".to_string(), plan.config.seed.to_string()),
        ("objectives".to_string(), objectives.join(",")),
        (
            "constraints".to_string(),
            plan.constraints
                .iter()
                .map(|c| c.text())
                .collect::<Vec<_>>()
                .join(","),
        ),
        (
            "hv_reference".to_string(),
            outcome.reference.as_deref().map(join).unwrap_or_default(),
        ),
        ("population".to_string(), plan.config.population.to_string()),
        (
            "generations".to_string(),
            plan.config.generations.to_string(),
        ),
    ])
}

fn write_parquet(
    path: &Path,
    plan: &OptimizePlan,
    designs: &Block,
    history: &[[f64; 3]],
    outcome: &OptimizeOutcome,
) -> Result<()> {
    let metadata = metadata(plan, outcome);
    let layout = plan.layout.clone().with_extras(&EXTRA_COLUMNS);
    let sidecar = hypervolume_path(path).with_extension("parquet");
    let rows: Vec<Vec<Field>> = history
        .iter()
        .map(|row| row.iter().map(|&v| Field::Number(v)).collect())
        .collect();
    let history_columns = [
        (HYPERVOLUME_COLUMNS[0], ColumnKind::Whole),
        (HYPERVOLUME_COLUMNS[1], ColumnKind::Whole),
        (HYPERVOLUME_COLUMNS[2], ColumnKind::Float),
    ];
    // The front is committed only after its history is, so a front never lacks one.
    write_fields(
        AtomicFile::create(&sidecar)?,
        &history_columns,
        &rows,
        &metadata,
    )?;
    let mut writer = ParquetWriter::for_layout(
        AtomicFile::create(path)?,
        plan.model.as_ref(),
        &layout,
        &metadata,
    )?;
    writer.append(ParquetEncoder::new(layout).encode(designs))?;
    writer.close()
}

fn write_mcap(
    path: &Path,
    plan: &OptimizePlan,
    designs: &Block,
    history: &[[f64; 3]],
    outcome: &OptimizeOutcome,
) -> Result<()> {
    let model = plan.model.as_ref();
    let name = model.name();
    let encoder = McapEncoder::new(plan.layout.clone().with_extras(&EXTRA_COLUMNS));
    let metadata = metadata(plan, outcome);
    let mut writer = McapWriter::with_metadata(
        AtomicFile::create(path)?,
        &format!("/hevis/optimize/{name}/front"),
        &format!("hevis.optimize.{name}.front"),
        &encoder.schema(model),
        metadata,
    )?;
    let history_schema = "{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"type\":\"object\",\"properties\":{\"generation\":{\"type\":\"integer\"},\"evaluations\":{\"type\":\"integer\"},\"hypervolume\":{\"type\":[\"number\",\"null\"]}}}";
    let channel = writer.add_channel(
        &format!("/hevis/optimize/{name}/hypervolume"),
        &format!("hevis.optimize.{name}.hypervolume"),
        history_schema,
    )?;
    let (_, messages) = encoder.encode(designs);
    for (k, m) in messages.iter().enumerate() {
        writer.message(k as u64, m)?;
    }
    let mut number = ryu::Buffer::new();
    for (g, row) in history.iter().enumerate() {
        let hv = if row[2].is_finite() {
            number.format_finite(row[2]).to_string()
        } else {
            "null".to_string()
        };
        let data = format!(
            "{{\"generation\":{},\"evaluations\":{},\"hypervolume\":{hv}}}",
            row[0] as u64, row[1] as u64
        );
        writer.message_on(
            channel,
            g as u32,
            (g as u64 + 1) * NANOS_PER_INDEX,
            data.as_bytes(),
        )?;
    }
    writer.close()
}

fn summary(
    plan: &OptimizePlan,
    threads: usize,
    seconds: f64,
    resumed_at: Option<usize>,
    outcome: &OptimizeOutcome,
    designs: &Block,
    err: &mut (dyn Write + Send),
) -> std::io::Result<()> {
    let columns: Vec<&str> = plan.objectives.iter().map(|o| o.column).collect();
    let resumed = resumed_at
        .map(|g| format!(", resumed at generation {g}"))
        .unwrap_or_default();
    writeln!(
        err,
        "NSGA-II {} x {} on {} (seed {}, {threads} threads{resumed}): {} evaluations in {seconds:.3} s; {} designs written, {} feasible; hypervolume {} (reference {} for {})",
        plan.config.population,
        plan.config.generations,
        plan.model.name(),
        plan.config.seed,
        outcome.evaluations,
        outcome.written,
        outcome.feasible,
        format_float(outcome.hypervolume),
        outcome.reference.as_deref().map(join).unwrap_or_else(|| "none".to_string()),
        columns.join(",")
    )?;
    if outcome.feasible == 0 && outcome.written > 0 {
        writeln!(
            err,
            "no feasible design found; the first written design's status: {}",
            designs.status[0].as_text()
        )?;
    }
    Ok(())
}
