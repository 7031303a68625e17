//! hevis: a design-space explorer for hybrid electromagnetic vibration isolation systems.
//!
//! This crate is a thin facade over the workspace members, so that downstream code and the
//! top-level cross-crate tests (`tests/`) and benchmarks (`benches/`) can name one crate:
//!
//! - [`model`]: the vocabulary of models: typed input and output tables, units, studies;
//! - [`sweep`]: the sweep engine: designs, parallel evaluation, CSV and MCAP sinks, shards;
//! - [`magnetics`]: elliptic integrals, the field of cylinders and solenoids, and the axial
//!   force between coaxial magnets and coils, the actuator stack and the tubular damper;
//! - [`optimize`]: a seeded, thread-count-independent NSGA-II with pymoo's operators,
//!   non-dominated sorting, the hypervolume and test problems (ZDT, DTLZ2);
//! - [`suspension`]: the hybrid quarter-car suspension (thesis chapter 4): exact H2 and
//!   band-limited objectives, the design problem for NSGA-II, Bode and bump responses;
//! - [`hydraulics`]: the twin-tube hydraulic damper (thesis section 2.3) and the pneumatic
//!   spring (section 5.3), with the stiff integrators they need;
//! - [`dynamics`]: the hybrid damper assembled (eq 1.1) and the active n-stack isolator under
//!   control (eqs 1.2-1.4, sections 5.3-5.4);
//! - [`codesign`]: the tubular damper in the quarter car, eq 4.1's constants and the masses
//!   from the damper's geometry and winding.
#![deny(missing_docs)]

pub use hevis_codesign as codesign;
pub use hevis_dynamics as dynamics;
pub use hevis_hydraulics as hydraulics;
pub use hevis_magnetics as magnetics;
pub use hevis_model as model;
pub use hevis_optimize as optimize;
pub use hevis_suspension as suspension;
pub use hevis_sweep as sweep;
