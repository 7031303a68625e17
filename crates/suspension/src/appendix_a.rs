//! Appendix A: the closed-form integral of a squared rational function (thesis eqs A.1-A.4,
//! Gradshteyn and Ryzhik 3.112), used as an independent check of the Gramian objectives.
//!
//! For `H(s) = N(s) / D(s)` with `D` Hurwitz of degree `n` and `deg N < n`, set
//! `h(omega) = D(i omega) = sum a_k omega^(n-k)` (roots in the upper half plane) and
//! `g(omega) = N(i omega) N(-i omega) = sum b_k omega^(2n-2-2k)`. Then
//! `int_{-inf}^{inf} |H(i omega)|^2 d omega = (-1)^(n+1) pi i M_n / (a_0 Delta_n)`,
//! with `Delta_n` the Hurwitz determinant of the `a_k` and `M_n` the same with its first row
//! replaced by the `b_k` (eq A.4).
//!
//! Erratum found here: eq A.3 as printed (`pi i M_n / (a_0 Delta_n)`) lacks the factor
//! `(-1)^(n+1)` under this reading; it gives `-pi / (c_1 c_0)` for `D = s^2 + c_1 s + c_0`, whose
//! integral is `+pi / (c_1 c_0)`. With the factor it agrees with the Lyapunov solution to
//! about 1e-10 relative for the quarter car (degree 5, and 8 with the filter).
//! Accuracy degrades with the coefficients' dynamic range (determinants in double precision).

use nalgebra::{Complex, DMatrix};

use crate::error::SuspensionError;
use crate::model::{poly_mul, transfer_polynomials, ISO2631_DENOMINATOR, ISO2631_NUMERATOR};
use crate::objectives::{Objectives, UnitVariances};
use crate::params::{Conditions, QuarterCar};

fn i_pow(k: usize) -> Complex<f64> {
    match k % 4 {
        0 => Complex::new(1.0, 0.0),
        1 => Complex::new(0.0, 1.0),
        2 => Complex::new(-1.0, 0.0),
        _ => Complex::new(0.0, -1.0),
    }
}

/// `int_{-inf}^{inf} |N(i w) / D(i w)|^2 dw` for ascending coefficient slices, `D` Hurwitz.
pub fn squared_integral(numerator: &[f64], denominator: &[f64]) -> Result<f64, SuspensionError> {
    let n = denominator.len().saturating_sub(1);
    if n == 0 || numerator.len() > n {
        return Err(SuspensionError::LengthMismatch {
            name: "Appendix A numerator (degree must be below the denominator's)",
            expected: n,
            got: numerator.len(),
        });
    }
    crate::linalg::is_hurwitz(denominator)
        .map_err(|reason| SuspensionError::Unstable { reason })?;
    let a: Vec<Complex<f64>> = (0..=n).map(|k| i_pow(n - k) * denominator[n - k]).collect();
    let n_plus: Vec<Complex<f64>> = numerator
        .iter()
        .enumerate()
        .map(|(j, c)| i_pow(j) * *c)
        .collect();
    let n_minus: Vec<Complex<f64>> = numerator
        .iter()
        .enumerate()
        .map(|(j, c)| i_pow(j).conj() * *c)
        .collect();
    let mut g = vec![0.0f64; 2 * n - 1];
    for (i, x) in n_plus.iter().enumerate() {
        for (j, y) in n_minus.iter().enumerate() {
            g[i + j] += (x * y).re;
        }
    }
    let b: Vec<f64> = (0..n).map(|k| g[2 * n - 2 - 2 * k]).collect();
    let coefficient = |k: isize| -> Complex<f64> {
        if k >= 0 && (k as usize) <= n {
            a[k as usize]
        } else {
            Complex::new(0.0, 0.0)
        }
    };
    let delta = DMatrix::from_fn(n, n, |r, c| coefficient(2 * c as isize - r as isize + 1));
    let mut m = delta.clone();
    for c in 0..n {
        m[(0, c)] = Complex::new(b[c], 0.0);
    }
    let sign = if (n + 1) % 2 == 0 { 1.0 } else { -1.0 };
    let value = Complex::new(0.0, core::f64::consts::PI) * m.determinant()
        / (a[0] * delta.determinant())
        * sign;
    if value.re.is_finite() && value.re >= 0.0 && value.im.abs() <= 1e-6 * value.re.abs() {
        Ok(value.re)
    } else {
        Err(SuspensionError::Numerical("Appendix A determinant ratio"))
    }
}

/// Unit-intensity variances by Appendix A (exact H2 only): `sigma^2 / W = I / (2 pi)`.
pub fn unit_variances(car: &QuarterCar) -> Result<UnitVariances, SuspensionError> {
    car.validate()?;
    let tf = transfer_polynomials(car);
    let two_pi = 2.0 * core::f64::consts::PI;
    let weighted_numerator = poly_mul(&ISO2631_NUMERATOR, &tf.acceleration);
    let weighted_denominator = poly_mul(&ISO2631_DENOMINATOR, &tf.denominator);
    Ok(UnitVariances {
        weighted_acceleration: squared_integral(&weighted_numerator, &weighted_denominator)?
            / two_pi,
        tyre_deflection: squared_integral(&tf.tyre_deflection, &tf.denominator)? / two_pi,
        force: if car.machine_constant > 0.0 {
            squared_integral(&tf.force, &tf.denominator)? / two_pi
        } else {
            0.0
        },
    })
}

/// The three objectives by Appendix A's closed form (exact H2; the band is ignored).
pub fn objectives(
    car: &QuarterCar,
    conditions: &Conditions,
) -> Result<Objectives, SuspensionError> {
    conditions.validate()?;
    Ok(unit_variances(car)?.objectives(car, conditions.velocity_intensity()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_order_closed_form() {
        // int 1 / |c0 - w^2 + i c1 w|^2 dw = pi / (c1 c0)
        let (c0, c1) = (3.0, 0.7);
        let v = squared_integral(&[1.0], &[c0, c1, 1.0]).unwrap();
        assert!((v / (core::f64::consts::PI / (c1 * c0)) - 1.0).abs() < 1e-14);
        // first order: int 1/(w^2 + c^2) = pi / c
        let v = squared_integral(&[1.0], &[2.0, 1.0]).unwrap();
        assert!((v - core::f64::consts::PI / 2.0).abs() < 1e-14);
    }
}
