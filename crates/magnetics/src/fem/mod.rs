//! Axisymmetric nonlinear magnetostatic finite elements.
//!
//! The analytic kernels of this crate cannot see iron. This module solves
//! `curl(nu(B) curl A) = J + curl(nu B_rem)` in the meridian half-plane `(r, z)` for the
//! azimuthal vector potential `A_phi`, with `A = 0` on the axis and on a far outer boundary, for
//! any arrangement of coaxial rectangular regions of air, permanent magnet (linear, recoil
//! permeability), coil (uniform current density) and soft iron (linear or saturating).
//!
//! # Layers
//! - [`quadrature`], [`element`]: triangle rules and the Lagrange basis (first and second order)
//!   of the weighted formulation, with the axis handled exactly ([`element`] explains how);
//! - [`bh`]: monotone-spline B-H curves from tables or the analytic atan law, with exact energy;
//! - [`geometry`]: regions and materials, validated;
//! - [`mesh`]: the structured graded mesh with lines on every region edge;
//! - [`solver`]: assembly, `faer` sparse Cholesky with shared symbolic factorizations,
//!   Newton-Raphson with exact Jacobian and line search;
//! - [`post`]: flux density, flux linkage, energy, and forces (weighted Maxwell stress, contour
//!   stress, Lorentz);
//! - [`study`]: a problem solved on the default mesh and on the coarse mesh of the
//!   mesh-refinement error estimate;
//! - [`devices`]: the actuator stack (configurations 1 and 2, back iron, coil yoke) and the
//!   tubular damper (saturating poles and tube, armature position, coil-by-coil linkage).
//!
//! # Units and signs
//! SI throughout; forces are z-components on the named body (CONVENTIONS.md).

// The kernels index several per-node arrays with one loop variable, and reject NaN with
// negated comparisons (`!(x > 0.0)` is true for NaN, `x <= 0.0` is not).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod bh;
pub mod element;
pub mod geometry;
pub mod mesh;
pub mod post;
pub mod quadrature;
pub mod solver;
pub mod stack;
pub mod study;
pub mod tubular;

pub use bh::BhCurve;
pub use geometry::{Boundary, IronLaw, Material, Problem, Rect, Region};
pub use mesh::{ElementOrder, Mesh, MeshOptions};
pub use solver::{FemModel, Solution, SolverOptions, Topology, TopologyCache};
pub use study::{Estimate, Solved, Study, StudyOptions};

use thiserror::Error;

/// Why a finite-element problem could not be solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FemError {
    /// Bad geometry: overlapping regions, a region outside the domain, a gap the mesh cannot
    /// resolve, a degenerate rectangle.
    #[error("{0}")]
    Geometry(String),
    /// A material parameter outside its domain.
    #[error("{0}")]
    BadMaterial(String),
    /// A B-H table that is not a magnetization curve.
    #[error("B-H curve: {0}")]
    BadBhCurve(String),
    /// Bad mesh options, or a mesh too large.
    #[error("{0}")]
    Mesh(String),
    /// A force that cannot be computed as asked.
    #[error("force: {0}")]
    Force(String),
    /// The linear algebra failed.
    #[error("solver: {0}")]
    Solver(String),
    /// Newton's method did not converge.
    #[error("Newton's method did not converge in {iterations} iterations (relative residual {residual:e})")]
    NoConvergence {
        /// Steps taken.
        iterations: usize,
        /// Residual norm relative to the load's.
        residual: f64,
    },
}
