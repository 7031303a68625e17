//! The semi-active hybrid damper assembled (thesis eq 1.1, sections 1.2.1 and 3.3):
//!
//! ```text
//! F_t = F_v + F_E + F_r
//! ```
//!
//! `F_v` the twin-tube hydraulic damper (`hevis_hydraulics::twin_tube`, eqs 2.22-2.35 fixed),
//! `F_E` the tubular electromagnetic machine's coil-by-coil dynamic model
//! ([`crate::electromagnetic::TubularElement`]) on its load, `F_r` the seal friction of section
//! 3.3.1 ([`crate::friction::Friction`]). All three are driven by the one rod stroke and are
//! forces on the rod along +z, so they add. The assembly is one [`ForceElement`] whose states
//! are the four chamber pressures followed by the machine's channel currents, integrated by the
//! hydraulics crate's stiff driver (diffsol BDF): the loops of the total force and of each part
//! come out of one run.
//!
//! # Damping range over the load (thesis section 3.3.2, "Damping Tuning")
//! Under a prescribed stroke the parts do not interact, so the energy per cycle is the sum of
//! the parts' energies, and the equivalent damping `c_eq = W / (pi w X^2)` is additive:
//! `c_t(R_ext) = c_v + c_E(R_ext) + c_r`. `c_E` falls monotonically from its short-circuit value
//! to 0 at open circuit. [`HybridDamper::damping_range`] gives both ends: the open-circuit end from
//! the assembled run with the coils open, the short-circuit end adding the machine's own
//! exact-propagator `tubular::dynamic::simulate` at `R_ext = 0`.
//!
//! # Defaults
//! The hydraulic part is hevis's reference twin-tube damper (1300.8 N s/m at 10 Hz, 4 mm); the
//! electromagnetic part is the prototype as built (`TubularDamper::built_prototype`: 245 turns,
//! 5.3e7 S/m), standard connection (each coil on its own load), short circuit; the friction is
//! 10 N Coulomb with no viscous part, regularised over 1 mm/s. The thesis's friction curve
//! (figure 3.4) is missing from the text and it gives no number: the 10 N is a placeholder of
//! the size of a rod seal's friction, and its equivalent damping `4 c_c / (pi w X)` (about
//! 51 N s/m at 10 Hz, 4 mm) is reported separately so it can be left out of comparisons with
//! the thesis's friction-free 1300-1538 N s/m.

use hevis_hydraulics::harmonic::{simulate_harmonic, HarmonicResponse};
use hevis_hydraulics::twin_tube::CHAMBERS;
use hevis_hydraulics::{
    ForceElement, Harmonic, HarmonicOptions, HydraulicsError, TwinTubeDamper, TwinTubeParams,
};
use hevis_magnetics::tubular::{dynamic, Connection, DynamicOptions, TubularDamper, Workspace};

use crate::electromagnetic::{Load, TubularElement};
use crate::error::DynamicsError;
use crate::friction::Friction;

/// Everything that defines a hybrid damper.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridDamperParams {
    /// The twin-tube hydraulic damper.
    pub hydraulic: TwinTubeParams,
    /// The tubular electromagnetic machine.
    pub electromagnetic: TubularDamper,
    /// How its coils are connected to the load.
    pub connection: Connection,
    /// The load.
    pub load: Load,
    /// The seal friction.
    pub friction: Friction,
}

/// The default friction of the assembled damper: 10 N Coulomb over 1 mm/s, no viscous part.
pub fn default_seal_friction() -> Friction {
    Friction::new(0.0, 10.0, 1e-3).unwrap_or_else(|_| Friction::none())
}

impl Default for HybridDamperParams {
    fn default() -> Self {
        Self {
            hydraulic: TwinTubeParams::default(),
            electromagnetic: TubularDamper::built_prototype(),
            connection: Connection::Standard,
            load: Load::Resistance(0.0),
            friction: default_seal_friction(),
        }
    }
}

/// The assembled damper, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridDamper {
    hydraulic: TwinTubeDamper,
    electromagnetic: TubularElement,
    friction: Friction,
}

/// The parts' forces at one sample (N, on the rod along +z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceParts {
    /// Hydraulic `F_v`.
    pub hydraulic: f64,
    /// Electromagnetic `F_E`.
    pub electromagnetic: f64,
    /// Friction `F_r`.
    pub friction: f64,
}

/// A harmonic run of the assembled damper.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridResponse {
    /// The total force's run: samples, states (pressures, then currents), exact first-harmonic
    /// quantities of `F_t`.
    pub total: HarmonicResponse,
    /// The parts' forces at each sample.
    pub parts: Vec<ForceParts>,
    /// Mean power in the load resistors over the recorded cycles (W), from the samples.
    pub load_power: f64,
}

/// The parts' equivalent damping (N s/m), from the sampled loop (rectangle rule over whole
/// cycles, spectrally accurate for smooth forces).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingParts {
    /// `c_v`.
    pub hydraulic: f64,
    /// `c_E`.
    pub electromagnetic: f64,
    /// `c_r`.
    pub friction: f64,
}

impl HybridResponse {
    /// Equivalent damping of the total force, exact to integrator tolerance (N s/m).
    pub fn equivalent_damping(&self) -> f64 {
        self.total.equivalent_damping()
    }

    /// Equivalent damping of each part, from the samples.
    pub fn damping_parts(&self) -> DampingParts {
        let samples = &self.total.samples;
        // The last sample closes the loop (it repeats the first cycle's start).
        let n = samples.len().saturating_sub(1).max(1);
        let (mut fv, mut fe, mut fr, mut v2) = (0.0, 0.0, 0.0, 0.0);
        for (s, p) in samples.iter().zip(&self.parts).take(n) {
            fv += p.hydraulic * s.velocity;
            fe += p.electromagnetic * s.velocity;
            fr += p.friction * s.velocity;
            v2 += s.velocity * s.velocity;
        }
        // `+ 0.0` turns the -0 of a part that does nothing into 0.
        DampingParts {
            hydraulic: -fv / v2 + 0.0,
            electromagnetic: -fe / v2 + 0.0,
            friction: -fr / v2 + 0.0,
        }
    }
}

/// The total damping at both ends of the load range, at one stroke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingRange {
    /// `c_v + c_r`: coils open (N s/m).
    pub open_circuit: f64,
    /// `c_v + c_E(0) + c_r`: coils shorted (N s/m).
    pub short_circuit: f64,
    /// `c_E(0)`, the machine's share when shorted (N s/m).
    pub electromagnetic_short: f64,
    /// The friction's share `c_r` (N s/m), from the sampled open-circuit loop.
    pub friction: f64,
}

impl HybridDamper {
    /// Validates every part and builds the damper.
    pub fn new(params: &HybridDamperParams) -> Result<Self, DynamicsError> {
        let hydraulic = TwinTubeDamper::new(params.hydraulic)?;
        let machine = params.electromagnetic.build()?;
        let electromagnetic = TubularElement::new(machine, params.connection, params.load)?;
        Ok(Self {
            hydraulic,
            electromagnetic,
            friction: params.friction,
        })
    }

    /// The hydraulic part.
    pub fn hydraulic(&self) -> &TwinTubeDamper {
        &self.hydraulic
    }

    /// The electromagnetic part.
    pub fn electromagnetic(&self) -> &TubularElement {
        &self.electromagnetic
    }

    /// The friction.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// The same damper on another load.
    pub fn with_load(&self, load: Load) -> Result<Self, DynamicsError> {
        let electromagnetic = TubularElement::new(
            *self.electromagnetic.machine(),
            self.electromagnetic.connection(),
            load,
        )?;
        Ok(Self {
            electromagnetic,
            ..self.clone()
        })
    }

    /// The parts' forces at stroke `x`, velocity `v` and assembled state `state`.
    pub fn parts(&self, x: f64, v: f64, state: &[f64]) -> ForceParts {
        let h = self.hydraulic.state_len();
        ForceParts {
            hydraulic: self.hydraulic.force(&state[..h]),
            electromagnetic: ForceElement::force(&self.electromagnetic, x, v, &state[h..]),
            friction: self.friction.force(v),
        }
    }

    /// Simulates a sinusoidal stroke of the assembled damper.
    ///
    /// Errors: a stroke beyond the hydraulic chambers' limits, cavitation in a sampled chamber
    /// pressure, integrator failures.
    pub fn simulate_harmonic(
        &self,
        excitation: Harmonic,
        options: &HarmonicOptions,
    ) -> Result<HybridResponse, DynamicsError> {
        self.hydraulic.check_stroke(excitation.amplitude())?;
        let total = simulate_harmonic(self, excitation, options)?;
        let h = self.hydraulic.state_len();
        let mut parts = Vec::with_capacity(total.samples.len());
        let mut power = 0.0;
        let n = total.samples.len().saturating_sub(1).max(1);
        for (k, (sample, state)) in total.samples.iter().zip(total.sample_states()).enumerate() {
            for (j, &pressure) in state[..h].iter().enumerate() {
                if pressure.is_nan() || pressure <= 0.0 {
                    return Err(HydraulicsError::Cavitation {
                        chamber: CHAMBERS[j],
                        pressure,
                        time: sample.time,
                    }
                    .into());
                }
            }
            parts.push(self.parts(sample.displacement, sample.velocity, state));
            if k < n {
                power += self.electromagnetic.load_power(
                    sample.displacement,
                    sample.velocity,
                    &state[h..],
                );
            }
        }
        Ok(HybridResponse {
            total,
            parts,
            load_power: power / n as f64,
        })
    }

    /// The total equivalent damping with the coils open and shorted, at `excitation`.
    pub fn damping_range(
        &self,
        excitation: Harmonic,
        options: &HarmonicOptions,
    ) -> Result<DampingRange, DynamicsError> {
        let open = self
            .with_load(Load::Open)?
            .simulate_harmonic(excitation, options)?;
        let (short, _) = dynamic::simulate(
            self.electromagnetic.machine(),
            self.electromagnetic.connection(),
            0.0,
            excitation.frequency(),
            excitation.amplitude(),
            &DynamicOptions::default(),
            &mut Workspace::default(),
        )?;
        let open_circuit = open.equivalent_damping();
        Ok(DampingRange {
            open_circuit,
            short_circuit: open_circuit + short.damping_energy,
            electromagnetic_short: short.damping_energy,
            friction: open.damping_parts().friction,
        })
    }
}

impl ForceElement for HybridDamper {
    fn state_len(&self) -> usize {
        self.hydraulic.state_len() + self.electromagnetic.state_len()
    }

    fn initial_state(&self, state: &mut [f64]) {
        let h = self.hydraulic.state_len();
        self.hydraulic.initial_state(&mut state[..h]);
        self.electromagnetic.initial_state(&mut state[h..]);
    }

    fn state_scale(&self, scale: &mut [f64]) {
        let h = self.hydraulic.state_len();
        self.hydraulic.state_scale(&mut scale[..h]);
        self.electromagnetic.state_scale(&mut scale[h..]);
    }

    fn state_rates(&self, x: f64, v: f64, state: &[f64], rates: &mut [f64]) {
        let h = self.hydraulic.state_len();
        self.hydraulic
            .state_rates(x, v, &state[..h], &mut rates[..h]);
        self.electromagnetic
            .state_rates(x, v, &state[h..], &mut rates[h..]);
    }

    fn force(&self, x: f64, v: f64, state: &[f64]) -> f64 {
        let p = self.parts(x, v, state);
        p.hydraulic + p.electromagnetic + p.friction
    }
}
