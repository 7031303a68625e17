//! Every model at the extremes of every input's domain: each input at its smallest and largest
//! admitted value (and each choice), one at a time with the others at their defaults, for every
//! method; then every input at its smallest, and every input at its largest, together. A point
//! the model's check refuses is a usage error before anything is written, which is allowed;
//! a point it accepts must evaluate without a panic, and its row must be finite where the
//! model promises: an `ok` row carries every plain (non-`Option`) output of its method, all
//! finite, and no row that is not failed carries an infinity. The rule is restated here
//! from the output tables, not taken from `hevis_model::finite_or_said`.

use hevis_model::{Domain, Input, InputKind, Model, Status};
use hevis_sweep::param::ParamSpec;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// The smallest and largest value `domain` admits.
fn extremes(domain: &Domain) -> [f64; 2] {
    let mut lo = if domain.min_inclusive {
        domain.min
    } else {
        domain.min.next_up()
    };
    let mut hi = if domain.admits_infinity() {
        f64::INFINITY
    } else if domain.max_inclusive {
        domain.max
    } else {
        domain.max.next_down()
    };
    if domain.integer {
        lo = lo.ceil();
        hi = hi.floor();
    }
    assert!(domain.contains(lo) && domain.contains(hi), "{domain:?}");
    [lo, hi]
}

/// An input's default as one value: a constant, or a range's middle value.
fn default_value(input: &Input) -> f64 {
    input.default_value().unwrap_or_else(|| {
        let spec = ParamSpec::parse(input, &input.default_text()).expect("defaults parse");
        spec.value(spec.count() / 2)
    })
}

/// One point to evaluate, with what it is.
struct Point {
    what: String,
    method: Option<&'static str>,
    row: Vec<f64>,
}

fn points(model: &dyn Model) -> Vec<Point> {
    let inputs = model.inputs();
    let base: Vec<f64> = inputs.iter().map(default_value).collect();
    let methods: Vec<Option<(usize, usize, &'static str)>> = match model.method_input() {
        Some(m) => inputs[m]
            .choices()
            .iter()
            .enumerate()
            .map(|(k, name)| Some((m, k, *name)))
            .collect(),
        None => vec![None],
    };
    let mut points = Vec::new();
    for method in methods {
        let mut start = base.clone();
        if let Some((m, k, _)) = method {
            start[m] = k as f64;
        }
        let name = method.map(|(_, _, n)| n);
        let reads = |input: &Input| name.is_none_or(|n| input.read_by(n));
        let mut all = [start.clone(), start.clone()];
        for (i, input) in inputs.iter().enumerate() {
            if Some(i) == method.map(|(m, _, _)| m) || !reads(input) {
                continue;
            }
            let values: Vec<f64> = match input.kind {
                InputKind::Number(domain) => extremes(&domain).to_vec(),
                InputKind::Choice(names) => (0..names.len()).map(|k| k as f64).collect(),
            };
            if let InputKind::Number(domain) = input.kind {
                let [lo, hi] = extremes(&domain);
                all[0][i] = lo;
                all[1][i] = hi;
            }
            for v in values {
                let mut row = start.clone();
                row[i] = v;
                points.push(Point {
                    what: format!("{} {}", input.flag(), hevis_model::format_float(v)),
                    method: name,
                    row,
                });
            }
        }
        for (row, what) in all
            .into_iter()
            .zip(["every input at its min", "every input at its max"])
        {
            points.push(Point {
                what: what.to_string(),
                method: name,
                row,
            });
        }
    }
    points
}

/// What became of one point.
enum Outcome {
    Refused,
    Row(Status),
}

fn violations(
    model: &dyn Model,
    method: Option<&str>,
    outputs: &[f64],
    status: &Status,
) -> Vec<String> {
    if matches!(status, Status::Failed(_)) {
        return Vec::new();
    }
    let mut broken = Vec::new();
    for (output, &v) in model.outputs().iter().zip(outputs) {
        if method.is_some_and(|m| !output.given_by(m)) {
            continue;
        }
        if v.is_infinite() {
            broken.push(format!("{} = {v}", output.name));
        }
        if *status == Status::Ok && output.finite && !v.is_finite() {
            broken.push(format!("{} = {v} on an ok row", output.name));
        }
    }
    broken
}

fn sweep_extremes(name: &str) {
    let model = hevis_cli::models::find(name).expect("a model");
    let model = model.as_ref();
    let points = points(model);
    let results: Vec<(String, Result<(Outcome, Duration), String>)> = points
        .par_iter()
        .map(|p| {
            let label = format!(
                "{name}{} {}",
                p.method
                    .map(|m| format!(" --model {m}"))
                    .unwrap_or_default(),
                p.what
            );
            if std::env::var_os("HEVIS_EXTREMES_VERBOSE").is_some() {
                eprintln!("{label} ...");
            }
            let started = Instant::now();
            let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                if model.check(&p.row).is_err() {
                    return Ok(Outcome::Refused);
                }
                let mut outputs = vec![f64::NAN; model.outputs().len()];
                let status = model.evaluate(&p.row, &mut outputs);
                let broken = violations(model, p.method, &outputs, &status);
                if broken.is_empty() {
                    Ok(Outcome::Row(status))
                } else {
                    Err(format!(
                        "status {}: {}",
                        status.as_text(),
                        broken.join(", ")
                    ))
                }
            }));
            let result = match run {
                Ok(Ok(outcome)) => Ok((outcome, started.elapsed())),
                Ok(Err(broken)) => Err(broken),
                Err(_) => Err("panicked".to_string()),
            };
            (label, result)
        })
        .collect();
    let mut failures = Vec::new();
    let (mut refused, mut ok, mut noted, mut failed) = (0, 0, 0, 0);
    let mut slowest = (Duration::ZERO, String::new());
    for (label, result) in &results {
        match result {
            Ok((outcome, took)) => {
                match outcome {
                    Outcome::Refused => refused += 1,
                    Outcome::Row(Status::Ok) => ok += 1,
                    Outcome::Row(Status::Note(_)) => noted += 1,
                    Outcome::Row(Status::Failed(why)) => {
                        failed += 1;
                        if std::env::var_os("HEVIS_EXTREMES_VERBOSE").is_some() {
                            eprintln!("{label}: failed: {why}");
                        }
                    }
                }
                if *took > slowest.0 {
                    slowest = (*took, label.clone());
                }
            }
            Err(why) => failures.push(format!("{label}: {why}")),
        }
    }
    eprintln!(
        "{name}: {} points: {refused} refused by the check, {ok} ok, {noted} noted, {failed} failed; slowest {:.2?} ({})",
        results.len(),
        slowest.0,
        slowest.1
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn stack_at_its_extremes() {
    sweep_extremes("stack");
}

#[test]
fn damper_at_its_extremes() {
    sweep_extremes("damper");
}

#[test]
fn suspension_at_its_extremes() {
    sweep_extremes("suspension");
}

#[test]
fn suspension_bode_at_its_extremes() {
    sweep_extremes("suspension-bode");
}

#[test]
fn isolator_at_its_extremes() {
    sweep_extremes("isolator");
}

#[test]
fn road_at_its_extremes() {
    sweep_extremes("road");
}

#[test]
fn codesign_at_its_extremes() {
    sweep_extremes("codesign");
}

#[test]
fn ishigami_at_its_extremes() {
    sweep_extremes("ishigami");
}

#[test]
fn g_function_at_its_extremes() {
    sweep_extremes("g-function");
}

/// A model registered later gets its own test above: this fails until it has one.
#[test]
fn every_model_has_an_extremes_test() {
    let swept = [
        "stack",
        "damper",
        "suspension",
        "suspension-bode",
        "isolator",
        "road",
        "codesign",
        "ishigami",
        "g-function",
    ];
    for model in hevis_cli::models::all() {
        assert!(
            swept.contains(&model.name()),
            "model {} has no extremes test in this file",
            model.name()
        );
    }
}
