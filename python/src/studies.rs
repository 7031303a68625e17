//! `sensitivity` and `tolerance` through hevis's uncertainty studies (`hevis_sensitivity`), the
//! GIL released while they run.
//!
//! As for a sweep, the Python layer turns keyword arguments into the CLI's spec texts, so a
//! study here is the study `hevis sensitivity MODEL` or `hevis tolerance MODEL` makes of the same
//! flags: the same points, and columns holding the very doubles its CSV cells print. `None`
//! settings are the CLI's defaults (`hevis_sensitivity`'s constants). Errors are `ValueError`
//! with the one-line message the CLI prints after `error: `.

use crate::models::find;
use crate::runs::{interruptible_with, message};
use hevis_sensitivity::sensitivity::{DEFAULT_BOOTSTRAP, DEFAULT_CONFIDENCE};
use hevis_sensitivity::tolerance::{DEFAULT_BUILDS, DEFAULT_DISTRIBUTION};
use hevis_sensitivity::DEFAULT_SEED;
use hevis_sensitivity::{
    sensitivity, tolerance, Evaluation, SensitivityRequest, StudyError, ToleranceRequest,
};
use hevis_sweep::Request;
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// The CLI's message for `e`: a usage error's own text, any other with its sources.
fn study_error(e: StudyError) -> PyErr {
    if e.is_usage() {
        PyValueError::new_err(e.to_string())
    } else {
        PyValueError::new_err(message(&e))
    }
}

/// A text column as `(name, (codes, texts))`, the distinct texts in order of appearance.
fn text_column<'py>(
    py: Python<'py>,
    list: &Bound<'py, PyList>,
    name: &str,
    values: &[&str],
) -> PyResult<()> {
    let mut texts: Vec<String> = Vec::new();
    let codes: Vec<u32> = values
        .iter()
        .map(|v| match texts.iter().position(|t| t == v) {
            Some(k) => k as u32,
            None => {
                texts.push(v.to_string());
                (texts.len() - 1) as u32
            }
        })
        .collect();
    list.append((name, (PyArray1::from_vec(py, codes), texts)))
}

fn number_column<'py>(
    py: Python<'py>,
    list: &Bound<'py, PyList>,
    name: &str,
    values: Vec<f64>,
) -> PyResult<()> {
    list.append((name, PyArray1::from_vec(py, values)))
}

/// `hevis.sensitivity`'s engine: Sobol indices of the study of `specs` and `options` (texts as
/// the CLI's flags take them). Returns `(indices, second_order, metadata)`: the columns
/// `output,factor,S1,S1_conf,ST,ST_conf`, and `output,factor_i,factor_j,S2,S2_conf` (empty
/// without `second_order`).
#[pyfunction]
#[pyo3(signature = (model, specs, options, distributions, samples=None, seed=None, second_order=false, bootstrap=None, confidence=None, outputs=None, design=None, samples_out=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn _sensitivity<'py>(
    py: Python<'py>,
    model: &str,
    specs: BTreeMap<String, String>,
    options: BTreeMap<String, String>,
    distributions: Vec<(String, String)>,
    samples: Option<u64>,
    seed: Option<u64>,
    second_order: bool,
    bootstrap: Option<usize>,
    confidence: Option<f64>,
    outputs: Option<Vec<String>>,
    design: Option<PathBuf>,
    samples_out: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyList>, Bound<'py, PyDict>)> {
    let model = find(model)?;
    let name = model.name();
    let req = SensitivityRequest {
        request: Request {
            specs,
            options,
            ..Request::default()
        },
        design,
        distributions,
        samples,
        seed: seed.unwrap_or(DEFAULT_SEED),
        second_order,
        bootstrap: bootstrap.unwrap_or(DEFAULT_BOOTSTRAP),
        confidence: confidence.unwrap_or(DEFAULT_CONFIDENCE),
        outputs,
    };
    // Ctrl-C stops the evaluations at their next block and raises KeyboardInterrupt.
    let stop = AtomicBool::new(false);
    let result = interruptible_with(
        py,
        &stop,
        || {
            let how = Evaluation {
                threads,
                progress: false,
                samples_out: samples_out.as_deref().map(|p| (p, None)),
                cancel: Some(&stop),
            };
            sensitivity(model, &req, &how)
        },
        study_error,
    )?;

    let (mut output, mut factor) = (Vec::new(), Vec::new());
    let (mut s1, mut s1_conf, mut st, mut st_conf) = (vec![], vec![], vec![], vec![]);
    let (mut pair_output, mut factor_i, mut factor_j) = (Vec::new(), Vec::new(), Vec::new());
    let (mut s2, mut s2_conf) = (vec![], vec![]);
    for (name, ix) in &result.outputs {
        for (i, f) in result.factors.iter().enumerate() {
            output.push(*name);
            factor.push(f.name);
            s1.push(ix.s1[i]);
            s1_conf.push(ix.s1_conf[i]);
            st.push(ix.st[i]);
            st_conf.push(ix.st_conf[i]);
        }
        if req.second_order {
            for &(i, j, value, conf) in &ix.s2 {
                pair_output.push(*name);
                factor_i.push(result.factors[i].name);
                factor_j.push(result.factors[j].name);
                s2.push(value);
                s2_conf.push(conf);
            }
        }
    }
    let table = PyList::empty(py);
    text_column(py, &table, "output", &output)?;
    text_column(py, &table, "factor", &factor)?;
    number_column(py, &table, "S1", s1)?;
    number_column(py, &table, "S1_conf", s1_conf)?;
    number_column(py, &table, "ST", st)?;
    number_column(py, &table, "ST_conf", st_conf)?;
    let pairs = PyList::empty(py);
    text_column(py, &pairs, "output", &pair_output)?;
    text_column(py, &pairs, "factor_i", &factor_i)?;
    text_column(py, &pairs, "factor_j", &factor_j)?;
    number_column(py, &pairs, "S2", s2)?;
    number_column(py, &pairs, "S2_conf", s2_conf)?;

    let meta = PyDict::new(py);
    meta.set_item("hevis_version", env!("CARGO_PKG_VERSION"))?;
    meta.set_item("model", name)?;
    meta.set_item("spec", &result.canonical)?;
    meta.set_item("seed", req.seed.to_string())?;
    meta.set_item("base_points", result.design.base)?;
    meta.set_item("runs", result.design.rows())?;
    meta.set_item("bootstrap", req.bootstrap)?;
    meta.set_item("confidence", req.confidence)?;
    meta.set_item("power_of_two", result.power_of_two)?;
    let factors = PyDict::new(py);
    for f in &result.factors {
        factors.set_item(f.name, f.distribution.as_ref().map(|d| d.canonical()))?;
    }
    meta.set_item("factors", factors)?;
    let variances = PyDict::new(py);
    for (name, ix) in &result.outputs {
        variances.set_item(*name, ix.variance)?;
    }
    meta.set_item("variance", variances)?;
    let skipped = PyDict::new(py);
    for (name, why) in &result.skipped {
        skipped.set_item(*name, why)?;
    }
    meta.set_item("skipped", skipped)?;
    Ok((table, pairs, meta))
}

/// `hevis.tolerance`'s engine: the nominal design of `specs` and `options` built `samples`
/// times with `tolerances` (`INPUT=±X%` texts) scattered, against `requirements`
/// (`COL>=V` texts). Returns `(statistics, metadata)`: the columns
/// `output,nominal,mean,sd,p1,p5,p50,p95,p99,count,yield,yield_low,yield_high` (the yield NaN
/// without requirements).
#[pyfunction]
#[pyo3(signature = (model, specs, options, tolerances, requirements, distribution=None, samples=None, seed=None, confidence=None, design=None, samples_out=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn _tolerance<'py>(
    py: Python<'py>,
    model: &str,
    specs: BTreeMap<String, String>,
    options: BTreeMap<String, String>,
    tolerances: Vec<String>,
    requirements: Vec<String>,
    distribution: Option<String>,
    samples: Option<u64>,
    seed: Option<u64>,
    confidence: Option<f64>,
    design: Option<PathBuf>,
    samples_out: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyDict>)> {
    let model = find(model)?;
    let name = model.name();
    let req = ToleranceRequest {
        request: Request {
            specs,
            options,
            ..Request::default()
        },
        tolerances,
        distribution: distribution.unwrap_or_else(|| DEFAULT_DISTRIBUTION.to_string()),
        samples: samples.unwrap_or(DEFAULT_BUILDS),
        seed: seed.unwrap_or(DEFAULT_SEED),
        requirements,
        design,
        confidence: confidence.unwrap_or(DEFAULT_CONFIDENCE),
    };
    // Ctrl-C stops the evaluations at their next block and raises KeyboardInterrupt.
    let stop = AtomicBool::new(false);
    let result = interruptible_with(
        py,
        &stop,
        || {
            let how = Evaluation {
                threads,
                progress: false,
                samples_out: samples_out.as_deref().map(|p| (p, None)),
                cancel: Some(&stop),
            };
            tolerance(model, &req, &how)
        },
        study_error,
    )?;

    let spreads = &result.spreads;
    let numbers = |f: &dyn Fn(&hevis_sensitivity::tolerance::Spread) -> f64| -> Vec<f64> {
        spreads.iter().map(f).collect()
    };
    let table = PyList::empty(py);
    let names: Vec<&str> = spreads.iter().map(|s| s.name).collect();
    text_column(py, &table, "output", &names)?;
    number_column(py, &table, "nominal", numbers(&|s| s.nominal))?;
    number_column(py, &table, "mean", numbers(&|s| s.mean))?;
    number_column(py, &table, "sd", numbers(&|s| s.sd))?;
    for (k, column) in ["p1", "p5", "p50", "p95", "p99"].iter().enumerate() {
        number_column(py, &table, column, numbers(&|s| s.quantiles[k]))?;
    }
    number_column(py, &table, "count", numbers(&|s| s.count as f64))?;
    let (p, low, high) = result
        .yield_interval
        .unwrap_or((f64::NAN, f64::NAN, f64::NAN));
    number_column(py, &table, "yield", vec![p; spreads.len()])?;
    number_column(py, &table, "yield_low", vec![low; spreads.len()])?;
    number_column(py, &table, "yield_high", vec![high; spreads.len()])?;

    let meta = PyDict::new(py);
    meta.set_item("hevis_version", env!("CARGO_PKG_VERSION"))?;
    meta.set_item("model", name)?;
    meta.set_item("spec", &result.canonical)?;
    meta.set_item("seed", req.seed.to_string())?;
    meta.set_item("builds", result.builds)?;
    meta.set_item("passed", result.passed)?;
    meta.set_item("confidence", req.confidence)?;
    meta.set_item("yield", result.yield_interval)?;
    let tolerances = PyDict::new(py);
    for t in &result.tolerances {
        tolerances.set_item(
            t.name,
            (t.nominal, t.half_width, t.distribution.canonical()),
        )?;
    }
    meta.set_item("tolerances", tolerances)?;
    let requirements = PyDict::new(py);
    for q in &result.requirements {
        requirements.set_item(&q.text, q.met)?;
    }
    meta.set_item("requirements", requirements)?;
    Ok((table, meta))
}
