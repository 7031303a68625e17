//! The assembled hybrid devices of hevis and the active isolator under control.
//!
//! - [`hybrid_damper`]: the semi-active hybrid damper, `F_t = F_v + F_E + F_r` (thesis eq 1.1):
//!   the twin-tube hydraulic damper, the tubular machine's coil-by-coil dynamic model
//!   ([`electromagnetic`]) and the seal friction ([`friction`]) as one stiff system, and its
//!   damping range over the load.
//! - [`stack_force`]: the active actuator's force law of eqs 5.21-5.23 (Table 5.3 as a preset),
//!   and its least-squares fit to hevis's own stack model.
//! - [`air_spring`]: the isolator's pneumatic spring with or without its tank (eqs 5.24-5.25).
//! - [`controller`]: the current amplifier, the penalty of eq 5.27 and the controllers of eqs
//!   5.28-5.37 behind the small [`controller::Controller`] trait.
//! - [`isolator`]: the n-stack column of eqs 1.2-1.4 in the two cases of figure 1.5, sampled
//!   control, harmonic (settled first-harmonic ratio) and random (RMS ratio) transmissibility,
//!   time series.
//! - [`linear`]: the linearised isolator, its passive frequency response, and the stability of
//!   the sampled closed loop.
//! - [`excitation`]: harmonic and seeded band-limited random base motion.
//! - [`table`]: the isolator as a sweepable model: every parameter and gain a flag, declared
//!   once, read into the library's parameters.
//!
//! Why a crate of its own: the isolator needs the stack force law (magnetics) and the pneumatic
//! spring (hydraulics), the hybrid damper needs the tubular machine (magnetics) and the
//! twin-tube damper (hydraulics); neither of those crates should depend on the other, and the
//! controllers belong next to the closed loop they are tuned on.
//!
//! Everything is SI; constructors validate and return [`DynamicsError`] naming the bad value.
#![deny(missing_docs)]

pub mod air_spring;
pub mod coil_table;
pub mod controller;
pub mod electromagnetic;
pub mod error;
pub mod excitation;
pub mod friction;
pub mod hybrid_damper;
pub mod isolator;
pub mod linear;
pub mod road;
pub mod stack_force;
pub mod table;

pub use controller::{Case, Controller, Measurement};
pub use error::DynamicsError;
pub use isolator::{Isolator, IsolatorParams};
