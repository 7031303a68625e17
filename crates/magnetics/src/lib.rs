//! Magnetics kernels and device models of hevis.
//!
//! The crate is layered bottom-up, and every layer is usable on its own:
//!
//! - [`elliptic`]: Bulirsch's generalized complete elliptic integral `cel` and Legendre's
//!   K, E, Pi (thesis eq 5.9), scalar and batched;
//! - [`field`]: the field of an axially polarized cylinder, an ideal solenoid, a ring and a thick
//!   coil (Derby and Olbert 2010; thesis eqs 5.1-5.8);
//! - [`force`]: the axial force between coaxial cylinders, rings and thick coils (Robertson et
//!   al. 2011; thesis eqs 5.10-5.16 with the prefactor corrected), and the mutual and self
//!   inductance of coaxial coils;
//! - [`inductance`]: the mutual inductance of coaxial thick coils and inductance matrices with
//!   their coupling coefficients;
//! - [`thermal`]: a coil's lumped thermal network, the continuous current at a winding limit;
//! - [`demag`]: the demagnetisation margin of a magnet under the arrangement's field.
//! - [`simd`]: the run-time choice of SIMD path for the batch kernels (`HEVIS_SIMD`).
//!
//! Kernels are pure functions of SI inputs (m, T, A) with no allocation; the geometry types that
//! validate user input return [`GeometryError`].
#![deny(missing_docs)]

pub mod body;
mod constants;
pub mod demag;
pub mod elliptic;
pub mod error;
pub mod fem;
pub mod field;
pub mod force;
mod force_batch;
pub mod inductance;
pub mod materials;
pub mod moments;
pub mod quadrature;
pub mod simd;
pub mod stack;
pub mod thermal;
pub mod tubular;
pub mod winding;

pub use body::{Body, Coil, Magnet};
pub use constants::MU0;
pub use error::GeometryError;
