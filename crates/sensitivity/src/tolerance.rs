//! A tolerance study of any model (`hevis tolerance MODEL`): the nominal design built many
//! times with its inputs scattered as manufacturing scatters them; the share of builds that
//! meet the requirements (the yield), and each output's spread.
//!
//! - A tolerance is `INPUT=±X%` (of the nominal value) or `INPUT=±X` (in the flag's unit;
//!   `+-` for `±`), with `:normal` or `:uniform` after it to choose its distribution for that
//!   input. Normal draws take `X` as three standard deviations (99.73 % of builds within `±X`);
//!   uniform draws are uniform on `nominal ± X`. A whole-number input's draws are rounded.
//! - Builds are independent draws (a counter-based generator: build `b`'s input `i` is a
//!   function of the seed, `b` and `i` alone), so the yield's binomial interval applies:
//!   Wilson's score interval (E. B. Wilson, "Probable inference, the law of succession, and
//!   statistical inference", JASA 22, 1927; R. G. Newcombe, Statistics in Medicine 17, 1998,
//!   method 3), which stays inside [0, 1] and keeps its coverage near 0 and 1.
//! - Requirements are `COL>=V`, `COL<=V`, `COL>V` or `COL<V` on a number column of the run;
//!   a build meets one when its value is there and satisfies it (an empty output or a failed
//!   evaluation fails it).
//! - Statistics over the builds where an output is not empty: the mean, the standard deviation
//!   (divided by n - 1) and the 1, 5, 50, 95 and 99 % quantiles by linear interpolation between
//!   order statistics (Hyndman and Fan's type 7, numpy's default).

use crate::distribution::Distribution;
use crate::error::{Result, StudyError};
use crate::evaluate::{evaluate, Evaluation, Rows};
use crate::sobol::{hash3, unit};
use hevis_model::{format_float, InputKind, Model};
use hevis_sweep::design_file::PointTable;
use hevis_sweep::sink::Source;
use hevis_sweep::{Plan, Points, Request};
use std::path::PathBuf;
use std::sync::Arc;

/// The quantiles reported, as fractions.
pub const QUANTILES: [f64; 5] = [0.01, 0.05, 0.50, 0.95, 0.99];

/// Builds when `--samples` is not given.
pub const DEFAULT_BUILDS: u64 = 10_000;

/// Distribution of a tolerance that names none when `--tol-distribution` is not given.
pub const DEFAULT_DISTRIBUTION: &str = "normal";

/// The fewest builds a study accepts: the 1 % and 99 % quantiles need a hundred.
pub const MIN_BUILDS: u64 = 100;

/// What a tolerance study is asked to do.
#[derive(Clone, Debug)]
pub struct ToleranceRequest {
    /// The nominal design (every spec a constant) and the model's options.
    pub request: Request,
    /// The tolerances' texts (`conductivity=±5%`).
    pub tolerances: Vec<String>,
    /// Distribution of a tolerance that names none: `normal` or `uniform`.
    pub distribution: String,
    /// Builds.
    pub samples: u64,
    /// Seed of the draws.
    pub seed: u64,
    /// Requirements' texts (`damping_short_N_s_per_m>=190`).
    pub requirements: Vec<String>,
    /// A design file of builds instead of hevis's draws.
    pub design: Option<PathBuf>,
    /// Confidence level of the yield's interval.
    pub confidence: f64,
}

/// One tolerance, resolved.
#[derive(Clone, Debug)]
pub struct Tolerance {
    /// The input's index.
    pub input: usize,
    /// Its name.
    pub name: &'static str,
    /// Its nominal value.
    pub nominal: f64,
    /// Half-width `X` in the flag's unit.
    pub half_width: f64,
    /// How builds scatter.
    pub distribution: Distribution,
}

/// A comparison of a requirement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    /// `>=`
    AtLeast,
    /// `<=`
    AtMost,
    /// `>`
    Above,
    /// `<`
    Below,
}

/// One requirement on a column.
#[derive(Clone, Debug)]
pub struct Requirement {
    /// As given.
    pub text: String,
    /// The column.
    pub column: &'static str,
    /// The comparison.
    pub comparison: Comparison,
    /// The bound.
    pub value: f64,
    /// Builds that meet it.
    pub met: u64,
}

impl Requirement {
    fn holds(&self, x: f64) -> bool {
        match self.comparison {
            Comparison::AtLeast => x >= self.value,
            Comparison::AtMost => x <= self.value,
            Comparison::Above => x > self.value,
            Comparison::Below => x < self.value,
        }
    }
}

/// One output's spread over the builds.
#[derive(Clone, Debug)]
pub struct Spread {
    /// The column.
    pub name: &'static str,
    /// Its value at the nominal design (NaN when empty or not known).
    pub nominal: f64,
    /// Builds where it is not empty.
    pub count: u64,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (n - 1).
    pub sd: f64,
    /// The [`QUANTILES`].
    pub quantiles: [f64; 5],
}

/// What a tolerance study found.
pub struct ToleranceResult {
    /// The tolerances (empty when a design file gave the builds).
    pub tolerances: Vec<Tolerance>,
    /// The requirements with their counts.
    pub requirements: Vec<Requirement>,
    /// Builds evaluated.
    pub builds: u64,
    /// Builds meeting every requirement.
    pub passed: u64,
    /// The yield and its interval, when there are requirements.
    pub yield_interval: Option<(f64, f64, f64)>,
    /// Each output's spread.
    pub spreads: Vec<Spread>,
    /// The run's canonical spec.
    pub canonical: String,
}

/// Wilson's score interval for `k` successes in `n` trials at `confidence`: `(p, low, high)`.
pub fn wilson(k: u64, n: u64, confidence: f64) -> (f64, f64, f64) {
    let z = crate::distribution::normal_quantile(0.5 + confidence / 2.0);
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (p, (centre - half).max(0.0), (centre + half).min(1.0))
}

/// The type-7 quantile of sorted values at `q`.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + frac * (sorted[hi] - sorted[lo])
}

/// Parses a tolerance against the base plan's nominal values.
fn parse_tolerance(
    model: &dyn Model,
    nominal: &[f64],
    text: &str,
    default: &str,
) -> Result<Tolerance> {
    let bad = |why: String| StudyError::Usage(format!("--tol '{text}': {why}"));
    let (name, rest) = text
        .split_once('=')
        .ok_or_else(|| bad("expected INPUT=±X% or INPUT=±X".to_string()))?;
    let name = name.trim().trim_start_matches("--").replace('-', "_");
    let input_index = model
        .inputs()
        .iter()
        .position(|i| i.name == name)
        .ok_or_else(|| bad(format!("the {} model has no input '{name}'", model.name())))?;
    let input = &model.inputs()[input_index];
    let domain = match input.kind {
        InputKind::Choice(names) => {
            return Err(bad(format!(
                "{} is a choice ({}): it has no tolerance",
                input.name,
                names.join(", ")
            )))
        }
        InputKind::Number(domain) => domain,
    };
    let (amount, how) = match rest.rsplit_once(':') {
        Some((amount, how)) => (amount, how.trim()),
        None => (rest, default),
    };
    let amount = amount.trim();
    let amount = amount
        .strip_prefix('±')
        .or_else(|| amount.strip_prefix("+-"))
        .ok_or_else(|| bad("expected ±X% or ±X (+- for ±)".to_string()))?;
    let (number, percent) = match amount.strip_suffix('%') {
        Some(n) => (n, true),
        None => (amount, false),
    };
    let x: f64 = number
        .trim()
        .parse()
        .ok()
        .filter(|x: &f64| x.is_finite() && *x > 0.0)
        .ok_or_else(|| bad(format!("'{number}' is not a positive number")))?;
    let nominal = nominal[input_index];
    let half_width = if percent {
        if nominal == 0.0 {
            return Err(bad(format!(
                "{name} is 0 at the nominal design, so a percentage of it is 0: give ±X in its unit"
            )));
        }
        nominal.abs() * x / 100.0
    } else {
        x
    };
    let distribution = match how {
        "normal" => Distribution::Normal {
            mean: nominal,
            sd: half_width / 3.0,
        },
        "uniform" => Distribution::Uniform {
            lo: nominal - half_width,
            hi: nominal + half_width,
        },
        other => {
            return Err(bad(format!(
                "unknown distribution '{other}' (normal or uniform)"
            )))
        }
    };
    let (lo, hi) = distribution.support();
    if !domain.contains(lo) || !domain.contains(hi) {
        return Err(bad(format!(
            "draws reach {} to {}, outside {name}'s domain ({})",
            format_float(lo),
            format_float(hi),
            domain.describe()
        )));
    }
    Ok(Tolerance {
        input: input_index,
        name: input.name,
        nominal,
        half_width,
        distribution,
    })
}

/// Parses a requirement on one of the plan's number columns.
fn parse_requirement(plan: &Plan, text: &str) -> Result<Requirement> {
    let bad = |why: String| StudyError::Usage(format!("--require '{text}': {why}"));
    let (at, op, comparison) = [
        (">=", Comparison::AtLeast),
        ("<=", Comparison::AtMost),
        (">", Comparison::Above),
        ("<", Comparison::Below),
    ]
    .iter()
    .find_map(|(op, c)| text.find(op).map(|at| (at, *op, *c)))
    .ok_or_else(|| bad("expected COL>=VALUE, COL<=VALUE, COL>VALUE or COL<VALUE".to_string()))?;
    let column = text[..at].trim();
    let value_text = text[at + op.len()..].trim();
    let value: f64 = value_text
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| bad(format!("'{value_text}' is not a finite number")))?;
    let numbers: Vec<&'static str> = plan
        .layout
        .names
        .iter()
        .zip(&plan.layout.sources)
        .filter(|(_, s)| {
            matches!(
                s,
                Source::Output(_) | Source::Input(_, InputKind::Number(_))
            )
        })
        .map(|(n, _)| *n)
        .collect();
    let column = numbers
        .iter()
        .copied()
        .find(|n| *n == column)
        .ok_or_else(|| {
            bad(format!(
                "no number column '{column}' (columns: {})",
                numbers.join(",")
            ))
        })?;
    Ok(Requirement {
        text: text.to_string(),
        column,
        comparison,
        value,
        met: 0,
    })
}

/// Where a layout column's values come from (looked up once per requirement, not per build).
fn column_source(plan: &Plan, column: &str) -> Source {
    let c = plan
        .layout
        .names
        .iter()
        .position(|n| *n == column)
        .expect("a requirement's column was checked against the layout");
    plan.layout.sources[c]
}

/// The value on row `r` of the column with `source`.
fn column_value(rows: &Rows, r: usize, source: Source) -> f64 {
    match source {
        Source::Output(j) => rows.output(r, j),
        Source::Input(i, _) => rows.input(r, i),
        // A sweep's layout has no extra columns; a status is no number.
        Source::Status | Source::Extra(_) => f64::NAN,
    }
}

/// Runs a tolerance study of `model`.
pub fn tolerance(
    model: Box<dyn Model>,
    req: &ToleranceRequest,
    how: &Evaluation,
) -> Result<ToleranceResult> {
    if !(req.confidence > 0.0 && req.confidence < 1.0) {
        return Err(StudyError::Usage(format!(
            "--confidence {}: must be between 0 and 1",
            req.confidence
        )));
    }
    let base = Plan::new(model, &req.request)?;
    // The nominal design, when every input has one value (with a design file, some may not).
    let nominal_row: Option<Vec<f64>> = base
        .design
        .specs()
        .iter()
        .map(|s| (!s.is_swept()).then(|| s.value(0)))
        .collect();
    let (tolerances, points) = match &req.design {
        Some(path) => {
            if !req.tolerances.is_empty() {
                return Err(StudyError::Usage(
                    "--design gives the builds: leave out --tol".to_string(),
                ));
            }
            (Vec::new(), Points::File(path.clone()))
        }
        None => {
            let inputs = base.model.inputs();
            // A tolerance on a choice is refused first: it is wrong whatever the other flags.
            for text in &req.tolerances {
                let name = text.split_once('=').map_or("", |(n, _)| n);
                let name = name.trim().trim_start_matches("--").replace('-', "_");
                if let Some(i) = inputs.iter().position(|i| i.name == name) {
                    if matches!(inputs[i].kind, InputKind::Choice(_)) {
                        let zeros = vec![0.0; inputs.len()];
                        parse_tolerance(base.model.as_ref(), &zeros, text, &req.distribution)?;
                    }
                }
            }
            for (k, spec) in base.design.specs().iter().enumerate() {
                if spec.is_swept() {
                    let input = &inputs[k];
                    let given = req.request.specs.get(input.name);
                    let text = given.cloned().unwrap_or_else(|| input.default_text());
                    return Err(StudyError::Usage(if given.is_some() {
                        format!(
                            "{} {text}: a tolerance study needs the nominal design as constants",
                            input.flag()
                        )
                    } else {
                        format!("{} defaults to the range {text}: give the nominal value (a tolerance study needs constants)", input.flag())
                    }));
                }
            }
            let nominal = nominal_row.clone().expect("every spec is a constant");
            if req.tolerances.is_empty() {
                return Err(StudyError::Usage(
                    "give at least one --tol INPUT=±X% (or ±X in its unit)".to_string(),
                ));
            }
            if req.samples < MIN_BUILDS {
                return Err(StudyError::Usage(format!(
                    "--samples {}: the 1 % and 99 % quantiles need at least {MIN_BUILDS} builds",
                    req.samples
                )));
            }
            let mut tolerances: Vec<Tolerance> = Vec::new();
            for text in &req.tolerances {
                let t = parse_tolerance(base.model.as_ref(), &nominal, text, &req.distribution)?;
                if tolerances.iter().any(|o| o.input == t.input) {
                    return Err(StudyError::Usage(format!("--tol {}: given twice", t.name)));
                }
                tolerances.push(t);
            }
            tolerances.sort_by_key(|t| t.input);
            let mut values = Vec::with_capacity(req.samples as usize * tolerances.len());
            for b in 0..req.samples {
                for t in &tolerances {
                    let u = unit(hash3(req.seed, b, t.input as u64 ^ 0x544F_4C00));
                    let v = t.distribution.quantile(u);
                    values.push(match inputs[t.input].kind {
                        InputKind::Number(d) if d.integer => v.round(),
                        _ => v,
                    });
                }
            }
            let table = PointTable::new(
                format!("the sampled builds (seed {})", req.seed),
                "build",
                inputs,
                tolerances.iter().map(|t| t.input).collect(),
                values,
            )?;
            (tolerances, Points::Table(Arc::new(table)))
        }
    };
    let request = Request {
        points: Some(points),
        ..req.request.clone()
    };
    let plan = Plan::new(base.model, &request)?;
    let mut requirements = req
        .requirements
        .iter()
        .map(|t| parse_requirement(&plan, t))
        .collect::<Result<Vec<_>>>()?;
    let nominal_outputs: Option<Vec<f64>> = nominal_row.map(|row| {
        let mut out = vec![f64::NAN; plan.model.outputs().len()];
        plan.model.evaluate(&row, &mut out);
        out
    });
    let rows = evaluate(&plan, how)?;
    let builds = rows.len() as u64;
    let sources: Vec<Source> = requirements
        .iter()
        .map(|q| column_source(&plan, q.column))
        .collect();
    let mut passed = 0;
    for r in 0..rows.len() {
        let mut all = !rows.failed[r];
        for (q, &source) in requirements.iter_mut().zip(&sources) {
            let x = column_value(&rows, r, source);
            let ok = !rows.failed[r] && !x.is_nan() && q.holds(x);
            q.met += u64::from(ok);
            all &= ok;
        }
        passed += u64::from(all);
    }
    let spreads = plan
        .layout
        .names
        .iter()
        .zip(&plan.layout.sources)
        .filter_map(|(name, s)| match s {
            Source::Output(j) => Some((*name, *j)),
            _ => None,
        })
        .map(|(name, j)| {
            let mut v: Vec<f64> = (0..rows.len())
                .map(|r| rows.output(r, j))
                .filter(|x| !x.is_nan())
                .collect();
            v.sort_by(f64::total_cmp);
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            Spread {
                name,
                nominal: nominal_outputs.as_ref().map_or(f64::NAN, |o| o[j]),
                count: v.len() as u64,
                mean: if v.is_empty() { f64::NAN } else { mean },
                sd: if v.len() < 2 { f64::NAN } else { sd },
                quantiles: QUANTILES.map(|q| quantile(&v, q)),
            }
        })
        .collect();
    let yield_interval = (!requirements.is_empty()).then(|| wilson(passed, builds, req.confidence));
    Ok(ToleranceResult {
        tolerances,
        requirements,
        builds,
        passed,
        yield_interval,
        spreads,
        canonical: plan.canonical.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_newcombe() {
        // Newcombe (1998), table I, method 3 (score interval without continuity correction)
        for (k, n, lo, hi) in [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ] {
            let (_, l, h) = wilson(k, n, 0.95);
            assert!(
                (l - lo).abs() < 6e-5 && (h - hi).abs() < 6e-5,
                "{k}/{n}: [{l}, {h}]"
            );
        }
    }

    #[test]
    fn quantiles_interpolate_as_numpy_does() {
        // numpy.quantile([1, 2, 3, 4, 10], [0.01, 0.05, 0.5, 0.95, 0.99])
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        let want = [1.04, 1.2, 3.0, 8.8, 9.76];
        for (q, w) in QUANTILES.iter().zip(want) {
            assert!((quantile(&v, *q) - w).abs() < 1e-12, "{q}");
        }
    }
}
