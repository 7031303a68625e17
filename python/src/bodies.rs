//! Coaxial bodies as small immutable Python classes, their field at points and the axial force
//! between two of them. SI units: lengths in metres, polarization in tesla, current in amperes;
//! `z` is a body's centre height, the polarization and a positive current point along +z.
//!
//! A body is validated when it is made (`Body::validate`: positive outer radius and height,
//! ordered radii, finite values); a bad one raises `ValueError` naming the quantity and value.

use crate::arrays::real_array;
use crate::broadcast::{broadcast, map};
use crate::kernels::array;
use hevis_magnetics::field::body_field;
use hevis_magnetics::force::{axial_force, DEFAULT_COIL_ORDER};
use hevis_magnetics::quadrature::GaussLegendre;
use hevis_magnetics::{Body, Coil as CoilBody, Magnet as MagnetBody};
use hevis_model::format_float;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

fn validated(kind: &str, body: Body) -> PyResult<Body> {
    body.validate()
        .map_err(|e| PyValueError::new_err(format!("{kind}: {e}")))?;
    Ok(body)
}

fn hash_of(values: &[f64]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    for v in values {
        // +0 and -0 are equal bodies, so they hash alike.
        (v + 0.0).to_bits().hash(&mut hasher);
    }
    hasher.finish()
}

/// An axially polarized ring (or solid, `ri = 0`) magnet: inner and outer radius `ri`, `ro`
/// (m), height `h` (m), centre height `z` (m), polarization `j = mu0 M` (T) along +z.
#[pyclass(frozen, eq, module = "hevis")]
#[derive(Clone, Copy, PartialEq)]
pub struct Magnet {
    body: MagnetBody,
}

#[pymethods]
impl Magnet {
    #[new]
    #[pyo3(signature = (*, ro, h, j, ri = 0.0, z = 0.0))]
    fn new(ro: f64, h: f64, j: f64, ri: f64, z: f64) -> PyResult<Self> {
        let body = MagnetBody {
            r_inner: ri,
            r_outer: ro,
            height: h,
            z_center: z,
            polarization: j,
        };
        validated("Magnet", Body::Magnet(body))?;
        Ok(Magnet { body })
    }

    /// Inner radius (m).
    #[getter]
    fn ri(&self) -> f64 {
        self.body.r_inner
    }
    /// Outer radius (m).
    #[getter]
    fn ro(&self) -> f64 {
        self.body.r_outer
    }
    /// Height (m).
    #[getter]
    fn h(&self) -> f64 {
        self.body.height
    }
    /// Centre height (m).
    #[getter]
    fn z(&self) -> f64 {
        self.body.z_center
    }
    /// Polarization (T), positive along +z.
    #[getter]
    fn j(&self) -> f64 {
        self.body.polarization
    }

    /// `(B_r, B_z)` in tesla at radii `r` and heights `z` (m, broadcast).
    #[pyo3(signature = (r, z, *, order = DEFAULT_COIL_ORDER))]
    fn field<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        z: &Bound<'py, PyAny>,
        order: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        field_at(py, Body::Magnet(self.body), r, z, order)
    }

    fn __repr__(&self) -> String {
        let b = &self.body;
        format!(
            "Magnet(ri={}, ro={}, h={}, z={}, j={})",
            format_float(b.r_inner),
            format_float(b.r_outer),
            format_float(b.height),
            format_float(b.z_center),
            format_float(b.polarization)
        )
    }

    fn __hash__(&self) -> u64 {
        let b = &self.body;
        hash_of(&[
            0.0,
            b.r_inner,
            b.r_outer,
            b.height,
            b.z_center,
            b.polarization,
        ])
    }
}

/// A coil of `turns` turns over a rectangular section (a thin sheet when `ri == ro`): inner and
/// outer winding radius `ri`, `ro` (m), height `h` (m), centre height `z` (m), current
/// `current` (A); a positive current magnetizes it along +z.
#[pyclass(frozen, eq, module = "hevis")]
#[derive(Clone, Copy, PartialEq)]
pub struct Coil {
    body: CoilBody,
}

#[pymethods]
impl Coil {
    #[new]
    #[pyo3(signature = (*, ro, h, turns, current, ri = 0.0, z = 0.0))]
    fn new(ro: f64, h: f64, turns: f64, current: f64, ri: f64, z: f64) -> PyResult<Self> {
        let body = CoilBody {
            r_inner: ri,
            r_outer: ro,
            height: h,
            z_center: z,
            turns,
            current,
        };
        validated("Coil", Body::Coil(body))?;
        Ok(Coil { body })
    }

    /// Inner winding radius (m).
    #[getter]
    fn ri(&self) -> f64 {
        self.body.r_inner
    }
    /// Outer winding radius (m).
    #[getter]
    fn ro(&self) -> f64 {
        self.body.r_outer
    }
    /// Height (m).
    #[getter]
    fn h(&self) -> f64 {
        self.body.height
    }
    /// Centre height (m).
    #[getter]
    fn z(&self) -> f64 {
        self.body.z_center
    }
    /// Number of turns.
    #[getter]
    fn turns(&self) -> f64 {
        self.body.turns
    }
    /// Current (A).
    #[getter]
    fn current(&self) -> f64 {
        self.body.current
    }

    /// `(B_r, B_z)` in tesla at radii `r` and heights `z` (m, broadcast); a thick coil's radial
    /// integral uses the Gauss-Legendre rule of `order` points.
    #[pyo3(signature = (r, z, *, order = DEFAULT_COIL_ORDER))]
    fn field<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        z: &Bound<'py, PyAny>,
        order: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        field_at(py, Body::Coil(self.body), r, z, order)
    }

    fn __repr__(&self) -> String {
        let b = &self.body;
        format!(
            "Coil(ri={}, ro={}, h={}, z={}, turns={}, current={})",
            format_float(b.r_inner),
            format_float(b.r_outer),
            format_float(b.height),
            format_float(b.z_center),
            format_float(b.turns),
            format_float(b.current)
        )
    }

    fn __hash__(&self) -> u64 {
        let b = &self.body;
        hash_of(&[
            1.0, b.r_inner, b.r_outer, b.height, b.z_center, b.turns, b.current,
        ])
    }
}

/// The body a Python object is, or a `TypeError` naming the argument.
fn body_of(func: &str, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Body> {
    if let Ok(m) = obj.cast::<Magnet>() {
        return Ok(Body::Magnet(m.get().body));
    }
    if let Ok(c) = obj.cast::<Coil>() {
        return Ok(Body::Coil(c.get().body));
    }
    Err(PyTypeError::new_err(format!(
        "{func}: {name} must be a hevis.Magnet or hevis.Coil, got {}",
        obj.get_type().name()?
    )))
}

fn rule(func: &str, order: usize) -> PyResult<GaussLegendre> {
    GaussLegendre::new(order)
        .map_err(|e| PyValueError::new_err(format!("{func}: order {order}: {e}")))
}

fn field_at<'py>(
    py: Python<'py>,
    body: Body,
    r: &Bound<'py, PyAny>,
    z: &Bound<'py, PyAny>,
    order: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let func = "hevis.field";
    let rule = rule(func, order)?;
    let (r, z) = (real_array(func, "r", r)?, real_array(func, "z", z)?);
    let mut args = broadcast(func, vec![("r", r.as_array()), ("z", z.as_array())])
        .map_err(PyValueError::new_err)?;
    let result = py.detach(|| {
        map(&mut args, |[r, z], [br, bz]| {
            for i in 0..br.len() {
                (br[i], bz[i]) = body_field(&body, r[i], z[i], &rule);
            }
        })
        .map_err(|i| {
            let (rv, zv) = (args.value(0, i), args.value(1, i));
            let bad = if rv.is_nan() { "r" } else { "z" };
            if rv.is_nan() || zv.is_nan() {
                format!("{func}: {bad} is NaN{}", args.at(i))
            } else {
                format!(
                    "{func}: no value{} for r={}, z={}",
                    args.at(i),
                    format_float(rv),
                    format_float(zv)
                )
            }
        })
    });
    let [br, bz] = result.map_err(PyValueError::new_err)?;
    let shape = args.shape.clone();
    Ok((array(py, &shape, br)?, array(py, &shape, bz)?))
}

/// `(B_r, B_z)` of `body` at radii `r` and heights `z` (m, broadcast).
#[pyfunction]
#[pyo3(signature = (body, r, z, *, order = DEFAULT_COIL_ORDER))]
pub fn field<'py>(
    py: Python<'py>,
    body: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    z: &Bound<'py, PyAny>,
    order: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let body = body_of("hevis.field", "body", body)?;
    field_at(py, body, r, z, order)
}

/// The axial force (N) on `upper` from `lower`, repulsion of an upper body positive; bodies
/// whose volumes intersect raise `ValueError` (touching and radially nested bodies are valid).
#[pyfunction]
#[pyo3(signature = (lower, upper, *, order = DEFAULT_COIL_ORDER))]
pub fn force(
    py: Python<'_>,
    lower: &Bound<'_, PyAny>,
    upper: &Bound<'_, PyAny>,
    order: usize,
) -> PyResult<f64> {
    let func = "hevis.force";
    let lower = body_of(func, "lower", lower)?;
    let upper = body_of(func, "upper", upper)?;
    let rule = rule(func, order)?;
    py.detach(|| axial_force(&lower, &upper, &rule))
        .map_err(|e| PyValueError::new_err(format!("{func}: lower and upper: {e}")))
}
