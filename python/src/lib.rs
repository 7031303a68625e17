//! The Python package `hevis` (module `hevis._hevis`): hevis's kernels, bodies, sweeps and
//! optimiser on numpy arrays, the GIL released while they compute (docs/python.md).
//!
//! Modules:
//! - [`arrays`]: what the kernels accept (anything numpy makes real numbers of, as float64);
//! - [`broadcast`]: numpy broadcasting and chunked evaluation with NaN diagnostics;
//! - [`kernels`]: `cel`, `ellipk`, `ellipe`, `ellippi`, `cylinder_field`;
//! - [`bodies`]: `Magnet`, `Coil`, `field`, `force`;
//! - [`models`]: `models`, and each model's table for `inputs`, `outputs`, `describe`;
//! - [`runs`]: `sweep` and `optimize` through the sweep and optimisation engines;
//! - [`studies`]: `sensitivity` and `tolerance` through the uncertainty studies.
#![deny(missing_docs)]

pub mod arrays;
pub mod bodies;
pub mod broadcast;
pub mod kernels;
pub mod models;
pub mod runs;
pub mod studies;

use pyo3::prelude::*;

/// hevis's native module; the package `hevis` re-exports it with its Python layer.
#[pymodule]
fn _hevis(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(kernels::cel, m)?)?;
    m.add_function(wrap_pyfunction!(kernels::ellipk, m)?)?;
    m.add_function(wrap_pyfunction!(kernels::ellipe, m)?)?;
    m.add_function(wrap_pyfunction!(kernels::ellippi, m)?)?;
    m.add_function(wrap_pyfunction!(kernels::cylinder_field, m)?)?;
    m.add_function(wrap_pyfunction!(kernels::_time_cel_batch, m)?)?;
    m.add_class::<bodies::Magnet>()?;
    m.add_class::<bodies::Coil>()?;
    m.add_function(wrap_pyfunction!(bodies::field, m)?)?;
    m.add_function(wrap_pyfunction!(bodies::force, m)?)?;
    m.add_function(wrap_pyfunction!(models::models, m)?)?;
    m.add_function(wrap_pyfunction!(models::_describe, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_optimize, m)?)?;
    m.add_function(wrap_pyfunction!(studies::_sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(studies::_tolerance, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
