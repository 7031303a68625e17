//! The isolator's pneumatic spring (thesis section 5.3), with or without its auxiliary tank.
//!
//! With the tank, the Nishimura model of eq 5.24 (`hevis_hydraulics::pneumatic`): one state
//! `y`, `F_p = F_n0 - k2 x - k1 (x - y)`, `c_n dy/dt = k1 (x - y) - lambda k1 y`. Without it
//! (the thesis removed the tank for its controller experiments, section 6.2.1) the gas is sealed
//! in the spring's volume `V_a`: the limit `V_b -> 0` (`lambda -> infinity`, `y -> 0`) of the same
//! model, a pure spring `F_p = F_n0 - (k1 + k2) x` with `k1 = n A_e^2 P0 / V_a`.

use hevis_hydraulics::pneumatic::{NishimuraCoefficients, PneumaticSpringParams};
use nalgebra::Complex;

use crate::error::DynamicsError;

/// The pneumatic spring of the isolator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AirSpring {
    /// Spring and tank: the Nishimura model, one state.
    Nishimura(NishimuraCoefficients),
    /// No tank: a sealed gas spring, no state.
    Sealed {
        /// `F_n0 = A_e (P0 - P_at)` (N).
        static_force: f64,
        /// `k1 + k2` (N/m).
        stiffness: f64,
    },
}

impl AirSpring {
    /// From physical parameters, with the tank (`tank = true`) or without.
    pub fn from_params(params: &PneumaticSpringParams, tank: bool) -> Result<Self, DynamicsError> {
        let coefficients = params.nishimura()?;
        Ok(if tank {
            AirSpring::Nishimura(coefficients)
        } else {
            AirSpring::Sealed {
                static_force: coefficients.static_force(),
                stiffness: coefficients.k1() + coefficients.k2(),
            }
        })
    }

    /// Number of states (1 with the tank, 0 without).
    pub fn state_len(&self) -> usize {
        match self {
            AirSpring::Nishimura(_) => 1,
            AirSpring::Sealed { .. } => 0,
        }
    }

    /// `F_n0` (N).
    pub fn static_force(&self) -> f64 {
        match self {
            AirSpring::Nishimura(c) => c.static_force(),
            AirSpring::Sealed { static_force, .. } => *static_force,
        }
    }

    /// The force on the top stack at relative displacement `x` (m) and state `y` (N).
    #[inline]
    pub fn force(&self, x: f64, y: f64) -> f64 {
        match self {
            AirSpring::Nishimura(c) => c.static_force() - c.k2() * x - c.k1() * (x - y),
            AirSpring::Sealed {
                static_force,
                stiffness,
            } => static_force - stiffness * x,
        }
    }

    /// `dy/dt` (m/s); 0 without the tank.
    #[inline]
    pub fn rate(&self, x: f64, y: f64) -> f64 {
        match self {
            AirSpring::Nishimura(c) => (c.k1() * (x - y) - c.lambda() * c.k1() * y) / c.damping(),
            AirSpring::Sealed { .. } => 0.0,
        }
    }

    /// The state's relaxation rate `(1 + lambda) k1 / c_n` (1/s); 0 without the tank.
    pub fn relaxation_rate(&self) -> f64 {
        match self {
            AirSpring::Nishimura(c) => c.loss_peak_angular_frequency(),
            AirSpring::Sealed { .. } => 0.0,
        }
    }

    /// `y` at rest under a constant `x`: `x / (1 + lambda)`; 0 without the tank.
    pub fn settled_state(&self, x: f64) -> f64 {
        match self {
            AirSpring::Nishimura(c) => x / (1.0 + c.lambda()),
            AirSpring::Sealed { .. } => 0.0,
        }
    }

    /// Dynamic stiffness `K(w)` (N/m) in closed form.
    pub fn dynamic_stiffness(&self, angular_frequency: f64) -> Complex<f64> {
        match self {
            AirSpring::Nishimura(c) => c.dynamic_stiffness(angular_frequency),
            AirSpring::Sealed { stiffness, .. } => Complex::new(*stiffness, 0.0),
        }
    }

    /// `K(infinity)` (N/m), the stiffest the spring gets.
    pub fn high_frequency_stiffness(&self) -> f64 {
        match self {
            AirSpring::Nishimura(c) => c.k1() + c.k2(),
            AirSpring::Sealed { stiffness, .. } => *stiffness,
        }
    }
}
