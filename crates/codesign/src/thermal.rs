//! The coils' current, current density and temperature rise on the random road: a simple
//! steady-state estimate.
//!
//! # Current
//! The single circuit's RMS current is `I_rms = sigma_fe / k_v` (thesis eq 4.15 with the RMS
//! force of eq 4.16), so that the harvested power is `R_l I_rms^2` (eq 4.14) and the copper
//! loss `R_c I_rms^2` (see [`crate::circuit`]: both are the whole machine's). The most loaded
//! winding carries `rho I_rms` ([`crate::circuit::SingleCircuit::winding_current_ratio`]).
//!
//! # Current density
//! The peak current density is `c_p rho I_rms / A_wire` on the bare copper area of one wire,
//! with the peak factor `c_p` (3 by default: a Gaussian response exceeds three standard
//! deviations 0.27 % of the time).
//!
//! # Temperature rise
//! Steady state, all the copper loss leaving through the stator's outer surface (the conductor
//! tube over the stator, `2 pi r_p L_s`) by convection: `dT = R_c I_rms^2 / (h 2 pi r_p L_s)`.
//! The default `h = 25 W/(m^2 K)` is where free convection in air ends and forced convection
//! begins (Incropera, DeWitt, Bergman and Lavine, *Fundamentals of Heat and Mass Transfer*,
//! table 1.1: free convection of gases 2-25, forced 25-250 W/(m^2 K)), for a damper in the air
//! under a moving car. The estimate ignores the oil and the twin-tube body around the tube
//! (more surface: lower), the hydraulic damper's own heat `c_s sigma_v^2`, usually far larger
//! than the copper loss (higher), and every heat capacity (it is the rise after a long steady
//! drive, not after a bump). It is the housing-to-ambient half of the damper's per-coil
//! network in `hevis sweep damper` ([`hevis_magnetics::tubular::limits`]), applied to the whole
//! machine's loss over the whole stator and without the winding's own conduction resistance,
//! with the same convection ([`hevis_magnetics::thermal::convective_resistance`]).

use crate::circuit::SingleCircuit;
use crate::error::CodesignError;

/// The default convective coefficient `h` (W/(m^2 K)); see the module documentation. The
/// magnetics crate's thermal network ([`hevis_magnetics::thermal`]) owns it.
pub const DEFAULT_HEAT_TRANSFER: f64 = hevis_magnetics::thermal::DEFAULT_HEAT_TRANSFER;

/// The default peak factor of the current density.
pub const DEFAULT_PEAK_FACTOR: f64 = 3.0;

/// How hard the coils work on the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoilLoading {
    /// RMS current of the single circuit `I_rms` (A).
    pub current_rms: f64,
    /// RMS current of the most loaded winding `rho I_rms` (A).
    pub winding_current_rms: f64,
    /// Peak current density of the most loaded winding (A/m^2).
    pub current_density_peak: f64,
    /// Copper loss `R_c I_rms^2` (W).
    pub copper_loss: f64,
    /// Steady temperature rise of the coils over the air (K).
    pub temperature_rise: f64,
}

impl CoilLoading {
    /// The loading of `circuit` whose electromagnetic force has variance `force_variance`
    /// (N^2), wound of wire of bare area `wire_area` (m^2), cooled through `surface` (m^2) at
    /// `heat_transfer` (W/(m^2 K)), with the current density's `peak_factor`.
    pub fn new(
        circuit: &SingleCircuit,
        force_variance: f64,
        wire_area: f64,
        surface: f64,
        heat_transfer: f64,
        peak_factor: f64,
    ) -> Result<CoilLoading, CodesignError> {
        for (name, value) in [
            ("convective coefficient h", heat_transfer),
            ("peak factor", peak_factor),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(CodesignError::Invalid {
                    name,
                    requirement: "positive and finite",
                    value,
                });
            }
        }
        let current_rms = force_variance.sqrt() / circuit.machine_constant;
        let winding_current_rms = circuit.winding_current_ratio * current_rms;
        let copper_loss = circuit.coil_resistance * current_rms * current_rms;
        Ok(CoilLoading {
            current_rms,
            winding_current_rms,
            current_density_peak: peak_factor * winding_current_rms / wire_area,
            copper_loss,
            temperature_rise: copper_loss
                * hevis_magnetics::thermal::convective_resistance(heat_transfer, surface),
        })
    }
}
