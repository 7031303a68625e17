//! The whole state of an NSGA-II run between two generations, as a value that serialises
//! (serde), so a run can be checkpointed and resumed with the same result as if it had never
//! stopped.
//!
//! Every number is stored by its bit pattern (`f64::to_bits`): objectives of failed designs are
//! NaN and crowding distances infinite, which text formats such as JSON cannot hold, and a
//! resumed run must see exactly the numbers it left.

use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// Every design a run evaluated, row-wise, if the run keeps them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Archive {
    /// Design variables, `n_var` per design.
    #[serde(with = "bits")]
    pub x: Vec<f64>,
    /// Objectives, `n_obj` per design.
    #[serde(with = "bits")]
    pub f: Vec<f64>,
    /// Constraint violation per design (0 when feasible).
    #[serde(with = "bits")]
    pub violation: Vec<f64>,
}

impl Archive {
    pub(crate) fn extend(&mut self, x: &[f64], f: &[f64], violation: &[f64]) {
        self.x.extend_from_slice(x);
        self.f.extend_from_slice(f);
        self.violation.extend_from_slice(violation);
    }
}

/// The population, the random stream and the bookkeeping of a run after some generation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Nsga2State {
    /// Generations completed after the initial population.
    pub generation: usize,
    /// Number of design variables.
    pub n_var: usize,
    /// Number of objectives.
    pub n_obj: usize,
    /// The random stream where the run left it.
    pub(crate) rng: Xoshiro256PlusPlus,
    /// Design variables of the population, row-wise.
    #[serde(with = "bits")]
    pub x: Vec<f64>,
    /// Objectives of the population, row-wise.
    #[serde(with = "bits")]
    pub f: Vec<f64>,
    /// Constraint violation of each member.
    #[serde(with = "bits")]
    pub violation: Vec<f64>,
    /// Objective evaluations so far.
    pub evaluations: usize,
    /// The hypervolume reference point in use, if any.
    #[serde(with = "option_bits")]
    pub hypervolume_reference: Option<Vec<f64>>,
    /// Rank-0 hypervolume after the initial population and after each generation.
    #[serde(with = "bits")]
    pub hypervolume_history: Vec<f64>,
    /// Every evaluated design, if kept.
    pub archive: Option<Archive>,
}

mod bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(values: &[f64], s: S) -> Result<S::Ok, S::Error> {
        values
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<u64>>()
            .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<u64>::deserialize(d)?
            .into_iter()
            .map(f64::from_bits)
            .collect())
    }
}

mod option_bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(values: &Option<Vec<f64>>, s: S) -> Result<S::Ok, S::Error> {
        values
            .as_ref()
            .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>())
            .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
        Ok(
            Option::<Vec<u64>>::deserialize(d)?
                .map(|v| v.into_iter().map(f64::from_bits).collect()),
        )
    }
}
