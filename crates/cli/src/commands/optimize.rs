//! `hevis optimize suspension`: NSGA-II over `(k_s, c_s, R_c, k_v)` against
//! `(ride comfort, road holding, -power)` (thesis eq 4.18, [`hevis_optimize::nsga2()`] on
//! [`hevis_suspension::problem::SuspensionProblem`]).
//!
//! Writes two tables:
//! - the front: `ks,cs,rc,kv,ce_N_s_per_m,ride_comfort,road_holding,power_W,rank,crowding`, one
//!   row per design of the final population's first front (`--all`: every rank; `--archive`:
//!   the non-dominated set of every design the run evaluated), ordered by rank, then by
//!   decreasing crowding distance (`inf` at a front's extremes, null in MCAP);
//! - the hypervolume of the population's first front after the initial population (generation
//!   0) and after each generation: `generation,evaluations,hypervolume`, with the reference
//!   point `--hv-reference`.
//!
//! Without `-o` the front goes to stdout as CSV. With `-o front.csv` (or `front.parquet`) the
//! front goes there and the hypervolume history beside it in `front.hypervolume.csv` (or
//! `.parquet`, with the run's settings as key-value metadata); with `-o front.mcap` both go
//! into one file as the channels `/hevis/optimize/suspension/front` (log_time: row index + 1 ms)
//! and `/hevis/optimize/suspension/hypervolume` (log_time: generation + 1 ms), with the run's
//! settings in the `hevis` metadata record. Given a seed, the files are byte-identical for any
//! `--threads` (only the objective evaluations run in parallel).

use super::suspension::{conditions, usage, with_car};
use crate::args::OptimizeSuspensionArgs;
use crate::UsageError;
use anyhow::{Context, Result};
use hevis_model::format_float;
use hevis_optimize::{
    crowding_distance, fast_non_dominated_sort, nsga2, Nsga2Config, OptimizeError,
};
use hevis_suspension::problem::SuspensionProblem;
use hevis_suspension::{QuarterCar, Road, SuspensionError};
use hevis_sweep::sink::mcap::NANOS_PER_INDEX;
use hevis_sweep::sink::series::{mcap_to_stdout, write_mcap, Channel};
use hevis_sweep::sink::series::{Field, Table};
use hevis_sweep::sink::{AtomicFile, Format};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Columns of the front table.
pub const FRONT_COLUMNS: [&str; 10] = [
    "ks",
    "cs",
    "rc",
    "kv",
    "ce_N_s_per_m",
    "ride_comfort",
    "road_holding",
    "power_W",
    "rank",
    "crowding",
];

/// Columns of the hypervolume table.
pub const HYPERVOLUME_COLUMNS: [&str; 3] = ["generation", "evaluations", "hypervolume"];

const VARIABLES: [&str; 4] = ["k_s", "c_s", "R_c", "k_v"];

fn four(flag: &str, values: &[f64]) -> Result<[f64; 4], UsageError> {
    let bounds: [f64; 4] = values.try_into().map_err(|_| {
        UsageError(format!(
            "{flag}: expected 4 comma-separated values for (k_s, c_s, R_c, k_v), got {}",
            values.len()
        ))
    })?;
    if let Some(v) = bounds.iter().find(|v| !v.is_finite()) {
        return Err(UsageError(format!("{flag}: {v} is not a finite number")));
    }
    Ok(bounds)
}

/// The settings of a run, resolved from the flags and checked.
struct Plan {
    problem: SuspensionProblem,
    config: Nsga2Config,
    threads: usize,
    command_line: String,
}

fn plan(args: &OptimizeSuspensionArgs) -> Result<Plan, UsageError> {
    let lower = four("--lb", &args.lb)?;
    let upper = four("--ub", &args.ub)?;
    for (i, (l, u)) in lower.iter().zip(&upper).enumerate() {
        if l >= u {
            return Err(UsageError(format!(
                "--lb/--ub: {} has lower bound {l}, not below its upper bound {u}",
                VARIABLES[i]
            )));
        }
    }
    if args.population < 4 {
        return Err(UsageError(format!(
            "--population {}: must be at least 4",
            args.population
        )));
    }
    if args.hv_reference.len() != 3 || args.hv_reference.iter().any(|v| !v.is_finite()) {
        return Err(UsageError(format!(
            "--hv-reference: expected 3 finite comma-separated values (ride comfort, road holding, -power), got {:?}",
            args.hv_reference
        )));
    }
    let threads = match args.threads {
        Some(0) => return Err(UsageError::new("--threads 0: need at least one thread")),
        Some(n) => n,
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
    };
    let base = with_car(QuarterCar::default(), &args.car)?;
    let conditions = conditions(&args.road)?;
    let problem = SuspensionProblem::new(base, conditions, lower, upper).map_err(|e| match e {
        SuspensionError::BadBounds { .. } => UsageError(format!("--lb/--ub: {e}")),
        other => UsageError(format!("--lb {}: {other}", join(&lower))),
    })?;
    let config = Nsga2Config {
        population: args.population,
        generations: args.generations,
        seed: args.seed,
        hypervolume_reference: Some(args.hv_reference.clone()),
        keep_archive: args.archive,
        ..Nsga2Config::default()
    };
    let road = match conditions.road {
        Road::Coefficient(g_r) => format!("--road-class none --road-gr {}", format_float(g_r)),
        Road::Iso8608(class) => format!("--road-class {class:?}"),
    };
    let command_line = format!(
        "hevis optimize suspension --population {} --generations {} --seed {} --lb {} --ub {} --hv-reference {} --ms {} --mu {} --kt {} --rl-ratio {} --alpha {} --speed {} {road} --band-rad-s {}:{}{}",
        args.population,
        args.generations,
        args.seed,
        join(&lower),
        join(&upper),
        join(&args.hv_reference),
        format_float(base.sprung_mass),
        format_float(base.unsprung_mass),
        format_float(base.tyre_stiffness),
        format_float(base.load_ratio),
        format_float(base.coil_time_constant),
        format_float(conditions.speed),
        format_float(conditions.band.lo),
        format_float(conditions.band.hi),
        if args.all {
            " --all"
        } else if args.archive {
            " --archive"
        } else {
            ""
        },
    );
    Ok(Plan {
        problem,
        config,
        threads,
        command_line,
    })
}

fn join(values: &[f64]) -> String {
    values
        .iter()
        .map(|&v| format_float(v))
        .collect::<Vec<_>>()
        .join(",")
}

/// One row of the front table.
fn front_row(
    problem: &SuspensionProblem,
    x: &[f64],
    f: &[f64],
    rank: usize,
    crowding: f64,
) -> Result<Vec<f64>> {
    let car = problem.car(x).context("a design of the front")?;
    // 0.0 - f: the optimiser minimises -power; a zero power stays +0, never -0.
    Ok(vec![
        x[0],
        x[1],
        x[2],
        x[3],
        car.equivalent_damping(),
        f[0],
        f[1],
        0.0 - f[2],
        rank as f64,
        crowding,
    ])
}

/// Runs `hevis optimize suspension`.
pub fn run(
    args: &OptimizeSuspensionArgs,
    out: &mut impl Write,
    err: &mut impl Write,
) -> Result<()> {
    let plan = plan(args)?;
    // `-o -` is the front on standard output, as without -o.
    let output = args.output.as_ref().filter(|p| p.as_os_str() != "-");
    let format = match output {
        Some(path) => Some(Format::resolve(args.format.as_deref(), Some(path))?),
        None => match args.format.as_deref() {
            None | Some("csv") => None,
            Some(_) => return Err(mcap_to_stdout().into()),
        },
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.threads)
        .build()
        .context("starting the worker threads")?;
    let start = Instant::now();
    let result = pool
        .install(|| nsga2(&plan.problem, &plan.config))
        .map_err(|e| match e {
            OptimizeError::BadSetting { .. } | OptimizeError::LengthMismatch { .. } => {
                usage("optimize suspension", e)
            }
            other => anyhow::anyhow!("optimize suspension: {other}"),
        })?;
    let seconds = start.elapsed().as_secs_f64();

    let problem = &plan.problem;
    let mut front = Vec::new();
    if args.archive {
        let (ax, af) = result.archive.as_ref().context("the run kept no archive")?;
        let (n, m) = (4, 3);
        let first = fast_non_dominated_sort(af, m)
            .into_iter()
            .next()
            .unwrap_or_default();
        // A design evaluated twice (in different generations) is one row.
        let mut seen = std::collections::HashSet::new();
        let unique: Vec<usize> = first
            .into_iter()
            .filter(|&i| {
                seen.insert(
                    ax[i * n..(i + 1) * n]
                        .iter()
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let crowding = crowding_distance(af, m, &unique);
        let mut order: Vec<usize> = (0..unique.len()).collect();
        order.sort_by(|&a, &b| crowding[b].total_cmp(&crowding[a]).then(a.cmp(&b)));
        for k in order {
            let i = unique[k];
            front.push(front_row(
                problem,
                &ax[i * n..(i + 1) * n],
                &af[i * m..(i + 1) * m],
                0,
                crowding[k],
            )?);
        }
    } else {
        for ind in result.population.iter().filter(|i| args.all || i.rank == 0) {
            front.push(front_row(problem, &ind.x, &ind.f, ind.rank, ind.crowding)?);
        }
    }
    let population = plan.config.population;
    let history: Vec<Vec<f64>> = result
        .hypervolume_history
        .iter()
        .enumerate()
        .map(|(g, &hv)| vec![g as f64, (population * (g + 1)) as f64, hv])
        .collect();

    match (output, format) {
        (Some(path), Some(Format::Csv)) => {
            let sidecar = hypervolume_path(path);
            let mut history_file = AtomicFile::create(&sidecar)?;
            write_csv(history_file.file(), &HYPERVOLUME_COLUMNS, &history, &[0, 1])
                .with_context(|| format!("writing {}", sidecar.display()))?;
            let mut front_file = AtomicFile::create(path)?;
            write_csv(front_file.file(), &FRONT_COLUMNS, &front, &[8])
                .with_context(|| format!("writing {}", path.display()))?;
            history_file.commit()?;
            front_file.commit()?;
        }
        (Some(path), Some(Format::Mcap)) => {
            let file = AtomicFile::create(path)?;
            let front_times: Vec<u64> = (1..=front.len() as u64)
                .map(|i| i * NANOS_PER_INDEX)
                .collect();
            let history_times: Vec<u64> = (1..=history.len() as u64)
                .map(|g| g * NANOS_PER_INDEX)
                .collect();
            let info = BTreeMap::from([
                ("command_line".to_string(), plan.command_line.clone()),
                ("seed".to_string(), args.seed.to_string()),
                ("hv_reference".to_string(), join(&args.hv_reference)),
            ]);
            write_mcap(
                file,
                &[
                    Channel {
                        topic: "/hevis/optimize/suspension/front",
                        schema_name: "hevis.optimize.suspension.front",
                        columns: &FRONT_COLUMNS,
                        rows: &front,
                        log_times: &front_times,
                    },
                    Channel {
                        topic: "/hevis/optimize/suspension/hypervolume",
                        schema_name: "hevis.optimize.suspension.hypervolume",
                        columns: &HYPERVOLUME_COLUMNS,
                        rows: &history,
                        log_times: &history_times,
                    },
                ],
                &info,
            )?;
        }
        (Some(path), Some(Format::Parquet)) => {
            let info = BTreeMap::from([
                ("command_line".to_string(), plan.command_line.clone()),
                ("seed".to_string(), args.seed.to_string()),
                ("hv_reference".to_string(), join(&args.hv_reference)),
            ]);
            let sidecar = hypervolume_path(path).with_extension("parquet");
            let history_file = AtomicFile::create(&sidecar)?;
            let front_file = AtomicFile::create(path)?;
            write_parquet(history_file, &HYPERVOLUME_COLUMNS, &history, &[0, 1], &info)?;
            write_parquet(front_file, &FRONT_COLUMNS, &front, &[8], &info)?;
        }
        _ => {
            write_csv(&mut *out, &FRONT_COLUMNS, &front, &[8])?;
            out.flush().context("writing to standard output")?;
        }
    }
    if !args.quiet {
        let last = result
            .hypervolume_history
            .last()
            .copied()
            .unwrap_or(f64::NAN);
        writeln!(
            err,
            "NSGA-II {} x {} (seed {}, {} threads): {} evaluations in {:.3} s; {} designs written; hypervolume {} (reference {})",
            population,
            plan.config.generations,
            args.seed,
            plan.threads,
            result.evaluations,
            seconds,
            front.len(),
            format_float(last),
            join(&args.hv_reference)
        )?;
    }
    Ok(())
}

/// `front.csv` -> `front.hypervolume.csv`.
pub fn hypervolume_path(front: &Path) -> PathBuf {
    let stem = front
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    front.with_file_name(format!("{stem}.hypervolume.csv"))
}

/// A Parquet table; the columns listed in `whole` are counts (integer columns).
fn write_parquet(
    file: AtomicFile,
    columns: &[&str],
    rows: &[Vec<f64>],
    whole: &[usize],
    info: &BTreeMap<String, String>,
) -> Result<()> {
    use hevis_sweep::sink::parquet::{write_fields, ColumnKind};
    let kinds: Vec<(&str, ColumnKind)> = columns
        .iter()
        .enumerate()
        .map(|(c, n)| {
            (
                *n,
                if whole.contains(&c) {
                    ColumnKind::Whole
                } else {
                    ColumnKind::Float
                },
            )
        })
        .collect();
    let fields: Vec<Vec<Field>> = rows
        .iter()
        .map(|row| row.iter().map(|&v| Field::Number(v)).collect())
        .collect();
    write_fields(file, &kinds, &fields, info)?;
    Ok(())
}

/// A CSV table; the columns listed in `whole` are counts, written without a decimal point.
fn write_csv(out: impl Write, columns: &[&str], rows: &[Vec<f64>], whole: &[usize]) -> Result<()> {
    let mut table = Table::new(out, columns)?;
    for row in rows {
        let fields: Vec<Field> = row
            .iter()
            .enumerate()
            .map(|(c, &v)| {
                if whole.contains(&c) {
                    Field::Text(format!("{}", v as u64))
                } else {
                    Field::Number(v)
                }
            })
            .collect();
        table.row(&fields)?;
    }
    table.finish()?;
    Ok(())
}
