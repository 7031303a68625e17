//! Harmonic (sinusoidal-stroke) simulation of any [`ForceElement`], with the force loops and the
//! first-harmonic quantities a damper or spring is judged by.
//!
//! The element is driven by `x(t) = X sin(omega t)`, `v(t) = X omega cos(omega t)` from rest
//! (its [`ForceElement::initial_state`]), for `settle_cycles` cycles to let the start-up transient
//! decay and then `recorded_cycles` cycles that are sampled. Beside the element's states the
//! integrated system carries three quadratures per cycle, `int F dt`, `int F cos(wt) dt`,
//! `int F sin(wt) dt` (of `F` less its value at rest, and under the integrator's error control
//! from the second cycle on), which give to integrator tolerance, not to sampling:
//!
//! - the mean force `F_0 = (1/T) int F dt`;
//! - the first-harmonic force `F^ = (2/T) int F e^{-i w t} dt`, with `F ~ F_0 + Re(F^ e^{iwt})`;
//! - the dynamic stiffness `K = -F^ / X^` with `X^ = -i X` (so a spring `F = -k x` has `K = k`
//!   and a damper `F = -c v` has `K = i w c`);
//! - the energy dissipated per cycle `W = -oint F dx = pi X^2 Im K`, and the equivalent damping
//!   `c_eq = W / (pi w X^2)` (the thesis's energy-per-cycle definition). Only the first harmonic
//!   of `F` does work on a sinusoidal stroke, so these are exact for nonlinear elements too.

use nalgebra::{Complex, SVector};

use crate::element::ForceElement;
use crate::error::{positive, HydraulicsError};
use crate::ode::{DormandPrince45, IntegrationStats, Integrator, OdeSystem, Tolerances, TrBdf2};

/// A sinusoidal stroke `x(t) = amplitude sin(2 pi frequency t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    amplitude: f64,
    frequency: f64,
}

impl Harmonic {
    /// A stroke of `amplitude` (m, zero-to-peak) at `frequency` (Hz); both positive and finite.
    pub fn new(amplitude: f64, frequency: f64) -> Result<Self, HydraulicsError> {
        Ok(Self {
            amplitude: positive("amplitude", amplitude)?,
            frequency: positive("frequency", frequency)?,
        })
    }
    /// Zero-to-peak amplitude (m).
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }
    /// Frequency (Hz).
    pub fn frequency(&self) -> f64 {
        self.frequency
    }
    /// Angular frequency (rad/s).
    pub fn angular_frequency(&self) -> f64 {
        2.0 * core::f64::consts::PI * self.frequency
    }
    /// Period (s).
    pub fn period(&self) -> f64 {
        1.0 / self.frequency
    }
    /// Displacement at `t` (m).
    pub fn displacement(&self, t: f64) -> f64 {
        self.amplitude * (self.angular_frequency() * t).sin()
    }
    /// Velocity at `t` (m/s).
    pub fn velocity(&self, t: f64) -> f64 {
        let w = self.angular_frequency();
        self.amplitude * w * (w * t).cos()
    }
}

/// Which integrator advances the element's states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// TR-BDF2, implicit and L-stable: the choice for the stiff hydraulic damper.
    #[default]
    TrBdf2,
    /// Dormand-Prince 5(4), explicit: the reference for step counts.
    DormandPrince45,
}

/// How a harmonic simulation is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicOptions {
    /// Cycles simulated and discarded before recording (start-up transient).
    pub settle_cycles: usize,
    /// Cycles recorded (sampled, and averaged for the first-harmonic quantities); at least 1.
    pub recorded_cycles: usize,
    /// Samples per recorded cycle (uniform in time); at least 4.
    pub samples_per_cycle: usize,
    /// Relative tolerance of the integrator; each state's absolute tolerance is this times the
    /// element's [`ForceElement::state_scale`].
    pub relative_tolerance: f64,
    /// Largest step as a fraction of the period (keeps the sampled loop accurate).
    pub max_step_fraction: f64,
    /// Integrator.
    pub method: Method,
    /// Step budget per cycle.
    pub max_steps_per_cycle: usize,
}

impl Default for HarmonicOptions {
    fn default() -> Self {
        Self {
            settle_cycles: 3,
            recorded_cycles: 1,
            samples_per_cycle: 200,
            relative_tolerance: 1e-6,
            max_step_fraction: 1.0 / 32.0,
            method: Method::TrBdf2,
            max_steps_per_cycle: 2_000_000,
        }
    }
}

impl HarmonicOptions {
    fn validate(&self) -> Result<(), HydraulicsError> {
        if self.recorded_cycles == 0 {
            return Err(HydraulicsError::BadParameter {
                name: "recorded_cycles",
                requirement: "at least 1",
                value: 0.0,
            });
        }
        if self.samples_per_cycle < 4 {
            return Err(HydraulicsError::BadParameter {
                name: "samples_per_cycle",
                requirement: "at least 4",
                value: self.samples_per_cycle as f64,
            });
        }
        positive("relative_tolerance", self.relative_tolerance)?;
        positive("max_step_fraction", self.max_step_fraction)?;
        if self.max_steps_per_cycle == 0 {
            return Err(HydraulicsError::BadParameter {
                name: "max_steps_per_cycle",
                requirement: "at least 1",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// One sample of a recorded cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Simulated time (s).
    pub time: f64,
    /// Displacement (m, positive in extension).
    pub displacement: f64,
    /// Velocity (m/s).
    pub velocity: f64,
    /// Force on the upper terminal along +z (N).
    pub force: f64,
}

/// The first-harmonic summary of one simulated cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleSummary {
    /// Mean force over the cycle (N).
    pub mean_force: f64,
    /// First-harmonic force `F^` (N), `F ~ F_0 + Re(F^ e^{i w t})`.
    pub first_harmonic_force: Complex<f64>,
    /// Energy dissipated in the cycle (J).
    pub dissipated_energy: f64,
}

/// The result of [`simulate_harmonic`].
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicResponse {
    /// The stroke.
    pub excitation: Harmonic,
    /// Samples of the recorded cycles, the last cycle's end included (a closed loop).
    pub samples: Vec<Sample>,
    /// The element's states at each sample, row-major (`state_len` values per sample).
    pub states: Vec<f64>,
    /// Number of element states per sample.
    pub state_len: usize,
    /// Every simulated cycle, settling ones first.
    pub cycles: Vec<CycleSummary>,
    /// Number of settling cycles at the head of `cycles`.
    pub settle_cycles: usize,
    /// Integrator work over the whole run.
    pub stats: IntegrationStats,
}

impl HarmonicResponse {
    /// The element states at sample `index`.
    pub fn state(&self, index: usize) -> &[f64] {
        &self.states[index * self.state_len..(index + 1) * self.state_len]
    }

    fn recorded(&self) -> &[CycleSummary] {
        &self.cycles[self.settle_cycles..]
    }

    /// Energy dissipated per cycle, averaged over the recorded cycles (J).
    pub fn dissipated_energy_per_cycle(&self) -> f64 {
        let r = self.recorded();
        r.iter().map(|c| c.dissipated_energy).sum::<f64>() / r.len() as f64
    }

    /// Equivalent damping `W / (pi w X^2)` over the recorded cycles (N s/m).
    pub fn equivalent_damping(&self) -> f64 {
        let x = self.excitation.amplitude();
        self.dissipated_energy_per_cycle()
            / (core::f64::consts::PI * self.excitation.angular_frequency() * x * x)
    }

    /// First-harmonic force averaged over the recorded cycles (N).
    pub fn first_harmonic_force(&self) -> Complex<f64> {
        let r = self.recorded();
        r.iter()
            .map(|c| c.first_harmonic_force)
            .sum::<Complex<f64>>()
            / r.len() as f64
    }

    /// Mean force over the recorded cycles (N).
    pub fn mean_force(&self) -> f64 {
        let r = self.recorded();
        r.iter().map(|c| c.mean_force).sum::<f64>() / r.len() as f64
    }

    /// Dynamic stiffness `K = -F^ / X^` (N/m), `X^ = -i X`.
    pub fn dynamic_stiffness(&self) -> Complex<f64> {
        let x_hat = Complex::new(0.0, -self.excitation.amplitude());
        -self.first_harmonic_force() / x_hat
    }

    /// Energy per cycle from the sampled loop by the trapezoidal rule on `-F dx` (J): a check
    /// on the exact quadrature, accurate to the sampling.
    pub fn loop_area_energy(&self) -> f64 {
        let cycles = self.cycles.len() - self.settle_cycles;
        let mut energy = 0.0;
        for pair in self.samples.windows(2) {
            energy -= 0.5
                * (pair[0].force + pair[1].force)
                * (pair[1].displacement - pair[0].displacement);
        }
        energy / cycles as f64
    }
}

/// The element driven by the stroke, with the three force quadratures appended.
struct Driven<'a, E: ?Sized, const N: usize> {
    element: &'a E,
    excitation: Harmonic,
    len: usize,
    scale: SVector<f64, N>,
    rest_force: f64,
}

impl<E: ForceElement + ?Sized, const N: usize> OdeSystem<N> for Driven<'_, E, N> {
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        let x = self.excitation.displacement(t);
        let v = self.excitation.velocity(t);
        let mut out = SVector::<f64, N>::zeros();
        let len = self.len;
        self.element
            .state_rates(x, v, &y.as_slice()[..len], &mut out.as_mut_slice()[..len]);
        let force = self.element.force(x, v, &y.as_slice()[..len]) - self.rest_force;
        let phase = self.excitation.angular_frequency() * t;
        out[len] = force;
        out[len + 1] = force * phase.cos();
        out[len + 2] = force * phase.sin();
        out
    }

    fn typical_magnitude(&self) -> SVector<f64, N> {
        self.scale
    }
}

/// Runs `element` through the stroke `excitation` (see the [module documentation](self)).
///
/// `N` must be the element's state count plus 3 (the force quadratures); the device types
/// offer methods that pick it for you.
pub fn simulate_harmonic<E: ForceElement + ?Sized, const N: usize>(
    element: &E,
    excitation: Harmonic,
    options: &HarmonicOptions,
) -> Result<HarmonicResponse, HydraulicsError> {
    options.validate()?;
    let len = element.state_len();
    if len + 3 != N {
        return Err(HydraulicsError::Inconsistent(format!(
            "simulate_harmonic: N = {N} must be the element's {len} states plus 3 quadratures"
        )));
    }
    let mut scale = SVector::<f64, N>::from_element(1.0);
    element.state_scale(&mut scale.as_mut_slice()[..len]);
    let mut y = SVector::<f64, N>::zeros();
    element.initial_state(&mut y.as_mut_slice()[..len]);

    let period = excitation.period();
    let rtol = options.relative_tolerance;
    let absolute = SVector::<f64, N>::from_fn(|i, _| {
        if i < len {
            rtol * scale[i]
        } else {
            f64::INFINITY
        }
    });
    let mut tolerances = Tolerances {
        relative: rtol,
        absolute,
        max_step: options.max_step_fraction * period,
        max_steps: options.max_steps_per_cycle,
    };
    let rest_force = element.force(0.0, 0.0, &y.as_slice()[..len]);
    let system = Driven {
        element,
        excitation,
        len,
        scale,
        rest_force,
    };
    // The quadratures join the error control once the force's swing is known (after the first
    // cycle), with an absolute tolerance of rtol x swing x period: a quadrature left out of the
    // control is only as accurate as the step the states allow, which for slow states is not
    // enough for the first harmonic.
    let mut force_swing: f64 = 0.0;
    let total = options.settle_cycles + options.recorded_cycles;
    let samples_len = options.recorded_cycles * options.samples_per_cycle + 1;
    let mut samples = Vec::with_capacity(samples_len);
    let mut states = Vec::with_capacity(samples_len * len);
    let mut cycles = Vec::with_capacity(total);
    let mut stats = IntegrationStats::default();
    let mut step: Option<f64> = None;
    let mut times = Vec::with_capacity(options.samples_per_cycle + 1);
    let omega = excitation.angular_frequency();

    for k in 0..total {
        let t0 = k as f64 * period;
        let t1 = (k + 1) as f64 * period;
        for i in len..N {
            y[i] = 0.0;
        }
        times.clear();
        let recording = k >= options.settle_cycles;
        let n = options.samples_per_cycle;
        times.extend((0..n).map(|j| t0 + period * j as f64 / n as f64));
        if k + 1 == total {
            times.push(t1);
        }
        if force_swing > 0.0 {
            for i in len..N {
                tolerances.absolute[i] = rtol * force_swing * period;
            }
        }
        let record = |_: usize, t: f64, state: &SVector<f64, N>| {
            let x = excitation.displacement(t);
            let v = excitation.velocity(t);
            let s = &state.as_slice()[..len];
            let force = element.force(x, v, s);
            force_swing = force_swing.max((force - rest_force).abs());
            if recording {
                samples.push(Sample {
                    time: t,
                    displacement: x,
                    velocity: v,
                    force,
                });
                states.extend_from_slice(s);
            }
        };
        let end = match options.method {
            Method::TrBdf2 => TrBdf2 {
                tolerances: tolerances.clone(),
            }
            .integrate(&system, t0, y, t1, step, &times, record)?,
            Method::DormandPrince45 => DormandPrince45 {
                tolerances: tolerances.clone(),
            }
            .integrate(&system, t0, y, t1, step, &times, record)?,
        };
        y = end.state;
        step = Some(end.next_step);
        stats += end.stats;
        let (q0, qc, qs) = (y[len], y[len + 1], y[len + 2]);
        let first = Complex::new(qc, -qs) * (2.0 / period);
        cycles.push(CycleSummary {
            mean_force: rest_force + q0 / period,
            first_harmonic_force: first,
            dissipated_energy: -excitation.amplitude() * omega * qc,
        });
    }
    Ok(HarmonicResponse {
        excitation,
        samples,
        states,
        state_len: len,
        cycles,
        settle_cycles: options.settle_cycles,
        stats,
    })
}
