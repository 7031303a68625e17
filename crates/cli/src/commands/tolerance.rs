//! `hevis tolerance MODEL [FLAGS]`: the nominal design built `--samples` times with its
//! toleranced inputs scattered; the yield against `--require` constraints and each output's
//! spread (`hevis_sensitivity::tolerance`).
//!
//! The table (CSV on stdout, or `-o FILE` as CSV, MCAP or Parquet) has one row per output:
//! `output,nominal,mean,sd,p1,p5,p50,p95,p99,count,yield,yield_low,yield_high` (the yield
//! repeated on each row, empty without requirements). stderr gets `yield 0.953 [0.946, 0.960]`
//! and a line per requirement and output.

use super::study::{self, command_line, report, short, target};
use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use hevis_model::Model;
use hevis_sensitivity::sensitivity::DEFAULT_CONFIDENCE;
use hevis_sensitivity::tolerance::{ToleranceResult, DEFAULT_BUILDS, DEFAULT_DISTRIBUTION};
use hevis_sensitivity::DEFAULT_SEED;
use hevis_sensitivity::{tolerance, Evaluation, ToleranceRequest};
use hevis_sweep::sink::parquet::ColumnKind;
use hevis_sweep::sink::records::{write_records, Records};
use hevis_sweep::sink::series::{Field, SeriesTarget};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The columns of the statistics table.
pub const COLUMNS: [(&str, ColumnKind); 13] = [
    ("output", ColumnKind::Category),
    ("nominal", ColumnKind::Float),
    ("mean", ColumnKind::Float),
    ("sd", ColumnKind::Float),
    ("p1", ColumnKind::Float),
    ("p5", ColumnKind::Float),
    ("p50", ColumnKind::Float),
    ("p95", ColumnKind::Float),
    ("p99", ColumnKind::Float),
    ("count", ColumnKind::Whole),
    ("yield", ColumnKind::Float),
    ("yield_low", ColumnKind::Float),
    ("yield_high", ColumnKind::Float),
];

/// The `tolerance` command.
pub fn command() -> Command {
    study::command(
        "tolerance",
        "Manufacturing tolerances: the yield against requirements and each output's spread",
        model_command,
    )
}

fn model_command(model: &dyn Model) -> Command {
    let cmd = study::model_command(
        model,
        format!("Tolerance study of {} (every flag a constant: the nominal design)", model.about()),
        "VALUE",
    )
    .arg(Arg::new("tol").long("tol").value_name("INPUT=±X%").action(ArgAction::Append).help("a tolerance: INPUT=±X% of the nominal value or INPUT=±X in the flag's unit (+- for ±), optionally :normal or :uniform after it; normal takes X as 3 standard deviations (repeatable)"))
    .arg(Arg::new("tol_distribution").long("tol-distribution").value_name("normal|uniform").help("distribution of a tolerance that names none [default: normal, X = 3 sigma]"))
    .arg(Arg::new("samples").long("samples").value_name("N").value_parser(clap::value_parser!(u64)).help("builds drawn [default: 10000]"))
    .arg(Arg::new("seed").long("seed").value_name("S").value_parser(clap::value_parser!(u64)).help(format!("seed of the draws [default: {DEFAULT_SEED}]")))
    .arg(Arg::new("require").long("require").value_name("COL>=VALUE").action(ArgAction::Append).help("a requirement on a number column: COL>=V, COL<=V, COL>V or COL<V, in the column's unit (repeatable)"))
    .arg(Arg::new("confidence").long("confidence").value_name("C").value_parser(clap::value_parser!(f64)).help("confidence level of the yield's interval [default: 0.95]"));
    study::output_args(
        cmd,
        "write the statistics to FILE (.csv, .mcap or .parquet) instead of CSV on stdout",
    )
}

/// Runs `hevis tolerance NAME` with its matches; setting `cancel` stops the study at the next
/// block of its evaluations, nothing written.
pub fn run_command(
    name: &str,
    m: &ArgMatches,
    cancel: Option<&AtomicBool>,
    err: &mut dyn Write,
) -> Result<()> {
    let (model, request) = study::request(name, m)?;
    let many = |id: &str| -> Vec<String> {
        m.get_many::<String>(id)
            .into_iter()
            .flatten()
            .cloned()
            .collect()
    };
    let req = ToleranceRequest {
        request,
        tolerances: many("tol"),
        distribution: m
            .get_one::<String>("tol_distribution")
            .cloned()
            .unwrap_or_else(|| DEFAULT_DISTRIBUTION.to_string()),
        samples: m
            .get_one::<u64>("samples")
            .copied()
            .unwrap_or(DEFAULT_BUILDS),
        seed: m.get_one::<u64>("seed").copied().unwrap_or(DEFAULT_SEED),
        requirements: many("require"),
        design: m.get_one::<PathBuf>("design").cloned(),
        confidence: m
            .get_one::<f64>("confidence")
            .copied()
            .unwrap_or(DEFAULT_CONFIDENCE),
    };
    let quiet = m.get_flag("quiet");
    let format = m.get_one::<String>("format").map(String::as_str);
    if let SeriesTarget::File(path) = target(m) {
        hevis_sweep::sink::Format::resolve(format, Some(path))?;
    }
    let samples_out = m.get_one::<PathBuf>("samples_out");
    let how = Evaluation {
        threads: m.get_one::<usize>("threads").copied(),
        progress: !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()),
        samples_out: samples_out.map(|p| (p.as_path(), None)),
        cancel,
    };
    let start = Instant::now();
    let result = tolerance(model, &req, &how).map_err(report)?;
    let seconds = start.elapsed().as_secs_f64();
    let mut info = BTreeMap::from([
        ("command_line".to_string(), command_line()),
        ("spec".to_string(), result.canonical.clone()),
        ("seed".to_string(), req.seed.to_string()),
        ("builds".to_string(), result.builds.to_string()),
        ("confidence".to_string(), req.confidence.to_string()),
    ]);
    if !req.requirements.is_empty() {
        info.insert("requirements".to_string(), req.requirements.join(";"));
    }
    let rows = rows(&result);
    let topic = format!("/hevis/tolerance/{name}");
    let records = Records {
        topic: &topic,
        schema_name: "hevis.tolerance",
        columns: &COLUMNS,
        rows: &rows,
        info: &info,
    };
    write_records(target(m), format, &records)?;
    if !quiet {
        summary(err, name, &result, &req, seconds)?;
    }
    Ok(())
}

fn rows(result: &ToleranceResult) -> Vec<Vec<Field>> {
    let y = result.yield_interval;
    result
        .spreads
        .iter()
        .map(|s| {
            let mut row = vec![
                Field::Text(s.name.to_string()),
                Field::Number(s.nominal),
                Field::Number(s.mean),
                Field::Number(s.sd),
            ];
            row.extend(s.quantiles.iter().map(|&q| Field::Number(q)));
            row.push(Field::Number(s.count as f64));
            match y {
                Some((p, lo, hi)) => {
                    row.extend([Field::Number(p), Field::Number(lo), Field::Number(hi)])
                }
                None => row.extend([Field::Empty, Field::Empty, Field::Empty]),
            }
            row
        })
        .collect()
}

fn summary(
    err: &mut dyn Write,
    name: &str,
    result: &ToleranceResult,
    req: &ToleranceRequest,
    seconds: f64,
) -> Result<()> {
    writeln!(
        err,
        "tolerance study of {name}: {} builds in {seconds:.2} s",
        result.builds
    )?;
    for t in &result.tolerances {
        writeln!(
            err,
            "  {} = {} ± {} ({})",
            t.name,
            hevis_model::format_float(t.nominal),
            short(t.half_width),
            match &t.distribution {
                hevis_sensitivity::distribution::Distribution::Normal { sd, .. } =>
                    format!("normal, sd {} = X/3", short(*sd)),
                other => other.canonical(),
            }
        )?;
    }
    for q in &result.requirements {
        writeln!(
            err,
            "  {}: {} of {} builds ({})",
            q.text,
            q.met,
            result.builds,
            short(q.met as f64 / result.builds as f64)
        )?;
    }
    if let Some((p, lo, hi)) = result.yield_interval {
        writeln!(
            err,
            "yield {p:.3} [{lo:.3}, {hi:.3}] ({} of {} builds meet every requirement; Wilson {} % interval)",
            result.passed,
            result.builds,
            req.confidence * 100.0
        )?;
    }
    for s in &result.spreads {
        if s.count == 0 {
            continue;
        }
        writeln!(
            err,
            "  {}: nominal {}, mean {} sd {}, 1-99 % {} .. {}",
            s.name,
            short(s.nominal),
            short(s.mean),
            short(s.sd),
            short(s.quantiles[0]),
            short(s.quantiles[4])
        )?;
    }
    Ok(())
}
