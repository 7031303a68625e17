//! The coil-by-coil dynamic model: every channel's circuit ODE
//! `L di/dt + (R + R_ext) i = u(t)` under the sinusoidal stroke `x = x0 + A sin(w t)`, with the
//! EMFs `e_k = -(d lambda_k / dx)(x) v` of the chosen flux profile (not assumed sinusoidal).
//!
//! # Integrator
//! The ODE is linear in `i` with a known forcing, so each step is the exact exponential
//! propagator with the forcing interpolated linearly over the step (first-order hold):
//! `i_(n+1) = a i_n + (c1 u_(n+1) + c0 u_n) / R_t`, `a = exp(-h / tau_e)`,
//! `c1 = 1 - (1 - a) tau_e / h`, `c0 = (1 - a) tau_e / h - a`. It is exact for piecewise-linear
//! forcing, unconditionally stable, second order otherwise, and has no stiffness limit: `L = 0`
//! gives the algebraic `i = u / R_t` and `tau_e` longer than a period is fine.
//!
//! # Settling
//! The periodic steady state is found exactly rather than by waiting: one period from `i = 0`
//! gives `i_N = b`, and since the map over a period is `i -> a^N i + b`, the periodic start is
//! `b / (1 - a^N)`. The recorded cycles start there, so they are all the same up to rounding;
//! [`DynamicOptions::cycles`] only sets how many are averaged.
//!
//! # Outputs
//! Sampled on the `N` grid points of each cycle: peak force (the largest `|F|`: every local
//! maximum of the samples within 2 % of the largest is refined by re-running the two steps around
//! it with 32 exact sub-steps each, because the square profile's force has corners and
//! near-equal peaks), `F_max / v_max`, the energy-equivalent damping
//! `-mean(F v) / mean(v^2)` (= `E_cycle / (pi w A^2)`), the mean load power and the RMS of the
//! instantaneous load power, the mean copper loss and the efficiency. Means use the rectangle
//! rule, which for a periodic integrand equals the trapezoid rule.
//!
//! # Cost
//! The channel constants are tabulated once per excitation over half a cycle (the stroke
//! retraces its positions in the second half), then each pass is `N` channel updates: no
//! allocation once the [`Workspace`] has grown.

use super::error::DamperError;
use super::linkage::{ForceConstants, MAX_COILS};
use super::machine::{Channels, Connection, Machine, Performance, MAX_CHANNELS};

/// Time-stepping options of the dynamic model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DynamicOptions {
    /// Time steps per cycle (a multiple of 4, at least 16).
    pub steps_per_cycle: usize,
    /// Settled cycles recorded and averaged (at least 1; all the same, see the module docs).
    pub cycles: usize,
}

impl Default for DynamicOptions {
    /// 1024 steps per cycle, 1 recorded cycle.
    fn default() -> Self {
        Self {
            steps_per_cycle: 1024,
            cycles: 1,
        }
    }
}

impl DynamicOptions {
    pub(super) fn validate(&self) -> Result<(), DamperError> {
        if self.steps_per_cycle < 16 || self.steps_per_cycle % 4 != 0 {
            return Err(DamperError::Count {
                name: "steps per cycle (a multiple of 4)",
                value: self.steps_per_cycle,
                min: 16,
                max: usize::MAX,
            });
        }
        if self.cycles == 0 {
            return Err(DamperError::Count {
                name: "recorded cycles",
                value: 0,
                min: 1,
                max: usize::MAX,
            });
        }
        Ok(())
    }
}

/// Reusable buffers for [`simulate`]; keep one per thread to avoid allocating per point.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    pub(super) table: Vec<f64>,
    pub(super) cosine: Vec<f64>,
    pub(super) force: Vec<f64>,
    pub(super) states: Vec<f64>,
}

/// FOH exponential step coefficients `(a, c1, c0)` for `z = h / tau_e` (`z = inf` for `L = 0`).
#[inline]
pub(super) fn foh_coefficients(z: f64) -> (f64, f64, f64) {
    if z.is_infinite() {
        return (0.0, 1.0, 0.0);
    }
    let a = (-z).exp();
    if z < 1e-3 {
        // 1 - beta and beta - a cancel: their series to z^4 (relative error below 1e-13).
        let c1 = z * (0.5 - z * (1.0 / 6.0 - z * (1.0 / 24.0 - z / 120.0)));
        let c0 = z * (0.5 - z * (1.0 / 3.0 - z * (1.0 / 8.0 - z / 30.0)));
        return (a, c1, c0);
    }
    let beta = -(-z).exp_m1() / z; // (1 - a) tau / h
    (a, 1.0 - beta, beta - a)
}

/// A prepared excitation: the channel-constant table for one stroke.
struct Prepared<'a> {
    machine: &'a Machine,
    constants: &'a dyn ForceConstants,
    connection: Connection,
    steps: usize,
    channels: usize,
    omega: f64,
    amplitude: f64,
}

/// Simulate the machine under `connection` with load `r_ext` (ohm), frequency `frequency`
/// (Hz) and amplitude `amplitude` (m). Returns the performance at `r_ext` and the peak ratio
/// `F_max / v_max` with the loads shorted (`R_ext = 0`).
pub fn simulate(
    machine: &Machine,
    connection: Connection,
    r_ext: f64,
    frequency: f64,
    amplitude: f64,
    options: &DynamicOptions,
    workspace: &mut Workspace,
) -> Result<(Performance, f64), DamperError> {
    simulate_with(
        machine,
        &machine.layout,
        connection,
        r_ext,
        frequency,
        amplitude,
        options,
        workspace,
    )
}

/// [`simulate`] with the coils' force constants taken from `constants` rather than the
/// machine's lumped flux profile: for a field solution's table over the stroke
/// (`crate::fem::tubular::LinkageTable`), which sees saturation and the field outside the tube.
/// The machine still gives the winding, resistances, inductance and connections.
#[allow(clippy::too_many_arguments)]
pub fn simulate_with(
    machine: &Machine,
    constants: &dyn ForceConstants,
    connection: Connection,
    r_ext: f64,
    frequency: f64,
    amplitude: f64,
    options: &DynamicOptions,
    workspace: &mut Workspace,
) -> Result<(Performance, f64), DamperError> {
    options.validate()?;
    let prepared = prepare(
        machine, constants, connection, frequency, amplitude, options, workspace,
    );
    let loaded = run(&prepared, r_ext, options.cycles, workspace);
    let shorted = if r_ext == 0.0 {
        loaded
    } else {
        run(&prepared, 0.0, 1, workspace)
    };
    Ok((loaded, shorted.damping_peak))
}

fn prepare<'a>(
    machine: &'a Machine,
    constants: &'a dyn ForceConstants,
    connection: Connection,
    frequency: f64,
    amplitude: f64,
    options: &DynamicOptions,
    workspace: &mut Workspace,
) -> Prepared<'a> {
    let steps = options.steps_per_cycle;
    let channels = machine.channels(connection, 0.0).count;
    let half = steps / 2;
    let quarter = steps / 4;
    workspace.table.clear();
    workspace.table.resize((half + 1) * channels, 0.0);
    let mut grads = [0.0; MAX_COILS];
    let mut k = [0.0; MAX_CHANNELS];
    let dtheta = core::f64::consts::TAU / steps as f64;
    workspace.cosine.clear();
    workspace
        .cosine
        .extend((0..steps).map(|n| (n as f64 * dtheta).cos()));
    for j in 0..=half {
        let theta = (j as f64 - quarter as f64) * dtheta;
        let x = machine.armature_offset + amplitude * theta.sin();
        constants.gradients(x, &mut grads);
        machine.channel_constants(connection, &grads, &mut k);
        workspace.table[j * channels..(j + 1) * channels].copy_from_slice(&k[..channels]);
    }
    Prepared {
        machine,
        constants,
        connection,
        steps,
        channels,
        omega: core::f64::consts::TAU * frequency,
        amplitude,
    }
}

/// Row of the half-cycle table holding step `n`'s position.
#[inline]
pub(super) fn table_row(n: usize, steps: usize) -> usize {
    let quarter = steps / 4;
    if n <= quarter {
        n + quarter
    } else {
        // Past the first quarter the stroke mirrors about 3N/4 (and wraps after it).
        n.abs_diff(3 * quarter)
    }
}

fn run(p: &Prepared<'_>, r_ext: f64, cycles: usize, ws: &mut Workspace) -> Performance {
    let ch: Channels = p.machine.channels(p.connection, r_ext);
    let m = p.channels;
    let steps = p.steps;
    let h = core::f64::consts::TAU / p.omega / steps as f64;
    let mut a = [0.0; MAX_CHANNELS];
    let mut c1 = [0.0; MAX_CHANNELS];
    let mut c0 = [0.0; MAX_CHANNELS];
    let mut decay = [0.0; MAX_CHANNELS];
    let mut r_load = [0.0; MAX_CHANNELS];
    let mut r_wind = [0.0; MAX_CHANNELS];
    for c in 0..m {
        let (rw, rl, l) = ch.parameters(c);
        r_wind[c] = rw;
        r_load[c] = rl;
        let rt = rw + rl;
        let z = if l > 0.0 { h * rt / l } else { f64::INFINITY };
        let (ac, c1c, c0c) = foh_coefficients(z);
        a[c] = ac;
        c1[c] = c1c / rt;
        c0[c] = c0c / rt;
        // 1 - a^N, accurately for a near 1.
        decay[c] = if z.is_infinite() {
            1.0
        } else {
            -(-(z * steps as f64)).exp_m1()
        };
    }
    let v_max = p.amplitude * p.omega;
    let table = &ws.table;

    // Pass 1: one period from rest gives b; the periodic start is b / (1 - a^N).
    let mut current = [0.0; MAX_CHANNELS];
    let mut u_prev = [0.0; MAX_CHANNELS];
    let row0 = table_row(0, steps);
    for c in 0..m {
        u_prev[c] = -table[row0 * m + c] * v_max;
    }
    for n in 0..steps {
        let row = table_row((n + 1) % steps, steps);
        let vel = -v_max * ws.cosine[(n + 1) % steps];
        let k_row = &table[row * m..row * m + m];
        for c in 0..m {
            let u = k_row[c] * vel;
            current[c] = a[c] * current[c] + c1[c] * u + c0[c] * u_prev[c];
            u_prev[c] = u;
        }
    }
    for c in 0..m {
        current[c] /= decay[c];
    }

    // Pass 2: record. Coil currents: channel c for the standard and star connections' coils;
    // the delta's windings carry their differential channel plus the circulating one (the
    // last).
    let groups = ch.differential;
    let circulating = (m > groups).then_some(groups);
    let mut sums = CycleSums::default();
    ws.force.clear();
    ws.force.resize(steps, 0.0);
    ws.states.clear();
    ws.states.resize(steps * m, 0.0);
    let total_steps = steps * cycles;
    for n in 0..total_steps {
        let idx = n % steps;
        let row = table_row(idx, steps);
        let cos = ws.cosine[idx];
        let vel = v_max * cos;
        let k_row = &table[row * m..row * m + m];
        let next = (idx + 1) % steps;
        let row1 = table_row(next, steps);
        let vel1 = -v_max * ws.cosine[next];
        let k1 = &table[row1 * m..row1 * m + m];
        if n < steps {
            ws.states[n * m..(n + 1) * m].copy_from_slice(&current[..m]);
        }
        // Sample at step n, then step to n + 1, in one pass over the channels.
        let (mut force, mut p_load, mut p_cu) = (0.0, 0.0, 0.0);
        let loop_current = circulating.map_or(0.0, |c| current[c]);
        for c in 0..groups {
            sums.add_coil(c, current[c] + loop_current);
        }
        for c in 0..m {
            let i = current[c];
            force += i * k_row[c];
            p_load += r_load[c] * i * i;
            p_cu += r_wind[c] * i * i;
            current[c] = a[c] * i + c1[c] * (k1[c] * vel1) - c0[c] * (k_row[c] * vel);
        }
        sums.add(force, vel, p_load, p_cu);
        if n < steps {
            ws.force[n] = force;
        }
    }
    let f_max = sums.force_max;
    // Refine every local maximum of |F| within PEAK_CANDIDATE_BAND of the largest sample: the
    // force can have near-equal peaks, and the true largest may fall between samples.
    let mut force_max = f_max;
    for start in refine_candidates(&ws.force, f_max) {
        let mut state = [0.0; MAX_CHANNELS];
        state[..m].copy_from_slice(&ws.states[start * m..(start + 1) * m]);
        force_max = force_max.max(refine_peak(p, &ch, &state, (start + 1) % steps, h));
    }
    sums.performance(force_max, v_max, total_steps)
}

/// The sums over the recorded samples that [`Performance`] is made of.
#[derive(Debug, Clone, Copy)]
pub(super) struct CycleSums {
    force_velocity: f64,
    load: f64,
    load_squared: f64,
    copper: f64,
    /// The largest `|F|` of the samples.
    pub(super) force_max: f64,
    /// Sum of the squared current of every coil (or group of coils carrying one current).
    coil_square: [f64; MAX_COILS],
    /// The largest `|i|` of any coil.
    coil_peak: f64,
}

impl Default for CycleSums {
    fn default() -> Self {
        CycleSums {
            force_velocity: 0.0,
            load: 0.0,
            load_squared: 0.0,
            copper: 0.0,
            force_max: 0.0,
            coil_square: [0.0; MAX_COILS],
            coil_peak: 0.0,
        }
    }
}

impl CycleSums {
    /// One sample: force `force` (N) at velocity `vel` (m/s), load and copper powers (W).
    #[inline]
    pub(super) fn add(&mut self, force: f64, vel: f64, p_load: f64, p_cu: f64) {
        self.force_velocity += force * vel;
        self.load += p_load;
        self.load_squared += p_load * p_load;
        self.copper += p_cu;
        self.force_max = self.force_max.max(force.abs());
    }

    /// One sample of coil (or coil group) `k`'s current `current` (A).
    #[inline]
    pub(super) fn add_coil(&mut self, k: usize, current: f64) {
        self.coil_square[k] += current * current;
        self.coil_peak = self.coil_peak.max(current.abs());
    }

    /// The means over `samples`, with the refined peak `force_max` at peak velocity `v_max`.
    pub(super) fn performance(&self, force_max: f64, v_max: f64, samples: usize) -> Performance {
        let count = samples as f64;
        let mean_v2 = 0.5 * v_max * v_max;
        let p_load = self.load / count;
        let p_cu = self.copper / count;
        let total = p_load + p_cu;
        Performance {
            force_max,
            damping_peak: force_max / v_max,
            damping_energy: -(self.force_velocity / count) / mean_v2,
            power_load_mean: p_load,
            power_load_rms: (self.load_squared / count).sqrt(),
            power_copper_mean: p_cu,
            efficiency: if total > 0.0 { p_load / total } else { 0.0 },
            coil_current_rms: (self.coil_square.iter().fold(0.0, |a: f64, &b| a.max(b)) / count)
                .sqrt(),
            coil_current_peak: self.coil_peak,
        }
    }
}

/// The samples whose force is a local maximum of `|F|` within [`PEAK_CANDIDATE_BAND`] of the
/// largest `f_max`, each given by the step before it (where the refinement starts).
pub(super) fn refine_candidates(force: &[f64], f_max: f64) -> impl Iterator<Item = usize> + '_ {
    let steps = force.len();
    (0..steps).filter_map(move |n| {
        let here = force[n].abs();
        let before = force[(n + steps - 1) % steps].abs();
        let after = force[(n + 1) % steps].abs();
        (here >= before && here >= after && here >= (1.0 - PEAK_CANDIDATE_BAND) * f_max)
            .then_some((n + steps - 1) % steps)
    })
}

/// Sub-steps per time step in the peak refinement.
pub(super) const PEAK_SUBSTEPS: usize = 32;

/// Local maxima of `|F|` this close (relative) to the largest sample are refined.
const PEAK_CANDIDATE_BAND: f64 = 0.02;

/// The largest `|F|` within one step either side of sample `peak_step`, found by re-running the
/// channels from `currents` (the state at `peak_step - 1`) with `PEAK_SUBSTEPS` exact sub-steps
/// a step and the channel constants evaluated at every sub-step. Needed because the square
/// profile's force has corners, often at the peak, which no interpolation of samples resolves.
fn refine_peak(
    p: &Prepared<'_>,
    ch: &Channels,
    currents: &[f64; MAX_CHANNELS],
    peak_step: usize,
    h: f64,
) -> f64 {
    let m = p.channels;
    let sub = h / PEAK_SUBSTEPS as f64;
    let mut a = [0.0; MAX_CHANNELS];
    let mut c1 = [0.0; MAX_CHANNELS];
    let mut c0 = [0.0; MAX_CHANNELS];
    for c in 0..m {
        let (rw, rl, l) = ch.parameters(c);
        let rt = rw + rl;
        let z = if l > 0.0 { sub * rt / l } else { f64::INFINITY };
        let (ac, c1c, c0c) = foh_coefficients(z);
        a[c] = ac;
        c1[c] = c1c / rt;
        c0[c] = c0c / rt;
    }
    let mut grads = [0.0; MAX_COILS];
    let mut k = [0.0; MAX_CHANNELS];
    let t_start = (peak_step as f64 - 1.0) * h;
    let constants = |t: f64, k: &mut [f64; MAX_CHANNELS], grads: &mut [f64; MAX_COILS]| {
        let x = p.machine.armature_offset + p.amplitude * (p.omega * t).sin();
        p.constants.gradients(x, grads);
        p.machine.channel_constants(p.connection, grads, k);
        p.amplitude * p.omega * (p.omega * t).cos()
    };
    let mut i = *currents;
    let mut v = constants(t_start, &mut k, &mut grads);
    let mut u_prev = [0.0; MAX_CHANNELS];
    for c in 0..m {
        u_prev[c] = -k[c] * v;
    }
    let mut best = 0.0f64;
    for s in 1..=2 * PEAK_SUBSTEPS {
        v = constants(t_start + s as f64 * sub, &mut k, &mut grads);
        let mut force = 0.0;
        for c in 0..m {
            let u = -k[c] * v;
            i[c] = a[c] * i[c] + c1[c] * u + c0[c] * u_prev[c];
            u_prev[c] = u;
            force += i[c] * k[c];
        }
        best = best.max(force.abs());
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn foh_limits() {
        // Small z: the series a = 1 - z + z^2/2, c1 = z/2 - z^2/6, c0 = z/2 - z^2/3 (the
        // trapezoidal rule to first order).
        let z = 1e-6;
        let (a, c1, c0) = foh_coefficients(z);
        assert!((a - (1.0 - z + 0.5 * z * z)).abs() < 1e-16);
        assert!((c1 - (0.5 * z - z * z / 6.0)).abs() < 1e-18, "{c1}");
        assert!((c0 - (0.5 * z - z * z / 3.0)).abs() < 1e-18, "{c0}");
        // Constant forcing: i -> a i + (1 - a) u / R exactly.
        for &z in &[1e-4, 1e-3, 0.5, 3.0, 40.0] {
            let (a, c1, c0) = foh_coefficients(z);
            assert!((c1 + c0 - (1.0 - a)).abs() < 1e-15, "z = {z}");
        }
        assert_eq!(foh_coefficients(f64::INFINITY), (0.0, 1.0, 0.0));
    }

    #[test]
    fn table_rows_mirror_the_stroke() {
        let steps = 64;
        for n in 0..steps {
            let row = table_row(n, steps);
            let theta = core::f64::consts::TAU * n as f64 / steps as f64;
            let theta_row = core::f64::consts::TAU * (row as f64 - 16.0) / steps as f64;
            assert!((theta.sin() - theta_row.sin()).abs() < 1e-14, "n = {n}");
        }
    }
}
