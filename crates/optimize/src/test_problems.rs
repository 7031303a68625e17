//! Standard test problems with known Pareto fronts: ZDT1, ZDT2, ZDT3 (Zitzler, Deb and Thiele
//! 2000; 30 variables in [0, 1]) and DTLZ2 (Deb, Thiele, Laumanns and Zitzler 2002; 3
//! objectives, 12 variables). True-front hypervolumes with reference point 1.1 in every
//! objective: ZDT1 `0.1 + 2/3 + 0.11`, ZDT2 `0.1 + 1/3 + 0.11`, DTLZ2 `1.1^3 - pi/6`, ZDT3 from
//! its analytic front (tests/data/suspension_true_fronts.csv).

use std::convert::Infallible;

use crate::problem::{Problem, Violation};

/// Which ZDT problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Zdt {
    /// Convex front `f2 = 1 - sqrt(f1)`.
    One,
    /// Concave front `f2 = 1 - f1^2`.
    Two,
    /// Disconnected front `f2 = 1 - sqrt(f1) - f1 sin(10 pi f1)`.
    Three,
}

/// A ZDT problem with `n` variables (30 in the literature).
#[derive(Debug, Clone)]
pub struct ZdtProblem {
    kind: Zdt,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl ZdtProblem {
    /// ZDT `kind` with `n` variables (at least 2 are used).
    pub fn new(kind: Zdt, n: usize) -> Self {
        let n = n.max(2);
        Self {
            kind,
            lower: vec![0.0; n],
            upper: vec![1.0; n],
        }
    }
}

impl Problem for ZdtProblem {
    type Error = Infallible;
    fn n_obj(&self) -> usize {
        2
    }
    fn lower_bounds(&self) -> &[f64] {
        &self.lower
    }
    fn upper_bounds(&self) -> &[f64] {
        &self.upper
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Infallible> {
        let n = x.len();
        let f1 = x[0];
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (n - 1) as f64;
        let ratio = f1 / g;
        let h = match self.kind {
            Zdt::One => 1.0 - ratio.sqrt(),
            Zdt::Two => 1.0 - ratio * ratio,
            Zdt::Three => 1.0 - ratio.sqrt() - ratio * (10.0 * core::f64::consts::PI * f1).sin(),
        };
        f[0] = f1;
        f[1] = g * h;
        Ok(Violation::NONE)
    }
}

/// DTLZ2 with 3 objectives and `n` variables (12 in the literature: `k = 10`).
#[derive(Debug, Clone)]
pub struct Dtlz2 {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Dtlz2 {
    /// DTLZ2 with `n` variables (at least 3 are used).
    pub fn new(n: usize) -> Self {
        let n = n.max(3);
        Self {
            lower: vec![0.0; n],
            upper: vec![1.0; n],
        }
    }
}

impl Problem for Dtlz2 {
    type Error = Infallible;
    fn n_obj(&self) -> usize {
        3
    }
    fn lower_bounds(&self) -> &[f64] {
        &self.lower
    }
    fn upper_bounds(&self) -> &[f64] {
        &self.upper
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Infallible> {
        let half_pi = core::f64::consts::FRAC_PI_2;
        let g: f64 = x[2..].iter().map(|v| (v - 0.5) * (v - 0.5)).sum();
        let scale = 1.0 + g;
        f[0] = scale * (x[0] * half_pi).cos() * (x[1] * half_pi).cos();
        f[1] = scale * (x[0] * half_pi).cos() * (x[1] * half_pi).sin();
        f[2] = scale * (x[0] * half_pi).sin();
        Ok(Violation::NONE)
    }
}
