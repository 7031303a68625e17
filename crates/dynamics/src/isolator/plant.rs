//! [`Isolator`], a validated isolator at its static equilibrium: the checks of its parameters, the
//! equilibrium found from the top pair down on the falling branch of the force law, the plant's
//! state derivatives and outputs ([`Isolator::evaluate`]), the controller's measurement, and the
//! controllers built for its case ([`Isolator::controller`]).

use super::params::IsolatorParams;
use crate::air_spring::AirSpring;
use crate::controller::{
    AccelerationPi, AccelerationTwisting, AnyController, Case, Controller, ControllerKind,
    FeedbackLinearization, ForceBoundaryLayer, ForcePid, ForceSuperTwisting, ForceTwisting, Gains,
    Measurement,
};
use crate::error::{finite, non_negative, positive, DynamicsError};
use crate::stack_force::CurveFit;

/// Most stacks in one column.
pub const MAX_STACKS: usize = 16;

/// The plant's algebraic outputs at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantOutputs {
    /// Top stack absolute acceleration (m/s^2); 0 with the top locked.
    pub mass_acceleration: f64,
    /// Force on the top stack from the isolator `F_e + F_p + F_r` (N).
    pub force: f64,
    /// The coil current (A).
    pub current: f64,
    /// The smallest gap in the column (m).
    pub min_gap: f64,
    /// Gap of the top pair (m).
    pub top_gap: f64,
    /// `x = x_n - x_1` (m).
    pub relative_displacement: f64,
    /// Its rate (m/s).
    pub relative_velocity: f64,
    /// Top stack displacement (m).
    pub mass_displacement: f64,
    /// Top stack velocity (m/s).
    pub mass_velocity: f64,
}

/// A validated isolator at its static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Isolator {
    pub(super) params: IsolatorParams,
    air: AirSpring,
    gaps: [f64; MAX_STACKS],
    pair_forces: [f64; MAX_STACKS],
    masses: [f64; MAX_STACKS],
    static_force: f64,
    moving: usize,
    pub(super) plant_len: usize,
    air_index: Option<usize>,
    pub(super) current_index: Option<usize>,
    fastest_rate: f64,
}

impl Isolator {
    /// Validates `params` and finds the static equilibrium.
    pub fn new(params: IsolatorParams) -> Result<Self, DynamicsError> {
        let p = &params;
        if !(2..=MAX_STACKS).contains(&p.stacks) {
            return Err(DynamicsError::BadCount {
                name: "stacks",
                requirement: "from 2 to 16",
                value: p.stacks,
            });
        }
        positive("stack mass", p.stack_mass)?;
        non_negative("load mass", p.load_mass)?;
        finite("external force", p.external_force)?;
        positive("gravity", p.gravity)?;
        positive("sample period", p.sample_period)?;
        if p.case == Case::Force {
            positive("locked gap", p.locked_gap)?;
        }
        let air = AirSpring::from_params(&p.pneumatic, p.tank)?;
        let n = p.stacks;
        let model = &p.force_model;
        let mut gaps = [0.0; MAX_STACKS];
        let mut pair_forces = [0.0; MAX_STACKS];
        let mut masses = [0.0; MAX_STACKS];
        let top_mass = p.stack_mass
            + if p.case == Case::Acceleration {
                p.load_mass
            } else {
                0.0
            };
        for (j, m) in masses.iter_mut().enumerate().take(n).skip(1) {
            *m = if j == n - 1 { top_mass } else { p.stack_mass };
        }
        // The top pair first.
        let top_pair = n - 2;
        match p.case {
            Case::Acceleration => {
                let needed = top_mass * p.gravity - air.static_force() - p.external_force;
                gaps[top_pair] = model.gap_for_force(needed).ok_or_else(|| {
                    DynamicsError::NoEquilibrium(format!(
                        "the top pair must carry {needed} N ((stack + load) g - F_n0 - F_ext), which the force law's falling branch (stiffness > 0, gap > 0) never gives; the zero-current force there spans down to {} N",
                        branch_minimum(model)
                    ))
                })?;
                pair_forces[top_pair] = needed;
            }
            Case::Force => {
                let z = p.locked_gap;
                if model.stiffness(z) <= 0.0 {
                    return Err(DynamicsError::NoEquilibrium(format!(
                        "the locked gap {z} m lies past the force law's minimum (its magnetic stiffness {} N/m is not positive)",
                        model.stiffness(z)
                    )));
                }
                gaps[top_pair] = z;
                pair_forces[top_pair] = model.zero_current_force(z);
            }
        }
        for pair in (0..top_pair).rev() {
            // Stack pair + 1 sits between pair and pair + 1.
            let needed = pair_forces[pair + 1] + masses[pair + 1] * p.gravity;
            gaps[pair] = model.gap_for_force(needed).ok_or_else(|| {
                DynamicsError::NoEquilibrium(format!(
                    "pair {} (stacks {} and {}) must carry {needed} N, beyond the force law's falling branch",
                    pair + 1,
                    pair + 1,
                    pair + 2
                ))
            })?;
            pair_forces[pair] = needed;
        }
        let static_force = pair_forces[top_pair] + air.static_force();
        let moving = match p.case {
            Case::Acceleration => n - 1,
            Case::Force => n - 2,
        };
        let mut plant_len = 2 * moving;
        let air_index = (air.state_len() == 1).then(|| {
            plant_len += 1;
            plant_len - 1
        });
        let current_index = (p.amplifier.time_constant() > 0.0).then(|| {
            plant_len += 1;
            plant_len - 1
        });
        // A bound on the fastest rate of the plant, for the step size.
        let friction_rate =
            p.friction.viscous() + p.friction.coulomb() / p.friction.velocity_scale();
        // The current loop is integrated in closed form (see `Runner`), so it sets no step.
        let mut fastest: f64 = air.relaxation_rate();
        for j in 1..n {
            let moves = p.case == Case::Acceleration || j < n - 1;
            if !moves {
                continue;
            }
            let mut k = model.stiffness(gaps[j - 1]).abs();
            if j < n - 1 {
                k += model.stiffness(gaps[j]).abs();
            } else {
                k += air.high_frequency_stiffness().abs();
            }
            fastest = fastest
                .max((k / masses[j]).sqrt())
                .max(friction_rate / masses[j]);
        }
        Ok(Self {
            params,
            air,
            gaps,
            pair_forces,
            masses,
            static_force,
            moving,
            plant_len,
            air_index,
            current_index,
            fastest_rate: fastest,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &IsolatorParams {
        &self.params
    }

    /// The pneumatic spring.
    pub fn air_spring(&self) -> &AirSpring {
        &self.air
    }

    /// Static gaps of the pairs, bottom first (m).
    pub fn static_gaps(&self) -> &[f64] {
        &self.gaps[..self.params.stacks - 1]
    }

    /// Static forces of the pairs, bottom first (N).
    pub fn static_pair_forces(&self) -> &[f64] {
        &self.pair_forces[..self.params.stacks - 1]
    }

    /// `F_st`: the force on the top stack from the isolator at rest (eq 5.31; N).
    pub fn static_force(&self) -> f64 {
        self.static_force
    }

    /// Number of plant states.
    pub fn plant_len(&self) -> usize {
        self.plant_len
    }

    /// Number of moving stacks.
    pub fn moving_stacks(&self) -> usize {
        self.moving
    }

    /// Index of the pneumatic state, if the tank is connected.
    pub fn air_index(&self) -> Option<usize> {
        self.air_index
    }

    /// Index of the coil-current state, if the amplifier has a lag.
    pub fn current_index(&self) -> Option<usize> {
        self.current_index
    }

    /// Masses of the moving stacks, bottom first (kg; the top's includes the load).
    pub fn moving_masses(&self) -> Vec<f64> {
        let first = 1;
        (first..first + self.moving)
            .map(|j| self.masses[j])
            .collect()
    }

    /// The bound on the plant's fastest rate used for the step size (1/s).
    pub fn fastest_rate(&self) -> f64 {
        self.fastest_rate
    }

    /// A controller for this isolator must be for its case.
    pub fn check_case(&self, controller: &dyn Controller) -> Result<(), DynamicsError> {
        if controller.case() != self.params.case {
            return Err(DynamicsError::Inconsistent(format!(
                "controller {} is for {} transmissibility, the isolator is set up for {}",
                controller.name(),
                case_name(controller.case()),
                case_name(self.params.case)
            )));
        }
        Ok(())
    }

    /// State derivatives and outputs at time-independent inputs: base `[x, v, a]`, plant
    /// `state`, commanded current `command` (A). `rates` has [`Isolator::plant_len`] slots.
    pub fn evaluate(
        &self,
        base: [f64; 3],
        state: &[f64],
        command: f64,
        rates: &mut [f64],
    ) -> PlantOutputs {
        let current = match self.current_index {
            Some(i) => state[i],
            None => command,
        };
        self.evaluate_with_current(base, state, current, command, rates)
    }

    /// [`Isolator::evaluate`] with the coil current given (the integrator knows it in closed
    /// form between samples), whatever the current state slot holds.
    pub(super) fn evaluate_with_current(
        &self,
        base: [f64; 3],
        state: &[f64],
        current: f64,
        command: f64,
        rates: &mut [f64],
    ) -> PlantOutputs {
        let p = &self.params;
        let n = p.stacks;
        let mut pos = [0.0; MAX_STACKS];
        let mut vel = [0.0; MAX_STACKS];
        pos[0] = base[0];
        vel[0] = base[1];
        for j in 0..self.moving {
            pos[j + 1] = state[2 * j];
            vel[j + 1] = state[2 * j + 1];
        }
        // A locked top stays at 0 (pos and vel are zero-filled).
        let model = &p.force_model;
        let mut pair = [0.0; MAX_STACKS];
        let mut min_gap = f64::INFINITY;
        for i in 0..n - 1 {
            let z = self.gaps[i] + pos[i + 1] - pos[i];
            min_gap = min_gap.min(z);
            pair[i] = model.force(z, current);
        }
        let x = pos[n - 1] - pos[0];
        let v = vel[n - 1] - vel[0];
        let y = self.air_index.map_or(0.0, |i| state[i]);
        let air = self.air.force(x, y);
        if let Some(i) = self.air_index {
            rates[i] = self.air.rate(x, y);
        }
        if let Some(i) = self.current_index {
            rates[i] = (command - current) / p.amplifier.time_constant();
        }
        let mut top_acceleration = 0.0;
        for j in 0..self.moving {
            let stack = j + 1;
            let mut f = pair[stack - 1] + p.friction.force(vel[stack] - vel[0])
                - self.masses[stack] * p.gravity;
            if stack < n - 1 {
                f -= pair[stack];
            } else {
                f += air + p.external_force;
            }
            let a = f / self.masses[stack];
            rates[2 * j] = vel[stack];
            rates[2 * j + 1] = a;
            if stack == n - 1 {
                top_acceleration = a;
            }
        }
        let force = pair[n - 2] + air + p.friction.force(v);
        PlantOutputs {
            mass_acceleration: top_acceleration,
            force,
            current,
            min_gap,
            top_gap: self.gaps[n - 2] + pos[n - 1] - pos[n - 2],
            relative_displacement: x,
            relative_velocity: v,
            mass_displacement: pos[n - 1],
            mass_velocity: vel[n - 1],
        }
    }

    /// The measurement the controller gets from `outputs` at time `t` with base `base`.
    pub fn measurement(&self, t: f64, base: [f64; 3], o: &PlantOutputs) -> Measurement {
        Measurement {
            time: t,
            mass_displacement: o.mass_displacement,
            mass_velocity: o.mass_velocity,
            mass_acceleration: o.mass_acceleration,
            relative_displacement: o.relative_displacement,
            relative_velocity: o.relative_velocity,
            top_gap: o.top_gap,
            force: o.force,
            static_force: self.static_force,
            base_acceleration: base[2],
        }
    }

    /// The output whose transmissibility is measured: `a_n` (case `T_a`) or `F - F_st` (`T_f`).
    #[inline]
    pub fn output(&self, o: &PlantOutputs) -> f64 {
        match self.params.case {
            Case::Acceleration => o.mass_acceleration,
            Case::Force => o.force - self.static_force,
        }
    }

    /// RK4 sub-steps per sample for a motion whose highest frequency is `f` (Hz).
    pub fn substeps(&self, highest_frequency: f64) -> usize {
        let ts = self.params.sample_period;
        let by_excitation = 1.0 / (128.0 * highest_frequency);
        let by_plant = 0.5 / self.fastest_rate.max(1e-300);
        let h = by_excitation.min(by_plant);
        ((ts / h).ceil() as usize).max(1)
    }
}

/// The smallest force on the falling branch of the force law's `F_e1` at a positive gap.
fn branch_minimum(model: &CurveFit) -> f64 {
    if model.a > 0.0 {
        let vertex = -model.b / (2.0 * model.a);
        if vertex > 0.0 {
            return model.zero_current_force(vertex);
        }
    }
    f64::NEG_INFINITY
}

/// `"acceleration"` or `"force"`.
pub fn case_name(case: Case) -> &'static str {
    match case {
        Case::Acceleration => "acceleration",
        Case::Force => "force",
    }
}

impl Isolator {
    /// The controller `kind` with `gains` for this isolator's case (`None` for
    /// [`ControllerKind::Off`]); the feedback linearisation gets this isolator's own force,
    /// pneumatic and friction models and amplifier gain.
    pub fn controller(
        &self,
        kind: ControllerKind,
        gains: &Gains,
    ) -> Result<Option<AnyController>, DynamicsError> {
        let case = self.params.case;
        if !kind.fits(case) {
            let hint = match case {
                Case::Acceleration => "off, pi or smc",
                Case::Force => "off, pid, smc, fl, smc-bl or smc-st",
            };
            return Err(DynamicsError::Inconsistent(format!(
                "controller {} is not defined for {} transmissibility (use {hint})",
                kind.name(),
                case_name(case)
            )));
        }
        let pid = ForcePid {
            kp: gains.kp_f,
            ki: gains.ki_f,
            kd: gains.kd_f,
        };
        Ok(match (kind, case) {
            (ControllerKind::Off, _) => None,
            (ControllerKind::Pi, _) => Some(AnyController::Pi(AccelerationPi {
                kp: gains.kp_a,
                ki: gains.ki_a,
            })),
            (ControllerKind::Smc, Case::Acceleration) => {
                Some(AnyController::AccelerationSmc(AccelerationTwisting {
                    gamma: gains.gamma,
                    r1: gains.r1,
                    r2: gains.r2,
                }))
            }
            (ControllerKind::Smc, Case::Force) => Some(AnyController::ForceSmc(ForceTwisting {
                lambda: gains.lambda,
                r3: gains.r3,
                r4: gains.r4,
            })),
            (ControllerKind::SmcBl, _) => {
                Some(AnyController::ForceBoundaryLayer(ForceBoundaryLayer {
                    lambda: gains.lambda,
                    gain: gains.k_bl,
                    width: gains.phi_bl,
                }))
            }
            (ControllerKind::SmcSt, _) => {
                Some(AnyController::ForceSuperTwisting(ForceSuperTwisting {
                    alpha: gains.alpha_st,
                    beta: gains.beta_st,
                }))
            }
            (ControllerKind::Pid, _) => Some(AnyController::Pid(pid)),
            (ControllerKind::Fl, _) => Some(AnyController::Fl(FeedbackLinearization {
                pid,
                model: self.params.force_model,
                air: self.air,
                friction: self.params.friction,
                amplifier_gain: self.params.amplifier.gain(),
            })),
        })
    }
}
