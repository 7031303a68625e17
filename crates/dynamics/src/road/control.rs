//! Semi-active control of the hybrid damper's load resistance `R_l(t)` (thesis section 4.1,
//! eq 4.1: `L_c dI/dt + (R_c + R_l) I = -k_v v`, the branch's force `f_e = k_v I`; section 7.1
//! names a closed loop on `R_l` as the next step).
//!
//! The converter sets the apparent load between `R_min` and `R_max`. At frequencies below the
//! electrical pole the branch is a damper of coefficient `c_e(R_l) = k_v^2 / (R_c + R_l)`, so a
//! law that asks for a damping coefficient `c` is realised by `R_l = k_v^2 / c - R_c`, clipped to
//! `[R_min, R_max]` (a request below `c_e(R_max)` gets `R_max`, above `c_e(R_min)` gets `R_min`).
//! The command is sampled at every integration step and held over it.
//!
//! | law | request |
//! | --- | --- |
//! | [`Fixed`] | `R_l` constant (the passive car) |
//! | [`SkyhookOnOff`] | `R_min` when `v_s (v_s - v_u) > 0`, else `R_max` |
//! | [`Skyhook`] | `c = c_sky v_s / (v_s - v_u)` when positive, else `R_max` |
//! | [`Groundhook`] | `c = -c_gnd v_u / (v_s - v_u)` when positive, else `R_max` |
//! | [`Hybrid`] | `c = (w c_sky v_s - (1 - w) c_gnd v_u) / (v_s - v_u)` when positive, else `R_max` |
//! | [`MaxPower`] | `R_l = R_c` (matched load, the most power at low frequency) while the running RMS of the body acceleration over `tau` stays below the bound, the [`Skyhook`] law above it |
//!
//! `v_s`, `v_u` are the absolute body and wheel velocities; the skyhook and groundhook request
//! the force of a damper to an inertial frame on the body (`-c_sky v_s`) or on the wheel.
//! Every law is passive (the load only dissipates), so no gain can destabilise the car; a gain
//! that is negative or not finite, a weight outside `[0, 1]` or a bound that is not positive is
//! refused by [`LoadController::check`], naming it.

use crate::error::{non_negative, positive, DynamicsError};

/// What a load controller sees at one sample (SI, from the static equilibrium).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadMeasurement {
    /// Time (s).
    pub time: f64,
    /// Body (sprung-mass) velocity `v_s` (m/s).
    pub body_velocity: f64,
    /// Wheel (unsprung-mass) velocity `v_u` (m/s).
    pub wheel_velocity: f64,
    /// Body acceleration (m/s^2).
    pub body_acceleration: f64,
    /// Suspension travel `x_s - x_u` (m, positive in extension).
    pub travel: f64,
    /// Coil current `I` (A).
    pub current: f64,
}

impl LoadMeasurement {
    /// Relative velocity `v_s - v_u` (m/s).
    pub fn relative_velocity(&self) -> f64 {
        self.body_velocity - self.wheel_velocity
    }
}

/// The electrical side a controller acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadLimits {
    /// Machine constant `k_v` (V s/m).
    pub machine_constant: f64,
    /// Coil resistance `R_c` (ohm).
    pub coil_resistance: f64,
    /// Smallest load the converter presents `R_min` (ohm).
    pub min: f64,
    /// Largest load `R_max` (ohm).
    pub max: f64,
}

impl LoadLimits {
    /// Checks `0 <= R_min <= R_max`, finite, `R_c > 0`, `k_v >= 0`.
    pub fn new(
        machine_constant: f64,
        coil_resistance: f64,
        min: f64,
        max: f64,
    ) -> Result<Self, DynamicsError> {
        non_negative("machine constant kv", machine_constant)?;
        positive("coil resistance rc", coil_resistance)?;
        non_negative("r_min_ohm", min)?;
        non_negative("r_max_ohm", max)?;
        if min > max {
            return Err(DynamicsError::Inconsistent(format!(
                "r_min_ohm {min} must not exceed r_max_ohm {max}"
            )));
        }
        Ok(Self {
            machine_constant,
            coil_resistance,
            min,
            max,
        })
    }

    /// `R_l` clipped to `[R_min, R_max]`.
    #[inline]
    pub fn clip(&self, r: f64) -> f64 {
        r.clamp(self.min, self.max)
    }

    /// The load that realises the damping request `c` (N s/m) at low frequency, clipped.
    #[inline]
    pub fn for_damping(&self, c: f64) -> f64 {
        let k2 = self.machine_constant * self.machine_constant;
        if c.is_nan() || c <= 0.0 || k2 == 0.0 {
            return self.max;
        }
        self.clip(k2 / c - self.coil_resistance)
    }
}

/// A sampled law for the load resistance. Its state lives in a slice the caller owns.
pub trait LoadController: Send + Sync {
    /// The name a command line uses.
    fn name(&self) -> &'static str;
    /// Number of state slots.
    fn state_len(&self) -> usize {
        0
    }
    /// The requested load `R_l` (ohm, before clipping) at a sample; advances `state` by `dt`.
    fn request(&self, state: &mut [f64], m: &LoadMeasurement, limits: &LoadLimits, dt: f64) -> f64;
    /// Checks the gains; the error names the bad one.
    fn check(&self) -> Result<(), DynamicsError> {
        Ok(())
    }
}

/// The passive car: `R_l` constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed {
    /// The load (ohm).
    pub load: f64,
}

impl LoadController for Fixed {
    fn name(&self) -> &'static str {
        "fixed"
    }
    fn request(&self, _: &mut [f64], _: &LoadMeasurement, _: &LoadLimits, _: f64) -> f64 {
        self.load
    }
    fn check(&self) -> Result<(), DynamicsError> {
        non_negative("rl_ohm", self.load).map(|_| ())
    }
}

/// On-off skyhook: the most damping when it opposes the body's absolute velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkyhookOnOff;

impl LoadController for SkyhookOnOff {
    fn name(&self) -> &'static str {
        "skyhook-onoff"
    }
    fn request(&self, _: &mut [f64], m: &LoadMeasurement, l: &LoadLimits, _: f64) -> f64 {
        if m.body_velocity * m.relative_velocity() > 0.0 {
            l.min
        } else {
            l.max
        }
    }
}

fn ratio_request(force_like: f64, relative_velocity: f64) -> f64 {
    if relative_velocity == 0.0 {
        0.0
    } else {
        force_like / relative_velocity
    }
}

/// Continuous skyhook, clipped to what the load can give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Skyhook {
    /// `c_sky` (N s/m).
    pub c_sky: f64,
}

impl LoadController for Skyhook {
    fn name(&self) -> &'static str {
        "skyhook"
    }
    fn request(&self, _: &mut [f64], m: &LoadMeasurement, l: &LoadLimits, _: f64) -> f64 {
        l.for_damping(ratio_request(
            self.c_sky * m.body_velocity,
            m.relative_velocity(),
        ))
    }
    fn check(&self) -> Result<(), DynamicsError> {
        non_negative("c_sky", self.c_sky).map(|_| ())
    }
}

/// Continuous groundhook (a damper from the wheel to the ground), clipped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groundhook {
    /// `c_gnd` (N s/m).
    pub c_ground: f64,
}

impl LoadController for Groundhook {
    fn name(&self) -> &'static str {
        "groundhook"
    }
    fn request(&self, _: &mut [f64], m: &LoadMeasurement, l: &LoadLimits, _: f64) -> f64 {
        l.for_damping(ratio_request(
            -self.c_ground * m.wheel_velocity,
            m.relative_velocity(),
        ))
    }
    fn check(&self) -> Result<(), DynamicsError> {
        non_negative("c_gnd", self.c_ground).map(|_| ())
    }
}

/// Skyhook and groundhook blended with a weight `w` (1: skyhook, 0: groundhook).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hybrid {
    /// `c_sky` (N s/m).
    pub c_sky: f64,
    /// `c_gnd` (N s/m).
    pub c_ground: f64,
    /// `w` in `[0, 1]`.
    pub weight: f64,
}

impl LoadController for Hybrid {
    fn name(&self) -> &'static str {
        "hybrid"
    }
    fn request(&self, _: &mut [f64], m: &LoadMeasurement, l: &LoadLimits, _: f64) -> f64 {
        let f = self.weight * self.c_sky * m.body_velocity
            - (1.0 - self.weight) * self.c_ground * m.wheel_velocity;
        l.for_damping(ratio_request(f, m.relative_velocity()))
    }
    fn check(&self) -> Result<(), DynamicsError> {
        non_negative("c_sky", self.c_sky)?;
        non_negative("c_gnd", self.c_ground)?;
        if !(0.0..=1.0).contains(&self.weight) {
            return Err(DynamicsError::BadParameter {
                name: "hybrid_weight",
                requirement: "in [0, 1]",
                value: self.weight,
            });
        }
        Ok(())
    }
}

/// The most harvested power (matched load `R_l = R_c`) while a running RMS of the body
/// acceleration over `tau` stays below `bound`; continuous skyhook while it exceeds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxPower {
    /// Comfort bound on the running RMS body acceleration (m/s^2).
    pub bound: f64,
    /// Averaging time constant `tau` of the running mean square (s).
    pub window: f64,
    /// The skyhook gain used above the bound (N s/m).
    pub c_sky: f64,
}

impl LoadController for MaxPower {
    fn name(&self) -> &'static str {
        "max-power"
    }
    fn state_len(&self) -> usize {
        1
    }
    fn request(&self, state: &mut [f64], m: &LoadMeasurement, l: &LoadLimits, dt: f64) -> f64 {
        // Exponentially weighted mean square, advanced exactly for a held sample.
        let decay = (-dt / self.window).exp();
        state[0] = decay * state[0] + (1.0 - decay) * m.body_acceleration * m.body_acceleration;
        if state[0].sqrt() <= self.bound {
            l.clip(l.coil_resistance)
        } else {
            Skyhook { c_sky: self.c_sky }.request(&mut [], m, l, dt)
        }
    }
    fn check(&self) -> Result<(), DynamicsError> {
        positive("comfort_bound_m_s2", self.bound)?;
        positive("comfort_window_s", self.window)?;
        non_negative("c_sky", self.c_sky)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> LoadLimits {
        LoadLimits::new(100.0, 10.0, 1.0, 1000.0).unwrap()
    }

    #[test]
    fn damping_requests_map_through_the_branch_coefficient() {
        let l = limits();
        // c = k_v^2 / (R_c + R_l): 10000 / (10 + 40) = 200 N s/m.
        assert!((l.for_damping(200.0) - 40.0).abs() < 1e-12);
        assert_eq!(l.for_damping(1e9), 1.0);
        assert_eq!(l.for_damping(1e-3), 1000.0);
        assert_eq!(l.for_damping(-5.0), 1000.0);
        assert!(LoadLimits::new(100.0, 10.0, 5.0, 1.0).is_err());
    }

    #[test]
    fn skyhook_and_groundhook_signs() {
        let l = limits();
        let m = LoadMeasurement {
            body_velocity: 0.1,
            wheel_velocity: -0.1,
            ..Default::default()
        };
        // Body moving up, suspension extending: skyhook damps (c = 1000 * 0.1 / 0.2 = 500).
        assert!((Skyhook { c_sky: 1000.0 }.request(&mut [], &m, &l, 1e-3) - 10.0).abs() < 1e-12);
        assert_eq!(SkyhookOnOff.request(&mut [], &m, &l, 1e-3), 1.0);
        // Wheel moving down while extending: groundhook damps too.
        assert!(Groundhook { c_ground: 1000.0 }.request(&mut [], &m, &l, 1e-3) < 1000.0);
        let h = Hybrid {
            c_sky: 1000.0,
            c_ground: 3.0,
            weight: 1.0,
        };
        assert_eq!(
            h.request(&mut [], &m, &l, 1e-3),
            Skyhook { c_sky: 1000.0 }.request(&mut [], &m, &l, 1e-3)
        );
        assert!(Hybrid { weight: 1.5, ..h }.check().is_err());
    }
}
