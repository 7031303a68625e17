//! The suspension design problem of thesis eq 4.18: minimise `(f1, f2, -power)` over
//! `v = (k_s, c_s, R_c, k_v)` within box bounds, the other parameters and the conditions fixed.
//! It implements [`hevis_optimize::Problem`], so `hevis_optimize::nsga2` optimises it.

use hevis_optimize::{Problem, Violation};

use crate::error::SuspensionError;
use crate::objectives::unit_variances_band;
use crate::params::{Conditions, QuarterCar};

/// Thesis section 4.3.1 bounds for `(k_s, c_s, R_c, k_v)`: lower.
pub const THESIS_LOWER: [f64; 4] = [4000.0, 100.0, 4.0, 18.0];
/// Thesis section 4.3.1 bounds for `(k_s, c_s, R_c, k_v)`: upper.
pub const THESIS_UPPER: [f64; 4] = [30000.0, 3000.0, 50.0, 300.0];

/// Minimise `[ride_comfort, road_holding, -power]` over `(k_s, c_s, R_c, k_v)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionProblem {
    /// The car whose other parameters stay fixed (its design variables are overwritten).
    pub base: QuarterCar,
    /// Speed, road and band of the objectives.
    pub conditions: Conditions,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl SuspensionProblem {
    /// A problem with validated base car, conditions and bounds.
    pub fn new(
        base: QuarterCar,
        conditions: Conditions,
        lower: [f64; 4],
        upper: [f64; 4],
    ) -> Result<Self, SuspensionError> {
        conditions.validate()?;
        for (index, (&l, &u)) in lower.iter().zip(&upper).enumerate() {
            if !(l.is_finite() && u.is_finite() && l < u) {
                return Err(SuspensionError::BadBounds {
                    index,
                    lower: l,
                    upper: u,
                });
            }
        }
        // The lower corner holds the smallest stiffness, damping, resistance and machine
        // constant: if it is valid (positive, and damped so that it is stable), every design in
        // the box is.
        base.validate()?;
        QuarterCar {
            spring_stiffness: lower[0],
            hydraulic_damping: lower[1],
            coil_resistance: lower[2],
            machine_constant: lower[3],
            ..base
        }
        .validate()?;
        Ok(Self {
            base,
            conditions,
            lower: lower.to_vec(),
            upper: upper.to_vec(),
        })
    }

    /// The thesis's problem: default car, bounds of section 4.3.1, the given conditions.
    pub fn thesis(conditions: Conditions) -> Result<Self, SuspensionError> {
        Self::new(
            QuarterCar::default(),
            conditions,
            THESIS_LOWER,
            THESIS_UPPER,
        )
    }

    /// The car for design `x = (k_s, c_s, R_c, k_v)` (exactly four values).
    pub fn car(&self, x: &[f64]) -> Result<QuarterCar, SuspensionError> {
        let &[k_s, c_s, r_c, k_v] = x else {
            return Err(SuspensionError::LengthMismatch {
                name: "suspension design vector (k_s, c_s, R_c, k_v)",
                expected: 4,
                got: x.len(),
            });
        };
        Ok(QuarterCar {
            spring_stiffness: k_s,
            hydraulic_damping: c_s,
            coil_resistance: r_c,
            machine_constant: k_v,
            ..self.base
        })
    }
}

impl Problem for SuspensionProblem {
    type Error = SuspensionError;
    fn n_obj(&self) -> usize {
        3
    }
    fn lower_bounds(&self) -> &[f64] {
        &self.lower
    }
    fn upper_bounds(&self) -> &[f64] {
        &self.upper
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, SuspensionError> {
        let car = self.car(x)?;
        car.validate()?;
        let unit = unit_variances_band(&car, &self.conditions.band)?;
        let o = unit.objectives(&car, self.conditions.velocity_intensity());
        f[0] = o.ride_comfort;
        f[1] = o.road_holding;
        f[2] = -o.power;
        Ok(Violation::NONE)
    }
}
