//! The isolator's active part: current amplifier, penalty function and controllers (thesis
//! section 5.4, eqs 5.26-5.37).
//!
//! # Signal chain (eq 5.26)
//! At every sample `t_k = k T_s` a [`Controller`] turns a [`Measurement`] into a control signal
//! `V` (V); the penalty `V_pe` of eq 5.27 ([`Penalty`]) is added, and the current amplifier
//! ([`Amplifier`]) commands the coil current `I = sat(g_amp (V + V_pe), +-I_max)`, held until
//! the next sample (zero-order hold), reached through a first-order current loop of time
//! constant `tau_a` (0: at once). Eq 5.26 writes the amplifier command as
//! `k_n g_amp (V + V_pe)` with `k_n = 2` the coils it feeds: with the coils in parallel the
//! amplifier's total current is `k_n` times the coil current, which is the current that enters
//! the force law, so here `g_amp` converts volts to coil amperes and `k_n` does not appear.
//! With the default `g_amp = 1 A/V` the control signals read directly as coil amperes.
//! With the controller off (`None` where a controller is taken) the command is zero, penalty
//! included, and the isolator is passive.
//!
//! # Controllers (each a pure function of its own state slice and the measurement)
//! | type | eq | law |
//! | --- | --- | --- |
//! | [`AccelerationPi`] | 5.28 | `V = -k_P a_m - k_I v_m` (absolute mass acceleration and velocity) |
//! | [`AccelerationTwisting`] | 5.29-5.30 | `s = gamma x_m + v_m`, `V = -r1 sign(s) - r2 sign(ds/dt)`, `ds/dt = gamma v_m + a_m` measured |
//! | [`ForcePid`] | 5.32 | `e = F - F_st`, `V = -k_P e - k_I int e dt - k_D de/dt` |
//! | [`ForceTwisting`] | 5.33-5.34 | `s = lambda int e dt + e`, `V = -r3 sign(s) - r4 sign(ds/dt)`, `ds/dt = lambda e + de/dt` |
//! | [`FeedbackLinearization`] | 5.35-5.37 | `V = I_d / g_amp - (PID of eq 5.32)`, `I_d = (F_st - F_p - F_r - F_e1(z)) / F_e2(z)` |
//! | [`ForceBoundaryLayer`] | not in the thesis | `V = -k sat(s / phi)` on eq 5.34's surface ([`smooth_sliding`]) |
//! | [`ForceSuperTwisting`] | not in the thesis | `V = -alpha sqrt(abs(sigma)) sign(sigma) + w`, `dw/dt = -beta sign(sigma)`, `sigma = int e dt` |
//!
//! Discrete forms (what a real-time target runs): `int e dt` by the rectangle rule
//! (`S_k = S_(k-1) + e_k T_s`), `de/dt` by the backward difference `(e_k - e_(k-1)) / T_s`,
//! `sign(0) = 0`. The feedback linearisation estimates `F_p` with its own copy of the pneumatic
//! model driven by the measured relative displacement (its state `y` advanced exactly over each
//! sample) and `F_r` from the measured relative velocity.
//!
//! # Signs (docs/thesis-corrections.md, eq 5.33)
//! Positive current raises the repulsion (docs/conventions.md), so negative feedback of a force or
//! an upward acceleration needs a negative sign. Eqs 5.28, 5.30 and 5.32 have it; eq 5.33 is
//! printed `V = +r3 sign(s) + r4 sign(ds/dt)`, which with positive `r3, r4` is positive feedback
//! against eq 5.32's sign. hevis uses `-r3 sign(s) - r4 sign(ds/dt)` with `r3 > r4 > 0`.
//! The twisting algorithm converges for `r1 > r2 > 0` (Levant's condition with a bounded
//! disturbance); [`Controller::check`] reports other gains as unstable.

mod amplifier;
mod laws;
mod signal;
pub mod smooth_sliding;

pub use amplifier::{Amplifier, Penalty};
pub use laws::{
    AccelerationPi, AccelerationTwisting, FeedbackLinearization, ForcePid, ForceTwisting,
};
pub use signal::{Case, Controller, Measurement, MAX_CONTROLLER_STATES};
pub use smooth_sliding::{ForceBoundaryLayer, ForceSuperTwisting};

/// The controllers by name, as the command line offers them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, hevis_model::Choice)]
pub enum ControllerKind {
    /// No control: the isolator is passive.
    Off,
    /// Eq 5.28 (acceleration case).
    Pi,
    /// Twisting sliding mode: eqs 5.29-5.30 (acceleration) or 5.33-5.34 (force).
    Smc,
    /// Eq 5.32 (force case).
    Pid,
    /// Feedback linearisation, eqs 5.35-5.37 (force case).
    Fl,
    /// Sliding mode with a boundary layer on eq 5.34's surface (force case; not in the thesis).
    #[choice(name = "smc-bl")]
    SmcBl,
    /// Super-twisting sliding mode on the force error's integral (force case; not in the thesis).
    #[choice(name = "smc-st")]
    SmcSt,
}

impl ControllerKind {
    /// Every kind, in command-line order.
    pub const ALL: [ControllerKind; 7] = [
        ControllerKind::Off,
        ControllerKind::Pi,
        ControllerKind::Smc,
        ControllerKind::Pid,
        ControllerKind::Fl,
        ControllerKind::SmcBl,
        ControllerKind::SmcSt,
    ];

    /// `off`, `pi`, `smc`, `pid`, `fl`, `smc-bl`, `smc-st`.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerKind::Off => "off",
            ControllerKind::Pi => "pi",
            ControllerKind::Smc => "smc",
            ControllerKind::Pid => "pid",
            ControllerKind::Fl => "fl",
            ControllerKind::SmcBl => "smc-bl",
            ControllerKind::SmcSt => "smc-st",
        }
    }

    /// Whether the kind exists for `case` (the thesis designs PI for `T_a` and PID, FL for
    /// `T_f`; sliding mode and off for both; the continuous sliding modes are for `T_f`).
    pub fn fits(&self, case: Case) -> bool {
        match self {
            ControllerKind::Off | ControllerKind::Smc => true,
            ControllerKind::Pi => case == Case::Acceleration,
            ControllerKind::Pid
            | ControllerKind::Fl
            | ControllerKind::SmcBl
            | ControllerKind::SmcSt => case == Case::Force,
        }
    }
}

/// Every controller gain, with hevis's defaults (tuned on the default isolator at 1 kHz; see
/// the crate README for the reductions they reach beside the thesis's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// PI, `k_P,a` (V s^2/m).
    pub kp_a: f64,
    /// PI, `k_I,a` (V s/m).
    pub ki_a: f64,
    /// Acceleration sliding surface `gamma` (1/s).
    pub gamma: f64,
    /// Acceleration twisting `r1` (V).
    pub r1: f64,
    /// Acceleration twisting `r2` (V).
    pub r2: f64,
    /// PID and FL, `k_P,f` (V/N).
    pub kp_f: f64,
    /// PID and FL, `k_I,f` (V/(N s)).
    pub ki_f: f64,
    /// PID and FL, `k_D,f` (V s/N).
    pub kd_f: f64,
    /// Force sliding surface `lambda` (1/s).
    pub lambda: f64,
    /// Force twisting `r3` (V).
    pub r3: f64,
    /// Force twisting `r4` (V).
    pub r4: f64,
    /// Boundary-layer sliding mode, switching amplitude `k` (V); its surface is `lambda`'s.
    pub k_bl: f64,
    /// Boundary-layer sliding mode, layer width `phi` (N).
    pub phi_bl: f64,
    /// Super-twisting `alpha` (V / sqrt(N s)).
    pub alpha_st: f64,
    /// Super-twisting `beta` (V/s).
    pub beta_st: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            kp_a: 0.01,
            ki_a: 5.0,
            gamma: 5.0,
            r1: 0.03,
            r2: 0.015,
            kp_f: 0.001,
            ki_f: 3.0,
            kd_f: 0.0,
            lambda: 1000.0,
            r3: 0.06,
            r4: 0.02,
            k_bl: 0.5,
            phi_bl: 500.0,
            alpha_st: 0.5,
            beta_st: 20.0,
        }
    }
}

/// A configured controller of any kind (no allocation, so sweeps build one per point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyController {
    /// Eq 5.28.
    Pi(AccelerationPi),
    /// Eqs 5.29-5.30.
    AccelerationSmc(AccelerationTwisting),
    /// Eq 5.32.
    Pid(ForcePid),
    /// Eqs 5.33-5.34.
    ForceSmc(ForceTwisting),
    /// Eqs 5.35-5.37.
    Fl(FeedbackLinearization),
    /// Boundary-layer sliding mode on the force.
    ForceBoundaryLayer(ForceBoundaryLayer),
    /// Super-twisting on the force.
    ForceSuperTwisting(ForceSuperTwisting),
}

impl AnyController {
    /// The controller as a trait object.
    pub fn as_dyn(&self) -> &dyn Controller {
        match self {
            AnyController::Pi(c) => c,
            AnyController::AccelerationSmc(c) => c,
            AnyController::Pid(c) => c,
            AnyController::ForceSmc(c) => c,
            AnyController::Fl(c) => c,
            AnyController::ForceBoundaryLayer(c) => c,
            AnyController::ForceSuperTwisting(c) => c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplifier_saturates_and_penalty_acts_beyond_the_limit() {
        let amp = Amplifier::new(2.0, 1.5, 0.0).expect("amplifier");
        assert_eq!(amp.command(0.5), 1.0);
        assert_eq!(amp.command(10.0), 1.5);
        assert_eq!(amp.command(-10.0), -1.5);
        assert_eq!(amp.command(f64::NAN), 0.0);
        let pe = Penalty::new(500.0, 2e-3).expect("penalty");
        assert_eq!(pe.signal(1.9e-3), 0.0);
        assert!((pe.signal(3e-3) + 0.5).abs() < 1e-12);
        assert!((pe.signal(-3e-3) - 0.5).abs() < 1e-12);
        assert!(Amplifier::new(0.0, 1.0, 0.0).is_err());
        assert!(Penalty::new(1.0, 0.0).is_err());
    }

    #[test]
    fn pid_runs_the_rectangle_rule_and_the_backward_difference() {
        let pid = ForcePid {
            kp: 2.0,
            ki: 3.0,
            kd: 5.0,
        };
        let mut state = [0.0; 2];
        let at = |f: f64| Measurement {
            force: f,
            static_force: 100.0,
            ..Default::default()
        };
        pid.start(&mut state, &at(100.0));
        let dt = 0.01;
        // e = 1, 3: S = 0.01, 0.04; de/dt = 100, 200.
        let v1 = pid.control(&mut state, &at(101.0), dt);
        assert!((v1 - (-2.0 - 3.0 * 0.01 - 5.0 * 100.0)).abs() < 1e-12);
        let v2 = pid.control(&mut state, &at(103.0), dt);
        assert!((v2 - (-6.0 - 3.0 * 0.04 - 5.0 * 200.0)).abs() < 1e-9);
    }

    #[test]
    fn twisting_signs_follow_the_surface() {
        let smc = AccelerationTwisting {
            gamma: 10.0,
            r1: 0.3,
            r2: 0.1,
        };
        let m = Measurement {
            mass_displacement: 1e-3,
            mass_velocity: 0.0,
            mass_acceleration: 1.0,
            ..Default::default()
        };
        // s = 0.01 > 0, ds = 1 > 0: full negative push.
        assert!((smc.control(&mut [], &m, 1e-3) + 0.4).abs() < 1e-15);
        let m = Measurement {
            mass_acceleration: -1.0,
            ..m
        };
        assert!((smc.control(&mut [], &m, 1e-3) + 0.2).abs() < 1e-15);
        assert!(smc.check().is_ok());
        assert!(AccelerationTwisting { r2: 0.3, ..smc }.check().is_err());
        assert!(AccelerationTwisting { gamma: 0.0, ..smc }.check().is_err());
    }
}
