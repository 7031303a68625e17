//! Typed errors for geometry that a kernel cannot evaluate.

use thiserror::Error;

/// A body or an arrangement of bodies that is not a valid coaxial geometry.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A dimension that must be positive (or non-negative) is not, or is not finite.
    #[error("{name} must be {requirement}, got {value}")]
    BadDimension {
        /// The name of the offending quantity, as the user knows it.
        name: &'static str,
        /// What it must be (e.g. "positive", "finite").
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// An inner radius that is not below the outer radius.
    #[error("inner radius {inner} m must be below outer radius {outer} m")]
    InvertedRadii {
        /// Inner radius (m).
        inner: f64,
        /// Outer radius (m).
        outer: f64,
    },
    /// Two bodies whose volumes intersect.
    #[error("the bodies intersect: {0}")]
    Intersecting(String),
    /// A quadrature order out of its supported range.
    #[error("quadrature order must be between 1 and {max}, got {order}")]
    BadOrder {
        /// The order asked for.
        order: usize,
        /// The largest supported order.
        max: usize,
    },
}
