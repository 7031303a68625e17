//! The magnetic flux density of axially polarized cylinders, solenoids, rings and thick coils.
//!
//! # Formula
//! Derby and Olbert, "Cylindrical magnets and ideal solenoids", Am. J. Phys. 78 (2010) 229;
//! thesis eqs 5.1-5.8. For a cylinder of radius `a`, half-height `b`, polarization `J` (a magnet;
//! an ideal solenoid of `N` turns, length `2b`, current `I` has `J = mu0 N I / (2b)`), centred at
//! the origin, at the point `(r, z)`:
//!
//! ```text
//! B_r = B0 [α+ C(k+, 1, 1, -1) - α- C(k-, 1, 1, -1)]
//! B_z = B0 a/(a + r) [β+ C(k+, γ², 1, γ) - β- C(k-, γ², 1, γ)]
//! B0 = J/pi,  z± = z ± b,  α± = a / sqrt(z±² + (r + a)²),  β± = z± / sqrt(z±² + (r + a)²),
//! γ = (a - r)/(a + r),  k± = sqrt(z±² + (a - r)²) / sqrt(z±² + (r + a)²)
//! ```
//!
//! with `C = cel` ([`crate::elliptic`]). The thesis's eq 5.2 prints `B0/(a + r)`: the factor `a`
//! is missing there (it is needed for the on-axis limit, which the tests check).
//!
//! # Evaluation
//! Each end face costs one AGM iteration that yields both of its integrals (the square roots are
//! shared; only the divisions are per integral). Near the axis `C(k, 1, 1, -1) = O(r)` and
//! Bulirsch's first step would form it by cancellation; that step is done analytically from
//! `1 - k = (4 a r / (z² + (a + r)²)) / (1 + k)`, so `B_r` keeps full relative precision down to
//! `r = 0`, where it is exactly zero. Far away (distance above [`FAR_FIELD_RADII`] times the
//! bounding radius `sqrt(a² + b²)`) the two faces' terms cancel to many digits, and the field is
//! summed instead from the exterior multipole expansion of the face charges (odd orders only),
//! carried until the terms fall below `1e-17` of the sum.
//!
//! # Singular geometry
//! - On the side surface `r = a` (where `γ = 0` and `C` has `p = 0, s = 0`) the value is the mean
//!   of the limits from inside and outside: `B_r` is continuous there and `B_z` jumps by `J`.
//! - On an edge circle (`r = a`, `z = ±b`) the field is singular. Policy: `B_r` is the infinity of
//!   the sign of its logarithmic divergence (`+sign(J)` at the top edge), and `B_z` is its finite
//!   limit along the face plane. The CLI reports such points explicitly.
//! - A zero radius or height gives zero field; a negative or non-finite one gives NaN (the body
//!   types in [`crate::force`] validate user input before it gets here).
//!
//! # Accuracy
//! Relative error at most `1e-13` of `|B|` against the same formula evaluated in mpmath at 60
//! digits (`tests/data/field_cylinder.csv`), at points `1e-9` radius from the axis, `1e-6` radius
//! from the faces and side surface, and out to `1e4` radii.
//!
//! # Layout
//! - `cylinder`: the cylinder's field ([`cylinder_field`]), its far-field series and singular
//!   cases;
//! - `bodies`: solenoid, ring, thick coil and [`Body`](crate::Body) fields built from it;
//! - `batch`: [`cylinder_field_batch`] and its run-time dispatch; `avx512`: its AVX-512 body
//!   (x86_64 only); `chunks`: the chunk code of its AVX2 and portable paths.

#[cfg(target_arch = "x86_64")]
mod avx512;
mod batch;
mod bodies;
mod chunks;
mod cylinder;

pub use batch::{cylinder_field_batch, cylinder_field_batch_on};
pub use bodies::{body_field, ring_field, solenoid_field, thick_coil_field};
pub use cylinder::{cylinder_field, FAR_FIELD_RADII};
