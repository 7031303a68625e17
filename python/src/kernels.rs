//! The vectorised kernels: `cel`, `ellipk`, `ellipe`, `ellippi` and `cylinder_field` over
//! broadcast float64 arrays, the GIL released while they run.
//!
//! Each takes float64 arrays (the Python layer converts integers and smaller floats and refuses
//! anything else) and returns float64 arrays of the broadcast shape. A NaN result means a bad
//! input: the call raises `ValueError` naming the argument, its value and its index (a NaN
//! input, `m > 1`, an infinite `c` or `s`, a negative radius). Infinite arguments
//! where the integral has a limit (`kc = inf`, `p = inf`, `n = 1`) give that limit, as the Rust
//! kernels define it.

use crate::arrays::real_array;
use crate::broadcast::{broadcast, map, Args};
use hevis_magnetics::elliptic::{cel_batch, ellip_e, ellip_k, ellip_pi};
use hevis_magnetics::field as magnetics_field;
use hevis_model::format_float;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{PyArray, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A rule an argument must satisfy for the kernel to have a value.
pub struct Check {
    /// The argument's position.
    pub arg: usize,
    /// Whether a (non-NaN) value is admissible.
    pub ok: fn(f64) -> bool,
    /// What it must be, for the message.
    pub requirement: &'static str,
}

fn is_finite(x: f64) -> bool {
    x.is_finite()
}

fn non_negative_finite(x: f64) -> bool {
    x >= 0.0 && x.is_finite()
}

fn at_most_one(m: f64) -> bool {
    m <= 1.0
}

/// Why the kernel has no value at flat index `i`: the first NaN argument, else the first
/// argument breaking its rule.
pub fn diagnose(func: &str, args: &Args, i: usize, checks: &[Check]) -> String {
    let n = args.count();
    let at = |k: usize| {
        if args.constant(k).is_some() {
            String::new()
        } else {
            args.at(i)
        }
    };
    for k in 0..n {
        if args.value(k, i).is_nan() {
            return format!("{func}: {} is NaN{}", args.name(k), at(k));
        }
    }
    for check in checks {
        let v = args.value(check.arg, i);
        if !(check.ok)(v) {
            return format!(
                "{func}: {} = {}{}: {}",
                args.name(check.arg),
                format_float(v),
                at(check.arg),
                check.requirement
            );
        }
    }
    let values: Vec<String> = (0..n)
        .map(|k| format!("{}={}", args.name(k), format_float(args.value(k, i))))
        .collect();
    format!("{func}: no value{} for {}", args.at(i), values.join(", "))
}

/// Refuses a bad argument that is one number everywhere before anything is computed.
fn check_constants(func: &str, args: &Args, checks: &[Check]) -> Result<(), String> {
    for k in 0..args.count() {
        if let Some(v) = args.constant(k) {
            let breaks = checks.iter().any(|c| c.arg == k && !(c.ok)(v));
            if v.is_nan() || breaks {
                return Err(diagnose(func, args, 0, checks));
            }
        }
    }
    Ok(())
}

/// `values` as an array of `shape`, or as a numpy float64 scalar when the shape is `()` (every
/// argument a scalar), as numpy's own functions return.
pub fn array<'py>(
    py: Python<'py>,
    shape: &[usize],
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let array = ArrayD::from_shape_vec(IxDyn(shape), values)
        .map_err(|e| PyValueError::new_err(format!("internal: a result of the wrong size: {e}")))?;
    let array = PyArray::from_owned_array(py, array).into_any();
    if shape.is_empty() {
        array.get_item(PyTuple::empty(py))
    } else {
        Ok(array)
    }
}

/// The arguments as float64 arrays, named.
fn real_arrays<'py, const N: usize>(
    func: &str,
    named: [(&'static str, &Bound<'py, PyAny>); N],
) -> PyResult<[(&'static str, PyReadonlyArrayDyn<'py, f64>); N]> {
    let mut converted = Vec::with_capacity(N);
    for (name, obj) in named {
        converted.push((name, real_array(func, name, obj)?));
    }
    Ok(converted
        .try_into()
        .unwrap_or_else(|_| unreachable!("one array per argument")))
}

/// Broadcasts, checks, evaluates with the GIL released, and names the first bad point.
fn evaluate<'py, const N_IN: usize, const N_OUT: usize>(
    py: Python<'py>,
    func: &str,
    named: &[(&'static str, PyReadonlyArrayDyn<'py, f64>); N_IN],
    checks: &[Check],
    kernel: impl Fn([&[f64]; N_IN], [&mut [f64]; N_OUT]) + Send + Sync,
) -> PyResult<[Bound<'py, PyAny>; N_OUT]> {
    let views = named.iter().map(|(n, a)| (*n, a.as_array())).collect();
    let mut args = broadcast(func, views).map_err(PyValueError::new_err)?;
    check_constants(func, &args, checks).map_err(PyValueError::new_err)?;
    let result = py.detach(|| map(&mut args, kernel).map_err(|i| diagnose(func, &args, i, checks)));
    let outs = result.map_err(PyValueError::new_err)?;
    let shape = args.shape.clone();
    let mut arrays = Vec::with_capacity(N_OUT);
    for values in outs {
        arrays.push(array(py, &shape, values)?);
    }
    Ok(arrays
        .try_into()
        .unwrap_or_else(|_| unreachable!("one array per output")))
}

/// `cel(kc, p, c, s)`, Bulirsch's complete elliptic integral, element by element.
#[pyfunction]
pub fn cel<'py>(
    py: Python<'py>,
    kc: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
    c: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let checks = [
        Check {
            arg: 2,
            ok: is_finite,
            requirement: "cel has no value for an infinite c or s",
        },
        Check {
            arg: 3,
            ok: is_finite,
            requirement: "cel has no value for an infinite c or s",
        },
    ];
    let func = "hevis.cel";
    let args = real_arrays(func, [("kc", kc), ("p", p), ("c", c), ("s", s)])?;
    let [out] = evaluate(py, func, &args, &checks, |[kc, p, c, s], [out]| {
        cel_batch(kc, p, c, s, out)
    })?;
    Ok(out)
}

const M_AT_MOST_ONE: Check = Check {
    arg: 0,
    ok: at_most_one,
    requirement: "the parameter m must not exceed 1",
};

/// `K(m)`, element by element.
#[pyfunction]
pub fn ellipk<'py>(py: Python<'py>, m: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let func = "hevis.ellipk";
    let args = real_arrays(func, [("m", m)])?;
    let [out] = evaluate(py, func, &args, &[M_AT_MOST_ONE], |[m], [out]| {
        for (o, &m) in out.iter_mut().zip(m) {
            *o = ellip_k(m);
        }
    })?;
    Ok(out)
}

/// `E(m)`, element by element.
#[pyfunction]
pub fn ellipe<'py>(py: Python<'py>, m: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let func = "hevis.ellipe";
    let args = real_arrays(func, [("m", m)])?;
    let [out] = evaluate(py, func, &args, &[M_AT_MOST_ONE], |[m], [out]| {
        for (o, &m) in out.iter_mut().zip(m) {
            *o = ellip_e(m);
        }
    })?;
    Ok(out)
}

/// `Pi(n|m)`, element by element.
#[pyfunction]
pub fn ellippi<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    m: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let checks = [Check {
        arg: 1,
        ..M_AT_MOST_ONE
    }];
    let func = "hevis.ellippi";
    let args = real_arrays(func, [("n", n), ("m", m)])?;
    let [out] = evaluate(py, func, &args, &checks, |[n, m], [out]| {
        for ((o, &n), &m) in out.iter_mut().zip(n).zip(m) {
            *o = ellip_pi(n, m);
        }
    })?;
    Ok(out)
}

/// `(B_r, B_z)` of an axially polarized cylinder centred at the origin.
#[pyfunction]
pub fn cylinder_field<'py>(
    py: Python<'py>,
    radius: &Bound<'py, PyAny>,
    height: &Bound<'py, PyAny>,
    polarization: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    z: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let checks = [
        Check {
            arg: 0,
            ok: non_negative_finite,
            requirement: "must be non-negative and finite",
        },
        Check {
            arg: 1,
            ok: non_negative_finite,
            requirement: "must be non-negative and finite",
        },
        Check {
            arg: 2,
            ok: is_finite,
            requirement: "must be finite",
        },
        Check {
            arg: 3,
            ok: is_finite,
            requirement: "must be finite",
        },
        Check {
            arg: 4,
            ok: is_finite,
            requirement: "must be finite",
        },
    ];
    let func = "hevis.cylinder_field";
    let args = real_arrays(
        func,
        [
            ("radius", radius),
            ("height", height),
            ("polarization", polarization),
            ("r", r),
            ("z", z),
        ],
    )?;
    // One cylinder (the usual call) takes the batch kernel; cylinders that vary point by point
    // take the scalar one.
    let single = |k: usize| {
        let view = args[k].1.as_array();
        (view.len() == 1).then(|| view.iter().next().copied().unwrap_or(f64::NAN))
    };
    let [br, bz] = match (single(0), single(1), single(2)) {
        (Some(a), Some(h), Some(j)) => evaluate(
            py,
            func,
            &args,
            &checks,
            move |[_, _, _, r, z], [br, bz]| {
                magnetics_field::cylinder_field_batch(a, h, j, r, z, br, bz)
            },
        )?,
        _ => evaluate(py, func, &args, &checks, |[a, h, j, r, z], [br, bz]| {
            for i in 0..br.len() {
                (br[i], bz[i]) = magnetics_field::cylinder_field(a[i], h[i], j[i], r[i], z[i]);
            }
        })?,
    };
    Ok((br, bz))
}

/// `cel_batch` alone on contiguous arrays, timed in Rust: the best of `repeats` calls, in
/// seconds (for the side-by-side measurement of the binding's overhead).
#[pyfunction]
pub fn _time_cel_batch(
    py: Python<'_>,
    kc: PyReadonlyArrayDyn<'_, f64>,
    p: PyReadonlyArrayDyn<'_, f64>,
    c: PyReadonlyArrayDyn<'_, f64>,
    s: PyReadonlyArrayDyn<'_, f64>,
    repeats: usize,
) -> PyResult<f64> {
    fn slice<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>) -> PyResult<&'a [f64]> {
        a.as_slice()
            .map_err(|_| PyValueError::new_err("contiguous arrays only"))
    }
    let (kc, p, c, s) = (slice(&kc)?, slice(&p)?, slice(&c)?, slice(&s)?);
    if p.len() != kc.len() || c.len() != kc.len() || s.len() != kc.len() {
        return Err(PyValueError::new_err("arrays of one length only"));
    }
    Ok(py.detach(|| {
        let mut out = vec![0.0; kc.len()];
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let start = std::time::Instant::now();
            cel_batch(kc, p, c, s, &mut out);
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box(&out);
        }
        best
    }))
}
