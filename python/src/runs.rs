//! `sweep` and `optimize` through hevis's sweep and optimisation engines (`hevis_sweep`), the
//! GIL released while they run.
//!
//! The Python layer turns keyword arguments into the CLI's spec texts (a number's shortest
//! round-trip text, `list:..` for a sequence), so a run here is the run `hevis sweep` makes of the
//! same flags: the same canonical spec, and columns holding the very doubles its CSV cells print.
//! A run is computed on a worker thread while the calling thread checks for signals every 50 ms;
//! Ctrl-C (or any signal handler that raises) stops the run between blocks (a sweep) or
//! generations (an optimisation) and re-raises.
//!
//! Errors are `ValueError` with the one-line message the CLI prints after `error: `.

use crate::models::find;
use hevis_optimize::Nsga2Config;
use hevis_sweep::engine::Run;
use hevis_sweep::optimize::run::{metadata, EXTRA_COLUMNS, HYPERVOLUME_COLUMNS};
use hevis_sweep::optimize::{
    solve, OptimizeDestination, OptimizeOptions, OptimizePlan, OptimizeRequest, Selection,
};
use hevis_sweep::sink::columns::{collect, of_block, Column, Columns};
use hevis_sweep::{Plan, Request, SweepError};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

/// The message the CLI prints for `e` (anyhow's `{:#}`: the error and its sources).
pub(crate) fn message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

fn value_error(e: SweepError) -> PyErr {
    PyValueError::new_err(message(&e))
}

/// Runs `job` on a worker thread with the GIL released; while it runs, checks for signals every
/// 50 ms and, when a handler raises (Ctrl-C's `KeyboardInterrupt`), sets `stop` and returns that
/// exception once the job has stopped.
fn interruptible<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    job: impl FnOnce() -> Result<T, SweepError> + Send,
) -> PyResult<T> {
    interruptible_with(py, stop, job, value_error)
}

/// [`interruptible`] for a job with its own error type, turned into Python's by `to_python`.
pub(crate) fn interruptible_with<T: Send, E: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    job: impl FnOnce() -> Result<T, E> + Send,
    to_python: impl FnOnce(E) -> PyErr,
) -> PyResult<T> {
    let mut raised: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|scope| {
            // The worker says when it is done, so a short run returns at once rather than at
            // the next 50 ms tick.
            let (done, finished) = mpsc::channel::<()>();
            let worker = scope.spawn(move || {
                let result = job();
                let _ = done.send(());
                result
            });
            while let Err(RecvTimeoutError::Timeout) =
                finished.recv_timeout(Duration::from_millis(50))
            {
                if raised.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        raised = Some(e);
                        stop.store(true, Ordering::Relaxed);
                    }
                }
            }
            worker.join()
        })
    });
    match (result, raised) {
        (_, Some(e)) => Err(e),
        (Ok(Ok(value)), None) => Ok(value),
        (Ok(Err(e)), None) => Err(to_python(e)),
        (Err(_), None) => Err(PyValueError::new_err("the run panicked")),
    }
}

pub(crate) fn pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    let threads = match threads {
        Some(0) => {
            return Err(PyValueError::new_err(
                "--threads 0: need at least one thread",
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PyValueError::new_err(format!("starting the worker threads: {e}")))
}

/// The columns as `[(name, array)]` for numbers and `[(name, (codes, texts))]` for texts.
fn columns_to_python<'py>(py: Python<'py>, table: Columns) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for (name, column) in table.names.into_iter().zip(table.columns) {
        match column {
            Column::Numbers(values) => {
                list.append((name, PyArray1::from_vec(py, values)))?;
            }
            Column::Text { codes, texts } => {
                list.append((name, (PyArray1::from_vec(py, codes), texts)))?;
            }
        }
    }
    Ok(list)
}

/// `hevis.sweep`'s engine: the plan of `specs` and `options` (texts as the CLI's flags take
/// them), evaluated into columns. Returns `(columns, metadata, summary)`.
#[pyfunction]
#[pyo3(signature = (model, specs, options, sample=None, samples=None, seed=None, columns=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn _sweep<'py>(
    py: Python<'py>,
    model: &str,
    specs: BTreeMap<String, String>,
    options: BTreeMap<String, String>,
    sample: Option<String>,
    samples: Option<u64>,
    seed: Option<u64>,
    columns: Option<String>,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyDict>, Option<String>)> {
    let model = find(model)?;
    let request = Request {
        specs,
        options,
        sample,
        samples,
        seed,
        columns,
        points: None,
    };
    let plan = Plan::new(model, &request).map_err(value_error)?;
    let pool = pool(threads)?;
    let stop = Arc::new(AtomicBool::new(false));
    let collected = interruptible(py, &stop, || {
        pool.install(|| {
            let run = Run {
                model: plan.model.as_ref(),
                design: &plan.design,
                range: 0..plan.design.len(),
                progress: false,
                cancel: None,
            };
            collect(&run, &plan.layout, Some(Arc::clone(&stop)))
        })
    })?;
    let meta = PyDict::new(py);
    meta.set_item("hevis_version", env!("CARGO_PKG_VERSION"))?;
    meta.set_item("model", plan.model.name())?;
    meta.set_item("command_line", &plan.command_line)?;
    meta.set_item("spec", &plan.canonical)?;
    meta.set_item("spec_hash", &plan.spec_hash)?;
    meta.set_item("seed", &plan.seed)?;
    meta.set_item("shard", "whole")?;
    meta.set_item("range_start", 0u64)?;
    meta.set_item("range_end", plan.design.len())?;
    meta.set_item("total", plan.design.len())?;
    Ok((
        columns_to_python(py, collected.columns)?,
        meta,
        collected.summary,
    ))
}

/// `hevis.optimize`'s engine: NSGA-II over the plan of `specs`, `options`, objectives and
/// constraints (texts as the CLI's flags take them); `None` settings are the CLI's defaults.
/// Returns `(columns, history, metadata)`.
#[pyfunction]
#[pyo3(signature = (model, specs, options, minimize, maximize, constraints, population=None, generations=None, seed=None, hv_reference=None, selection="front", threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn _optimize<'py>(
    py: Python<'py>,
    model: &str,
    specs: BTreeMap<String, String>,
    options: BTreeMap<String, String>,
    minimize: Vec<String>,
    maximize: Vec<String>,
    constraints: Vec<String>,
    population: Option<usize>,
    generations: Option<usize>,
    seed: Option<u64>,
    hv_reference: Option<String>,
    selection: &str,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyList>, Bound<'py, PyDict>)> {
    let model = find(model)?;
    let selection = match selection {
        "front" => Selection::Front,
        "all" => Selection::All,
        "archive" => Selection::Archive,
        other => {
            return Err(PyValueError::new_err(format!(
                "select '{other}': expected front, all or archive"
            )))
        }
    };
    let config = Nsga2Config::default();
    let request = OptimizeRequest {
        specs,
        options,
        minimize,
        maximize,
        constraints,
        population: population.unwrap_or(config.population),
        generations: generations.unwrap_or(config.generations),
        seed: seed.unwrap_or(config.seed),
        hypervolume_reference: hv_reference,
        selection,
    };
    let plan = OptimizePlan::new(model, &request).map_err(value_error)?;
    let options = OptimizeOptions {
        destination: OptimizeDestination::Stdout,
        format: None,
        threads,
        checkpoint: None,
        checkpoint_every: 1,
        resume: None,
        quiet: true,
    };
    let stop = AtomicBool::new(false);
    let solved = interruptible(py, &stop, || solve(&plan, &options, Some(&stop)))?;
    let layout = plan.layout.clone().with_extras(&EXTRA_COLUMNS);
    let table = of_block(&layout, &solved.designs).map_err(value_error)?;
    let history = PyList::empty(py);
    for (k, name) in HYPERVOLUME_COLUMNS.iter().enumerate() {
        let values: Vec<f64> = solved.history.iter().map(|row| row[k]).collect();
        history.append((*name, PyArray1::from_vec(py, values)))?;
    }
    let meta = PyDict::new(py);
    for (key, value) in metadata(&plan, &solved.outcome) {
        meta.set_item(key, value)?;
    }
    meta.set_item("model", plan.model.name())?;
    meta.set_item("evaluations", solved.outcome.evaluations)?;
    meta.set_item("feasible", solved.outcome.feasible)?;
    meta.set_item("hypervolume", solved.outcome.hypervolume)?;
    meta.set_item("threads", solved.threads)?;
    meta.set_item("seconds", solved.seconds)?;
    Ok((columns_to_python(py, table)?, history, meta))
}
