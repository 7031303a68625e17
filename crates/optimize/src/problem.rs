//! [`Problem`]: what NSGA-II optimises, in the style of argmin's problem traits.

/// How far a design is from meeting its problem's constraints: `0` when it meets them all,
/// else a positive total (NSGA-II compares infeasible designs by it: Deb 2000's constrained
/// domination). `+inf` marks a design that could not be evaluated at all.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Violation(pub f64);

impl Violation {
    /// A feasible design.
    pub const NONE: Violation = Violation(0.0);
    /// A design whose evaluation failed: worse than any design that was evaluated.
    pub const FAILED: Violation = Violation(f64::INFINITY);

    /// Whether the design meets every constraint.
    pub fn is_feasible(self) -> bool {
        self.0 == 0.0
    }
}

/// A box-bounded multi-objective minimisation problem, optionally constrained and with
/// variables that take whole values only.
///
/// `evaluate` must be a pure function of `x`: NSGA-II calls it from several threads at once
/// (hence `Sync`) and relies on it for its determinism. An error stops the run with
/// [`OptimizeError::Evaluation`](crate::OptimizeError::Evaluation) carrying the
/// [`Problem::Error`]; a design that is merely bad (it breaks a constraint, or its model says it
/// cannot be built) is not an error but a [`Violation`], which keeps the run going. A problem
/// that cannot fail uses [`std::convert::Infallible`].
pub trait Problem: Sync {
    /// Why an evaluation can fail.
    type Error: std::error::Error + Send + Sync + 'static;
    /// Number of objectives.
    fn n_obj(&self) -> usize;
    /// Lower bounds, one per design variable.
    fn lower_bounds(&self) -> &[f64];
    /// Upper bounds, one per design variable.
    fn upper_bounds(&self) -> &[f64];
    /// Which variables take whole values only (rounded after sampling, crossover and mutation,
    /// as pymoo's `RoundingRepair`); empty (the default) means every variable is continuous.
    fn integer_variables(&self) -> &[bool] {
        &[]
    }
    /// Writes the `n_obj` objectives of design `x` into `f` and returns its constraint
    /// violation. Must be a pure function of `x`. The objectives of an infeasible design may
    /// be NaN; those of a feasible one may not.
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Self::Error>;
    /// Number of design variables.
    fn n_var(&self) -> usize {
        self.lower_bounds().len()
    }
}
