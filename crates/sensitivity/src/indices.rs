//! Sobol indices from a Saltelli sample by Jansen's estimators, with bootstrap intervals.
//!
//! With `f_A`, `f_B`, `f_AB(i)`, `f_BA(i)` the outputs on the rows of [`crate::saltelli`] and
//! `V` the variance of the `2N` outputs on `A` and `B` (divided by `2N`):
//! - first order (M. J. W. Jansen, "Analysis of variance designs for model output", Computer
//!   Physics Communications 117, 1999; Saltelli et al. 2010, table 2 (f)):
//!   `S1_i = 1 - mean((f_B - f_AB(i))^2) / (2V)`; `f_B` and `f_AB(i)` share only factor `i`;
//! - total (Jansen 1999; Saltelli et al. 2010, table 2 (f)): `ST_i = mean((f_A - f_AB(i))^2) /
//!   (2V)`; `f_A` and `f_AB(i)` differ only in factor `i`;
//! - second order, closed (Saltelli 2002's scheme, in Jansen's form):
//!   `S2_ij = 1 - mean((f_BA(i) - f_AB(j))^2) / (2V) - S1_i - S1_j`; `f_BA(i)` and `f_AB(j)`
//!   share factors `i` and `j` only.
//!
//! Each index's interval is the normal one from `B` bootstrap resamples of the base points
//! (drawn with replacement, seeded, each resample a function of the seed and its number):
//! `z_(1+c)/2` times the resamples' standard deviation (divided by `B - 1`), as SALib reports
//! `S1_conf` and `ST_conf`. The estimators' error falls as `1/sqrt(N)` for Monte Carlo samples
//! and faster for Sobol samples, for which the bootstrap, which treats the rows as
//! independent, is conservative. An output that is constant over the sample has no indices
//! (NaN, written empty).

use crate::saltelli::SaltelliDesign;
use crate::sobol::hash3;
use rayon::prelude::*;

/// One bootstrap resample's first-order, total and second-order estimates.
type Draw = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The indices of one output.
#[derive(Clone, Debug, PartialEq)]
pub struct Indices {
    /// First-order index per factor.
    pub s1: Vec<f64>,
    /// Half-width of each first-order index's interval.
    pub s1_conf: Vec<f64>,
    /// Total index per factor.
    pub st: Vec<f64>,
    /// Half-width of each total index's interval.
    pub st_conf: Vec<f64>,
    /// Second-order indices `(i, j, S2_ij, half-width)` for `i < j`, when the sample has them.
    pub s2: Vec<(usize, usize, f64, f64)>,
    /// The output's variance over `A` and `B`.
    pub variance: f64,
    /// The output's mean over `A` and `B`.
    pub mean: f64,
}

/// Point estimates on the base points `base` (indices, repeats allowed).
fn estimate(
    y: &[f64],
    d: &SaltelliDesign,
    base: &[usize],
) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64, f64) {
    let k = d.factors;
    let per = d.rows_per_base();
    let n = base.len() as f64;
    let (mut sum, mut sum2) = (0.0, 0.0);
    let (mut shift_set, mut shift) = (false, 0.0);
    for &j in base {
        for v in [y[j * per], y[j * per + per - 1]] {
            if !shift_set {
                // shifted sums keep the variance accurate for outputs far from zero
                shift = v;
                shift_set = true;
            }
            sum += v - shift;
            sum2 += (v - shift) * (v - shift);
        }
    }
    let mean_shifted = sum / (2.0 * n);
    let variance = sum2 / (2.0 * n) - mean_shifted * mean_shifted;
    let mean = shift + mean_shifted;
    let mut first = vec![0.0; k];
    let mut total = vec![0.0; k];
    let mut closed = vec![0.0; if d.second_order { k * k } else { 0 }];
    for &j in base {
        let row = &y[j * per..(j + 1) * per];
        let (fa, fb) = (row[0], row[per - 1]);
        for i in 0..k {
            let fab = row[1 + i];
            first[i] += (fb - fab) * (fb - fab);
            total[i] += (fa - fab) * (fa - fab);
            if d.second_order {
                let fba = row[1 + k + i];
                for jj in i + 1..k {
                    let fab_j = row[1 + jj];
                    closed[i * k + jj] += (fba - fab_j) * (fba - fab_j);
                }
            }
        }
    }
    let s1: Vec<f64> = first
        .iter()
        .map(|s| 1.0 - s / (2.0 * n * variance))
        .collect();
    let st: Vec<f64> = total.iter().map(|s| s / (2.0 * n * variance)).collect();
    let mut s2 = Vec::new();
    if d.second_order {
        for i in 0..k {
            for j in i + 1..k {
                s2.push(1.0 - closed[i * k + j] / (2.0 * n * variance) - s1[i] - s1[j]);
            }
        }
    }
    (s1, st, s2, variance, mean)
}

/// The indices of the output `y` (one value per row of `design`, in its order), with
/// `resamples` bootstrap resamples drawn with `seed` for intervals at `confidence` (0.95).
pub fn indices(
    y: &[f64],
    design: &SaltelliDesign,
    resamples: usize,
    seed: u64,
    confidence: f64,
) -> Indices {
    assert_eq!(y.len(), design.rows(), "one output per row of the design");
    let all: Vec<usize> = (0..design.base).collect();
    let (s1, st, s2, variance, mean) = estimate(y, design, &all);
    let k = design.factors;
    let n = design.base as u64;
    let draws: Vec<Draw> = (0..resamples as u64)
        .into_par_iter()
        .map(|b| {
            let base: Vec<usize> = (0..n)
                .map(|t| ((hash3(seed, b, t) as u128 * n as u128) >> 64) as usize)
                .collect();
            let (s1, st, s2, _, _) = estimate(y, design, &base);
            (s1, st, s2)
        })
        .collect();
    let z = crate::distribution::normal_quantile(0.5 + confidence / 2.0);
    let spread = |pick: &dyn Fn(&Draw) -> f64| -> f64 {
        if draws.len() < 2 {
            return f64::NAN;
        }
        let m = draws.iter().map(pick).sum::<f64>() / draws.len() as f64;
        let v = draws.iter().map(|d| (pick(d) - m).powi(2)).sum::<f64>() / (draws.len() - 1) as f64;
        z * v.sqrt()
    };
    let s1_conf = (0..k).map(|i| spread(&|d| d.0[i])).collect();
    let st_conf = (0..k).map(|i| spread(&|d| d.1[i])).collect();
    let mut pairs = Vec::new();
    let mut p = 0;
    for i in 0..k {
        for j in i + 1..k {
            if design.second_order {
                pairs.push((i, j, s2[p], spread(&|d| d.2[p])));
                p += 1;
            }
        }
    }
    Indices {
        s1,
        s1_conf,
        st,
        st_conf,
        s2: pairs,
        variance,
        mean,
    }
}
