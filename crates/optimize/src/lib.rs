//! Multi-objective optimisation for hevis: a seeded, thread-count-independent NSGA-II (Deb,
//! Pratap, Agarwal and Meyarivan 2002) with pymoo 0.6's default operators, and the tools to
//! judge a front.
//!
//! Modules, one per algorithm:
//! - [`mod@nsga2`]: the generational loop (tournament, variation, duplicate elimination,
//!   `(mu + lambda)` survival), deterministic whatever the number of threads;
//! - [`operators`]: bounded SBX and bounded polynomial mutation, as pymoo's `SBX` and `PM`;
//! - [`sort`]: Pareto dominance, fast non-dominated sorting and crowding distance (Deb et al.
//!   2002, sections III-A and III-B), and Deb's (2000) constrained sort;
//! - [`state`]: a run's whole state between generations, serialisable (checkpoints);
//! - [`mod@hypervolume`]: the hypervolume indicator (exact, any number of objectives);
//! - [`test_problems`]: ZDT1-3 and DTLZ2, whose true fronts are known.
//!
//! A model is optimised by implementing the small [`Problem`] trait (argmin style: the problem
//! is a value, evaluation a pure method with its own error type). Settings, bounds and
//! reference points that cannot be used, and evaluations that fail, are reported as
//! [`OptimizeError`], which carries the problem's own error unchanged.
//!
//! ```
//! use hevis_optimize::test_problems::{Zdt, ZdtProblem};
//! use hevis_optimize::{hypervolume, nsga2, Nsga2Config};
//!
//! let problem = ZdtProblem::new(Zdt::One, 10);
//! let config = Nsga2Config { population: 20, generations: 10, ..Nsga2Config::default() };
//! let result = nsga2(&problem, &config)?;
//! // Ten generations are far from the true front (f2 <= 1); every design has f1 <= 1.
//! let hv = hypervolume(&result.front_objectives(), &[1.1, 10.0])?;
//! assert!(hv > 0.0);
//! assert_eq!(result.evaluations, 20 * 11);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod error;
pub mod hypervolume;
pub mod nsga2;
pub mod operators;
pub mod problem;
pub mod sort;
pub mod state;
pub mod test_problems;

pub use error::OptimizeError;
pub use hypervolume::hypervolume;
pub use nsga2::{nsga2, HypervolumeReference, Individual, Nsga2, Nsga2Config, Nsga2Result};
pub use operators::{PolynomialMutation, Sbx};
pub use problem::{Problem, Violation};
pub use sort::{
    constrained_non_dominated_sort, crowding_distance, dominates, fast_non_dominated_sort,
};
pub use state::{Archive, Nsga2State};
