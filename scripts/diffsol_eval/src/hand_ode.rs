//! The hand-written integrators hevis-hydraulics was first built on, kept here only so the
//! evaluation against diffsol can be rerun (see main.rs). Small fixed-size ODE integrators: TR-BDF2 (implicit, L-stable) and Dormand-Prince 5(4)
//! (explicit), behind one [`Integrator`] trait.
//!
//! # What is implemented
//! - [`TrBdf2`]: the TR-BDF2 method of Bank et al. (1985) in the one-step ESDIRK form and with
//!   the embedded third-order error estimate of Hosea and Shampine ("Analysis and
//!   implementation of TR-BDF2", Appl. Numer. Math. 20, 1996), the method of MATLAB's ode23tb.
//!   Tableau (`g = 2 - sqrt 2`, `d = g/2`, `w = sqrt(2)/4`):
//!
//!   ```text
//!   0 | 0  0  0
//!   g | d  d  0        b  = [w, w, d]              (second order, stiffly accurate)
//!   1 | w  w  d        b^ = [(1-w)/3, (3w+1)/3, d/3] (third order, for the error estimate)
//!   ```
//!
//!   Both implicit stages share the iteration matrix `I - d h J`; they are solved by simplified
//!   Newton with that matrix (one LU per step on a stack-allocated `N x N` matrix). The local
//!   error estimate `h sum (b_i - b^_i) k_i` is filtered through `(I - d h J)^-1`, as Hosea and
//!   Shampine recommend, so that it stays bounded for the stiff components. `J` is the
//!   system's [`OdeSystem::jacobian`] (forward differences unless the system overrides it).
//! - [`DormandPrince45`]: the explicit Runge-Kutta pair of Dormand and Prince (1980), the
//!   method of MATLAB's ode45 and scipy's RK45, used as the explicit reference when counting
//!   steps on stiff problems.
//!
//! Both control the step with the weighted RMS norm `sqrt(mean((e_i / (atol_i + rtol |y_i|))^2))`
//! and hand the caller each requested output time through a cubic Hermite interpolant built
//! from the values and derivatives at the ends of the step (fourth-order local accuracy).
//! Components with an infinite absolute tolerance are left out of the error norm (used for
//! quadrature states such as dissipated energy, whose accuracy follows the others').
//!
//! # Domain and singular cases
//! The step is rejected and shrunk when Newton fails to converge or the error test fails; the
//! integrator gives up with [`IntegrationFailure`] when the step underflows the resolution of
//! `t`, the step budget is spent, the derivative is not finite or `I - d h J` is singular.
//! Nothing allocates per step: states are `SVector<f64, N>`.

use nalgebra::{SMatrix, SVector};

/// Why the hand-written integrator stopped (the evaluation copy's own error type).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegrationFailure {
    StepSizeUnderflow,
    TooManySteps,
    NonFinite,
    SingularMatrix,
}

/// The failure and where it happened.
#[derive(Debug, Clone, PartialEq)]
pub enum HydraulicsError {
    Integration {
        time: f64,
        reason: IntegrationFailure,
    },
}

/// A first-order system `dy/dt = f(t, y)` of fixed dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// The derivative `f(t, y)`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// The Jacobian `df/dy` at `(t, y)`, given `f0 = f(t, y)`.
    ///
    /// The default is forward differences with the increment `sqrt(eps) max(|y_j|, scale_j)`,
    /// where `scale` is what [`OdeSystem::typical_magnitude`] returns.
    fn jacobian(&self, t: f64, y: &SVector<f64, N>, f0: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let scale = self.typical_magnitude();
        let mut jac = SMatrix::<f64, N, N>::zeros();
        let mut y_step = *y;
        for j in 0..N {
            let increment = f64::EPSILON.sqrt() * y[j].abs().max(scale[j]);
            y_step[j] = y[j] + increment;
            let actual = y_step[j] - y[j];
            let f1 = self.rhs(t, &y_step);
            jac.set_column(j, &((f1 - f0) / actual));
            y_step[j] = y[j];
        }
        jac
    }

    /// The magnitude below which a component counts as zero when differencing (default 1).
    fn typical_magnitude(&self) -> SVector<f64, N> {
        SVector::from_element(1.0)
    }
}

/// Error tolerances and step limits of an integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances<const N: usize> {
    /// Relative tolerance (dimensionless).
    pub relative: f64,
    /// Absolute tolerance of each component, in its own unit; `f64::INFINITY` leaves the
    /// component out of the error norm.
    pub absolute: SVector<f64, N>,
    /// Largest step (s); `f64::INFINITY` for none.
    pub max_step: f64,
    /// Step budget of one call to [`Integrator::integrate`].
    pub max_steps: usize,
}

/// What an integration cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error test or Newton failure).
    pub rejected: usize,
    /// Evaluations of the right-hand side (Jacobian differencing included).
    pub rhs_evaluations: usize,
    /// Jacobian evaluations.
    pub jacobians: usize,
    /// LU factorizations.
    pub factorizations: usize,
    /// Newton iterations, all stages together.
    pub newton_iterations: usize,
}

impl core::ops::AddAssign for IntegrationStats {
    fn add_assign(&mut self, other: Self) {
        self.steps += other.steps;
        self.rejected += other.rejected;
        self.rhs_evaluations += other.rhs_evaluations;
        self.jacobians += other.jacobians;
        self.factorizations += other.factorizations;
        self.newton_iterations += other.newton_iterations;
    }
}

/// The end of an integration: the final state, the step size to continue with, and the cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrated<const N: usize> {
    /// The state at the final time.
    pub state: SVector<f64, N>,
    /// The step size the controller proposes for a continuation (s).
    pub next_step: f64,
    /// Work counters.
    pub stats: IntegrationStats,
}

/// A method that advances an [`OdeSystem`] over an interval.
pub trait Integrator<const N: usize> {
    /// Integrates from `(t0, y0)` to `t_end`, calling `output(i, t, y)` at each
    /// `output_times[i]` (ascending, inside `[t0, t_end]`) with the interpolated state.
    ///
    /// `initial_step` is the first step to try; `None` picks one from the derivative.
    fn integrate<S, F>(
        &self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        initial_step: Option<f64>,
        output_times: &[f64],
        output: F,
    ) -> Result<Integrated<N>, HydraulicsError>
    where
        S: OdeSystem<N>,
        F: FnMut(usize, f64, &SVector<f64, N>);
}

/// The implicit TR-BDF2 method (see the [module documentation](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct TrBdf2<const N: usize> {
    /// Tolerances and limits.
    pub tolerances: Tolerances<N>,
}

/// The explicit Dormand-Prince 5(4) method (see the [module documentation](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct DormandPrince45<const N: usize> {
    /// Tolerances and limits.
    pub tolerances: Tolerances<N>,
}

fn weights<const N: usize>(
    tol: &Tolerances<N>,
    a: &SVector<f64, N>,
    b: &SVector<f64, N>,
) -> SVector<f64, N> {
    SVector::from_fn(|i, _| {
        let atol = tol.absolute[i];
        if atol.is_infinite() {
            0.0
        } else {
            1.0 / (atol + tol.relative * a[i].abs().max(b[i].abs()))
        }
    })
}

fn weighted_rms<const N: usize>(e: &SVector<f64, N>, w: &SVector<f64, N>) -> f64 {
    let mut sum = 0.0;
    let mut count = 0usize;
    for i in 0..N {
        if w[i] > 0.0 {
            let s = e[i] * w[i];
            sum += s * s;
            count += 1;
        }
    }
    if count == 0 {
        0.0
    } else {
        (sum / count as f64).sqrt()
    }
}

fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Cubic Hermite interpolation on `[t0, t0 + h]` at `t`.
fn hermite<const N: usize>(
    t0: f64,
    h: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    f1: &SVector<f64, N>,
    t: f64,
) -> SVector<f64, N> {
    let s = (t - t0) / h;
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    y0 * h00 + f0 * (h10 * h) + y1 * h01 + f1 * (h11 * h)
}

/// First step from the derivative's size (Hairer, Norsett, Wanner, section II.4, simplified).
fn starting_step<const N: usize>(
    tol: &Tolerances<N>,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    span: f64,
    order: f64,
) -> f64 {
    let w = weights(tol, y0, y0);
    let d0 = weighted_rms(y0, &w);
    let d1 = weighted_rms(f0, &w);
    let h = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let _ = order;
    h.min(span).min(tol.max_step)
}

/// Emits the outputs that fall inside the accepted step `[t, t + h]`.
#[allow(clippy::too_many_arguments)]
fn emit<const N: usize, F: FnMut(usize, f64, &SVector<f64, N>)>(
    output_times: &[f64],
    next_output: &mut usize,
    t: f64,
    h: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    f1: &SVector<f64, N>,
    last_step: bool,
    output: &mut F,
) {
    while *next_output < output_times.len() {
        let to = output_times[*next_output];
        if to <= t + h || last_step {
            let y = if to <= t {
                *y0
            } else if to >= t + h {
                *y1
            } else {
                hermite(t, h, y0, f0, y1, f1, to)
            };
            output(*next_output, to, &y);
            *next_output += 1;
        } else {
            break;
        }
    }
}

const SAFETY: f64 = 0.9;
const MAX_GROWTH: f64 = 5.0;
const MIN_SHRINK: f64 = 0.2;

impl<const N: usize> Integrator<N> for TrBdf2<N> {
    fn integrate<S, F>(
        &self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        initial_step: Option<f64>,
        output_times: &[f64],
        mut output: F,
    ) -> Result<Integrated<N>, HydraulicsError>
    where
        S: OdeSystem<N>,
        F: FnMut(usize, f64, &SVector<f64, N>),
    {
        const SQRT2: f64 = core::f64::consts::SQRT_2;
        let gamma = 2.0 - SQRT2;
        let d = gamma / 2.0;
        let w = SQRT2 / 4.0;
        // b - b^ of the embedded pair
        let e0 = (4.0 * w - 1.0) / 3.0;
        let e1 = -1.0 / 3.0;
        let e2 = 2.0 * d / 3.0;
        const MAX_NEWTON: usize = 8;
        // Newton stops when the update is this fraction of the error tolerance.
        const NEWTON_TOL: f64 = 0.03;

        let tol = &self.tolerances;
        let mut stats = IntegrationStats::default();
        let mut t = t0;
        let mut y = y0;
        let mut f = system.rhs(t, &y);
        stats.rhs_evaluations += 1;
        if !all_finite(&f) {
            return Err(fail(t, IntegrationFailure::NonFinite));
        }
        let span = t_end - t0;
        let mut next_output = 0usize;
        if span <= 0.0 {
            emit(
                output_times,
                &mut next_output,
                t,
                0.0,
                &y,
                &f,
                &y,
                &f,
                true,
                &mut output,
            );
            return Ok(Integrated {
                state: y,
                next_step: initial_step.unwrap_or(0.0),
                stats,
            });
        }
        // The last accepted step, whose Hermite cubic extrapolated forward predicts the stages.
        let mut previous: Option<(f64, f64, SVector<f64, N>, SVector<f64, N>)> = None;
        let mut h = initial_step.unwrap_or_else(|| starting_step(tol, &y, &f, span, 2.0));
        h = h.min(tol.max_step);
        let mut jac = system.jacobian(t, &y, &f);
        stats.jacobians += 1;
        stats.rhs_evaluations += N;
        let mut jac_fresh = true;

        loop {
            if stats.steps + stats.rejected >= tol.max_steps {
                return Err(fail(t, IntegrationFailure::TooManySteps));
            }
            let remaining = t_end - t;
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            if h <= 16.0 * f64::EPSILON * t.abs().max(span) {
                return Err(fail(t, IntegrationFailure::StepSizeUnderflow));
            }
            let matrix = SMatrix::<f64, N, N>::identity() - jac * (d * h);
            stats.factorizations += 1;
            let Some(mut lu) = Lu::factor(matrix) else {
                return Err(fail(t, IntegrationFailure::SingularMatrix));
            };

            // Stage 1: trapezoid to t + gamma h.
            let t_g = t + gamma * h;
            let base_g = y + f * (d * h);
            let predict = |t_target: f64, fallback: SVector<f64, N>| match &previous {
                Some((t_prev, h_prev, y_prev, f_prev)) => {
                    hermite(*t_prev, *h_prev, y_prev, f_prev, &y, &f, t_target)
                }
                None => fallback,
            };
            let mut z_g = predict(t_g, y + f * (gamma * h));
            let mut f_g = f;
            let weight = weights(tol, &y, &y);
            let mut slowest_rate: f64 = 0.0;
            let converged_g = newton(
                system,
                &mut lu,
                &mut jac,
                &mut jac_fresh,
                t_g,
                d * h,
                &base_g,
                &mut z_g,
                &mut f_g,
                &weight,
                MAX_NEWTON,
                NEWTON_TOL,
                &mut stats,
                &mut slowest_rate,
            );
            let mut accepted = false;
            let mut y_new = y;
            let mut f_new = f;
            let mut error_norm = f64::INFINITY;
            if converged_g {
                // Stage 2: BDF2 to t + h.
                let base_1 = y + (f + f_g) * (w * h);
                let mut z_1 = predict(t + h, y + (z_g - y) / gamma);
                let mut f_1 = f_g;
                let converged_1 = newton(
                    system,
                    &mut lu,
                    &mut jac,
                    &mut jac_fresh,
                    t + h,
                    d * h,
                    &base_1,
                    &mut z_1,
                    &mut f_1,
                    &weight,
                    MAX_NEWTON,
                    NEWTON_TOL,
                    &mut stats,
                    &mut slowest_rate,
                );
                if converged_1 {
                    let raw = (f * e0 + f_g * e1 + f_1 * e2) * h;
                    let filtered = lu.solve(&raw);
                    let w_err = weights(tol, &y, &z_1);
                    error_norm = weighted_rms(&filtered, &w_err);
                    if error_norm <= 1.0 {
                        accepted = true;
                        y_new = z_1;
                        f_new = f_1;
                    }
                }
            }

            if accepted {
                stats.steps += 1;
                emit(
                    output_times,
                    &mut next_output,
                    t,
                    h,
                    &y,
                    &f,
                    &y_new,
                    &f_new,
                    last,
                    &mut output,
                );
                previous = Some((t, h, y, f));
                t = if last { t_end } else { t + h };
                y = y_new;
                f = f_new;
                let factor = if error_norm == 0.0 {
                    MAX_GROWTH
                } else {
                    (SAFETY * error_norm.powf(-1.0 / 3.0)).clamp(MIN_SHRINK, MAX_GROWTH)
                };
                let proposed = (h * factor).min(tol.max_step);
                if last {
                    return Ok(Integrated {
                        state: y,
                        next_step: proposed,
                        stats,
                    });
                }
                h = proposed;
                // The Jacobian is kept across steps while Newton contracts fast (Hairer and
                // Wanner's RADAU5 rule); Newton also refreshes it when it converges slowly.
                if slowest_rate > 0.1 {
                    jac = system.jacobian(t, &y, &f);
                    stats.jacobians += 1;
                    stats.rhs_evaluations += N;
                    jac_fresh = true;
                } else {
                    jac_fresh = false;
                }
            } else {
                stats.rejected += 1;
                if error_norm.is_finite() {
                    h *= (SAFETY * error_norm.powf(-1.0 / 3.0)).clamp(MIN_SHRINK, 1.0);
                } else {
                    // Newton failed: shrink hard.
                    h *= 0.25;
                }
                // A stale Jacobian also spoils the filtered error estimate: refresh it.
                if !jac_fresh {
                    jac = system.jacobian(t, &y, &f);
                    stats.jacobians += 1;
                    stats.rhs_evaluations += N;
                    jac_fresh = true;
                }
            }
        }
    }
}

/// Newton for `z - c f(t, z) = base`, starting with the factorized `I - c J` of the step.
///
/// Orifice flows change their slope by orders of magnitude within a few pascals of `dP = 0`,
/// so a Jacobian from the start of the step can make the simplified iteration crawl. When the
/// contraction rate exceeds one half (or the iteration diverges) the Jacobian is re-evaluated at
/// the current iterate and `lu` re-factorized, at most `MAX_REFRESH` times per stage; the step
/// is rejected only if that fails too.
#[allow(clippy::too_many_arguments)]
fn newton<const N: usize, S: OdeSystem<N>>(
    system: &S,
    lu: &mut Lu<N>,
    jac: &mut SMatrix<f64, N, N>,
    jac_fresh: &mut bool,
    t: f64,
    c: f64,
    base: &SVector<f64, N>,
    z: &mut SVector<f64, N>,
    fz: &mut SVector<f64, N>,
    weight: &SVector<f64, N>,
    max_iterations: usize,
    tolerance: f64,
    stats: &mut IntegrationStats,
    slowest_rate: &mut f64,
) -> bool {
    const MAX_REFRESH: usize = 2;
    let mut refreshes = 0;
    let mut previous = f64::INFINITY;
    let mut iterations = 0;
    *fz = system.rhs(t, z);
    stats.rhs_evaluations += 1;
    while iterations < max_iterations {
        iterations += 1;
        stats.newton_iterations += 1;
        if !all_finite(fz) {
            return false;
        }
        let residual = *base + *fz * c - *z;
        let delta = lu.solve(&residual);
        let norm = weighted_rms(&delta, weight);
        if !norm.is_finite() {
            return false;
        }
        let rate = norm / previous;
        if rate > 0.5 && refreshes < MAX_REFRESH {
            // Slow or diverging: refresh the Jacobian where the iterate is, and retry from it.
            refreshes += 1;
            *jac = system.jacobian(t, z, fz);
            *jac_fresh = true;
            stats.jacobians += 1;
            stats.rhs_evaluations += N;
            stats.factorizations += 1;
            match Lu::factor(SMatrix::<f64, N, N>::identity() - *jac * c) {
                Some(fresh) => *lu = fresh,
                None => return false,
            }
            previous = f64::INFINITY;
            iterations = 0;
            continue;
        }
        if rate >= 1.0 {
            return false;
        }
        if rate.is_finite() {
            *slowest_rate = slowest_rate.max(rate);
        }
        *z += delta;
        *fz = system.rhs(t, z);
        stats.rhs_evaluations += 1;
        if norm <= tolerance {
            return all_finite(fz);
        }
        previous = norm;
    }
    false
}

/// LU factorization with partial pivoting of a small dense matrix, on the stack.
///
/// nalgebra's own LU needs dimension bounds that a const-generic `N` cannot satisfy on stable
/// Rust, and at N <= 8 a plain Doolittle loop is as fast as anything.
pub struct Lu<const N: usize> {
    factors: SMatrix<f64, N, N>,
    pivots: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorizes `matrix`; `None` when a pivot is zero or not finite.
    pub fn factor(mut matrix: SMatrix<f64, N, N>) -> Option<Self> {
        let mut pivots = [0usize; N];
        for k in 0..N {
            let mut best = k;
            let mut best_abs = matrix[(k, k)].abs();
            for i in k + 1..N {
                let a = matrix[(i, k)].abs();
                if a > best_abs {
                    best = i;
                    best_abs = a;
                }
            }
            if !(best_abs > 0.0) || !best_abs.is_finite() {
                return None;
            }
            pivots[k] = best;
            if best != k {
                matrix.swap_rows(k, best);
            }
            let inverse_pivot = 1.0 / matrix[(k, k)];
            for i in k + 1..N {
                let factor = matrix[(i, k)] * inverse_pivot;
                matrix[(i, k)] = factor;
                if factor != 0.0 {
                    for j in k + 1..N {
                        matrix[(i, j)] -= factor * matrix[(k, j)];
                    }
                }
            }
        }
        Some(Self {
            factors: matrix,
            pivots,
        })
    }

    /// Solves `A x = b` with the factorization of `A`.
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = *b;
        for k in 0..N {
            x.swap_rows(k, self.pivots[k]);
        }
        for i in 0..N {
            let mut sum = x[i];
            for j in 0..i {
                sum -= self.factors[(i, j)] * x[j];
            }
            x[i] = sum;
        }
        for i in (0..N).rev() {
            let mut sum = x[i];
            for j in i + 1..N {
                sum -= self.factors[(i, j)] * x[j];
            }
            x[i] = sum / self.factors[(i, i)];
        }
        x
    }
}

fn fail(time: f64, reason: IntegrationFailure) -> HydraulicsError {
    HydraulicsError::Integration { time, reason }
}

// Dormand-Prince 5(4) coefficients (Hairer, Norsett, Wanner, table II.5.2).
const DP_C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const DP_A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
// b - b^ (fifth-order weights minus the fourth-order ones)
const DP_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl<const N: usize> Integrator<N> for DormandPrince45<N> {
    fn integrate<S, F>(
        &self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        initial_step: Option<f64>,
        output_times: &[f64],
        mut output: F,
    ) -> Result<Integrated<N>, HydraulicsError>
    where
        S: OdeSystem<N>,
        F: FnMut(usize, f64, &SVector<f64, N>),
    {
        let tol = &self.tolerances;
        let mut stats = IntegrationStats::default();
        let mut t = t0;
        let mut y = y0;
        let mut f = system.rhs(t, &y);
        stats.rhs_evaluations += 1;
        if !all_finite(&f) {
            return Err(fail(t, IntegrationFailure::NonFinite));
        }
        let span = t_end - t0;
        let mut next_output = 0usize;
        if span <= 0.0 {
            emit(
                output_times,
                &mut next_output,
                t,
                0.0,
                &y,
                &f,
                &y,
                &f,
                true,
                &mut output,
            );
            return Ok(Integrated {
                state: y,
                next_step: initial_step.unwrap_or(0.0),
                stats,
            });
        }
        let mut h = initial_step.unwrap_or_else(|| starting_step(tol, &y, &f, span, 5.0));
        h = h.min(tol.max_step);
        let mut k = [SVector::<f64, N>::zeros(); 7];
        loop {
            if stats.steps + stats.rejected >= tol.max_steps {
                return Err(fail(t, IntegrationFailure::TooManySteps));
            }
            let remaining = t_end - t;
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            if h <= 16.0 * f64::EPSILON * t.abs().max(span) {
                return Err(fail(t, IntegrationFailure::StepSizeUnderflow));
            }
            k[0] = f;
            for s in 1..7 {
                let mut ys = y;
                for (j, kj) in k.iter().enumerate().take(s) {
                    let a = DP_A[s][j];
                    if a != 0.0 {
                        ys += kj * (a * h);
                    }
                }
                k[s] = system.rhs(t + DP_C[s] * h, &ys);
                stats.rhs_evaluations += 1;
            }
            // FSAL: the seventh stage is evaluated at the fifth-order solution.
            let mut y_new = y;
            for (j, kj) in k.iter().enumerate().take(6) {
                y_new += kj * (DP_A[6][j] * h);
            }
            let f_new = k[6];
            let mut err = SVector::<f64, N>::zeros();
            for (j, kj) in k.iter().enumerate() {
                err += kj * (DP_E[j] * h);
            }
            let error_norm = if all_finite(&f_new) && all_finite(&y_new) {
                weighted_rms(&err, &weights(tol, &y, &y_new))
            } else {
                f64::INFINITY
            };
            if error_norm <= 1.0 {
                stats.steps += 1;
                emit(
                    output_times,
                    &mut next_output,
                    t,
                    h,
                    &y,
                    &f,
                    &y_new,
                    &f_new,
                    last,
                    &mut output,
                );
                t = if last { t_end } else { t + h };
                y = y_new;
                f = f_new;
                let factor = if error_norm == 0.0 {
                    MAX_GROWTH
                } else {
                    (SAFETY * error_norm.powf(-0.2)).clamp(MIN_SHRINK, MAX_GROWTH)
                };
                let proposed = (h * factor).min(tol.max_step);
                if last {
                    return Ok(Integrated {
                        state: y,
                        next_step: proposed,
                        stats,
                    });
                }
                h = proposed;
            } else {
                stats.rejected += 1;
                let factor = if error_norm.is_finite() {
                    (SAFETY * error_norm.powf(-0.2)).clamp(MIN_SHRINK, 1.0)
                } else {
                    0.25
                };
                h *= factor;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Prothero-Robinson problem y' = lambda (y - g(t)) + g'(t), exact solution g(t) when
    /// started on it, with g = sin t: stiff for lambda << 0.
    struct ProtheroRobinson {
        lambda: f64,
    }

    impl OdeSystem<1> for ProtheroRobinson {
        fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
            SVector::from([self.lambda * (y[0] - t.sin()) + t.cos()])
        }
    }

    fn tolerances<const N: usize>(rtol: f64, atol: f64) -> Tolerances<N> {
        Tolerances {
            relative: rtol,
            absolute: SVector::from_element(atol),
            max_step: f64::INFINITY,
            max_steps: 1_000_000,
        }
    }

    #[test]
    fn tr_bdf2_tracks_stiff_solution_with_few_steps() {
        let system = ProtheroRobinson { lambda: -1e6 };
        // The stiff problem lets TR-BDF2 take long steps; the Hermite output between them is
        // not error-controlled, so bound the step for the interpolated samples.
        let mut tol = tolerances::<1>(1e-8, 1e-10);
        tol.max_step = 0.05;
        let solver = TrBdf2 { tolerances: tol };
        let mut max_err: f64 = 0.0;
        let times: Vec<f64> = (0..=100).map(|i| 0.1 * i as f64).collect();
        let end = solver
            .integrate(
                &system,
                0.0,
                SVector::from([0.0]),
                10.0,
                None,
                &times,
                |_, t, y| {
                    max_err = max_err.max((y[0] - t.sin()).abs());
                },
            )
            .unwrap();
        assert!(
            (end.state[0] - 10f64.sin()).abs() < 1e-7,
            "{}",
            end.state[0]
        );
        assert!(max_err < 1e-6, "{max_err}");
        assert!(end.stats.steps < 5000, "{:?}", end.stats);
    }

    #[test]
    fn tr_bdf2_is_second_order() {
        // y' = -y, y(0) = 1 with fixed steps (tolerance loose, max_step sets h).
        struct Decay;
        impl OdeSystem<1> for Decay {
            fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
                -y
            }
        }
        let run = |h: f64| {
            let mut tol = tolerances::<1>(1.0, 1.0);
            tol.max_step = h;
            let solver = TrBdf2 { tolerances: tol };
            let end = solver.integrate(
                &Decay,
                0.0,
                SVector::from([1.0]),
                1.0,
                Some(h),
                &[],
                |_, _, _| {},
            );
            (end.unwrap().state[0] - (-1f64).exp()).abs()
        };
        let ratio = run(0.02) / run(0.01);
        assert!((ratio - 4.0).abs() < 0.1, "{ratio}");
    }

    #[test]
    fn lu_solves_pivoting_system() {
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0);
        let x = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let b = a * x;
        let lu = Lu::factor(a).unwrap();
        assert!((lu.solve(&b) - x).norm() < 1e-14);
        assert!(Lu::factor(SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 4.0)).is_none());
    }

    #[test]
    fn dormand_prince_matches_exponential() {
        struct Oscillator;
        impl OdeSystem<2> for Oscillator {
            fn rhs(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
                SVector::from([y[1], -y[0]])
            }
        }
        let solver = DormandPrince45 {
            tolerances: tolerances::<2>(1e-10, 1e-12),
        };
        let end = solver
            .integrate(
                &Oscillator,
                0.0,
                SVector::from([1.0, 0.0]),
                10.0,
                None,
                &[],
                |_, _, _| {},
            )
            .unwrap();
        assert!((end.state[0] - 10f64.cos()).abs() < 1e-8);
        assert!((end.state[1] + 10f64.sin()).abs() < 1e-8);
    }

    #[test]
    fn outputs_are_interpolated_in_order() {
        struct Linear;
        impl OdeSystem<1> for Linear {
            fn rhs(&self, t: f64, _y: &SVector<f64, 1>) -> SVector<f64, 1> {
                SVector::from([3.0 * t * t])
            }
        }
        let solver = TrBdf2 {
            tolerances: tolerances::<1>(1e-9, 1e-12),
        };
        let times = [0.0, 0.25, 0.5, 0.75, 1.0];
        let mut seen = Vec::new();
        solver
            .integrate(
                &Linear,
                0.0,
                SVector::from([0.0]),
                1.0,
                None,
                &times,
                |i, t, y| {
                    seen.push((i, t, y[0]));
                },
            )
            .unwrap();
        assert_eq!(seen.len(), 5);
        for (i, t, y) in seen {
            assert_eq!(times[i], t);
            // global error of a second-order method is about (number of steps) x tolerance
            assert!((y - t * t * t).abs() < 1e-6, "{t} {y}");
        }
    }
}
