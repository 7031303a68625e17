//! The three objectives of thesis section 4.2, computed exactly from Gramians.
//!
//! - `ride_comfort` `f1` (eq 4.11): RMS of the sprung-mass acceleration weighted by the ISO 2631
//!   filter of eq 4.10 in series (m/s^2);
//! - `road_holding` `f2` (eqs 4.12-4.13): RMS of the dynamic-to-static tyre load ratio
//!   `k_t (x_u - y) / ((m_s + m_u) g)` (dimensionless);
//! - `power` `f3'` (eqs 4.14-4.16): `R_l (sigma_fe / k_v)^2` (W), reported positive (the
//!   optimiser minimises `-power`, eq 4.17). Zero when `k_v = 0`.
//!
//! All are `sigma^2 = W C P C^T` for the ground-velocity intensity `W` (see [`crate::params`]).
//!
//! **Exact H2** ([`Band::FULL`]): `P` solves `A P + P A^T + B B^T = 0`. The cascade of plant and
//! filter is block lower-triangular, so instead of one 8-state Lyapunov equation we solve the
//! plant's 5-state Lyapunov equation, a 5x3 Sylvester equation for the cross block and the
//! filter's 3-state Lyapunov equation (15 + 15 + 6 unknowns, about a microsecond).
//!
//! **Band-limited** (`[lo, hi]` rad/s, exact, no frequency grid): the frequency-limited Gramian of
//! Gawronski and Juang (1990), `P_band = (S(hi) - S(lo)) P + P (S(hi) - S(lo))^T` with
//! `S(omega) = (1/pi) atan(-omega A^-1)` on the 8-state cascade ([`crate::linalg::atanm`]).
//! It equals `(1/pi) int_lo^hi (j w - A)^-1 B B^T (j w - A)^-H dw`, the two-sided integral of
//! eq 4.9 restricted to `lo <= |omega| <= hi`. Accuracy about 1e-12 relative (tests compare with
//! quadrature and Appendix A to 1e-9); cost tens of microseconds.
//!
//! Singular cases: none for a stable model (the parameter check rejects unstable sets); with
//! `k_v = 0` the force state is decoupled and the power is exactly zero.

use nalgebra::{Matrix3, Matrix5, SMatrix, SVector, Vector5};

use crate::error::SuspensionError;
use crate::linalg::{balance, gramian_factor, lyapunov, similarity, sylvester};
use crate::model::{state_space, weighting_filter, EM_FORCE, TYRE_DEFLECTION};
use crate::params::{Band, Conditions, QuarterCar};

/// The three performance indexes of one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objectives {
    /// ISO 2631-weighted RMS sprung-mass acceleration `f1` (m/s^2).
    pub ride_comfort: f64,
    /// RMS dynamic-to-static tyre load ratio `f2` (dimensionless).
    pub road_holding: f64,
    /// Mean harvested power in the load `R_l (sigma_fe / k_v)^2` (W, positive).
    pub power: f64,
}

/// Unit-intensity output variances: `sigma^2 / W` for each output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitVariances {
    /// Weighted sprung acceleration variance per unit intensity.
    pub weighted_acceleration: f64,
    /// Tyre deflection `x_u - y` variance per unit intensity.
    pub tyre_deflection: f64,
    /// Electromagnetic force variance per unit intensity.
    pub force: f64,
}

impl UnitVariances {
    /// Scales to objectives for a car and a ground-velocity intensity `W`.
    pub fn objectives(&self, car: &QuarterCar, intensity: f64) -> Objectives {
        let ride_comfort = (intensity * self.weighted_acceleration).sqrt();
        let road_holding =
            car.tyre_stiffness / car.static_tyre_load() * (intensity * self.tyre_deflection).sqrt();
        let power = if car.machine_constant > 0.0 {
            car.load_resistance() * intensity * self.force
                / (car.machine_constant * car.machine_constant)
        } else {
            0.0
        };
        Objectives {
            ride_comfort,
            road_holding,
            power,
        }
    }
}

/// Balanced realization of the cascade (plant, filter), with the diagonal scalings that map it
/// back to physical states.
struct Cascade {
    a: Matrix5<f64>,
    b: Vector5<f64>,
    c_acceleration: nalgebra::RowVector5<f64>,
    d_plant: Vector5<f64>,
    a_w: Matrix3<f64>,
    b_w: nalgebra::Vector3<f64>,
    c_w: nalgebra::RowVector3<f64>,
}

type Filter = (
    Matrix3<f64>,
    nalgebra::Vector3<f64>,
    nalgebra::RowVector3<f64>,
);

/// The ISO 2631 filter's balanced realization, computed once (it is a constant).
fn balanced_filter() -> &'static Filter {
    static FILTER: std::sync::OnceLock<Filter> = std::sync::OnceLock::new();
    FILTER.get_or_init(|| {
        let (a, b, c) = weighting_filter();
        let d = balance(&a);
        (
            similarity(&a, &d),
            b.component_div(&d),
            c.component_mul(&d.transpose()),
        )
    })
}

fn cascade(car: &QuarterCar) -> Cascade {
    let ss = state_space(car);
    let d_plant = balance(&ss.a);
    let a = similarity(&ss.a, &d_plant);
    let b = ss.b.component_div(&d_plant);
    let c_acceleration = ss.c_acceleration.component_mul(&d_plant.transpose());
    let (a_w, b_w, c_w) = *balanced_filter();
    Cascade {
        a,
        b,
        c_acceleration,
        d_plant,
        a_w,
        b_w,
        c_w,
    }
}

fn positive_variance(value: f64, what: &'static str) -> Result<f64, SuspensionError> {
    // Round-off can leave a tiny negative variance for a vanishing output; anything clearly
    // negative or non-finite is a numerical failure, never passed on as NaN.
    if value.is_finite() && value >= -1e-12 * value.abs().max(1e-300) {
        Ok(value.max(0.0))
    } else {
        Err(SuspensionError::Numerical(what))
    }
}

/// Exact H2 unit-intensity variances. The car must be valid (see [`QuarterCar::validate`]).
pub fn unit_variances_h2(car: &QuarterCar) -> Result<UnitVariances, SuspensionError> {
    let c = cascade(car);
    let p11 = lyapunov::<5, 15>(&c.a, &(c.b * c.b.transpose()))
        .ok_or(SuspensionError::Numerical("plant Lyapunov equation"))?;
    let q12 = p11 * c.c_acceleration.transpose() * c.b_w.transpose();
    let p12 = sylvester::<5, 3, 15>(&c.a, &c.a_w, &q12)
        .ok_or(SuspensionError::Numerical("cascade Sylvester equation"))?;
    let coupling = c.b_w * (c.c_acceleration * p12);
    let q22 = coupling + coupling.transpose();
    let p22 = lyapunov::<3, 6>(&c.a_w, &q22)
        .ok_or(SuspensionError::Numerical("filter Lyapunov equation"))?;
    let weighted = (c.c_w * p22 * c.c_w.transpose())[(0, 0)];
    let d_t = c.d_plant[TYRE_DEFLECTION];
    let d_f = c.d_plant[EM_FORCE];
    Ok(UnitVariances {
        weighted_acceleration: positive_variance(weighted, "weighted acceleration variance")?,
        tyre_deflection: positive_variance(
            p11[(TYRE_DEFLECTION, TYRE_DEFLECTION)] * d_t * d_t,
            "tyre deflection variance",
        )?,
        force: positive_variance(p11[(EM_FORCE, EM_FORCE)] * d_f * d_f, "force variance")?,
    })
}

/// Band-limited unit-intensity variances over `lo <= |omega| <= hi` (frequency-limited Gramian).
/// The full band is delegated to [`unit_variances_h2`].
pub fn unit_variances_band(
    car: &QuarterCar,
    band: &Band,
) -> Result<UnitVariances, SuspensionError> {
    band.validate()?;
    if band.is_full() {
        return unit_variances_h2(car);
    }
    let c = cascade(car);
    let mut a = SMatrix::<f64, 8, 8>::zeros();
    a.fixed_view_mut::<5, 5>(0, 0).copy_from(&c.a);
    a.fixed_view_mut::<3, 5>(5, 0)
        .copy_from(&(c.b_w * c.c_acceleration));
    a.fixed_view_mut::<3, 3>(5, 5).copy_from(&c.a_w);
    // Re-balance the cascade as a whole: the coupling block can be large.
    let d = balance(&a);
    let a = similarity(&a, &d);
    let mut b = SVector::<f64, 8>::zeros();
    b.fixed_rows_mut::<5>(0).copy_from(&c.b);
    let b = b.component_div(&d);
    let p = full_gramian(&a, &b)?;
    let s_hi = gramian_factor(&a, band.hi).ok_or(SuspensionError::Numerical("S(hi)"))?;
    let s_lo = gramian_factor(&a, band.lo).ok_or(SuspensionError::Numerical("S(lo)"))?;
    let s = s_hi - s_lo;
    let p_band = s * p + p * s.transpose();
    let mut c_w = SVector::<f64, 8>::zeros();
    for k in 0..3 {
        c_w[5 + k] = c.c_w[k] * d[5 + k];
    }
    let weighted = (c_w.transpose() * p_band * c_w)[(0, 0)];
    let scale_t = c.d_plant[TYRE_DEFLECTION] * d[TYRE_DEFLECTION];
    let scale_f = c.d_plant[EM_FORCE] * d[EM_FORCE];
    Ok(UnitVariances {
        weighted_acceleration: positive_variance(weighted, "band weighted acceleration variance")?,
        tyre_deflection: positive_variance(
            p_band[(TYRE_DEFLECTION, TYRE_DEFLECTION)] * scale_t * scale_t,
            "band tyre deflection variance",
        )?,
        force: positive_variance(
            p_band[(EM_FORCE, EM_FORCE)] * scale_f * scale_f,
            "band force variance",
        )?,
    })
}

/// Controllability Gramian of the balanced 8-state cascade, assembled from its blocks.
fn full_gramian(
    a: &SMatrix<f64, 8, 8>,
    b: &SVector<f64, 8>,
) -> Result<SMatrix<f64, 8, 8>, SuspensionError> {
    let a11: Matrix5<f64> = a.fixed_view::<5, 5>(0, 0).into_owned();
    let a21: SMatrix<f64, 3, 5> = a.fixed_view::<3, 5>(5, 0).into_owned();
    let a22: Matrix3<f64> = a.fixed_view::<3, 3>(5, 5).into_owned();
    let b1: Vector5<f64> = b.fixed_rows::<5>(0).into_owned();
    let p11 = lyapunov::<5, 15>(&a11, &(b1 * b1.transpose()))
        .ok_or(SuspensionError::Numerical("plant Lyapunov equation"))?;
    let p12 = sylvester::<5, 3, 15>(&a11, &a22, &(p11 * a21.transpose()))
        .ok_or(SuspensionError::Numerical("cascade Sylvester equation"))?;
    let coupling = a21 * p12;
    let p22 = lyapunov::<3, 6>(&a22, &(coupling + coupling.transpose()))
        .ok_or(SuspensionError::Numerical("filter Lyapunov equation"))?;
    let mut p = SMatrix::<f64, 8, 8>::zeros();
    p.fixed_view_mut::<5, 5>(0, 0).copy_from(&p11);
    p.fixed_view_mut::<5, 3>(0, 5).copy_from(&p12);
    p.fixed_view_mut::<3, 5>(5, 0).copy_from(&p12.transpose());
    p.fixed_view_mut::<3, 3>(5, 5).copy_from(&p22);
    Ok(p)
}

/// Validates car and conditions, then evaluates the three objectives (exact H2 or band-limited
/// according to `conditions.band`).
pub fn evaluate(car: &QuarterCar, conditions: &Conditions) -> Result<Objectives, SuspensionError> {
    car.validate()?;
    conditions.validate()?;
    let unit = unit_variances_band(car, &conditions.band)?;
    Ok(unit.objectives(car, conditions.velocity_intensity()))
}

/// Objectives for a list of speeds (thesis figures 4.6-4.8): the unit variances are computed
/// once, since every objective scales with the intensity `2 pi G_r V`.
pub fn objectives_vs_speed(
    car: &QuarterCar,
    conditions: &Conditions,
    speeds: &[f64],
) -> Result<Vec<Objectives>, SuspensionError> {
    car.validate()?;
    conditions.validate()?;
    for &v in speeds {
        crate::error::positive("speed", v)?;
    }
    let unit = unit_variances_band(car, &conditions.band)?;
    Ok(speeds
        .iter()
        .map(|&v| unit.objectives(car, conditions.road.velocity_intensity(v)))
        .collect())
}
