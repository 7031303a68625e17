//! The active actuator's magnet-coil stacks (thesis section 5.1.1, configuration 1).
//!
//! # Geometry (docs/conventions.md; the thesis's figure 5.2a is missing)
//! One stack is a short cylinder of outer radius `c` and height `e` with a bore of radius `d`
//! (`d/c`); the radial room `a = c - d` holds a ring magnet from `d` to `d + b` (`b/a`), axially
//! polarized, and a coil filling the rest, from `d + b` to `c`, both of height `e`.
//! Configuration 2 replaces the gap-facing height `f` (`f/e`) of the magnet by iron and needs the
//! finite-element model; it is refused here ([`StackError::IronNeedsFem`]).
//!
//! Two stacks face each other across the air gap `z` (between their facing surfaces): the bottom
//! stack fills `-e <= z' <= 0`, the top stack `z <= z' <= z + e`. The top stack mirrors the
//! bottom one: the magnets are opposed (bottom `+B_rem`, top `-B_rem`), so they repel, and each
//! coil is wound so that a positive current magnetizes it like its own stack's magnet. The force
//! from the bottom stack (M1, C1) on the top stack (M2, C2) is (eq 5.18 as corrected in
//! docs/thesis-corrections.md)
//!
//! ```text
//! F = F(M1, M2) + F(M1, C2) + F(C1, M2) + F(C1, C2) = F0(z) + k1(z) I + k2(z) I²
//! ```
//!
//! exactly quadratic in the current for these linear materials: `F0` is the magnet pair, `k1`
//! the two magnet-coil pairs at unit current, `k2` the coil pair at unit current. The mirror
//! symmetry makes the two magnet-coil pairs equal, so `k1` costs one pair (the tests check both
//! against a direct sum of [`crate::force::coaxial_cylinders_force`] over every cylinder pair).
//! Repulsion is positive, and positive current raises it.
//!
//! # Derived design figures
//! - force variation `F(+Imax) - F(-Imax) = 2 k1 Imax`;
//! - the equilibrium gap under a static load `W` at zero current, `F0(z_eq) = W`, searched on a
//!   gap interval (default 0.1-50 mm) by a safeguarded Newton iteration on `ln F0` with the
//!   analytic stiffness; "no equilibrium" when `F0` cannot carry `W` anywhere in the interval;
//! - the magnetic-spring stiffness `-dF0/dz` there, from the analytic face-pair derivative
//!   `dW/dd = (2/mu0) M(R1, R2, d)` (Maxwell's loop mutual inductance; see
//!   [`crate::force::face_pair_derivative`]), and the natural frequency
//!   `sqrt(stiffness / m) / (2 pi)` with the load's mass `m = W / g`;
//! - turns from the coil window, AWG and copper fill factor, resistance, air-core
//!   self-inductance and `L/R`, copper loss `2 R Imax²` of the two coils;
//! - masses of the two stacks' magnets and copper, and the force variation per kilogram.
//!
//! # Defaults
//! From the thesis: `B_rem = 1.3` T (N42), AWG 28, `Imax = 2` A, `c = 60` mm, `d/c = 1/12`,
//! 600 N static load. Not given there, and chosen here: copper fill factor 0.6 (orthocyclic
//! enamelled round wire typically reaches 0.55-0.65), copper conductivity 5.96e7 S/m, NdFeB
//! density 7500 kg/m³, copper density 8960 kg/m³, standard gravity 9.80665 m/s².

pub mod coil;
pub mod pair;
pub mod quadrature;
pub mod study;
pub mod table;

pub use crate::thermal::ThermalSettings;
pub use coil::{stack_coil_network, stack_magnet_volume, stack_winding};
pub use pair::{
    Equilibrium, ForceCoefficients, StackError, StackGeometry, StackMaterials, StackPair,
    StackReport,
};
pub use quadrature::{
    CoilOrders, CoilQuadrature, DEFAULT_COIL_TOLERANCE, MAX_COIL_TOLERANCE, MIN_COIL_TOLERANCE,
};
pub use study::{EquilibriumSearch, FemFigures, StackDesign, StackMethod, StackPoint, StackStudy};
pub use table::{CoilQuadratureName, StackInputs, StackMethodName, StackOutputs};
