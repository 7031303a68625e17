//! Self and mutual inductance of coaxial air-core coils, and the inductance matrix of a set of
//! them with its coupling coefficients.
//!
//! # Model
//! A coil of `N` turns spread uniformly over the rectangle `r_i..r_o` by `h` is the radial
//! integral of thin current sheets (docs/conventions.md). Two coaxial sheets of radii `R1`, `R2`
//! (turns `N1`, `N2`, heights `h1`, `h2`) have the mutual inductance
//! `M = -(mu0 N1 N2 / (2 h1 h2)) Σ_faces s1 s2 U1(R1, R2, z2f - z1f)` with `s = +1` on a top
//! face and `-1` on a bottom one, and `U1` the closed form of [`face_pair_potential`] (the
//! antiderivative of the face-pair kernel of thesis eqs 5.12-5.16 in the face separation, built
//! from Bulirsch's `cel`). Two thick coils (radial builds `w1`, `w2`) therefore have
//!
//! ```text
//! M = -(mu0 N1 N2 / (2 h1 h2 w1 w2)) ∫_{r_i1}^{r_o1} ∫_{r_i2}^{r_o2} Σ_faces s1 s2 U1(ρ1, ρ2, z2f - z1f) dρ2 dρ1
//! ```
//!
//! (a thin sheet, `w = 0`, drops its integral and its `1/w`). This is the same sheet
//! superposition as [`coil_self_inductance`], which is the special case of a coil with itself.
//!
//! # Quadrature
//! When two faces are coplanar (coils that touch end to end, or overlap in z) the integrand has
//! a `δ² ln δ` singularity on the line `ρ1 = ρ2`, and the inner integral, as a function of `ρ1`,
//! has weaker ones where `ρ1` crosses the other coil's radii. So the inner range is split at
//! `ρ1`, the outer at the other coil's radii, and every piece is mapped by the two-sided grading
//! `ρ = a + (b - a) t² (3 - 2t)` before a Gauss-Legendre rule of [`DEFAULT_ORDER`] points: the
//! singular terms become `t⁵ ln t`, which the rule integrates to spectral-like accuracy. A pair
//! of thick coils costs up to `3 n × 2 n × 4` evaluations of `U1` (about a millisecond at
//! `n = 20`); a coil's self-inductance uses the cheaper diagonal scheme of
//! [`coil_self_inductance`].
//!
//! # Accuracy and domain
//! Relative error at most 6e-11 (the pair 0.3 m apart, 30 coil heights; below 1e-13 for the others)
//! against Neumann's double integral evaluated in mpmath to 25 digits
//! (`scripts/reference_mutual_inductance.py`, `tests/data/mutual_inductance_reference.csv`) for
//! touching, separated, radially nested, overlapping and distant pairs. Any two valid coils are
//! accepted, overlapping or not (the mutual inductance of overlapping windings is finite); a coil's
//! turns must be positive. Far apart the four face terms cancel: the relative error grows about
//! like `(d / h)²` to `(d / h)³` ulps at distance `d` (5.7e-11 at `d = 30 h`). The model is
//! air-core: iron nearby raises both self and mutual inductance; [`coupling`] coefficients, which
//! iron changes less, are what the damper model carries over to a self-inductance estimated
//! otherwise.

use crate::body::{Body, Coil};
use crate::error::GeometryError;
use crate::force::{coil_self_inductance, face_pair_potential};
use crate::MU0;

/// Gauss-Legendre points per graded piece of the radial integrals.
pub const DEFAULT_ORDER: usize = 20;

/// The four signed face offsets `(s1 s2, z2f - z1f)` of two coils.
fn face_offsets(a: &Coil, b: &Coil) -> [(f64, f64); 4] {
    let (t1, b1) = (a.z_center + 0.5 * a.height, a.z_center - 0.5 * a.height);
    let (t2, b2) = (b.z_center + 0.5 * b.height, b.z_center - 0.5 * b.height);
    [
        (1.0, t2 - t1),
        (-1.0, b2 - t1),
        (-1.0, t2 - b1),
        (1.0, b2 - b1),
    ]
}

#[inline]
fn sheet_kernel(r1: f64, r2: f64, offsets: &[(f64, f64); 4]) -> f64 {
    offsets
        .iter()
        .map(|&(s, d)| s * face_pair_potential(r1, r2, d))
        .sum()
}

/// `∫_a^b f` with the two-sided grading `x = a + (b - a) t² (3 - 2t)` and `n` points.
fn graded(a: f64, b: f64, n: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    let len = b - a;
    crate::quadrature::shared_rule(n)
        .on_interval(0.0, 1.0)
        .map(|(t, w)| {
            let x = a + len * t * t * (3.0 - 2.0 * t);
            w * 6.0 * len * t * (1.0 - t) * f(x)
        })
        .sum()
}

/// `∫_lo^hi f` split at the points of `cuts` strictly inside, each piece graded.
fn split_graded(lo: f64, hi: f64, cuts: &[f64], n: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    let mut points = [lo, hi, hi, hi];
    let mut count = 1;
    for &c in cuts {
        if c > lo && c < hi {
            points[count] = c;
            count += 1;
        }
    }
    points[count] = hi;
    points[..=count].sort_unstable_by(f64::total_cmp);
    points[..=count]
        .windows(2)
        .map(|w| graded(w[0], w[1], n, &mut f))
        .sum()
}

fn check_coil(coil: &Coil) -> Result<(), GeometryError> {
    Body::Coil(*coil).validate()
}

/// Mutual inductance (H) of two coaxial coils by the sheet integral of the module
/// documentation with `order` Gauss-Legendre points per graded piece (1..=64). The coils'
/// currents are ignored. Symmetric in its arguments to rounding; errors on an invalid coil or
/// order.
pub fn mutual_inductance_with(a: &Coil, b: &Coil, order: usize) -> Result<f64, GeometryError> {
    check_coil(a)?;
    check_coil(b)?;
    if order == 0 || order > crate::quadrature::MAX_ORDER {
        return Err(GeometryError::BadOrder {
            order,
            max: crate::quadrature::MAX_ORDER,
        });
    }
    // Integrate in a canonical order so that M(a, b) and M(b, a) take the same path.
    let (a, b) = if canonical_key(a) <= canonical_key(b) {
        (a, b)
    } else {
        (b, a)
    };
    let offsets = face_offsets(a, b);
    let (w1, w2) = (a.r_outer - a.r_inner, b.r_outer - b.r_inner);
    let inner = |r1: f64| -> f64 {
        if w2 == 0.0 {
            sheet_kernel(r1, b.r_outer, &offsets)
        } else {
            split_graded(b.r_inner, b.r_outer, &[r1], order, |r2| {
                sheet_kernel(r1, r2, &offsets)
            }) / w2
        }
    };
    let integral = if w1 == 0.0 {
        inner(a.r_outer)
    } else {
        split_graded(a.r_inner, a.r_outer, &[b.r_inner, b.r_outer], order, inner) / w1
    };
    Ok(-MU0 * a.turns * b.turns / (2.0 * a.height * b.height) * integral)
}

fn canonical_key(c: &Coil) -> [u64; 5] {
    [
        c.r_inner.to_bits(),
        c.r_outer.to_bits(),
        c.height.to_bits(),
        c.z_center.to_bits(),
        c.turns.to_bits(),
    ]
}

/// [`mutual_inductance_with`] at [`DEFAULT_ORDER`].
pub fn mutual_inductance(a: &Coil, b: &Coil) -> Result<f64, GeometryError> {
    mutual_inductance_with(a, b, DEFAULT_ORDER)
}

/// Self-inductance (H) of a valid coil ([`coil_self_inductance`]).
pub fn self_inductance(coil: &Coil) -> Result<f64, GeometryError> {
    check_coil(coil)?;
    Ok(coil_self_inductance(
        coil.r_inner,
        coil.r_outer,
        coil.height,
        coil.turns,
    ))
}

/// Coupling coefficient `k = M / sqrt(L1 L2)` (in `[-1, 1]` for a physical set; 0 when either
/// self-inductance is 0).
#[inline]
pub fn coupling(mutual: f64, l1: f64, l2: f64) -> f64 {
    let denom = (l1 * l2).sqrt();
    if denom > 0.0 {
        mutual / denom
    } else {
        0.0
    }
}

/// The symmetric inductance matrix (H, row-major `n × n`) of `coils`: self-inductances on the
/// diagonal, mutual inductances off it (each pair computed once).
pub fn inductance_matrix(coils: &[Coil]) -> Result<Vec<f64>, GeometryError> {
    let n = coils.len();
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = self_inductance(&coils[i])?;
        for j in 0..i {
            let value = mutual_inductance(&coils[i], &coils[j])?;
            m[i * n + j] = value;
            m[j * n + i] = value;
        }
    }
    Ok(m)
}

/// Whether the symmetric `n × n` matrix `m` (row-major) is positive definite, by Cholesky.
pub fn is_positive_definite(m: &[f64], n: usize) -> bool {
    cholesky(m, n).is_some()
}

/// The lower Cholesky factor of the symmetric positive definite `n × n` matrix `m`, or `None`
/// when a pivot is not positive.
pub fn cholesky(m: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut sum = m[i * n + j];
            for k in 0..j {
                sum -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if sum.is_nan() || sum <= 0.0 {
                    return None;
                }
                l[i * n + i] = sum.sqrt();
            } else {
                l[i * n + j] = sum / l[j * n + j];
            }
        }
    }
    Some(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coil(ri: f64, ro: f64, h: f64, z: f64, n: f64) -> Coil {
        Coil {
            r_inner: ri,
            r_outer: ro,
            height: h,
            z_center: z,
            turns: n,
            current: 0.0,
        }
    }

    #[test]
    fn a_coil_with_itself_is_its_self_inductance() {
        let c = coil(0.015, 0.02, 0.01, 0.0, 300.0);
        let m = mutual_inductance(&c, &c).unwrap();
        let l = self_inductance(&c).unwrap();
        assert!((m / l - 1.0).abs() < 1e-11, "{m} {l}");
    }

    #[test]
    fn far_coils_approach_the_dipole_limit() {
        let (a, b) = (
            coil(0.01, 0.02, 0.01, 0.0, 100.0),
            coil(0.005, 0.015, 0.02, 1.0, 50.0),
        );
        // m = N pi <r^2> for unit current; M = mu0 m1 m2 / (2 pi d^3).
        let mean_sq =
            |c: &Coil| (c.r_outer.powi(3) - c.r_inner.powi(3)) / (3.0 * (c.r_outer - c.r_inner));
        let (m1, m2) = (
            a.turns * core::f64::consts::PI * mean_sq(&a),
            b.turns * core::f64::consts::PI * mean_sq(&b),
        );
        let dipole = MU0 * m1 * m2 / (2.0 * core::f64::consts::PI);
        let got = mutual_inductance(&a, &b).unwrap();
        assert!((got / dipole - 1.0).abs() < 2e-3, "{got} {dipole}");
    }

    #[test]
    fn symmetric_and_rejects_bad_coils() {
        let (a, b) = (
            coil(0.01, 0.02, 0.01, 0.0, 100.0),
            coil(0.015, 0.03, 0.01, 0.004, 150.0),
        );
        assert_eq!(
            mutual_inductance(&a, &b).unwrap(),
            mutual_inductance(&b, &a).unwrap()
        );
        assert!(mutual_inductance(&a, &coil(0.02, 0.01, 0.01, 0.0, 1.0)).is_err());
        assert!(mutual_inductance(&a, &coil(0.01, 0.02, 0.01, 0.0, 0.0)).is_err());
        assert!(mutual_inductance_with(&a, &b, 0).is_err());
    }
}
