//! `hevis sensitivity MODEL [FLAGS]`: Sobol indices of a model's outputs to its factors
//! (`hevis_sensitivity::sensitivity`).
//!
//! Every flag given a range (`lin:A:B:N`, `log:A:B:N`, `list:..`; or a default that is one) is
//! a factor; `--samples N` base points make `N (k + 2)` runs (`N (2k + 2)` with
//! `--second-order`). The table (CSV on stdout, or `-o FILE` as CSV, MCAP or Parquet) has one
//! row per (output, factor): `output,factor,S1,S1_conf,ST,ST_conf`; second-order indices go to
//! `FILE_STEM.second-order.EXT` (`output,factor_i,factor_j,S2,S2_conf`). A summary goes to
//! stderr.

use super::study::{self, command_line, report, short, sidecar, target};
use crate::UsageError;
use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use hevis_model::Model;
use hevis_sensitivity::sensitivity::{DEFAULT_BASE, DEFAULT_BOOTSTRAP, DEFAULT_CONFIDENCE};
use hevis_sensitivity::DEFAULT_SEED;
use hevis_sensitivity::{sensitivity, Evaluation, SensitivityRequest, SensitivityResult};
use hevis_sweep::sink::parquet::ColumnKind;
use hevis_sweep::sink::records::{write_records, Records};
use hevis_sweep::sink::series::{Field, SeriesTarget};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The columns of the indices table.
pub const COLUMNS: [(&str, ColumnKind); 6] = [
    ("output", ColumnKind::Category),
    ("factor", ColumnKind::Category),
    ("S1", ColumnKind::Float),
    ("S1_conf", ColumnKind::Float),
    ("ST", ColumnKind::Float),
    ("ST_conf", ColumnKind::Float),
];

/// The columns of the second-order table.
pub const SECOND_ORDER_COLUMNS: [(&str, ColumnKind); 5] = [
    ("output", ColumnKind::Category),
    ("factor_i", ColumnKind::Category),
    ("factor_j", ColumnKind::Category),
    ("S2", ColumnKind::Float),
    ("S2_conf", ColumnKind::Float),
];

/// The `sensitivity` command.
pub fn command() -> Command {
    study::command(
        "sensitivity",
        "Sobol indices (first-order and total) of a model's outputs to the inputs given ranges",
        model_command,
    )
}

fn model_command(model: &dyn Model) -> Command {
    let cmd = study::model_command(
        model,
        format!(
            "Sensitivity of {} (a flag given a range is a factor: lin:A:B:N uniform, log:A:B:N log-uniform, list:A,B,C)",
            model.about()
        ),
        "SPEC",
    )
    .arg(Arg::new("samples").long("samples").value_name("N").value_parser(clap::value_parser!(u64)).help(format!("base points N of the Saltelli sample, best a power of two: N (k + 2) runs for k factors [default: {DEFAULT_BASE}]")))
    .arg(Arg::new("seed").long("seed").value_name("S").value_parser(clap::value_parser!(u64)).help(format!("seed of the Sobol scrambling and of the bootstrap [default: {DEFAULT_SEED}]")))
    .arg(Arg::new("distribution").long("distribution").value_name("INPUT=DIST").action(ArgAction::Append).help("a factor's distribution instead of uniform on its range: normal:MEAN:SD, uniform:A:B or loguniform:A:B (repeatable)"))
    .arg(Arg::new("outputs").long("outputs").value_name("A,B,..").help("the output columns to analyse [default: every output of the run]"))
    .arg(Arg::new("second_order").long("second-order").action(ArgAction::SetTrue).help("also the second-order indices (N (2k + 2) runs)"))
    .arg(Arg::new("bootstrap").long("bootstrap").value_name("B").value_parser(clap::value_parser!(usize)).help("bootstrap resamples for the intervals [default: 100]"))
    .arg(Arg::new("confidence").long("confidence").value_name("C").value_parser(clap::value_parser!(f64)).help("confidence level of the intervals [default: 0.95]"));
    study::output_args(
        cmd,
        "write the indices to FILE (.csv, .mcap or .parquet) instead of CSV on stdout",
    )
}

/// Runs `hevis sensitivity NAME` with its matches; setting `cancel` stops the study at the next
/// block of its evaluations, nothing written.
pub fn run_command(
    name: &str,
    m: &ArgMatches,
    cancel: Option<&AtomicBool>,
    err: &mut dyn Write,
) -> Result<()> {
    let (model, request) = study::request(name, m)?;
    let distributions = m
        .get_many::<String>("distribution")
        .into_iter()
        .flatten()
        .map(|t| {
            t.split_once('=')
                .map(|(i, d)| {
                    (
                        i.trim().trim_start_matches("--").replace('-', "_"),
                        d.to_string(),
                    )
                })
                .ok_or_else(|| UsageError(format!("--distribution '{t}': expected INPUT=DIST")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let req = SensitivityRequest {
        request,
        design: m.get_one::<PathBuf>("design").cloned(),
        distributions,
        samples: m.get_one::<u64>("samples").copied(),
        seed: m.get_one::<u64>("seed").copied().unwrap_or(DEFAULT_SEED),
        second_order: m.get_flag("second_order"),
        bootstrap: m
            .get_one::<usize>("bootstrap")
            .copied()
            .unwrap_or(DEFAULT_BOOTSTRAP),
        confidence: m
            .get_one::<f64>("confidence")
            .copied()
            .unwrap_or(DEFAULT_CONFIDENCE),
        outputs: m
            .get_one::<String>("outputs")
            .map(|o| o.split(',').map(|s| s.trim().to_string()).collect()),
    };
    let quiet = m.get_flag("quiet");
    let samples_out = m.get_one::<PathBuf>("samples_out");
    let format = m.get_one::<String>("format").map(String::as_str);
    // Refuse a format the output cannot take before running anything.
    if let SeriesTarget::File(path) = target(m) {
        hevis_sweep::sink::Format::resolve(format, Some(path))?;
    }
    let how = Evaluation {
        threads: m.get_one::<usize>("threads").copied(),
        progress: !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()),
        samples_out: samples_out.map(|p| (p.as_path(), None)),
        cancel,
    };
    let start = Instant::now();
    let result = sensitivity(model, &req, &how).map_err(report)?;
    let seconds = start.elapsed().as_secs_f64();
    let info = BTreeMap::from([
        ("command_line".to_string(), command_line()),
        ("spec".to_string(), result.canonical.clone()),
        ("seed".to_string(), req.seed.to_string()),
        ("base_points".to_string(), result.design.base.to_string()),
        ("runs".to_string(), result.design.rows().to_string()),
        ("bootstrap".to_string(), req.bootstrap.to_string()),
        ("confidence".to_string(), req.confidence.to_string()),
    ]);
    let rows = index_rows(&result);
    let topic = format!("/hevis/sensitivity/{name}");
    let records = Records {
        topic: &topic,
        schema_name: "hevis.sensitivity",
        columns: &COLUMNS,
        rows: &rows,
        info: &info,
    };
    if result.design.second_order && req.second_order {
        if let SeriesTarget::File(path) = target(m) {
            let rows = second_order_rows(&result);
            let topic = format!("/hevis/sensitivity/{name}/second-order");
            let pairs = Records {
                topic: &topic,
                schema_name: "hevis.sensitivity.second_order",
                columns: &SECOND_ORDER_COLUMNS,
                rows: &rows,
                info: &info,
            };
            write_records(
                SeriesTarget::File(&sidecar(path, "second-order")),
                format,
                &pairs,
            )?;
        }
    }
    write_records(target(m), format, &records)?;
    if !quiet {
        summary(err, name, &result, &req, seconds)?;
    }
    Ok(())
}

fn index_rows(result: &SensitivityResult) -> Vec<Vec<Field>> {
    let mut rows = Vec::new();
    for (output, ix) in &result.outputs {
        for (i, f) in result.factors.iter().enumerate() {
            rows.push(vec![
                Field::Text(output.to_string()),
                Field::Text(f.name.to_string()),
                Field::Number(ix.s1[i]),
                Field::Number(ix.s1_conf[i]),
                Field::Number(ix.st[i]),
                Field::Number(ix.st_conf[i]),
            ]);
        }
    }
    rows
}

fn second_order_rows(result: &SensitivityResult) -> Vec<Vec<Field>> {
    let mut rows = Vec::new();
    for (output, ix) in &result.outputs {
        for &(i, j, s2, conf) in &ix.s2 {
            rows.push(vec![
                Field::Text(output.to_string()),
                Field::Text(result.factors[i].name.to_string()),
                Field::Text(result.factors[j].name.to_string()),
                Field::Number(s2),
                Field::Number(conf),
            ]);
        }
    }
    rows
}

fn summary(
    err: &mut dyn Write,
    name: &str,
    result: &SensitivityResult,
    req: &SensitivityRequest,
    seconds: f64,
) -> Result<()> {
    let d = &result.design;
    writeln!(
        err,
        "sensitivity of {name}: {} factors, N = {} base points, {} runs in {seconds:.2} s; {} bootstrap resamples, {} % intervals",
        d.factors,
        d.base,
        d.rows(),
        req.bootstrap,
        req.confidence * 100.0
    )?;
    for f in &result.factors {
        let how = f
            .distribution
            .as_ref()
            .map_or("from the design file".to_string(), |d| d.canonical());
        writeln!(err, "  factor {} {how}", f.name)?;
    }
    if !result.power_of_two {
        writeln!(
            err,
            "note: N = {} is not a power of two; Sobol samples are balanced only at powers of two",
            d.base
        )?;
    }
    let width = result
        .factors
        .iter()
        .map(|f| f.name.len())
        .max()
        .unwrap_or(6)
        .max(6);
    for (output, ix) in &result.outputs {
        writeln!(err, "{output} (variance {}):", short(ix.variance))?;
        writeln!(err, "  {:width$}  {:>17}  {:>17}", "factor", "S1", "ST")?;
        for (i, f) in result.factors.iter().enumerate() {
            writeln!(
                err,
                "  {:width$}  {:>8} ± {:<6}  {:>8} ± {:<6}",
                f.name,
                short(ix.s1[i]),
                short(ix.s1_conf[i]),
                short(ix.st[i]),
                short(ix.st_conf[i])
            )?;
        }
        if req.second_order {
            for &(i, j, s2, conf) in &ix.s2 {
                writeln!(
                    err,
                    "  S2 {} {}: {} ± {}",
                    result.factors[i].name,
                    result.factors[j].name,
                    short(s2),
                    short(conf)
                )?;
            }
        }
    }
    for (output, why) in &result.skipped {
        writeln!(err, "{output}: left out, {why}")?;
    }
    Ok(())
}
