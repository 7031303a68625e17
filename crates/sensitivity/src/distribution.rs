//! What a factor's values are: the distribution a sample's unit coordinate is mapped through.
//!
//! A factor given a range in a sweep spec is uniform on it (`lin:A:B:N`), log-uniform
//! (`log:A:B:N`), or equally likely among the listed values (`list:A,B,C`; `N` is ignored);
//! `--distribution INPUT=normal:MEAN:SD` or `INPUT=uniform:A:B` replaces that. The normal
//! quantile is Acklam's rational approximation (relative error below 1.2e-9 over the whole
//! range, P. J. Acklam, "An algorithm for computing the inverse normal cumulative distribution
//! function", 2003), tested against scipy's `norm.ppf`; the coordinate is kept within
//! `[2^-53, 1 - 2^-53]`, so a draw lies within 8.2 standard deviations of the mean.

use crate::error::{Result, StudyError};
use hevis_model::format_float;
use hevis_sweep::param::ParamSpec;

/// A factor's distribution, in the flag's unit.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Log-uniform on `[lo, hi]`, `lo > 0`.
    LogUniform {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Normal.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// Each value equally likely.
    Discrete(Vec<f64>),
}

impl Distribution {
    /// The distribution a swept spec's range gives.
    pub fn of_spec(spec: &ParamSpec) -> Distribution {
        match spec {
            ParamSpec::Log { start, end, .. } => Distribution::LogUniform {
                lo: start.min(*end),
                hi: start.max(*end),
            },
            ParamSpec::List(values) => Distribution::Discrete(values.clone()),
            other => {
                let (lo, hi) = other.range();
                Distribution::Uniform { lo, hi }
            }
        }
    }

    /// Parses `normal:MEAN:SD`, `uniform:A:B` or `loguniform:A:B` (`what` names the flag in
    /// errors).
    pub fn parse(what: &str, text: &str) -> Result<Distribution> {
        let bad = |why: &str| StudyError::Usage(format!("{what} '{text}': {why}"));
        let parts: Vec<&str> = text.trim().split(':').collect();
        let number = |s: &str| -> Result<f64> {
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad(&format!("'{s}' is not a finite number"))),
            }
        };
        match parts.as_slice() {
            ["normal", mean, sd] => {
                let (mean, sd) = (number(mean)?, number(sd)?);
                if sd <= 0.0 {
                    return Err(bad("the standard deviation must be positive"));
                }
                Ok(Distribution::Normal { mean, sd })
            }
            ["uniform", a, b] => {
                let (lo, hi) = (number(a)?, number(b)?);
                if lo >= hi {
                    return Err(bad("expected uniform:A:B with A < B"));
                }
                Ok(Distribution::Uniform { lo, hi })
            }
            ["loguniform", a, b] => {
                let (lo, hi) = (number(a)?, number(b)?);
                if !(lo > 0.0 && lo < hi) {
                    return Err(bad("expected loguniform:A:B with 0 < A < B"));
                }
                Ok(Distribution::LogUniform { lo, hi })
            }
            _ => Err(bad(
                "expected normal:MEAN:SD, uniform:A:B or loguniform:A:B",
            )),
        }
    }

    /// The value at unit coordinate `u` in `[0, 1)`.
    pub fn quantile(&self, u: f64) -> f64 {
        match self {
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * u,
            Distribution::LogUniform { lo, hi } => (lo.ln() + (hi.ln() - lo.ln()) * u).exp(),
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(u),
            Distribution::Discrete(values) => {
                values[((u * values.len() as f64) as usize).min(values.len() - 1)]
            }
        }
    }

    /// The smallest and largest value a draw can take.
    pub fn support(&self) -> (f64, f64) {
        match self {
            Distribution::Uniform { lo, hi } | Distribution::LogUniform { lo, hi } => (*lo, *hi),
            Distribution::Normal { .. } => (self.quantile(0.0), self.quantile(1.0)),
            Distribution::Discrete(values) => (
                values.iter().copied().fold(f64::INFINITY, f64::min),
                values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
        }
    }

    /// The canonical text (`uniform:0.3:0.7`).
    pub fn canonical(&self) -> String {
        let n = format_float;
        match self {
            Distribution::Uniform { lo, hi } => format!("uniform:{}:{}", n(*lo), n(*hi)),
            Distribution::LogUniform { lo, hi } => format!("loguniform:{}:{}", n(*lo), n(*hi)),
            Distribution::Normal { mean, sd } => format!("normal:{}:{}", n(*mean), n(*sd)),
            Distribution::Discrete(values) => format!(
                "discrete:{}",
                values.iter().map(|&v| n(v)).collect::<Vec<_>>().join(",")
            ),
        }
    }
}

/// The standard normal quantile (inverse CDF) at `p`, with `p` kept within
/// `[2^-53, 1 - 2^-53]` (Acklam's algorithm; relative error below 1.2e-9).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e+01,
        2.209460984245205e+02,
        -2.759285104469687e+02,
        1.383_577_518_672_69e+02,
        -3.066479806614716e+01,
        2.506628277459239e+00,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e+01,
        1.615858368580409e+02,
        -1.556989798598866e+02,
        6.680131188771972e+01,
        -1.328068155288572e+01,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-03,
        -3.223964580411365e-01,
        -2.400758277161838e+00,
        -2.549732539343734e+00,
        4.374664141464968e+00,
        2.938163982698783e+00,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-03,
        3.224671290700398e-01,
        2.445134137142996e+00,
        3.754408661907416e+00,
    ];
    const LOW: f64 = 0.02425;
    let eps = f64::EPSILON / 2.0;
    let p = p.clamp(eps, 1.0 - eps);
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - LOW {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_quantile_matches_scipy() {
        // scipy.stats.norm.ppf (scipy 1.17)
        let reference = [
            (1e-10, -6.361340902404056),
            (1e-05, -4.264890793922825),
            (0.001, -3.090232306167813),
            (0.02425, -1.972961051311885),
            (0.025, -1.9599639845400545),
            (0.1, -1.2815515655446004),
            (0.3, -0.5244005127080409),
            (0.5, 0.0),
            (0.7, 0.5244005127080407),
            (0.975, 1.959963984540054),
            (0.99, 2.3263478740408408),
            (0.999999, 4.753424308817087),
        ];
        for (p, want) in reference {
            let got = normal_quantile(p);
            assert!(
                (got - want).abs() <= 1.2e-9 * want.abs().max(1.0),
                "{p}: {got} vs {want}"
            );
        }
        assert!(normal_quantile(0.0).is_finite() && normal_quantile(0.0) > -8.3);
    }

    #[test]
    fn specs_and_texts_give_distributions() {
        use hevis_sweep::param::ParamSpec;
        let log = Distribution::of_spec(&ParamSpec::Log {
            start: 1.0,
            end: 100.0,
            count: 3,
        });
        assert!((log.quantile(0.5) - 10.0).abs() < 1e-12);
        let n = Distribution::parse("--distribution x", "normal:4:0.5").unwrap();
        assert_eq!(n, Distribution::Normal { mean: 4.0, sd: 0.5 });
        assert!((n.quantile(0.975) - (4.0 + 0.5 * 1.959963984540054)).abs() < 1e-8);
        for bad in ["normal:4:0", "uniform:2:1", "beta:1:2", "normal:x:1"] {
            assert!(
                Distribution::parse("--distribution x", bad).is_err(),
                "{bad}"
            );
        }
    }
}
