//! Continuous sliding modes on the force, beside the printed twisting law of eqs 5.33-5.34.
//!
//! The printed law switches the amplifier between `+-(r3 +- r4)`: at a 1 kHz sample the force,
//! which follows the current within one sample, chatters at the sample rate, and the first
//! harmonic of the transmitted force falls by only about 40 % at the passive resonance. Two
//! standard remedies, neither in the thesis:
//!
//! | type | law | reference |
//! | --- | --- | --- |
//! | [`ForceBoundaryLayer`] | `V = -k sat(s / phi)`, `s = lambda int e dt + e` (eq 5.34's surface) | Slotine and Li, *Applied Nonlinear Control*, 1991, section 7.2 |
//! | [`ForceSuperTwisting`] | `V = -alpha sqrt(abs(sigma)) sign(sigma) + w`, `dw/dt = -beta sign(sigma)`, `sigma = int e dt` | Levant, Int. J. Control 58 (1993); Moreno and Osorio, CDC 2008 |
//!
//! Why these surfaces. The boundary layer replaces `sign` by a saturation of width `phi` (N):
//! outside the layer the law is the relay of a first-order sliding mode, pushing `s` towards
//! the layer; inside it is linear, `V = -(k/phi)(e + lambda int e dt)`, a PI on the force
//! error, so its sampled loop has the linearised stability analysis of the smooth controllers
//! (the in-layer gain `k / phi` is what that analysis checks). The twisting term
//! `r4 sign(ds/dt)` is dropped: its continuous counterpart is a derivative gain, which the
//! sampled force loop tolerates only below about 8.5e-7 V s/N (docs/dynamics.md).
//!
//! The super-twisting algorithm needs a sliding variable of relative degree one in the control.
//! The force error `e` responds to the current within a sample (relative degree zero), so the
//! printed surface `lambda int e dt + e` does too; its integral `sigma = int e dt` (N s) has
//! relative degree one, `d sigma / dt = e = d(t) + g V`, and the algorithm brings `sigma` and
//! `e` to zero in finite time for `beta` above the bound of `|dd/dt| / g` (`g` the force per
//! volt of the coil at the locked gap). Its control is continuous (the `sign` acts only through
//! the integral `w`), so it does not chatter at the sample rate; it is not differentiable at
//! `sigma = 0`, so its gains are checked for sign only.
//!
//! Discrete forms as for the printed laws: rectangle rule for the integrals, `sign(0) = 0`,
//! `w` advanced after the control of the sample is formed.

use super::laws::{advance_error, start_force_error, INTEGRAL};
use super::signal::{finite_gain, sign, Case, Controller, Measurement};
use crate::error::DynamicsError;

/// A first-order sliding mode with a boundary layer on `s = lambda int e dt + e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceBoundaryLayer {
    /// Surface constant `lambda` (1/s), positive.
    pub lambda: f64,
    /// Switching amplitude `k` (V), positive: the control outside the layer.
    pub gain: f64,
    /// Layer width `phi` (N), positive.
    pub width: f64,
}

impl Controller for ForceBoundaryLayer {
    fn name(&self) -> &'static str {
        "smc-bl"
    }
    fn case(&self) -> Case {
        Case::Force
    }
    fn state_len(&self) -> usize {
        2
    }
    fn start(&self, state: &mut [f64], first: &Measurement) {
        start_force_error(state, first);
    }
    fn control(&self, state: &mut [f64], m: &Measurement, dt: f64) -> f64 {
        let e = m.dynamic_force();
        let (integral, _) = advance_error(state, e, dt);
        let s = self.lambda * integral + e;
        -self.gain * (s / self.width).clamp(-1.0, 1.0)
    }
    fn check(&self) -> Result<(), DynamicsError> {
        positive_gain("lambda", self.lambda)?;
        positive_gain("k_bl", self.gain)?;
        positive_gain("phi_bl", self.width)?;
        Ok(())
    }
}

/// The super-twisting algorithm on `sigma = int e dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSuperTwisting {
    /// `alpha` (V / sqrt(N s)), positive.
    pub alpha: f64,
    /// `beta` (V/s), positive.
    pub beta: f64,
}

/// The super-twisting's integral term `w` (V), after the error integral.
const TWIST: usize = 1;

impl Controller for ForceSuperTwisting {
    fn name(&self) -> &'static str {
        "smc-st"
    }
    fn case(&self) -> Case {
        Case::Force
    }
    fn state_len(&self) -> usize {
        2
    }
    fn control(&self, state: &mut [f64], m: &Measurement, dt: f64) -> f64 {
        let e = m.dynamic_force();
        let sigma = state[INTEGRAL] + e * dt;
        state[INTEGRAL] = sigma;
        let w = state[TWIST];
        let v = -self.alpha * sigma.abs().sqrt() * sign(sigma) + w;
        state[TWIST] = w - self.beta * dt * sign(sigma);
        v
    }
    fn smooth(&self) -> bool {
        false
    }
    fn check(&self) -> Result<(), DynamicsError> {
        positive_gain("alpha_st", self.alpha)?;
        positive_gain("beta_st", self.beta)?;
        Ok(())
    }
}

fn positive_gain(name: &'static str, value: f64) -> Result<(), DynamicsError> {
    let value = finite_gain(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::Unstable(format!(
            "the sliding-mode gain {name} = {value} must be positive"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(force: f64) -> Measurement {
        Measurement {
            force,
            static_force: 100.0,
            ..Default::default()
        }
    }

    #[test]
    fn boundary_layer_is_a_pi_inside_and_a_relay_outside() {
        let c = ForceBoundaryLayer {
            lambda: 100.0,
            gain: 0.5,
            width: 50.0,
        };
        let dt = 1e-3;
        let mut state = [0.0; 2];
        c.start(&mut state, &at(100.0));
        // e = 2: S = 2e-3, s = 0.2 + 2 = 2.2, inside the layer: V = -(0.5/50) 2.2.
        let v = c.control(&mut state, &at(102.0), dt);
        assert!((v + 0.5 / 50.0 * 2.2).abs() < 1e-15, "{v}");
        // e = 80: s = 100 (2e-3 + 0.08) + 80 = 88.2 > 50: the relay's -k.
        assert_eq!(c.control(&mut state, &at(180.0), dt), -0.5);
        assert_eq!(c.control(&mut state, &at(-1000.0), dt), 0.5);
        assert!(c.smooth());
        assert!(c.check().is_ok());
        assert!(ForceBoundaryLayer { width: 0.0, ..c }.check().is_err());
        assert!(ForceBoundaryLayer { gain: -1.0, ..c }.check().is_err());
        assert!(ForceBoundaryLayer {
            lambda: f64::NAN,
            ..c
        }
        .check()
        .is_err());
    }

    #[test]
    fn super_twisting_integrates_the_sign_of_the_error_integral() {
        let c = ForceSuperTwisting {
            alpha: 0.4,
            beta: 20.0,
        };
        let dt = 1e-3;
        let mut state = [0.0; 2];
        c.start(&mut state, &at(100.0));
        // e = 4: sigma = 4e-3, w = 0: V = -0.4 sqrt(4e-3); then w = -0.02.
        let v1 = c.control(&mut state, &at(104.0), dt);
        assert!((v1 + 0.4 * 4e-3_f64.sqrt()).abs() < 1e-15, "{v1}");
        // e = -4: sigma = 0, V = w = -0.02 and w stays.
        let v2 = c.control(&mut state, &at(96.0), dt);
        assert!((v2 + 0.02).abs() < 1e-15, "{v2}");
        assert!((state[TWIST] + 0.02).abs() < 1e-15);
        assert!(!c.smooth());
        assert!(ForceSuperTwisting { beta: 0.0, ..c }.check().is_err());
    }
}
