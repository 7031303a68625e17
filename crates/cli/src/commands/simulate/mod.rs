//! `hevis simulate ...`: time-domain runs of one device, a one-row summary on stdout and, with
//! `-o`, the time series (CSV, or MCAP with the simulated time as `log_time`; `-o -` writes the
//! series as CSV on stdout and the summary on stderr).
//!
//! - [`bump`]: the hybrid quarter car over a haversine bump;
//! - [`devices`]: the hydraulic damper, the assembled hybrid damper and the active isolator;
//! - [`road`]: the hybrid quarter car on a random road under semi-active load control.

pub mod bump;
pub mod devices;
mod output;
pub mod road;

pub use bump::bump_command;
pub use devices::{hybrid_damper, hydraulic, isolator};
pub use road::road;
