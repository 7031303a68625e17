//! Magnetization curves of soft iron as monotone splines of `H(B)`.
//!
//! # The curve
//! A table of points `(B_k, H_k)` from `(0, 0)`, strictly increasing in both, is interpolated by a
//! monotone piecewise-cubic Hermite spline of `H(B)`: the Fritsch-Butland weighted harmonic mean
//! of the neighbouring secants at interior points (the PCHIP rule of Fritsch and Carlson, 1980;
//! what `scipy.interpolate.PchipInterpolator` does), and PCHIP's one-sided three-point slopes at
//! the two ends, clamped to `[s/2, 3 s]` of the end secant `s` (PCHIP clamps to `[0, 3 s]`; a
//! zero slope at `B = 0` would mean an infinite initial permeability and a singular Newton
//! matrix) and at the top end also to `1/mu0` (no iron is flatter than vacuum). Beyond the last
//! point the curve continues with slope `dH/dB = 1/mu0`, the saturation asymptote of any iron.
//! Odd symmetry is implied: only `|B|` is used.
//!
//! With every secant positive the spline is strictly increasing, so the energy density
//! `w(B) = ∫_0^B H db` is strictly convex: the nonlinear magnetostatic problem is the minimization
//! of a convex functional, and Newton's method with a backtracking line search on it converges
//! from any start ([`super::solver`]). `w` is integrated exactly, segment by segment.
//!
//! # The analytic law
//! [`BhCurve::atan`] samples `B(H) = mu0 H + J_s (2/pi) atan(pi mu0 (mu_i - 1) H / (2 J_s))`
//! (initial relative permeability `mu_i`, saturation polarization `J_s`) at [`ATAN_SAMPLES`]
//! points, geometrically spaced in `H` from 1e-3 to 1e4 times the knee field
//! `H_k = J_s / (mu0 (mu_i - 1))`, and fits the spline to them. The spline reproduces the law's
//! `H(B)` to a relative 2e-6 or better at every `B` (checked in the tests against Newton's
//! inversion of the law).

use crate::MU0;

use super::FemError;

/// Points sampled from the analytic law by [`BhCurve::atan`].
pub const ATAN_SAMPLES: usize = 600;

/// A monotone spline `H(B)` with its exact energy integral (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct BhCurve {
    b: Vec<f64>,
    h: Vec<f64>,
    /// `dH/dB` at the knots.
    slope: Vec<f64>,
    /// `∫_0^{b_k} H db` at the knots.
    energy: Vec<f64>,
}

impl BhCurve {
    /// The spline through `(h[k], b[k])` (A/m, T). A leading `(0, 0)` is added when missing.
    /// Errors unless both columns are finite and strictly increasing from `(0, 0)`, and no
    /// segment is flatter than vacuum (`dB/dH >= mu0`).
    pub fn from_table(h: &[f64], b: &[f64]) -> Result<BhCurve, FemError> {
        let (hs, bs) =
            crate::tubular::circuit::bh_table_points(h, b).map_err(FemError::BadBhCurve)?;
        if hs.len() < 2 {
            return Err(FemError::BadBhCurve(
                "need at least one point besides (0, 0)".into(),
            ));
        }
        let slope = pchip_slopes(&bs, &hs);
        let mut energy = vec![0.0; bs.len()];
        for k in 1..bs.len() {
            let d = bs[k] - bs[k - 1];
            energy[k] = energy[k - 1]
                + d * 0.5 * (hs[k - 1] + hs[k])
                + d * d * (slope[k - 1] - slope[k]) / 12.0;
        }
        Ok(BhCurve {
            b: bs,
            h: hs,
            slope,
            energy,
        })
    }

    /// The analytic saturation law sampled and splined (see the module documentation).
    /// `mu_i > 1` and `J_s > 0`, both finite.
    pub fn atan(
        initial_relative_permeability: f64,
        saturation_polarization: f64,
    ) -> Result<BhCurve, FemError> {
        let (mu_i, js) = (initial_relative_permeability, saturation_polarization);
        if !(mu_i > 1.0 && mu_i.is_finite()) {
            return Err(FemError::BadMaterial(format!(
                "initial relative permeability mu_i = {mu_i} must be above 1 and finite"
            )));
        }
        if !(js > 0.0 && js.is_finite()) {
            return Err(FemError::BadMaterial(format!(
                "saturation polarization J_s = {js} T must be positive and finite"
            )));
        }
        let knee = js / (MU0 * (mu_i - 1.0));
        let (low, high) = (1e-3f64.ln(), 1e4f64.ln());
        let mut h = Vec::with_capacity(ATAN_SAMPLES);
        let mut b = Vec::with_capacity(ATAN_SAMPLES);
        for k in 0..ATAN_SAMPLES {
            let x = low + (high - low) * k as f64 / (ATAN_SAMPLES - 1) as f64;
            let hk = knee * x.exp();
            h.push(hk);
            b.push(atan_law_b(mu_i, js, hk));
        }
        BhCurve::from_table(&h, &b)
    }

    /// The knots `(B_k, H_k)`, from `(0, 0)`.
    pub fn knots(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.b.iter().copied().zip(self.h.iter().copied())
    }

    /// `H` (A/m) and `dH/dB` (m/H) at `|b|` (T).
    #[inline]
    pub fn h_of_b(&self, b: f64) -> (f64, f64) {
        let b = b.abs();
        let n = self.b.len();
        if b >= self.b[n - 1] {
            return (self.h[n - 1] + (b - self.b[n - 1]) / MU0, 1.0 / MU0);
        }
        // b[0] = 0 <= b < b[n-1]: the segment k..k+1 with b[k] <= b < b[k+1].
        let k = self.b.partition_point(|&x| x <= b) - 1;
        let d = self.b[k + 1] - self.b[k];
        let t = (b - self.b[k]) / d;
        let (h0, h1, m0, m1) = (
            self.h[k],
            self.h[k + 1],
            self.slope[k] * d,
            self.slope[k + 1] * d,
        );
        let t2 = t * t;
        let t3 = t2 * t;
        let h = (2.0 * t3 - 3.0 * t2 + 1.0) * h0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * h1
            + (t3 - t2) * m1;
        let dh = ((6.0 * t2 - 6.0 * t) * h0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * h1
            + (3.0 * t2 - 2.0 * t) * m1)
            / d;
        (h, dh)
    }

    /// Reluctivity `nu = H/B` and differential reluctivity `dH/dB` at `|b|` (both m/H);
    /// at `B = 0` both are the initial slope.
    #[inline]
    pub fn reluctivity(&self, b: f64) -> (f64, f64) {
        let b = b.abs();
        if b <= 1e-12 * self.b[1] {
            return (self.slope[0], self.slope[0]);
        }
        let (h, dh) = self.h_of_b(b);
        (h / b, dh)
    }

    /// The energy density `w(B) = ∫_0^|b| H db` (J/m³).
    #[inline]
    pub fn energy(&self, b: f64) -> f64 {
        let b = b.abs();
        let n = self.b.len();
        if b >= self.b[n - 1] {
            let x = b - self.b[n - 1];
            return self.energy[n - 1] + self.h[n - 1] * x + 0.5 * x * x / MU0;
        }
        let k = self.b.partition_point(|&x| x <= b) - 1;
        let d = self.b[k + 1] - self.b[k];
        let t = (b - self.b[k]) / d;
        let t2 = t * t;
        let t3 = t2 * t;
        let t4 = t2 * t2;
        let (h0, h1, m0, m1) = (
            self.h[k],
            self.h[k + 1],
            self.slope[k] * d,
            self.slope[k + 1] * d,
        );
        self.energy[k]
            + d * ((0.5 * t4 - t3 + t) * h0
                + (0.25 * t4 - 2.0 * t3 / 3.0 + 0.5 * t2) * m0
                + (-0.5 * t4 + t3) * h1
                + (0.25 * t4 - t3 / 3.0) * m1)
    }
}

/// `B(H)` of the analytic saturation law (T), for `H >= 0` (A/m).
#[inline]
pub fn atan_law_b(initial_relative_permeability: f64, saturation_polarization: f64, h: f64) -> f64 {
    let js = saturation_polarization;
    let c = core::f64::consts::FRAC_PI_2 * MU0 * (initial_relative_permeability - 1.0) / js;
    MU0 * h + js * core::f64::consts::FRAC_2_PI * (c * h).atan()
}

/// PCHIP slopes `dH/dB` at the knots (see the module documentation for the end rules).
fn pchip_slopes(b: &[f64], h: &[f64]) -> Vec<f64> {
    let n = b.len();
    let width: Vec<f64> = (0..n - 1).map(|k| b[k + 1] - b[k]).collect();
    let secant: Vec<f64> = (0..n - 1).map(|k| (h[k + 1] - h[k]) / width[k]).collect();
    let mut m = vec![0.0; n];
    if n == 2 {
        m[0] = secant[0];
        m[1] = secant[0].min(1.0 / MU0);
        return m;
    }
    for k in 1..n - 1 {
        let (h0, h1) = (width[k - 1], width[k]);
        let (d0, d1) = (secant[k - 1], secant[k]);
        let w1 = 2.0 * h1 + h0;
        let w2 = h1 + 2.0 * h0;
        m[k] = (w1 + w2) / (w1 / d0 + w2 / d1);
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| -> f64 {
        let raw = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        raw.clamp(0.5 * d0, 3.0 * d0)
    };
    m[0] = end(width[0], width[1], secant[0], secant[1]);
    m[n - 1] = end(width[n - 2], width[n - 3], secant[n - 2], secant[n - 3]).min(1.0 / MU0);
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `H(B)` of the analytic law by bisection-safeguarded Newton (independent of the spline).
    fn atan_h_of_b(mu_i: f64, js: f64, b: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, b / MU0);
        let mut h = 0.5 * (lo + hi);
        for _ in 0..200 {
            let f = atan_law_b(mu_i, js, h) - b;
            if f > 0.0 {
                hi = h;
            } else {
                lo = h;
            }
            let c = core::f64::consts::FRAC_PI_2 * MU0 * (mu_i - 1.0) / js;
            let df = MU0 + js * core::f64::consts::FRAC_2_PI * c / (1.0 + (c * h).powi(2));
            let next = h - f / df;
            h = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo < 1e-15 * hi {
                break;
            }
        }
        h
    }

    #[test]
    fn atan_spline_reproduces_the_law() {
        for &(mu_i, js) in &[(1000.0, 2.1), (5000.0, 1.6), (50.0, 2.0)] {
            let curve = BhCurve::atan(mu_i, js).expect("valid law");
            let mut worst: f64 = 0.0;
            for k in 1..4000 {
                let b = 4.0 * k as f64 / 4000.0;
                let want = atan_h_of_b(mu_i, js, b);
                let (got, _) = curve.h_of_b(b);
                worst = worst.max(((got - want) / want).abs());
            }
            assert!(
                worst < 2e-6,
                "mu_i {mu_i} js {js}: worst relative error {worst}"
            );
        }
    }

    #[test]
    fn spline_is_monotone_with_consistent_derivative_and_energy() {
        // A coarse, sharply bent table (a FEMM-like steel curve).
        let h = [0.0, 100.0, 200.0, 500.0, 1000.0, 5000.0, 20000.0, 1.0e5];
        let b = [0.0, 0.8, 1.1, 1.35, 1.5, 1.7, 1.9, 2.2];
        let curve = BhCurve::from_table(&h, &b).expect("valid table");
        for (bk, hk) in curve.knots() {
            let (hh, _) = curve.h_of_b(bk);
            assert!(
                (hh - hk).abs() <= 1e-9 * hk.max(1.0),
                "interpolates at {bk}"
            );
        }
        let mut previous = -1.0;
        for k in 0..=3000 {
            let x = 3.0 * k as f64 / 3000.0;
            let (hx, dh) = curve.h_of_b(x);
            assert!(hx > previous, "monotone at {x}");
            assert!(dh > 0.0, "positive slope at {x}");
            previous = hx;
            // derivative and energy against central differences
            let e = 1e-6;
            let (hp, _) = curve.h_of_b(x + e);
            if x > e && (x - 2.2).abs() > 2.0 * e {
                let (hm, _) = curve.h_of_b(x - e);
                let fd = (hp - hm) / (2.0 * e);
                assert!(
                    (fd - dh).abs() <= 1e-5 * dh.abs().max(1.0),
                    "dH/dB at {x}: {fd} vs {dh}"
                );
                let dw = (curve.energy(x + e) - curve.energy(x - e)) / (2.0 * e);
                assert!(
                    (dw - hx).abs() <= 1e-5 * hx.max(1.0),
                    "dw/dB at {x}: {dw} vs {hx}"
                );
            }
        }
        // Beyond the table: vacuum slope, energy continuous.
        let (h_end, dh_end) = curve.h_of_b(2.5);
        assert!((dh_end - 1.0 / MU0).abs() < 1e-6 / MU0);
        assert!((h_end - (1.0e5 + 0.3 / MU0)).abs() < 1e-6 * h_end);
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(BhCurve::from_table(&[0.0, 10.0], &[0.0, 1.0, 2.0]).is_err());
        assert!(BhCurve::from_table(&[100.0, 50.0], &[1.0, 1.5]).is_err());
        assert!(BhCurve::from_table(&[100.0, 1.0e9], &[1.0, 1.1]).is_err());
        assert!(BhCurve::from_table(&[100.0, f64::NAN], &[1.0, 1.5]).is_err());
        assert!(BhCurve::atan(1.0, 2.0).is_err());
        assert!(BhCurve::atan(1000.0, 0.0).is_err());
    }
}
