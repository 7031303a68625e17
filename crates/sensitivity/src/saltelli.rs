//! Saltelli's sampling scheme for Sobol indices (A. Saltelli, "Making best use of model
//! evaluations to compute sensitivity indices", Computer Physics Communications 145, 2002;
//! A. Saltelli et al., "Variance based sensitivity analysis of model output. Design and
//! estimator for the total sensitivity index", Computer Physics Communications 181, 2010).
//!
//! Two independent `N x k` matrices `A` and `B` of the `k` factors are the two halves of a
//! `2k`-dimensional scrambled Sobol sample; `A_B^(i)` is `A` with its column `i` taken from `B`
//! (and, for second-order indices, `B_A^(i)` is `B` with column `i` from `A`). The rows are laid
//! out as SALib's `saltelli.sample` and `sobol.sample` lay them out, base row after base row:
//! `A_j, A_B^(1)_j, .., A_B^(k)_j, [B_A^(1)_j, .., B_A^(k)_j,] B_j`, so `N (k + 2)` model runs
//! (`N (2k + 2)` with second order), and a file of SALib's samples is a design hevis reads
//! ([`SaltelliDesign::recognise`]).

use crate::error::{Result, StudyError};
use crate::sobol::ScrambledSobol;

/// The smallest number of base points the estimators accept: their bootstrap and variance
/// need a few dozen rows to mean anything (1024 or more is usual).
pub const MIN_BASE: usize = 16;

/// The shape of a Saltelli sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SaltelliDesign {
    /// Base points `N`.
    pub base: usize,
    /// Factors `k`.
    pub factors: usize,
    /// Whether the `B_A^(i)` rows for second-order indices are there.
    pub second_order: bool,
}

impl SaltelliDesign {
    /// Rows per base point: `k + 2`, or `2k + 2` with second order.
    pub fn rows_per_base(&self) -> usize {
        if self.second_order {
            2 * self.factors + 2
        } else {
            self.factors + 2
        }
    }

    /// Model runs: `N` times [`SaltelliDesign::rows_per_base`].
    pub fn rows(&self) -> usize {
        self.base * self.rows_per_base()
    }

    /// The sample in the unit cube, `rows() x k` row after row, from the scrambled Sobol
    /// sequence in `2k` dimensions with `seed`.
    pub fn unit_sample(&self, seed: u64) -> Vec<f64> {
        let k = self.factors;
        let sobol = ScrambledSobol::new(2 * k, seed);
        let mut out = Vec::with_capacity(self.rows() * k);
        for j in 0..self.base as u64 {
            let a: Vec<f64> = (0..k).map(|d| sobol.coordinate(j, d)).collect();
            let b: Vec<f64> = (0..k).map(|d| sobol.coordinate(j, k + d)).collect();
            out.extend_from_slice(&a);
            for i in 0..k {
                out.extend((0..k).map(|c| if c == i { b[c] } else { a[c] }));
            }
            if self.second_order {
                for i in 0..k {
                    out.extend((0..k).map(|c| if c == i { a[c] } else { b[c] }));
                }
            }
            out.extend_from_slice(&b);
        }
        out
    }

    /// The Saltelli design that `rows x k` values (row after row) are, checking every row:
    /// without second order if they fit both. `source` names the file in errors.
    pub fn recognise(source: &str, rows: usize, factors: usize, values: &[f64]) -> Result<Self> {
        let mut why = String::new();
        for second_order in [false, true] {
            if second_order && factors < 2 {
                continue;
            }
            let shape = SaltelliDesign {
                base: 0,
                factors,
                second_order,
            };
            let per = shape.rows_per_base();
            if !rows.is_multiple_of(per) {
                why = format!(
                    "{rows} rows are not a multiple of k + 2 = {} (or 2k + 2 = {}) for its {factors} factor columns",
                    factors + 2,
                    2 * factors + 2
                );
                continue;
            }
            let design = SaltelliDesign {
                base: rows / per,
                ..shape
            };
            match design.check(values) {
                Ok(()) => {
                    if design.base < MIN_BASE {
                        return Err(too_small(design.base, design.rows()));
                    }
                    return Ok(design);
                }
                Err(row) => {
                    why = format!(
                        "row {} is not what a Saltelli sample has there (A, A with one column from B, ..., B per base point, as SALib lays them out)",
                        row + 1
                    );
                }
            }
        }
        Err(StudyError::Usage(format!(
            "{source}: not a Saltelli sample: {why}"
        )))
    }

    /// The first row (0-based) that breaks the layout, if any.
    fn check(&self, values: &[f64]) -> std::result::Result<(), usize> {
        let k = self.factors;
        let per = self.rows_per_base();
        let row = |r: usize| &values[r * k..(r + 1) * k];
        for j in 0..self.base {
            let first = j * per;
            let (a, b) = (row(first), row(first + per - 1));
            for i in 0..k {
                let ab = row(first + 1 + i);
                if (0..k).any(|c| ab[c].to_bits() != if c == i { b[c] } else { a[c] }.to_bits()) {
                    return Err(first + 1 + i);
                }
                if self.second_order {
                    let ba = row(first + 1 + k + i);
                    if (0..k).any(|c| ba[c].to_bits() != if c == i { a[c] } else { b[c] }.to_bits())
                    {
                        return Err(first + 1 + k + i);
                    }
                }
            }
        }
        Ok(())
    }
}

/// The error for too few base points.
pub fn too_small(base: usize, rows: usize) -> StudyError {
    StudyError::Usage(format!(
        "--samples {base}: the estimators need at least {MIN_BASE} base points ({rows} model runs here); 1024 or more is usual"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_recognised_and_a_broken_one_is_not() {
        for second_order in [false, true] {
            let design = SaltelliDesign {
                base: 32,
                factors: 3,
                second_order,
            };
            let mut values = design.unit_sample(5);
            assert_eq!(values.len(), design.rows() * 3);
            assert_eq!(
                SaltelliDesign::recognise("s", design.rows(), 3, &values).unwrap(),
                design
            );
            values[3 * 7 + 1] += 0.25;
            let err = SaltelliDesign::recognise("s", design.rows(), 3, &values)
                .unwrap_err()
                .to_string();
            assert!(err.contains("not a Saltelli sample"), "{err}");
        }
        let small = SaltelliDesign {
            base: 8,
            factors: 2,
            second_order: false,
        };
        let err = SaltelliDesign::recognise("s", small.rows(), 2, &small.unit_sample(1))
            .unwrap_err()
            .to_string();
        assert!(err.contains("at least 16 base points"), "{err}");
    }
}
