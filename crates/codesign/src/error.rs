//! [`CodesignError`]: why a co-design point cannot be evaluated. Every module of the crate
//! returns it, so it has a file of its own.

use hevis_magnetics::tubular::DamperError;
use hevis_suspension::SuspensionError;
use thiserror::Error;

/// A co-design point that cannot be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CodesignError {
    /// The damper design cannot be built (geometry, materials, counts, winding).
    #[error("damper: {0}")]
    Damper(#[from] DamperError),
    /// The quarter car with the derived constants and masses cannot be evaluated.
    #[error("quarter car: {0}")]
    Suspension(#[from] SuspensionError),
    /// A parameter of the co-design itself outside its domain.
    #[error("{name} must be {requirement}, got {value}")]
    Invalid {
        /// The parameter, as the user knows it.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// No coil links any flux over the stroke (the armature is beside the stator, say): the
    /// machine has no constant `k_v` to give the quarter car.
    #[error(
        "no coil links the armature's flux at armature offset {offset} m over amplitude \
         {amplitude} m: the machine constant k_v is 0"
    )]
    NoFlux {
        /// The mean armature position (m, scaled).
        offset: f64,
        /// The averaging amplitude (m).
        amplitude: f64,
    },
    /// Valid inputs whose result overflowed or underflowed to a non-finite value.
    #[error(
        "{column} came out {value}: the inputs are beyond the range the model's arithmetic holds"
    )]
    NotFinite {
        /// The first output that is not finite.
        column: &'static str,
        /// Its value.
        value: f64,
    },
}
