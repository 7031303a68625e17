//! Typed errors of the hydraulic and pneumatic models and of their integrators.

use thiserror::Error;

/// Everything that can go wrong when building or simulating a fluid element.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HydraulicsError {
    /// A parameter outside its physical domain (negative volume or area, non-finite value, ...).
    #[error("{name} must be {requirement}, got {value}")]
    BadParameter {
        /// The parameter's name, as the user knows it.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// A gas charge below atmospheric pressure: a gas spring cannot be charged to a vacuum.
    #[error("{name} {value} Pa is below atmospheric pressure {atmospheric} Pa")]
    BelowAtmospheric {
        /// The parameter's name.
        name: &'static str,
        /// The absolute pressure given (Pa).
        value: f64,
        /// The atmospheric pressure it was compared with (Pa).
        atmospheric: f64,
    },
    /// Two parameters that are each valid but not together (rod wider than the piston, gas
    /// volume larger than the space that holds it, a stroke longer than a chamber, ...).
    #[error("{0}")]
    Inconsistent(String),
    /// A chamber's absolute pressure fell to zero or below: the oil would cavitate, which the
    /// model does not represent, so its numbers would be meaningless.
    #[error("chamber {chamber} pressure fell to {pressure} Pa at t = {time} s (cavitation is not modelled)")]
    Cavitation {
        /// The chamber's letter (A-E, thesis figure 2.5).
        chamber: char,
        /// The absolute pressure reached (Pa).
        pressure: f64,
        /// The simulated time (s).
        time: f64,
    },
    /// The integrator could not continue.
    #[error("integrator failed at t = {time} s: {reason}")]
    Integration {
        /// The simulated time reached (s).
        time: f64,
        /// Why it stopped.
        reason: IntegrationFailure,
    },
}

/// Why an integrator stopped before the end of its interval.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum IntegrationFailure {
    /// The ODE solver (diffsol) reported an error; its message.
    #[error("{0}")]
    Solver(String),
    /// The step size fell below the resolution of the time variable.
    #[error("step size underflow")]
    StepSizeUnderflow,
    /// More steps than the configured maximum.
    #[error("maximum number of steps exceeded")]
    TooManySteps,
    /// The right-hand side returned a NaN or an infinity.
    #[error("non-finite derivative")]
    NonFinite,
    /// The iteration matrix of an implicit method is singular.
    #[error("singular iteration matrix")]
    SingularMatrix,
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, HydraulicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(HydraulicsError::BadParameter {
            name,
            requirement: "positive and finite",
            value,
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, HydraulicsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(HydraulicsError::BadParameter {
            name,
            requirement: "non-negative and finite",
            value,
        })
    }
}

/// Checks that `value` lies in `[low, high]`.
pub(crate) fn in_range(
    name: &'static str,
    requirement: &'static str,
    value: f64,
    low: f64,
    high: f64,
) -> Result<f64, HydraulicsError> {
    if value.is_finite() && value >= low && value <= high {
        Ok(value)
    } else {
        Err(HydraulicsError::BadParameter {
            name,
            requirement,
            value,
        })
    }
}
