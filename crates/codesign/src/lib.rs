//! The damper and the car designed together: a three-phase tubular damper (thesis chapter 2),
//! evaluated by its lumped model, fitted to the hybrid quarter car of thesis chapter 4, whose
//! electrical constants `k_v`, `R_c`, `L_c` (eq 4.1) and whose masses come from the damper's
//! geometry and winding instead of being design variables of their own (eq 4.18's
//! `(k_s, c_s, R_c, k_v)`).
//!
//! Layers, bottom-up:
//! - [`circuit`]: the machine's coils, connected star, delta or each to its own load, as eq
//!   4.1's single circuit with the same mean force and load power at a relative velocity (the
//!   derivation is in the module's documentation);
//! - [`mass`]: the masses of magnets, poles, rod, copper and tube from the geometry, the
//!   envelope, and where the mass goes in the car ([`MassConvention`]);
//! - [`thermal`]: the coils' RMS current, peak current density and steady temperature rise on
//!   the random road;
//! - [`design`]: [`CoDesign`], one damper in one car, and its evaluation;
//! - [`table`]: the co-design as a sweepable model, `hevis sweep codesign`.
//!
//! Reference: Ehsan Asadi, "Hybrid Electromagnetic Vibration Isolation Systems", PhD thesis,
//! University of Waterloo, 2016 (the thesis); docs/codesign.md describes the model and the
//! sequential route through it.
#![deny(missing_docs)]

pub mod circuit;
pub mod design;
pub mod error;
pub mod mass;
pub mod table;
pub mod thermal;

pub use circuit::SingleCircuit;
pub use design::{CoDesign, CodesignOutcome, CodesignPoint};
pub use error::CodesignError;
pub use mass::{Build, DamperMasses, Densities, Envelope, MassConvention};
pub use table::{CodesignInputs, CodesignOutputs, CodesignStudy};
pub use thermal::CoilLoading;
