//! Frequency weightings of the body acceleration, discretised by the bilinear (Tustin) rule on
//! the integration step:
//!
//! - [`Weighting::thesis`]: the thesis's ISO 2631 filter of eq 4.10, the weighting of
//!   `sweep suspension`'s `ride_comfort` (taken from `hevis_suspension::model` itself, so the two
//!   definitions cannot drift apart);
//! - [`Weighting::wk`]: ISO 2631-1 (1997) Annex A's vertical weighting `W_k`, the product of the
//!   band limits `H_h` (0.4 Hz) and `H_l` (100 Hz, both second-order Butterworth), the
//!   acceleration-velocity transition `H_t` (`f3 = f4 = 12.5 Hz`, `Q4 = 0.63`) and the upward
//!   step `H_s = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)` (`f5 = 2.37 Hz`, `Q5 = 0.91`, `f6 = 3.35 Hz`, `Q6 = 0.91`), as four second-order
//!   sections in series (each well conditioned on its own).
//!
//! The Tustin rule is the trapezoidal rule on the filter's states with the input sampled at the
//! step ends: exact for the filter to `O((omega h)^2)`, 1e-4 relative at 100 Hz with 0.37 ms
//! steps.

use nalgebra::DMatrix;

/// One linear section `dx/dt = A x + B u`, `y = C x + D u`, discretised.
#[derive(Debug, Clone, PartialEq)]
struct Section {
    ad: DMatrix<f64>,
    bd: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    x: Vec<f64>,
    last_input: f64,
}

impl Section {
    fn new(a: DMatrix<f64>, b: Vec<f64>, c: Vec<f64>, d: f64, h: f64) -> Self {
        let n = a.nrows();
        let eye = DMatrix::<f64>::identity(n, n);
        let left = (&eye - &a * (0.5 * h))
            .try_inverse()
            .unwrap_or_else(|| DMatrix::identity(n, n));
        let ad = &left * (&eye + &a * (0.5 * h));
        let bvec = DMatrix::from_column_slice(n, 1, &b);
        let bd = (&left * bvec * (0.5 * h)).as_slice().to_vec();
        Self {
            ad,
            bd,
            c,
            d,
            x: vec![0.0; n],
            last_input: 0.0,
        }
    }

    /// Controllable form of `(b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0)`.
    fn biquad(b: [f64; 3], a: [f64; 2], h: f64) -> Self {
        let [b0, b1, b2] = b;
        let [a0, a1] = a;
        // y = b2 u + (b1 - b2 a1) x2 + (b0 - b2 a0) x1, x1' = x2, x2' = -a0 x1 - a1 x2 + u.
        let am = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -a0, -a1]);
        Self::new(am, vec![0.0, 1.0], vec![b0 - b2 * a0, b1 - b2 * a1], b2, h)
    }

    fn step(&mut self, u: f64) -> f64 {
        let n = self.x.len();
        let s = self.last_input + u;
        let mut next = vec![0.0; n];
        for (i, v) in next.iter_mut().enumerate() {
            let mut acc = self.bd[i] * s;
            for j in 0..n {
                acc += self.ad[(i, j)] * self.x[j];
            }
            *v = acc;
        }
        self.x = next;
        self.last_input = u;
        self.c.iter().zip(&self.x).map(|(c, x)| c * x).sum::<f64>() + self.d * u
    }
}

/// A weighting filter in the time domain: sections in series, started at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Weighting {
    sections: Vec<Section>,
}

impl Weighting {
    /// The thesis's eq 4.10 filter (the weighting of `sweep suspension`'s `ride_comfort`) for
    /// step `h` (s).
    pub fn thesis(h: f64) -> Self {
        let (a, b, c) = hevis_suspension::model::weighting_filter();
        let am = DMatrix::from_fn(3, 3, |i, j| a[(i, j)]);
        Self {
            sections: vec![Section::new(
                am,
                b.as_slice().to_vec(),
                c.iter().copied().collect(),
                0.0,
                h,
            )],
        }
    }

    /// ISO 2631-1 `W_k` for step `h` (s).
    pub fn wk(h: f64) -> Self {
        let w = |f: f64| core::f64::consts::TAU * f;
        let q1 = core::f64::consts::FRAC_1_SQRT_2;
        let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
        let (q4, q5, q6) = (0.63, 0.91, 0.91);
        let sections = vec![
            // H_h = s^2 / (s^2 + w1 s / Q + w1^2)
            Section::biquad([0.0, 0.0, 1.0], [w1 * w1, w1 / q1], h),
            // H_l = w2^2 / (s^2 + w2 s / Q + w2^2)
            Section::biquad([w2 * w2, 0.0, 0.0], [w2 * w2, w2 / q1], h),
            // H_t = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
            Section::biquad([w4 * w4, w4 * w4 / w3, 0.0], [w4 * w4, w4 / q4], h),
            // H_s = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)
            Section::biquad([w5 * w5, w5 / q5, 1.0], [w6 * w6, w6 / q6], h),
        ];
        Self { sections }
    }

    /// Feeds the input at the next step end and returns the weighted output there.
    pub fn step(&mut self, u: f64) -> f64 {
        self.sections.iter_mut().fold(u, |v, s| s.step(v))
    }
}

/// `|W_k(j 2 pi f)|` of the analogue filter (for checks against the standard's table).
pub fn wk_magnitude(f: f64) -> f64 {
    use nalgebra::Complex;
    let s = Complex::new(0.0, core::f64::consts::TAU * f);
    let w = |f: f64| core::f64::consts::TAU * f;
    let q1 = core::f64::consts::FRAC_1_SQRT_2;
    let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
    let one = Complex::new(1.0, 0.0);
    let hh = s * s / (s * s + s * (w1 / q1) + w1 * w1);
    let hl = one * (w2 * w2) / (s * s + s * (w2 / q1) + w2 * w2);
    let ht = (one + s / w3) / (one + s / (0.63 * w4) + s * s / (w4 * w4));
    let hs = (s * s + s * (w5 / 0.91) + w5 * w5) / (s * s + s * (w6 / 0.91) + w6 * w6);
    (hh * hl * ht * hs).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 2631-1 (1997) Table 3, W_k weighting factors (x 1000) at one-third-octave centres.
    const TABLE_3: [(f64, f64); 12] = [
        (1.0, 482.0),
        (1.6, 494.0),
        (2.0, 531.0),
        (2.5, 631.0),
        (3.15, 804.0),
        (4.0, 967.0),
        (5.0, 1039.0),
        (6.3, 1054.0),
        (8.0, 1036.0),
        (10.0, 988.0),
        (12.5, 902.0),
        (16.0, 768.0),
    ];

    #[test]
    fn wk_matches_the_standards_table() {
        for (f, w) in TABLE_3 {
            let m = wk_magnitude(f) * 1000.0;
            assert!((m / w - 1.0).abs() < 0.01, "{f} Hz: {m} against {w}");
        }
    }

    #[test]
    fn discrete_wk_follows_the_analogue_gain() {
        let h = 1e-4;
        for f in [1.0, 5.0, 12.5] {
            let mut filter = Weighting::wk(h);
            let w = core::f64::consts::TAU * f;
            let n = (20.0 / h) as usize;
            let mut peak: f64 = 0.0;
            for k in 0..n {
                let y = filter.step((w * k as f64 * h).sin());
                if k > n / 2 {
                    peak = peak.max(y.abs());
                }
            }
            assert!(
                (peak / wk_magnitude(f) - 1.0).abs() < 2e-3,
                "{f} Hz: {peak}"
            );
        }
    }
}
