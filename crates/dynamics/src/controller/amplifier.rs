//! The current amplifier and the penalty function of eq 5.26-5.27.

use crate::error::{non_negative, positive, DynamicsError};

/// The current amplifier: gain, saturation and current-loop lag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Amplifier {
    gain: f64,
    max_current: f64,
    time_constant: f64,
}

impl Amplifier {
    /// Gain `g_amp` (A/V), saturation `I_max` (A), current-loop time constant `tau_a` (s, 0 = ideal).
    pub fn new(gain: f64, max_current: f64, time_constant: f64) -> Result<Self, DynamicsError> {
        Ok(Self {
            gain: positive("amplifier gain", gain)?,
            max_current: positive("maximum current", max_current)?,
            time_constant: non_negative("amplifier time constant", time_constant)?,
        })
    }
    /// `g_amp` (A/V).
    pub fn gain(&self) -> f64 {
        self.gain
    }
    /// `I_max` (A).
    pub fn max_current(&self) -> f64 {
        self.max_current
    }
    /// `tau_a` (s).
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }
    /// The commanded coil current for signal `v` (V): `sat(g_amp v, +-I_max)` (A).
    #[inline]
    pub fn command(&self, v: f64) -> f64 {
        let i = self.gain * v;
        if i.is_nan() {
            0.0
        } else {
            i.clamp(-self.max_current, self.max_current)
        }
    }
}

impl Default for Amplifier {
    /// 1 A/V, +-2.5 A (the thesis's current limits, section 6.1.2), an ideal current source
    /// (the thesis's current-mode amplifier). A current loop of finite bandwidth `tau_a > 0`
    /// costs integrator sub-steps of at most `tau_a / 2` while a controller runs.
    fn default() -> Self {
        Self {
            gain: 1.0,
            max_current: 2.5,
            time_constant: 0.0,
        }
    }
}

/// Eq 5.27: `V_pe = -k_pe (x - sat(x, x_max))`, keeping the stacks off their end stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penalty {
    gain: f64,
    limit: f64,
}

impl Penalty {
    /// `k_pe` (V/m, >= 0) and `x_max` (m, > 0).
    pub fn new(gain: f64, limit: f64) -> Result<Self, DynamicsError> {
        Ok(Self {
            gain: non_negative("penalty gain k_pe", gain)?,
            limit: positive("penalty limit x_max", limit)?,
        })
    }
    /// `k_pe` (V/m).
    pub fn gain(&self) -> f64 {
        self.gain
    }
    /// `x_max` (m).
    pub fn limit(&self) -> f64 {
        self.limit
    }
    /// `V_pe` (V) at relative displacement `x` (m).
    #[inline]
    pub fn signal(&self, x: f64) -> f64 {
        -self.gain * (x - x.clamp(-self.limit, self.limit))
    }
}

impl Default for Penalty {
    /// 500 V/m beyond 2 mm (0.5 A per mm with the default amplifier).
    fn default() -> Self {
        Self {
            gain: 500.0,
            limit: 2e-3,
        }
    }
}
