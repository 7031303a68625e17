//! Quadrature rules on triangles, in barycentric coordinates, weights as fractions of the area.
//!
//! - [`RADON_7`]: Radon's 7-point rule (Stroud T2:5-1), exact for polynomials of degree 5. It
//!   integrates every bilinear form of the second-order elements with a polynomial weight
//!   exactly (the weighted stiffness `r grad N_i . grad N_j` is of degree 3, the magnet and coil
//!   loads of degree 2 and 3), so it is the rule of every element away from the axis.
//! - [`DuffyRule`]: an `n x n` Gauss-Legendre product rule on the triangle collapsed onto one
//!   vertex (the Duffy transform). It is used on the elements that touch the axis `r = 0` at a
//!   single vertex: there `N_i / r` is bounded but homogeneous of degree 0 at that vertex, not a
//!   polynomial; in the collapsed coordinates it is a smooth function of the angle alone, so the
//!   rule converges spectrally where a polynomial rule converges slowly.

use crate::quadrature::GaussLegendre;

/// A quadrature point: barycentric coordinates and weight (fraction of the triangle's area).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrianglePoint {
    /// Barycentric coordinates, summing to 1.
    pub lambda: [f64; 3],
    /// Weight as a fraction of the area; the weights of a rule sum to 1.
    pub weight: f64,
}

const fn radon() -> [TrianglePoint; 7] {
    // sqrt(15), to full precision.
    const S15: f64 = 3.872_983_346_207_417;
    const A: f64 = (6.0 - S15) / 21.0;
    const B: f64 = (6.0 + S15) / 21.0;
    const WA: f64 = (155.0 - S15) / 1200.0;
    const WB: f64 = (155.0 + S15) / 1200.0;
    const fn p(l0: f64, l1: f64, w: f64) -> TrianglePoint {
        TrianglePoint {
            lambda: [l0, l1, 1.0 - l0 - l1],
            weight: w,
        }
    }
    [
        p(1.0 / 3.0, 1.0 / 3.0, 9.0 / 40.0),
        p(A, A, WA),
        p(1.0 - 2.0 * A, A, WA),
        p(A, 1.0 - 2.0 * A, WA),
        p(B, B, WB),
        p(1.0 - 2.0 * B, B, WB),
        p(B, 1.0 - 2.0 * B, WB),
    ]
}

/// Radon's 7-point degree-5 rule.
pub const RADON_7: [TrianglePoint; 7] = radon();

/// Largest number of points per direction of a [`DuffyRule`].
pub const MAX_DUFFY: usize = 8;

/// An `n x n` collapsed Gauss-Legendre rule; the collapse is at barycentric vertex 0.
#[derive(Clone, Copy, Debug)]
pub struct DuffyRule {
    points: [TrianglePoint; MAX_DUFFY * MAX_DUFFY],
    count: usize,
}

impl DuffyRule {
    /// The rule with `n` points per direction (`1 <= n <= MAX_DUFFY`, clamped).
    pub fn new(n: usize) -> DuffyRule {
        let n = n.clamp(1, MAX_DUFFY);
        let rule = GaussLegendre::new(n).expect("1 <= n <= MAX_DUFFY is a valid order");
        let mut points = [TrianglePoint {
            lambda: [1.0, 0.0, 0.0],
            weight: 0.0,
        }; MAX_DUFFY * MAX_DUFFY];
        let mut count = 0;
        // x = v0 + s ((1 - t)(v1 - v0) + t (v2 - v0)), area element 2 s ds dt (fraction).
        for (s, ws) in rule.on_interval(0.0, 1.0) {
            for (t, wt) in rule.on_interval(0.0, 1.0) {
                points[count] = TrianglePoint {
                    lambda: [1.0 - s, s * (1.0 - t), s * t],
                    weight: 2.0 * s * ws * wt,
                };
                count += 1;
            }
        }
        DuffyRule { points, count }
    }

    /// The points, collapsed at vertex 0.
    pub fn points(&self) -> &[TrianglePoint] {
        &self.points[..self.count]
    }
}

/// Rotates a rule collapsed at vertex 0 so that it is collapsed at vertex `apex`.
#[inline]
pub fn rotate(point: TrianglePoint, apex: usize) -> TrianglePoint {
    let l = point.lambda;
    let lambda = match apex {
        0 => l,
        1 => [l[2], l[0], l[1]],
        _ => [l[1], l[2], l[0]],
    };
    TrianglePoint {
        lambda,
        weight: point.weight,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn factorial(n: u32) -> f64 {
        (1..=n).map(f64::from).product()
    }

    /// `∫ l0^a l1^b l2^c dA / area = 2 a! b! c! / (a + b + c + 2)!`.
    fn exact(a: u32, b: u32, c: u32) -> f64 {
        2.0 * factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 2)
    }

    fn integrate(points: &[TrianglePoint], a: u32, b: u32, c: u32) -> f64 {
        points
            .iter()
            .map(|p| {
                p.weight
                    * p.lambda[0].powi(a as i32)
                    * p.lambda[1].powi(b as i32)
                    * p.lambda[2].powi(c as i32)
            })
            .sum()
    }

    #[test]
    fn radon_is_exact_to_degree_5() {
        for a in 0..=5 {
            for b in 0..=5 - a {
                for c in 0..=5 - a - b {
                    let got = integrate(&RADON_7, a, b, c);
                    let want = exact(a, b, c);
                    assert!((got - want).abs() < 1e-15, "{a} {b} {c}: {got} vs {want}");
                }
            }
        }
        // and not to degree 6 (it is a degree-5 rule)
        assert!((integrate(&RADON_7, 6, 0, 0) - exact(6, 0, 0)).abs() > 1e-6);
    }

    #[test]
    fn duffy_is_exact_to_degree_2n_minus_2_at_any_apex() {
        for n in 1..=MAX_DUFFY {
            let rule = DuffyRule::new(n);
            let degree = 2 * n as u32 - 2;
            for apex in 0..3 {
                let points: Vec<TrianglePoint> =
                    rule.points().iter().map(|&p| rotate(p, apex)).collect();
                for a in 0..=degree {
                    for b in 0..=degree - a {
                        let c = degree - a - b;
                        let got = integrate(&points, a, b, c);
                        let want = exact(a, b, c);
                        assert!((got - want).abs() < 1e-14, "n {n} apex {apex} {a} {b} {c}");
                    }
                }
            }
        }
    }
}
