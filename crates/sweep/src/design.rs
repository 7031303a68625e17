//! Designs: which design points a sweep visits, with random access by index.
//!
//! Every design point is a pure function of (specs, design, seed, index), so a shard, a thread
//! or a resumed run computes exactly the point an unsharded sequential run would.
//!
//! - **Factorial** (the default): the full grid of every spec's values, the first input varying
//!   slowest (the index is a mixed-radix number whose last digit is the last input).
//! - **Sampled** (`--sample lhs|halton|sobol --samples N --seed S`): each swept input is drawn
//!   from its spec's range (`lin:` uniformly, `log:` log-uniformly, `list:` as a discrete set;
//!   whole-number inputs are rounded), constants stay constant:
//!   - `lhs`: Latin hypercube; each dimension's strata are a keyed pseudorandom permutation of
//!     `0..N` (a four-round Feistel network with cycle walking), jittered within the stratum;
//!   - `halton`: Halton in the first primes with seeded random digit permutations;
//!   - `sobol`: Sobol with Joe and Kuo's D6 direction numbers (the `sobol` crate's tables), the
//!     point read directly from the Gray code of the index, with a seeded digital shift.
//! - **Table** (`--design FILE`, and the points a sensitivity or tolerance study makes): the
//!   rows of a [`PointTable`] in its order, its columns' inputs taking the row's values and
//!   every other input its constant.

use crate::design_file::PointTable;
use crate::error::SweepError;
use crate::param::ParamSpec;
use hevis_model::{Input, InputKind};
use std::sync::Arc;

/// How the points of a sweep are chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum DesignKind {
    /// The full grid.
    Factorial,
    /// `samples` points drawn by `method` with `seed`.
    Sampled {
        /// The sampler.
        method: Sampler,
        /// Number of points.
        samples: u64,
        /// Seed of the randomization.
        seed: u64,
    },
    /// The rows of a table, in order.
    Table(Arc<PointTable>),
}

/// A space-filling sampler.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    /// Latin hypercube.
    Lhs,
    /// Scrambled Halton.
    Halton,
    /// Digitally shifted Sobol.
    Sobol,
}

impl Sampler {
    /// Parses `lhs`, `halton` or `sobol`.
    pub fn parse(text: &str) -> Result<Sampler, SweepError> {
        match text {
            "lhs" => Ok(Sampler::Lhs),
            "halton" => Ok(Sampler::Halton),
            "sobol" => Ok(Sampler::Sobol),
            other => Err(SweepError::Spec {
                flag: "--sample".to_string(),
                text: other.to_string(),
                why: "expected lhs, halton or sobol".to_string(),
            }),
        }
    }

    /// The name used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Sampler::Lhs => "lhs",
            Sampler::Halton => "halton",
            Sampler::Sobol => "sobol",
        }
    }
}

/// A design over a model's inputs.
pub struct Design {
    specs: Vec<ParamSpec>,
    kinds: Vec<InputKind>,
    kind: DesignKind,
    len: u64,
    /// For the factorial design, the stride of each input's digit.
    strides: Vec<u64>,
    /// For the factorial design, every spec's values, computed once.
    grid: Vec<Vec<f64>>,
    /// For sampled designs, the indices of the swept inputs (the sampled dimensions).
    swept: Vec<usize>,
    sobol_directions: Vec<Vec<u64>>,
}

/// The most design points a sweep may have.
pub const MAX_POINTS: u64 = 1 << 48;

/// Number of dimensions the Sobol tables here provide.
const SOBOL_MAX_DIMS: usize = 100;

/// The first primes, one per Halton dimension.
const PRIMES: [u64; 40] = [
    2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97,
    101, 103, 107, 109, 113, 127, 131, 137, 139, 149, 151, 157, 163, 167, 173,
];

impl Design {
    /// A design over `inputs` with one spec each.
    pub fn new(
        inputs: &[Input],
        specs: Vec<ParamSpec>,
        kind: DesignKind,
    ) -> Result<Design, SweepError> {
        assert_eq!(inputs.len(), specs.len(), "one spec per input");
        let kinds: Vec<InputKind> = inputs.iter().map(|i| i.kind).collect();
        let mut strides = vec![0u64; specs.len()];
        let swept: Vec<usize> = (0..specs.len()).filter(|&i| specs[i].is_swept()).collect();
        let mut sobol_directions = Vec::new();
        let len = match &kind {
            DesignKind::Factorial => {
                let mut len: u64 = 1;
                for i in (0..specs.len()).rev() {
                    strides[i] = len;
                    len = len
                        .checked_mul(specs[i].count() as u64)
                        .filter(|&n| n <= MAX_POINTS)
                        .ok_or_else(|| {
                            SweepError::Design(format!(
                                "the factorial design has more than {MAX_POINTS} points"
                            ))
                        })?;
                }
                len
            }
            DesignKind::Sampled {
                method, samples, ..
            } => {
                if *samples < 1 || *samples > MAX_POINTS {
                    return Err(SweepError::Design(format!(
                        "--samples {samples}: must be between 1 and {MAX_POINTS}"
                    )));
                }
                if swept.is_empty() {
                    return Err(SweepError::Design(String::from(
                        "--sample needs at least one swept input (a lin:, log: or list: spec)",
                    )));
                }
                match method {
                    Sampler::Halton if swept.len() > PRIMES.len() => {
                        return Err(SweepError::Design(format!(
                            "--sample halton supports at most {} swept inputs",
                            PRIMES.len()
                        )));
                    }
                    Sampler::Sobol => {
                        if swept.len() > SOBOL_MAX_DIMS {
                            return Err(SweepError::Design(format!(
                                "--sample sobol supports at most {SOBOL_MAX_DIMS} swept inputs"
                            )));
                        }
                        let params = sobol::params::JoeKuoD6::minimal();
                        sobol_directions = sobol::Sobol::<f64>::init_direction_vals::<u32>(
                            swept.len(),
                            64,
                            &params,
                        );
                    }
                    _ => {}
                }
                *samples
            }
            DesignKind::Table(table) => table.rows as u64,
        };
        let grid = match kind {
            DesignKind::Factorial => specs
                .iter()
                .map(|s| (0..s.count()).map(|i| s.value(i)).collect())
                .collect(),
            DesignKind::Sampled { .. } | DesignKind::Table(_) => {
                specs.iter().map(|s| vec![s.value(0)]).collect()
            }
        };
        Ok(Design {
            specs,
            kinds,
            kind,
            len,
            strides,
            grid,
            swept,
            sobol_directions,
        })
    }

    /// Number of design points.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the design is empty (never: every spec names at least one value).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The specs, one per input.
    pub fn specs(&self) -> &[ParamSpec] {
        &self.specs
    }

    /// The design kind.
    pub fn kind(&self) -> &DesignKind {
        &self.kind
    }

    /// Writes the input values of design point `index` (< `len()`) into `values`.
    pub fn point(&self, index: u64, values: &mut [f64]) {
        match &self.kind {
            DesignKind::Factorial => {
                for (i, grid) in self.grid.iter().enumerate() {
                    let digit = (index / self.strides[i]) % grid.len() as u64;
                    values[i] = grid[digit as usize];
                }
            }
            DesignKind::Table(table) => {
                for (i, grid) in self.grid.iter().enumerate() {
                    values[i] = grid[0];
                }
                let width = table.columns.len();
                let row = &table.values[index as usize * width..(index as usize + 1) * width];
                for (&i, &v) in table.columns.iter().zip(row) {
                    values[i] = v;
                }
            }
            &DesignKind::Sampled {
                method,
                samples,
                seed,
            } => {
                for (i, grid) in self.grid.iter().enumerate() {
                    values[i] = grid[0];
                }
                for (dim, &i) in self.swept.iter().enumerate() {
                    let u = match method {
                        Sampler::Lhs => lhs(index, dim as u64, samples, seed),
                        Sampler::Halton => halton(index + 1, dim, seed),
                        Sampler::Sobol => {
                            sobol_point(&self.sobol_directions[dim], index, dim as u64, seed)
                        }
                    };
                    values[i] = self.map_unit(i, u);
                }
            }
        }
    }

    /// Maps `u` in `[0, 1)` onto input `i`'s spec.
    fn map_unit(&self, i: usize, u: f64) -> f64 {
        let spec = &self.specs[i];
        let value = match spec {
            ParamSpec::List(values) => {
                values[((u * values.len() as f64) as usize).min(values.len() - 1)]
            }
            ParamSpec::Log { start, end, .. } => (start.ln() + (end.ln() - start.ln()) * u).exp(),
            _ => {
                let (lo, hi) = spec.range();
                lo + (hi - lo) * u
            }
        };
        match self.kinds[i] {
            InputKind::Number(domain) if domain.integer => {
                let (lo, hi) = spec.range();
                value.round().clamp(lo.ceil(), hi.floor())
            }
            _ => value,
        }
    }

    /// The canonical text of the design (`factorial`, or `sobol:N:seed` etc.).
    pub fn canonical(&self) -> String {
        match &self.kind {
            DesignKind::Factorial => "factorial".to_string(),
            DesignKind::Sampled {
                method,
                samples,
                seed,
            } => format!("{}:{samples}:{seed}", method.name()),
            DesignKind::Table(table) => format!("table:{}:{}", table.rows, table.digest),
        }
    }
}

/// SplitMix64's finalizer: a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A hash of `(seed, a, b)` to 64 bits.
fn hash3(seed: u64, a: u64, b: u64) -> u64 {
    mix(
        mix(mix(seed ^ 0x9E37_79B9_7F4A_7C15).wrapping_add(a) ^ 0xD1B5_4A32_D192_ED03)
            .wrapping_add(b),
    )
}

/// The top 53 bits of `x` as a number in `[0, 1)`.
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A keyed pseudorandom permutation of `0..n` evaluated at `i` (Feistel network, cycle walking).
fn permute(i: u64, n: u64, key: u64) -> u64 {
    let bits = (64 - (n - 1).leading_zeros()).max(2);
    let half = bits.div_ceil(2);
    let mask = (1u64 << half) - 1;
    let mut x = i;
    loop {
        let (mut left, mut right) = (x >> half, x & mask);
        for round in 0..4u64 {
            let f = hash3(key, round, right) & mask;
            (left, right) = (right, left ^ f);
        }
        x = (left << half) | right;
        // Odd total widths leave a top bit beyond `bits`: walk until inside 0..n.
        if x < n {
            return x;
        }
    }
}

/// Latin hypercube coordinate of point `index` in dimension `dim`.
fn lhs(index: u64, dim: u64, samples: u64, seed: u64) -> f64 {
    let stratum = permute(index, samples, hash3(seed, dim, 0x4C48_5300));
    let jitter = unit(hash3(seed, dim, index ^ 0x6A09_E667_F3BC_C909));
    (stratum as f64 + jitter) / samples as f64
}

/// Scrambled Halton coordinate: the radical inverse of `index` in the `dim`-th prime with every
/// digit mapped through a seeded permutation of `0..base`.
fn halton(mut index: u64, dim: usize, seed: u64) -> f64 {
    let base = PRIMES[dim];
    let key = hash3(seed, dim as u64, 0x4841_4C54);
    let digit_map = |d: u64| permute(d, base, key);
    let inv = 1.0 / base as f64;
    let mut factor = inv;
    let mut value = 0.0;
    while index > 0 {
        value += digit_map(index % base) as f64 * factor;
        index /= base;
        factor *= inv;
    }
    // The infinitely many leading zero digits map to digit_map(0) each.
    value += digit_map(0) as f64 * factor / (1.0 - inv);
    value.min(1.0 - f64::EPSILON)
}

/// Sobol coordinate of point `index` (Gray-code order) with a seeded digital shift.
fn sobol_point(directions: &[u64], index: u64, dim: u64, seed: u64) -> f64 {
    let gray = index ^ (index >> 1);
    let mut x = hash3(seed, dim, 0x0533_0B01);
    for (bit, &v) in directions.iter().enumerate().take(64) {
        if gray >> bit & 1 == 1 {
            x ^= v;
        }
    }
    unit(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hevis_model::Domain;

    fn input(name: &'static str) -> Input {
        Input::number(name, "0", Domain::ANY)
    }

    #[test]
    fn permutation_is_a_bijection() {
        for n in [1u64, 2, 3, 7, 100, 1000] {
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = permute(i, n, 42) as usize;
                assert!(!seen[j]);
                seen[j] = true;
            }
        }
    }

    #[test]
    fn factorial_order_first_input_slowest() {
        let inputs = [input("a"), input("b")];
        let specs = vec![
            ParamSpec::List(vec![1.0, 2.0]),
            ParamSpec::List(vec![10.0, 20.0, 30.0]),
        ];
        let design = Design::new(&inputs, specs, DesignKind::Factorial).unwrap();
        assert_eq!(design.len(), 6);
        let mut v = [0.0; 2];
        design.point(4, &mut v);
        assert_eq!(v, [2.0, 20.0]);
    }

    #[test]
    fn lhs_fills_every_stratum_once() {
        let inputs = [input("a"), input("b")];
        let specs = vec![
            ParamSpec::Linear {
                start: 0.0,
                end: 1.0,
                count: 2,
            },
            ParamSpec::Linear {
                start: 0.0,
                end: 1.0,
                count: 2,
            },
        ];
        let n = 97;
        let design = Design::new(
            &inputs,
            specs,
            DesignKind::Sampled {
                method: Sampler::Lhs,
                samples: n,
                seed: 7,
            },
        )
        .unwrap();
        for dim in 0..2 {
            let mut seen = vec![false; n as usize];
            let mut v = [0.0; 2];
            for i in 0..n {
                design.point(i, &mut v);
                let s = (v[dim] * n as f64) as usize;
                assert!(!seen[s]);
                seen[s] = true;
            }
        }
    }

    #[test]
    fn samplers_are_uniform_enough_and_seeded() {
        for method in [Sampler::Lhs, Sampler::Halton, Sampler::Sobol] {
            let inputs = [input("a"), input("b"), input("c")];
            let specs = vec![
                ParamSpec::Linear {
                    start: 0.0,
                    end: 1.0,
                    count: 2
                };
                3
            ];
            let n = 4096;
            let design = Design::new(
                &inputs,
                specs.clone(),
                DesignKind::Sampled {
                    method,
                    samples: n,
                    seed: 1,
                },
            )
            .unwrap();
            let other = Design::new(
                &inputs,
                specs,
                DesignKind::Sampled {
                    method,
                    samples: n,
                    seed: 2,
                },
            )
            .unwrap();
            let (mut v, mut w) = ([0.0; 3], [0.0; 3]);
            let mut mean = [0.0; 3];
            let mut differ = false;
            for i in 0..n {
                design.point(i, &mut v);
                other.point(i, &mut w);
                differ |= v != w;
                for d in 0..3 {
                    assert!((0.0..1.0).contains(&v[d]));
                    mean[d] += v[d] / n as f64;
                }
            }
            assert!(differ, "{method:?}: the seed must matter");
            for m in mean {
                assert!((m - 0.5).abs() < 0.01, "{method:?}: mean {m}");
            }
        }
    }
}
