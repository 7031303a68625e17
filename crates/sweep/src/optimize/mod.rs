//! `hevis optimize MODEL`: NSGA-II ([`hevis_optimize`]) over any model's inputs, against any of
//! its columns, under constraints on any of them.
//!
//! The same flags as a sweep say what is searched ([`OptimizePlan`]): an input given a range
//! (`lin:A:B:N` or `log:A:B:N`, `N` ignored) is a continuous decision variable on `[A, B]`
//! (searched in `ln` for `log:`), one given `list:..` a discrete one (its index is searched), an
//! input with a whole-number domain (AWG, poles, turns) stays whole through crossover and
//! mutation; every other input is a constant. Below the user's flags and the model's options,
//! a model may supply default search ranges and objectives ([`hevis_model::OptimizeDefaults`]).
//!
//! Objectives name columns (`--minimize`, `--maximize`); constraints (`COL>=VALUE`,
//! `COL<=VALUE`) are handled by Deb's constrained domination, each violation measured relative
//! to `|VALUE|` (absolute when `VALUE` is 0) and summed. A design the model cannot evaluate
//! (its check refuses it, its status is failed, or an objective or a constrained column is
//! empty) is infeasible with infinite violation; its reason is the `status` of its row
//! ([`problem`]).
//!
//! The run ([`run()`]) writes the final front (or the whole population, or the non-dominated
//! set of every design evaluated) with every column of the model, re-evaluated as a sweep would
//! (so `hevis sweep MODEL` with a row's inputs as constants gives its outputs digit for digit),
//! then `rank`, `crowding` and `violation`; beside it the hypervolume after every generation.
//! The whole state can be written every K generations and a run resumed from it
//! ([`checkpoint`]); resumed or not, and whatever the thread count, the files are the same
//! bytes.

pub mod checkpoint;
pub mod plan;
pub mod problem;
pub mod run;

pub use plan::{Constraint, Decision, OptimizePlan, OptimizeRequest, Selection, Variable};
pub use problem::ModelProblem;
pub use run::{run, OptimizeDestination, OptimizeOptions, OptimizeOutcome};
