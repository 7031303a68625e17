//! Upper bounds for inputs that have none in physics (a length, a current, a stiffness), so that
//! the largest value a domain admits still gives finite arithmetic: `--e-mm 1e308` is refused as
//! outside its domain instead of giving rows of infinities. Each bound is far beyond any device
//! hevis models (a stack 10 m tall, ten kiloamperes in a coil) and shows in `--help` and
//! `docs/columns.md` with the domain. The tables use them through
//! [`Domain::positive_up_to`](crate::Domain::positive_up_to) and its kin.

/// Lengths: 10 m.
pub const LENGTH_MM: f64 = 10_000.0;
/// Lengths in metres (tables in SI).
pub const LENGTH_M: f64 = 10.0;
/// Currents: 10 kA.
pub const CURRENT_A: f64 = 10_000.0;
/// Flux densities and polarizations: 10 T (permanent magnets reach about 1.5 T, iron
/// saturates near 2.4 T).
pub const FLUX_DENSITY_T: f64 = 10.0;
/// Electrical conductivities: 1e9 S/m (copper is 6e7).
pub const CONDUCTIVITY_S_PER_M: f64 = 1e9;
/// Forces and loads: 1 GN.
pub const FORCE_N: f64 = 1e9;
/// Mass densities: 1e5 kg/m3 (osmium is 2.26e4).
pub const DENSITY_KG_PER_M3: f64 = 1e5;
/// Masses: 1e6 kg.
pub const MASS_KG: f64 = 1e6;
/// Stiffnesses: 1e10 N/m.
pub const STIFFNESS_N_PER_M: f64 = 1e10;
/// Damping coefficients: 1e9 N s/m.
pub const DAMPING_N_S_PER_M: f64 = 1e9;
/// Resistances: 1e9 ohm.
pub const RESISTANCE_OHM: f64 = 1e9;
/// Frequencies: 1 MHz (and 2 pi 1e6 rad/s).
pub const FREQUENCY_HZ: f64 = 1e6;
/// Angular frequencies: 1e7 rad/s.
pub const ANGULAR_FREQUENCY_RAD_S: f64 = 1e7;
/// Time constants: 1000 s.
pub const TIME_S: f64 = 1000.0;
/// Speeds: 1000 m/s.
pub const SPEED_M_S: f64 = 1000.0;
/// Dimensionless ratios with no physical bound: 1e6.
pub const RATIO: f64 = 1e6;
