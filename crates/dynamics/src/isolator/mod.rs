//! The active hybrid isolator: `n` magnet-coil stacks in a column (thesis eqs 1.2-1.4), the
//! pneumatic spring, friction, and the sampled controller loop (section 5.4), in the two
//! isolation cases of figure 1.5.
//!
//! # Model
//! Stack 1 is the base (the shaker), stack `n` the top; pair `i` (stacks `i`, `i+1`) has the gap
//! `z_i = z0_i + x_(i+1) - x_i`, with `x_i` each stack's displacement from the static
//! equilibrium (`z0_i`). Eq 1.2, with friction added on every moving stack:
//!
//! ```text
//! m_j a_j = F_e(z_(j-1), I) - F_e(z_j, I) + F_r(v_j - v_1) - m_j g                  (1 < j < n)
//! (m_n + m_ext) a_n = F_e(z_(n-1), I) + F_p(x, y) + F_r(v_n - v_1) + F_ext - (m_n + m_ext) g
//! ```
//!
//! `F_e` the curve fit of eqs 5.21-5.23 ([`crate::stack_force::CurveFit`]), every coil carrying
//! the amplifier's current `I`; `F_p` the pneumatic spring between the base and the top
//! ([`crate::air_spring::AirSpring`]) acting on the relative displacement `x = x_n - x_1`
//! (eq 5.19's `x`); `F_r` viscous and regularised Coulomb friction ([`crate::friction`]); the
//! load's weight included (eq 1.2 folds it into `F_ext`). For `n = 2` this is eq 5.19 on one mass.
//! In matrix form it is eq 1.4, `M a = A F + B (F_air + F_ext) - M g` (plus friction).
//!
//! - [`Case::Acceleration`] (figure 1.5a): stacks `2..n` move; the output is the top's
//!   absolute acceleration `a_n`, and `T_a = |a_n| / |a_1|`.
//! - [`Case::Force`] (figure 1.5b): the top is locked (`x_n = 0`) to a fixture, no load; stacks
//!   `2..n-1` move; the output is the dynamic force on the fixture
//!   `F - F_st = F_e(z_(n-1), I) + F_p + F_r - F_st` (eq 5.31's `F_st`), and
//!   `T_f = |F - F_st| / |a_1|` (N s^2/m, the thesis's "normalized force").
//!
//! # Static equilibrium
//! Found from the top down on the falling branch of `F_e1` ([`CurveFit::gap_for_force`]): in
//! case `T_a` the top pair carries `(m_n + m_ext) g - F_n0 - F_ext`, in case `T_f` the top pair's
//! gap is the locked gap; each pair below carries the one above plus its stack's weight. No
//! equilibrium (the load is below the branch's minimum force, or the magnets cannot carry it) is
//! an error.
//!
//! # Integration
//! The controller runs at the sample rate (zero-order hold, see [`crate::controller`]); between
//! samples the plant is advanced by the classical fourth-order Runge-Kutta method with equal
//! sub-steps, at most `1 / (8 f)` of the highest excitation frequency's period divided by 8
//! (`T / 64`) and at most `0.5 / w_fast`, with `w_fast` a bound on the plant's fastest rate (the
//! stiffest stack, the friction's `c_c / v_s`, the pneumatic relaxation, the current loop). The
//! output's quadratures (first harmonic, mean square, the current's mean square) are integrated
//! by the same steps as extra states, so they are exact to the integrator's order, not to any
//! sampling. A cycle boundary that falls inside a sub-step splits it.
//!
//! A harmonic run starts from the linearised passive system's periodic solution (so the
//! passive transient is only the nonlinearity's), then runs whole cycles until the first
//! harmonic agrees to the settling tolerance twice in a row, then averages the recorded cycles.
//! With a controller the comparison is between averages over windows of cycles that fit the
//! sample grid (its beat: the steady state of a sampled loop repeats only when a whole number
//! of samples fits in a whole number of cycles, and jitters by about 1e-3 from cycle to cycle
//! otherwise), judged against the larger of the response and a tenth of the passive one.
//! The transmissibility is the first-harmonic amplitude ratio of output to base acceleration.
//! A random run starts at rest, discards a settling time, and gives the RMS ratio (means removed).
//!
//! # Accuracy
//! Against scipy's DOP853 at rtol 1e-10 on the same sampled loop (`scripts/reference_isolator_
//! sampled.py`): 1.5e-5 on the transmissibility; against the linearised closed form at a
//! 0.05 mm stroke: 2e-4 (the rest at larger strokes is the nonlinearity of `F_e1`).
//!
//! # Domain
//! `n` from 2 to [`MAX_STACKS`]; positive masses and sample period; the run stops with an error
//! if a gap closes (the stacks collide, which the model does not represent) or a state stops
//! being finite.
//!
//! # Layout
//! - `params`: [`IsolatorParams`] and the default pneumatic spring;
//! - `coils`: the stacks' coils, their inductance matrix, connection, current-loop time constant
//!   and thermal network ([`coils::StackCoils`]);
//! - `limits`: what the coils allow at a run's current ([`Isolator::coil_report`]);
//! - `plant`: [`Isolator`], its equilibrium, state derivatives, measurement and controllers;
//! - `simulation`: the sampled loop stepped by RK4, and time series;
//! - `response`: harmonic and random responses ([`Isolator::harmonic_response`],
//!   [`Isolator::random_response`]), which start from [`crate::linear`]'s periodic solution.
//!
//! [`crate::linear`] imports `params` and `plant` only, and `response` imports it: the
//! linearisation sits between the plant and the runs built on it.
//!
//! [`Case::Acceleration`]: crate::Case::Acceleration
//! [`Case::Force`]: crate::Case::Force
//! [`CurveFit::gap_for_force`]: crate::stack_force::CurveFit::gap_for_force

pub mod coils;
mod limits;
pub(crate) mod params;
pub(crate) mod plant;
mod response;
mod simulation;

pub use coils::{CoilCircuit, Connection, CurrentLoop, StackCoils};
pub use limits::CoilReport;
pub use params::{default_pneumatic, IsolatorParams, DEFAULT_GAUGE_PRESSURE, DEFAULT_LOSS_PEAK_HZ};
pub use plant::{case_name, Isolator, PlantOutputs, MAX_STACKS};
pub use response::{
    HarmonicResult, HarmonicRunOptions, RandomResult, MAX_BEAT_TIME, NONSMOOTH_SETTLE_TOLERANCE,
    SAMPLED_SETTLE_TOLERANCE,
};
pub use simulation::{SeriesSample, MAX_STEPS};
