//! The printed laws of thesis section 5.4: eqs 5.28 (PI), 5.29-5.30 (twisting on the mass),
//! 5.32 (PID on the force), 5.33-5.34 (twisting on the force), 5.35-5.37 (feedback
//! linearisation). The module documentation of [`crate::controller`] gives the discrete forms
//! and the sign correction of eq 5.33.

use super::signal::{finite_gain, sign, Case, Controller, Measurement};
use crate::air_spring::AirSpring;
use crate::error::{positive, DynamicsError};
use crate::friction::Friction;
use crate::stack_force::CurveFit;

/// Eq 5.28: `V = -k_P a_m - k_I v_m` for acceleration transmissibility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerationPi {
    /// `k_P,a` (V s^2/m).
    pub kp: f64,
    /// `k_I,a` (V s/m).
    pub ki: f64,
}

impl Controller for AccelerationPi {
    fn name(&self) -> &'static str {
        "pi"
    }
    fn case(&self) -> Case {
        Case::Acceleration
    }
    fn control(&self, _state: &mut [f64], m: &Measurement, _dt: f64) -> f64 {
        -self.kp * m.mass_acceleration - self.ki * m.mass_velocity
    }
    fn check(&self) -> Result<(), DynamicsError> {
        finite_gain("kp_a", self.kp)?;
        finite_gain("ki_a", self.ki)?;
        Ok(())
    }
}

/// Eqs 5.29-5.30: twisting sliding mode on `s = gamma x_m + v_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerationTwisting {
    /// Surface constant `gamma` (1/s), positive.
    pub gamma: f64,
    /// `r1` (V), above `r2`.
    pub r1: f64,
    /// `r2` (V), positive.
    pub r2: f64,
}

impl Controller for AccelerationTwisting {
    fn name(&self) -> &'static str {
        "smc"
    }
    fn case(&self) -> Case {
        Case::Acceleration
    }
    fn control(&self, _state: &mut [f64], m: &Measurement, _dt: f64) -> f64 {
        let s = self.gamma * m.mass_displacement + m.mass_velocity;
        let ds = self.gamma * m.mass_velocity + m.mass_acceleration;
        -self.r1 * sign(s) - self.r2 * sign(ds)
    }
    fn smooth(&self) -> bool {
        false
    }
    fn check(&self) -> Result<(), DynamicsError> {
        twisting_check("gamma", self.gamma, "r1", self.r1, "r2", self.r2)
    }
}

pub(super) fn twisting_check(
    surface_name: &'static str,
    surface: f64,
    r1_name: &'static str,
    r1: f64,
    r2_name: &'static str,
    r2: f64,
) -> Result<(), DynamicsError> {
    if !(surface.is_finite() && surface > 0.0) {
        return Err(DynamicsError::Unstable(format!(
            "the sliding surface constant {surface_name} = {surface} must be positive (the surface is then a stable first-order motion)"
        )));
    }
    if !(r2.is_finite() && r1.is_finite() && r2 > 0.0 && r1 > r2) {
        return Err(DynamicsError::Unstable(format!(
            "the twisting algorithm converges only for {r1_name} > {r2_name} > 0, got {r1_name} = {r1}, {r2_name} = {r2}"
        )));
    }
    Ok(())
}

/// State slots of the force controllers: the error integral, the previous error.
pub(super) const INTEGRAL: usize = 0;
pub(super) const PREVIOUS: usize = 1;

/// The force controllers' start: the integral at zero, the previous error the first one.
pub(super) fn start_force_error(state: &mut [f64], first: &Measurement) {
    state.fill(0.0);
    state[PREVIOUS] = first.dynamic_force();
}

pub(super) fn advance_error(state: &mut [f64], e: f64, dt: f64) -> (f64, f64) {
    let integral = state[INTEGRAL] + e * dt;
    let rate = (e - state[PREVIOUS]) / dt;
    state[INTEGRAL] = integral;
    state[PREVIOUS] = e;
    (integral, rate)
}

/// Eq 5.32: PID on the dynamic force for force transmissibility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcePid {
    /// `k_P,f` (V/N).
    pub kp: f64,
    /// `k_I,f` (V/(N s)).
    pub ki: f64,
    /// `k_D,f` (V s/N).
    pub kd: f64,
}

impl ForcePid {
    fn law(&self, state: &mut [f64], m: &Measurement, dt: f64) -> f64 {
        let e = m.dynamic_force();
        let (integral, rate) = advance_error(state, e, dt);
        -self.kp * e - self.ki * integral - self.kd * rate
    }
}

impl Controller for ForcePid {
    fn name(&self) -> &'static str {
        "pid"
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
        self.law(state, m, dt)
    }
    fn check(&self) -> Result<(), DynamicsError> {
        finite_gain("kp_f", self.kp)?;
        finite_gain("ki_f", self.ki)?;
        finite_gain("kd_f", self.kd)?;
        Ok(())
    }
}

/// Eqs 5.33-5.34 (sign corrected, see the module documentation): twisting sliding mode on
/// `s = lambda int e dt + e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceTwisting {
    /// Surface constant `lambda` (1/s), positive.
    pub lambda: f64,
    /// `r3` (V), above `r4`.
    pub r3: f64,
    /// `r4` (V), positive.
    pub r4: f64,
}

impl Controller for ForceTwisting {
    fn name(&self) -> &'static str {
        "smc"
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
        let (integral, rate) = advance_error(state, e, dt);
        let s = self.lambda * integral + e;
        let ds = self.lambda * e + rate;
        -self.r3 * sign(s) - self.r4 * sign(ds)
    }
    fn smooth(&self) -> bool {
        false
    }
    fn check(&self) -> Result<(), DynamicsError> {
        twisting_check("lambda", self.lambda, "r3", self.r3, "r4", self.r4)
    }
}

/// Eqs 5.35-5.37: feedback linearisation plus the PID of eq 5.32.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedbackLinearization {
    /// The PID part.
    pub pid: ForcePid,
    /// The controller's force model (eqs 5.21-5.23).
    pub model: CurveFit,
    /// Its pneumatic model (eqs 5.24-5.25).
    pub air: AirSpring,
    /// Its friction model (eq 5.20).
    pub friction: Friction,
    /// The amplifier gain it divides `I_d` by (A/V).
    pub amplifier_gain: f64,
}

/// The feedback linearisation's pneumatic estimate `y`.
const ESTIMATE: usize = 2;

impl FeedbackLinearization {
    /// The desired current `I_d` of eq 5.36 (A) at measurement `m` with pneumatic estimate `y`.
    pub fn desired_current(&self, m: &Measurement, y: f64) -> f64 {
        let x = m.relative_displacement;
        let air = self.air.force(x, y);
        let friction = self.friction.force(m.relative_velocity);
        let gain = self.model.current_gain(m.top_gap);
        let needed = m.static_force - air - friction - self.model.zero_current_force(m.top_gap);
        if gain.abs() > 1e-9 {
            needed / gain
        } else {
            0.0
        }
    }
}

impl Controller for FeedbackLinearization {
    fn name(&self) -> &'static str {
        "fl"
    }
    fn case(&self) -> Case {
        Case::Force
    }
    fn state_len(&self) -> usize {
        3
    }
    fn start(&self, state: &mut [f64], first: &Measurement) {
        start_force_error(state, first);
        state[ESTIMATE] = self.air.settled_state(first.relative_displacement);
    }
    fn control(&self, state: &mut [f64], m: &Measurement, dt: f64) -> f64 {
        let y = state[ESTIMATE];
        let desired = self.desired_current(m, y);
        let pid = self.pid.law(state, m, dt);
        // Advance the pneumatic estimate exactly over the sample with x held.
        let rate = self.air.relaxation_rate();
        if rate > 0.0 {
            let target = self.air.settled_state(m.relative_displacement);
            let decay = (-rate * dt).exp();
            state[ESTIMATE] = target + (y - target) * decay;
        }
        desired / self.amplifier_gain + pid
    }
    fn check(&self) -> Result<(), DynamicsError> {
        self.pid.check()?;
        positive("amplifier gain", self.amplifier_gain)?;
        Ok(())
    }
}
