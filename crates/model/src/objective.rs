//! What optimising a model means by default: its objectives, the search ranges of inputs whose
//! sweep default is one value, and a hypervolume reference point. `hevis optimize NAME` uses
//! them when its flags say nothing else.

use crate::study::InputSpecs;

/// Whether an objective is to be made small or large.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    /// Smaller is better.
    Minimize,
    /// Larger is better.
    Maximize,
}

/// An objective: a result (or input) column and its sense.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Objective {
    /// Column name (`ride_comfort`, `power_W`).
    pub column: &'static str,
    /// Its sense.
    pub sense: Sense,
}

impl Objective {
    /// Minimise `column`.
    pub const fn minimize(column: &'static str) -> Objective {
        Objective {
            column,
            sense: Sense::Minimize,
        }
    }

    /// Maximise `column`.
    pub const fn maximize(column: &'static str) -> Objective {
        Objective {
            column,
            sense: Sense::Maximize,
        }
    }
}

/// A model's defaults for optimisation; `Default` has none (the user names the objectives and
/// gives the ranges).
#[derive(Clone, Debug, Default)]
pub struct OptimizeDefaults {
    /// The objectives when neither `--minimize` nor `--maximize` is given.
    pub objectives: Vec<Objective>,
    /// Search ranges (`lin:A:B:N`, `log:A:B:N`, `list:..`) for inputs whose sweep default is one
    /// value: below the user's flags and the model's options, above the inputs' own defaults.
    pub search: InputSpecs,
    /// The hypervolume reference point of the default objectives, in their columns' values and
    /// order (empty: the initial population's nadir).
    pub hypervolume_reference: Vec<f64>,
}
