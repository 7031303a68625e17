//! Typed errors of the assembled devices, the isolator and its controllers.

use hevis_hydraulics::HydraulicsError;
use hevis_magnetics::stack::StackError;
use hevis_magnetics::tubular::DamperError;
use thiserror::Error;

/// Everything that can go wrong when building or simulating a hybrid device.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynamicsError {
    /// A parameter outside its domain.
    #[error("{name} must be {requirement}, got {value}")]
    BadParameter {
        /// The parameter's name, as the user knows it.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// A count outside its domain (stacks, cycles, samples).
    #[error("{name} must be {requirement}, got {value}")]
    BadCount {
        /// What is counted.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The count given.
        value: usize,
    },
    /// Parameters that are each valid but not together.
    #[error("{0}")]
    Inconsistent(String),
    /// The stacks cannot float: no gap on the force model's falling branch carries the load.
    #[error("no static equilibrium: {0}")]
    NoEquilibrium(String),
    /// Controller gains that make the linearised sampled closed loop unstable, or that violate
    /// a sliding-mode controller's convergence condition.
    #[error("unstable gains: {0}")]
    Unstable(String),
    /// A simulation left the model's domain (stacks collided, non-finite state).
    #[error("{0}")]
    Diverged(String),
    /// A least-squares fit that cannot be made (too few points, degenerate grid).
    #[error("fit: {0}")]
    Fit(String),
    /// From the hydraulic and pneumatic models.
    #[error(transparent)]
    Hydraulics(#[from] HydraulicsError),
    /// From the tubular electromagnetic damper.
    #[error(transparent)]
    Damper(#[from] DamperError),
    /// From the actuator stack model.
    #[error(transparent)]
    Stack(#[from] StackError),
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, DynamicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DynamicsError::BadParameter {
            name,
            requirement: "positive and finite",
            value,
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, DynamicsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(DynamicsError::BadParameter {
            name,
            requirement: "non-negative and finite",
            value,
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, DynamicsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DynamicsError::BadParameter {
            name,
            requirement: "finite",
            value,
        })
    }
}
