//! The three-phase tubular permanent-magnet damper of thesis chapter 2 (figure 2.2) and
//! section 3.3: lumped magnetic circuit, winding and electrical model, coil-by-coil dynamics,
//! scaling and load selection.
//!
//! # Layers
//! - [`circuit`]: the lumped equivalent magnetic circuit (eqs 2.3-2.12 corrected), linear
//!   iron by default, saturating iron and a fringing allowance as options: `B_m`, the flux
//!   density in every part, the flux per pitch `phi / tau` (figure 2.6's objective).
//! - [`crate::winding`]: turns, resistance, inductance estimates of one coil.
//! - [`electrical`]: the inductance choice, the one-coil sinusoidal closed form (eqs 2.19-2.21),
//!   the scaling laws (eqs 2.42-2.51), the load rules of table 2.2.
//! - [`linkage`]: the flux linkage of each coil against armature position (square and smoothed
//!   flux profiles), the phase layout.
//! - [`machine`]: the connections (standard, star, delta) as independent circuit channels and
//!   the small-stroke closed form (the "lumped" model's force and power).
//! - [`dynamic`]: the time-domain model of every channel under a sinusoidal stroke.
//! - [`coupled`]: the full inductance matrix (air-core mutual inductance between coils) in the
//!   circuit equations of every connection, small-stroke closed form.
//!
//! # Entry point
//! [`TubularDamper`] holds every design parameter with the thesis prototype as its default
//! (docs/conventions.md); [`evaluate`] maps a design, an [`Excitation`] and a [`Model`] to an
//! [`Evaluation`] ([`Evaluation::named`] gives each figure its sweep column's name). The
//! lumped model costs well under a microsecond and never touches the time-domain code. An
//! evaluation returns finite numbers or an error: valid inputs at the extremes of floating point
//! whose results overflow are [`DamperError::NotFinite`], naming the column.
//!
//! # Scale factor
//! Every length of the design (radii, pitch, smoothing width, armature offset) is multiplied by
//! `scale`; the wire gauge is not (thesis eqs 2.45-2.47 keep the gauge).
//!
//! # Known limits (see also docs/thesis-corrections.md)
//! No leakage flux between poles (all magnet flux crosses the gap radially), end poles carry one
//! magnet's flux at the interior operating point, no cogging force, no eddy currents in the tube,
//! no mutual inductance between coils except in the [`coupled`] model (small stroke only), a linear magnet. The armature position relative to the stator is not
//! given by the thesis: it is [`TubularDamper::armature_offset`] (0 = centred).

pub mod circuit;
pub mod coupled;
pub mod damper;
pub mod dynamic;
pub mod dynamic_coupled;
pub mod electrical;
pub mod error;
pub mod limits;
pub mod linkage;
pub mod machine;
pub mod study;
pub mod table;

pub use crate::materials::{AtanLaw, BhCurve, IronLaw, MaterialError};
pub use circuit::{CircuitGeometry, CircuitSolution, MagnetMaterial};
pub use damper::{
    evaluate, evaluate_with, Evaluation, Excitation, Model, TubularDamper,
    PROTOTYPE_COIL_TIME_CONSTANT_S, PROTOTYPE_FILL_FACTOR,
};
pub use dynamic::{DynamicOptions, Workspace};
pub use electrical::{InductanceModel, LoadChoice, LoadRule, SinusoidalResponse};
pub use error::DamperError;
pub use linkage::{CoilLayout, FluxProfile, ForceConstants};
pub use machine::{Connection, Machine, Performance};
pub use study::{DamperMethod, DamperOutcome, DamperPoint, DamperStudy, DamperStudyError};
pub use table::{DamperInputs, DamperMethodName, DamperOutputs};
