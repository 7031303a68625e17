//! Semi-active control of the hybrid damper on a random road, in the time domain (thesis
//! sections 4.1-4.3, eqs 4.1-4.8; section 7.1's closed loop on the load resistance).
//!
//! - [`profile`]: ISO 8608 / `G_r` road profiles by white-slope synthesis (eq 4.8), seeded, or
//!   measured (distance, height) pairs;
//! - [`control`]: the [`control::LoadController`] trait and the fixed, skyhook (on-off and
//!   clipped continuous), groundhook, hybrid and max-power laws for `R_l(t)`;
//! - [`filters`]: the eq 4.10 and ISO 2631-1 `W_k` weightings in the time domain;
//! - [`quarter_car`]: the quarter car with the linear or twin-tube hydraulic element, eq 4.1's
//!   coil with its inductance, friction, the clipped and lagged load, and the energy ledger;
//! - [`table`]: the `road` model (`hevis sweep road`, `hevis simulate road`).

pub mod control;
pub mod filters;
pub mod profile;
pub mod quarter_car;
pub mod table;
