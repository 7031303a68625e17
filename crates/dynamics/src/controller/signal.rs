//! What a controller sees and the trait every sampled law implements.

use crate::error::DynamicsError;

/// What the controller sees at one sample (SI). Displacements are from the static equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Simulated time (s).
    pub time: f64,
    /// Top stack (mass) displacement `x_m` (m); 0 when the top is locked.
    pub mass_displacement: f64,
    /// Top stack velocity (m/s).
    pub mass_velocity: f64,
    /// Top stack acceleration (m/s^2).
    pub mass_acceleration: f64,
    /// Relative displacement top - bottom stack `x` (m, positive opening).
    pub relative_displacement: f64,
    /// Relative velocity (m/s).
    pub relative_velocity: f64,
    /// Gap of the top pair of stacks `z` (m).
    pub top_gap: f64,
    /// Force on the top stack from the isolator, `F = F_e + F_p + F_r` (N, up).
    pub force: f64,
    /// Its static value `F_st` (eq 5.31; N).
    pub static_force: f64,
    /// Base (bottom stack) acceleration (m/s^2).
    pub base_acceleration: f64,
}

impl Measurement {
    /// Number of measured signals in [`Measurement::to_array`] (time excluded).
    pub const LEN: usize = 9;

    /// The signals as an array, in field order without the time (for linearisation).
    pub fn to_array(&self) -> [f64; Self::LEN] {
        [
            self.mass_displacement,
            self.mass_velocity,
            self.mass_acceleration,
            self.relative_displacement,
            self.relative_velocity,
            self.top_gap,
            self.force,
            self.static_force,
            self.base_acceleration,
        ]
    }

    /// The inverse of [`Measurement::to_array`], at `time`.
    pub fn from_array(time: f64, v: &[f64; Self::LEN]) -> Self {
        Self {
            time,
            mass_displacement: v[0],
            mass_velocity: v[1],
            mass_acceleration: v[2],
            relative_displacement: v[3],
            relative_velocity: v[4],
            top_gap: v[5],
            force: v[6],
            static_force: v[7],
            base_acceleration: v[8],
        }
    }

    /// The dynamic force `F - F_st` (N).
    pub fn dynamic_force(&self) -> f64 {
        self.force - self.static_force
    }
}

/// Largest controller state (slots).
pub const MAX_CONTROLLER_STATES: usize = 8;

/// Which isolation case a controller is for (thesis section 1.3.2, figure 1.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, hevis_model::Choice)]
pub enum Case {
    /// Acceleration transmissibility `T_a`: a load mass on a moving base (figure 1.5a).
    #[choice(name = "accel")]
    Acceleration,
    /// Force transmissibility `T_f`: the top locked to a fixture, the base moving (figure 1.5b).
    Force,
}

/// A sampled feedback law. Its state lives in a slice the caller owns, so a controller is
/// shared freely between threads and a run is a pure function of its inputs.
pub trait Controller: Send + Sync {
    /// A short name (`pi`, `smc`, `pid`, `fl`).
    fn name(&self) -> &'static str;
    /// The case it is designed for.
    fn case(&self) -> Case;
    /// Number of state slots (at most [`MAX_CONTROLLER_STATES`]).
    fn state_len(&self) -> usize {
        0
    }
    /// Initialises the state from the first measurement.
    fn start(&self, state: &mut [f64], first: &Measurement) {
        let _ = first;
        state.fill(0.0);
    }
    /// The control signal `V` (V) at a sample; advances `state` by one sample of `dt` (s).
    fn control(&self, state: &mut [f64], measurement: &Measurement, dt: f64) -> f64;
    /// Whether the law is smooth, so that the linearised closed loop decides its stability
    /// (the sliding-mode laws are not).
    fn smooth(&self) -> bool {
        true
    }
    /// Conditions on the gains that do not need the plant (the twisting condition, surface
    /// constants); the error names the gain.
    fn check(&self) -> Result<(), DynamicsError> {
        Ok(())
    }
}

#[inline]
pub(super) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

pub(super) fn finite_gain(name: &'static str, value: f64) -> Result<f64, DynamicsError> {
    crate::error::finite(name, value)
}
