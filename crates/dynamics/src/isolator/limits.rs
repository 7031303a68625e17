//! What the coils allow at a run's current ([`Isolator::coil_report`]): their circuit, the
//! steady winding temperature at the RMS coil current, the continuous current at the winding
//! limit and the force variation there (see [`super::coils`] and [`hevis_magnetics::thermal`]).

use super::coils::CoilCircuit;
use super::plant::Isolator;
use crate::error::DynamicsError;
use hevis_magnetics::thermal::{remanence_factor, SteadyState};

/// The coils' circuit and heat at one RMS coil current.
#[derive(Clone, Debug, PartialEq)]
pub struct CoilReport {
    /// The circuit at the static gaps.
    pub circuit: CoilCircuit,
    /// One coil's steady state at the RMS current (`None` past thermal runaway).
    pub steady: Option<SteadyState>,
    /// The coil current whose steady winding temperature is the winding limit (A).
    pub continuous_current: f64,
    /// `2 F_e2(z) I_c` at the top pair's static gap, the current gain scaled by the remanence at
    /// the housing temperature of continuous duty (N).
    pub force_variation_continuous: f64,
}

impl Isolator {
    /// The coils' circuit and heat at the RMS coil current `current_rms` (A).
    pub fn coil_report(&self, current_rms: f64) -> Result<CoilReport, DynamicsError> {
        let circuit = self.coil_circuit()?;
        let network = self.thermal_network();
        let r20 = circuit.coil_resistance;
        let limit = self.params().coils.thermal.winding_limit;
        let continuous = network.continuous_current(r20, limit);
        let housing = network.steady(continuous, r20).map_or(limit, |s| s.housing);
        let top_gap = self.static_gaps()[self.params().stacks - 2];
        let gain = self.params().force_model.current_gain(top_gap);
        Ok(CoilReport {
            steady: network.steady(current_rms, r20),
            continuous_current: continuous,
            force_variation_continuous: 2.0 * gain * remanence_factor(housing) * continuous,
            circuit,
        })
    }
}
