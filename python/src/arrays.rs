//! What the kernels accept: anything numpy turns into an array of real numbers, read as float64.
//!
//! A float64 array is used as it is (no copy, any strides); Python numbers, lists, integer and
//! smaller float arrays go through `numpy.asarray` and are converted to float64 (exactly, but
//! for integers beyond 2^53). Booleans, complex numbers, strings, objects and ragged lists are
//! refused with a `TypeError` or `ValueError` that names the function and the argument.

use numpy::{
    PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// `obj` as a read-only float64 array, or an exception naming `func` and `name`.
pub fn real_array<'py>(
    func: &str,
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>() {
        return array
            .try_readonly()
            .map_err(|e| PyValueError::new_err(format!("{func}: {name}: {e}")));
    }
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let converted = numpy.getattr("asarray")?.call1((obj,)).map_err(|e| {
        PyValueError::new_err(format!(
            "{func}: {name} is not an array of numbers: {}",
            e.value(py)
        ))
    })?;
    let untyped = converted.cast::<PyUntypedArray>()?;
    let kind = untyped.dtype().kind();
    if !matches!(kind, b'f' | b'i' | b'u') {
        let what = match kind {
            b'b' => "booleans".to_string(),
            b'c' => "complex numbers".to_string(),
            b'U' | b'S' => "strings".to_string(),
            _ => format!("a {}", obj.get_type().name()?),
        };
        return Err(PyTypeError::new_err(format!(
            "{func}: {name} must be real numbers (float64, or integers and floats that convert to it), got {what}"
        )));
    }
    let float = converted.call_method1("astype", ("float64",))?;
    let array = float.cast::<PyArrayDyn<f64>>()?;
    array
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{func}: {name}: {e}")))
}
