//! Uncertainty studies of any hevis model: global sensitivity (Sobol indices) and
//! manufacturing tolerances (yield).
//!
//! - [`sensitivity()`]: which inputs matter. Saltelli's sampling scheme ([`saltelli`]) on a
//!   scrambled Sobol sequence ([`sobol`]), the factors distributed as [`distribution`] says,
//!   Jansen's estimators of the first-order and total indices with bootstrap intervals, and
//!   optionally the second-order ones ([`indices`]). Validated on Ishigami's function and
//!   Sobol's g-function, whose indices are known in closed form ([`test_functions`]), and
//!   against SALib on the same samples.
//! - [`tolerance()`]: will the built part meet spec. The nominal design drawn many times with
//!   each toleranced input scattered (normal, the tolerance being three standard deviations, or
//!   uniform), the yield against requirements with Wilson's interval, and each output's mean,
//!   standard deviation and quantiles ([`tolerance`]).
//!
//! Both run their points through `hevis-sweep` as a table design ([`evaluate`]): the model's
//! checks, the parallel engine (the same numbers for any thread count) and, on request, a file
//! of every point as `hevis sweep` writes it. Errors are [`StudyError`]s that say whether the
//! user is at fault.
#![deny(missing_docs)]

pub mod distribution;
pub mod error;
pub mod evaluate;
pub mod indices;
pub mod saltelli;
pub mod sensitivity;
pub mod sobol;
pub mod test_functions;
pub mod tolerance;

pub use error::{Result, StudyError};

/// The seed of a study's draws (Sobol scrambling and bootstrap, or the builds' scatter) when
/// none is given: the CLI's `--seed` and the Python package's `seed=None` both take it.
pub const DEFAULT_SEED: u64 = 0;
pub use evaluate::Evaluation;
pub use sensitivity::{sensitivity, SensitivityRequest, SensitivityResult};
pub use tolerance::{tolerance, ToleranceRequest, ToleranceResult};
