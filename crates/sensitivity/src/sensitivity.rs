//! A sensitivity study of any model (`hevis sensitivity MODEL`): which inputs matter, by how
//! much, alone and with the others.
//!
//! Every input whose spec is a range (given, or the model's default) is a factor, distributed
//! as [`crate::distribution`] says; the others keep their constants. The points are the
//! Saltelli sample of [`crate::saltelli`] on the scrambled Sobol sequence (or the rows of a
//! design file laid out as SALib lays out its samples); they run through the sweep engine as a
//! table design, so they are checked, evaluated in parallel and, with `--samples-out`, written
//! exactly as `hevis sweep --design` would write them. Each output asked for gets Jansen's
//! first-order and total indices with bootstrap intervals ([`crate::indices`]).

use crate::distribution::Distribution;
use crate::error::{Result, StudyError};
use crate::evaluate::{evaluate, Evaluation};
use crate::indices::{indices, Indices};
use crate::saltelli::{too_small, SaltelliDesign, MIN_BASE};
use hevis_model::{InputKind, Model};
use hevis_sweep::design::DesignKind;
use hevis_sweep::design_file::PointTable;
use hevis_sweep::sink::Source;
use hevis_sweep::{Plan, Points, Request};
use std::path::PathBuf;
use std::sync::Arc;

/// What a sensitivity study is asked to do.
#[derive(Clone, Debug)]
pub struct SensitivityRequest {
    /// The model's specs and options, as for a sweep (ranges make factors).
    pub request: Request,
    /// A design file of Saltelli samples instead of hevis's own.
    pub design: Option<PathBuf>,
    /// `(input name, distribution text)` for factors not uniform on their range.
    pub distributions: Vec<(String, String)>,
    /// Base points `N` (default [`DEFAULT_BASE`]).
    pub samples: Option<u64>,
    /// Seed of the Sobol scrambling and of the bootstrap.
    pub seed: u64,
    /// Also the second-order indices (`N (2k + 2)` runs).
    pub second_order: bool,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// Confidence level of the intervals.
    pub confidence: f64,
    /// The output columns to analyse (default: every output of the run).
    pub outputs: Option<Vec<String>>,
}

/// Base points when `--samples` is not given.
pub const DEFAULT_BASE: u64 = 1024;

/// Bootstrap resamples when `--bootstrap` is not given.
pub const DEFAULT_BOOTSTRAP: usize = 100;

/// Confidence level of the intervals when `--confidence` is not given (also the tolerance
/// study's yield interval).
pub const DEFAULT_CONFIDENCE: f64 = 0.95;

/// One factor of a study.
#[derive(Clone, Debug)]
pub struct Factor {
    /// The input's index in the model.
    pub input: usize,
    /// Its name (the column).
    pub name: &'static str,
    /// Its distribution (`None` when a design file gives the points).
    pub distribution: Option<Distribution>,
}

/// What a sensitivity study found.
pub struct SensitivityResult {
    /// The factors, in the model's input order.
    pub factors: Vec<Factor>,
    /// The sample's shape.
    pub design: SaltelliDesign,
    /// The indices of each output analysed.
    pub outputs: Vec<(&'static str, Indices)>,
    /// Outputs left out, with the reason (empty or failed on some points).
    pub skipped: Vec<(&'static str, String)>,
    /// The run's canonical spec (model, constants, the table's digest).
    pub canonical: String,
    /// Whether the base size is a power of two (Sobol's balance needs it).
    pub power_of_two: bool,
}

/// Runs a sensitivity study of `model`.
pub fn sensitivity(
    model: Box<dyn Model>,
    req: &SensitivityRequest,
    how: &Evaluation,
) -> Result<SensitivityResult> {
    if !(req.confidence > 0.0 && req.confidence < 1.0) {
        return Err(StudyError::Usage(format!(
            "--confidence {}: must be between 0 and 1",
            req.confidence
        )));
    }
    let (plan, design, factors) = match &req.design {
        Some(path) => from_file(model, req, path)?,
        None => generated(model, req)?,
    };
    let rows = evaluate(&plan, how)?;
    let wanted: Vec<(&'static str, usize)> = outputs(&plan, req.outputs.as_deref())?;
    let mut analysed = Vec::new();
    let mut skipped = Vec::new();
    for (name, j) in wanted {
        let y: Vec<f64> = (0..rows.len()).map(|r| rows.output(r, j)).collect();
        let empty = y.iter().filter(|v| v.is_nan()).count();
        if empty > 0 {
            let why = match &rows.first_failure {
                Some((index, message)) => format!(
                    "empty on {empty} of {} points (point {index}: {message})",
                    y.len()
                ),
                None => format!("empty on {empty} of {} points", y.len()),
            };
            if req.outputs.is_some() {
                return Err(StudyError::Usage(format!("--outputs {name}: {why}")));
            }
            skipped.push((name, why));
            continue;
        }
        analysed.push((
            name,
            indices(&y, &design, req.bootstrap, req.seed, req.confidence),
        ));
    }
    Ok(SensitivityResult {
        factors,
        design,
        outputs: analysed,
        skipped,
        canonical: plan.canonical.clone(),
        power_of_two: design.base.is_power_of_two(),
    })
}

/// The output columns to analyse: those named, or every output the run writes.
fn outputs(plan: &Plan, named: Option<&[String]>) -> Result<Vec<(&'static str, usize)>> {
    let available: Vec<(&'static str, usize)> = plan
        .layout
        .names
        .iter()
        .zip(&plan.layout.sources)
        .filter_map(|(n, s)| match s {
            Source::Output(j) => Some((*n, *j)),
            _ => None,
        })
        .collect();
    let Some(named) = named else {
        return Ok(available);
    };
    named
        .iter()
        .map(|name| {
            available
                .iter()
                .find(|(n, _)| n == name)
                .copied()
                .ok_or_else(|| {
                    StudyError::Usage(format!(
                        "--outputs: unknown output '{name}' for model {} (outputs: {})",
                        plan.model.name(),
                        available
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(",")
                    ))
                })
        })
        .collect()
}

/// The plan, shape and factors of a study whose samples hevis draws.
fn generated(
    model: Box<dyn Model>,
    req: &SensitivityRequest,
) -> Result<(Plan, SaltelliDesign, Vec<Factor>)> {
    let base = Plan::new(model, &req.request)?;
    let inputs = base.model.inputs();
    let mut factors: Vec<Factor> = base
        .design
        .specs()
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_swept())
        .map(|(i, s)| Factor {
            input: i,
            name: inputs[i].name,
            distribution: Some(Distribution::of_spec(s)),
        })
        .collect();
    if factors.is_empty() {
        return Err(StudyError::Usage(format!(
            "the {} model has no factor: give at least one input a range (lin:A:B:N)",
            base.model.name()
        )));
    }
    for (name, text) in &req.distributions {
        let what = format!("--distribution {name}");
        let factor = factors
            .iter_mut()
            .find(|f| f.name == name.as_str())
            .ok_or_else(|| {
                StudyError::Usage(format!(
                    "{what}: not a factor (factors: {}); give its flag a range to make it one",
                    base.design
                        .specs()
                        .iter()
                        .enumerate()
                        .filter(|(_, s)| s.is_swept())
                        .map(|(i, _)| inputs[i].name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
        if matches!(inputs[factor.input].kind, InputKind::Choice(_)) {
            return Err(StudyError::Usage(format!(
                "{what}: a choice takes its listed names, not a distribution"
            )));
        }
        let distribution = Distribution::parse(&what, text)?;
        if let InputKind::Number(domain) = inputs[factor.input].kind {
            let (lo, hi) = distribution.support();
            if !domain.contains(lo) || !domain.contains(hi) {
                return Err(StudyError::Usage(format!(
                    "{what}={text}: draws reach {} to {}, outside {}'s domain ({})",
                    hevis_model::format_float(lo),
                    hevis_model::format_float(hi),
                    name,
                    domain.describe()
                )));
            }
        }
        factor.distribution = Some(distribution);
    }
    let n = req.samples.unwrap_or(DEFAULT_BASE);
    let k = factors.len();
    let design = SaltelliDesign {
        base: n as usize,
        factors: k,
        second_order: req.second_order,
    };
    if req.second_order && k < 2 {
        return Err(StudyError::Usage(
            "--second-order needs at least two factors".to_string(),
        ));
    }
    if (n as usize) < MIN_BASE {
        return Err(too_small(n as usize, design.rows()));
    }
    if n > 1 << 28 {
        return Err(StudyError::Usage(format!(
            "--samples {n}: at most 2^28 base points"
        )));
    }
    let unit = design.unit_sample(req.seed);
    let values: Vec<f64> = unit
        .chunks(k)
        .flat_map(|row| {
            row.iter().zip(&factors).map(|(&u, f)| {
                let v = f.distribution.as_ref().map_or(u, |d| d.quantile(u));
                match inputs[f.input].kind {
                    InputKind::Number(domain) if domain.integer => v.round(),
                    _ => v,
                }
            })
        })
        .collect();
    let table = PointTable::new(
        format!("the Saltelli sample (seed {})", req.seed),
        "sample",
        inputs,
        factors.iter().map(|f| f.input).collect(),
        values,
    )?;
    let request = Request {
        points: Some(Points::Table(Arc::new(table))),
        ..req.request.clone()
    };
    let plan = Plan::new(base.model, &request)?;
    Ok((plan, design, factors))
}

/// The plan, shape and factors of a study whose samples a design file holds.
fn from_file(
    model: Box<dyn Model>,
    req: &SensitivityRequest,
    path: &std::path::Path,
) -> Result<(Plan, SaltelliDesign, Vec<Factor>)> {
    if !req.distributions.is_empty() || req.samples.is_some() {
        return Err(StudyError::Usage(
            "--design gives the samples: leave out --distribution and --samples".to_string(),
        ));
    }
    let request = Request {
        points: Some(Points::File(path.to_path_buf())),
        ..req.request.clone()
    };
    let plan = Plan::new(model, &request)?;
    let DesignKind::Table(table) = plan.design.kind() else {
        unreachable!("a design file makes a table design");
    };
    let factors: Vec<Factor> = table
        .columns
        .iter()
        .map(|&i| Factor {
            input: i,
            name: plan.model.inputs()[i].name,
            distribution: None,
        })
        .collect();
    let design =
        SaltelliDesign::recognise(&table.source, table.rows, factors.len(), &table.values)?;
    if req.second_order && !design.second_order {
        return Err(StudyError::Usage(format!(
            "--second-order: {} has no second-order rows (SALib: calc_second_order=True)",
            table.source
        )));
    }
    Ok((plan, design, factors))
}
