//! The coil-by-coil time-domain model with the full inductance matrix: the mesh equations of
//! [`super::coupled`], `L_m dj/dt + R_t j = u(t)`, `L_m = C^T M C`, `R_t = C^T R C + R_ext B^T B`,
//! `u = C^T e`, `e_k = -(d lambda_k / dx)(x) v`, under the sinusoidal stroke of
//! [`super::dynamic`], at any stroke (the flux profile is not linearised).
//!
//! # Modes
//! `L_m` is symmetric positive definite (the coils' air-core matrix is, and `C` has full
//! column rank) and `R_t` symmetric positive definite, so the pencil `(R_t, L_m)` has real
//! positive eigenvalues `lambda_c` and `L_m`-orthonormal eigenvectors: with
//! `P = L_m^(-1/2) U`, `U` the eigenvectors of `L_m^(-1/2) R_t L_m^(-1/2)`, the mesh currents
//! are `j = P q` and each modal current obeys the scalar equation
//! `dq_c/dt + lambda_c q_c = (P^T u)_c`. Each is stepped by the uncoupled model's exact
//! exponential propagator with first-order-hold forcing (an RL circuit of `L = 1`,
//! `R = lambda_c`), and its periodic start is found the same way (`b / (1 - a^N)`), so the
//! coupled model keeps every property of [`super::dynamic`]: unconditionally stable, exact for
//! piecewise-linear forcing, no settling transient. The force is `F = g^T C j = k_q^T q` with
//! the modal constants `k_q = P^T C^T g`; the load and copper powers come from the branch and
//! coil currents `B P q` and `C P q`.
//!
//! # Cost and checks
//! Two symmetric eigendecompositions per load (faer's), a table of modal constants over half a
//! cycle, then per step the modal update and the `(coils + loads) x meshes` products for the
//! powers. With zero mutual inductance the modes are the uncoupled channels (tested against
//! [`super::dynamic::simulate`] for every connection); at a small stroke the result tends to
//! the coupled closed form [`super::coupled::small_stroke_at_mean`] (tested). A machine without
//! inductance (`L = 0`) has algebraic currents and no coupling: it runs the uncoupled model.

use super::coupled::meshes;
use super::dynamic::{
    foh_coefficients, refine_candidates, simulate, table_row, CycleSums, DynamicOptions, Workspace,
};
use super::error::DamperError;
use super::linkage::MAX_COILS;
use super::machine::{Connection, Machine, Performance};
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, Side};

/// The circuit of one connection in mesh form (row-major matrices) and the split of its mesh
/// space by the inductance matrix.
struct MeshCircuit {
    meshes: usize,
    loads: usize,
    /// Coil currents from mesh currents, `coils x meshes`.
    coil_rows: Vec<f64>,
    /// Load-branch currents from mesh currents, `loads x meshes`.
    load_rows: Vec<f64>,
    /// Eigenvectors of `L_m` with a positive eigenvalue, `meshes x r`.
    inductive: Mat<f64>,
    /// Their eigenvalues (H).
    inductances: Vec<f64>,
    /// Eigenvectors of `L_m` in its null space, `meshes x (meshes - r)`: meshes through loads
    /// only (the delta's loop of the three load branches), algebraic.
    resistive: Mat<f64>,
}

/// The modes of a [`MeshCircuit`] at one load: `j = J q + Z u`, `dq/dt + Lambda q = J^T u`.
struct Modes {
    rates: Vec<f64>,
    /// `J`, `meshes x r`.
    modal: Mat<f64>,
    /// `Z`, `meshes x meshes` (zero without resistive meshes).
    feedthrough: Mat<f64>,
}

fn not_definite(value: f64) -> DamperError {
    DamperError::Invalid {
        name: "mesh inductance matrix of the coupled coils",
        requirement: "positive semi-definite, positive on every mesh through a coil",
        value,
    }
}

/// Eigenvalues below this fraction of the largest count as zero inductance.
const NULL_INDUCTANCE: f64 = 1e-9;

impl MeshCircuit {
    fn new(machine: &Machine, matrix: &[f64], connection: Connection) -> Result<Self, DamperError> {
        let coils = machine.layout.coils();
        let (m, c, loads, b) = meshes(connection, coils);
        let lm = Mat::from_fn(m, m, |a, bb| {
            let mut s = 0.0;
            for k in 0..coils {
                let ck = c[k * m + a];
                if ck == 0.0 {
                    continue;
                }
                for l in 0..coils {
                    s += ck * matrix[k * coils + l] * c[l * m + bb];
                }
            }
            s
        });
        let eig = lm
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| not_definite(f64::NAN))?;
        let d = eig.S().column_vector();
        let q = eig.U();
        let largest = (0..m).map(|i| d[i]).fold(0.0, f64::max);
        let (null, positive): (Vec<usize>, Vec<usize>) =
            (0..m).partition(|&i| d[i].abs() <= NULL_INDUCTANCE * largest);
        if let Some(i) = (0..m).find(|&i| d[i] < -NULL_INDUCTANCE * largest) {
            return Err(not_definite(d[i]));
        }
        // A null direction must carry no coil current: its mesh is resistive (loads only).
        for &i in &null {
            let coil_current = (0..coils)
                .map(|k| (0..m).map(|a| c[k * m + a] * q[(a, i)]).sum::<f64>().abs())
                .fold(0.0, f64::max);
            if coil_current > 1e-6 {
                return Err(not_definite(d[i]));
            }
        }
        let pick = |cols: &[usize]| Mat::from_fn(m, cols.len(), |a, j| q[(a, cols[j])]);
        Ok(Self {
            meshes: m,
            loads,
            coil_rows: c,
            load_rows: b,
            inductive: pick(&positive),
            inductances: positive.iter().map(|&i| d[i]).collect(),
            resistive: pick(&null),
        })
    }

    /// The modes at load `r_ext` (ohm), the coils' resistance `winding` (ohm).
    fn modes(&self, winding: f64, r_ext: f64) -> Result<Modes, DamperError> {
        let (m, coils) = (self.meshes, self.coil_rows.len() / self.meshes);
        let rt = Mat::from_fn(m, m, |a, bb| {
            let wound: f64 = (0..coils)
                .map(|k| self.coil_rows[k * m + a] * self.coil_rows[k * m + bb])
                .sum();
            let loaded: f64 = (0..self.loads)
                .map(|p| self.load_rows[p * m + a] * self.load_rows[p * m + bb])
                .sum();
            winding * wound + r_ext * loaded
        });
        let (q1, q0) = (&self.inductive, &self.resistive);
        // The algebraic meshes: Q0^T R_t (Q1 x + Q0 y) = Q0^T u, so y = Y^-1 Q0^T (u - R_t Q1 x).
        // Shorted loads (r_ext = 0) leave a loop of shorts whose current does nothing: y = 0.
        let z = if q0.ncols() == 0 || r_ext == 0.0 {
            Mat::zeros(m, m)
        } else {
            let y = q0.transpose() * &rt * q0;
            let inverse = y
                .llt(Side::Lower)
                .map_err(|_| DamperError::Invalid {
                    name: "load resistance of a mesh without inductance",
                    requirement: "positive",
                    value: r_ext,
                })?
                .inverse();
            q0 * inverse * q0.transpose()
        };
        // j = A_x x + Z u with A_x = Q1 - Z R_t Q1; D1 dx/dt + Q1^T R_t A_x x = A_x^T u.
        let ax = q1 - &z * &rt * q1;
        let reduced = q1.transpose() * &rt * &ax;
        let r = self.inductances.len();
        let scale: Vec<f64> = self.inductances.iter().map(|l| 1.0 / l.sqrt()).collect();
        let s = Mat::from_fn(r, r, |a, bb| {
            0.5 * (reduced[(a, bb)] + reduced[(bb, a)]) * scale[a] * scale[bb]
        });
        let eig = s
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| not_definite(f64::NAN))?;
        let rates: Vec<f64> = (0..r).map(|i| eig.S().column_vector()[i]).collect();
        if let Some(&bad) = rates.iter().find(|&&v| !(v > 0.0 && v.is_finite())) {
            return Err(DamperError::Invalid {
                name: "mesh resistance of the coupled coils",
                requirement: "positive definite",
                value: bad,
            });
        }
        let p1 = Mat::from_fn(r, r, |a, bb| scale[a] * eig.U()[(a, bb)]);
        Ok(Modes {
            rates,
            modal: &ax * p1,
            feedthrough: z,
        })
    }
}

/// [`super::dynamic::simulate`] with the inductance matrix `matrix` (H, row-major
/// `coils x coils`, symmetric positive definite; e.g. [`super::coupled::inductance_matrix`]).
/// Returns the performance at `r_ext` and the peak ratio `F_max / v_max` with the loads shorted.
#[allow(clippy::too_many_arguments)]
pub fn simulate_coupled(
    machine: &Machine,
    matrix: &[f64],
    connection: Connection,
    r_ext: f64,
    frequency: f64,
    amplitude: f64,
    options: &DynamicOptions,
    workspace: &mut Workspace,
) -> Result<(Performance, f64), DamperError> {
    if machine.coil_inductance == 0.0 {
        return simulate(
            machine, connection, r_ext, frequency, amplitude, options, workspace,
        );
    }
    options.validate()?;
    let circuit = MeshCircuit::new(machine, matrix, connection)?;
    let omega = core::f64::consts::TAU * frequency;
    let loaded = run(
        machine, &circuit, r_ext, omega, amplitude, options, workspace,
    )?;
    let shorted = if r_ext == 0.0 {
        loaded
    } else {
        let once = DynamicOptions {
            cycles: 1,
            ..*options
        };
        run(machine, &circuit, 0.0, omega, amplitude, &once, workspace)?
    };
    Ok((loaded, shorted.damping_peak))
}

/// One row of constants at armature position `x`: the modal constants `k_q = J^T C^T g`
/// (`r` values), then the feedthrough per unit velocity of the coil currents `C Z C^T g`
/// (`coils`), of the load currents `B Z C^T g` (`loads`), and of the force `g^T C Z C^T g`.
fn constants_row(machine: &Machine, circuit: &MeshCircuit, modes: &Modes, x: f64, out: &mut [f64]) {
    let coils = machine.layout.coils();
    let m = circuit.meshes;
    let r = modes.rates.len();
    let mut grads = [0.0; MAX_COILS];
    machine.layout.linkage_gradients(x, &mut grads);
    let mut mesh = [0.0; MAX_COILS];
    for (a, value) in mesh.iter_mut().enumerate().take(m) {
        *value = (0..coils)
            .map(|k| circuit.coil_rows[k * m + a] * grads[k])
            .sum();
    }
    for (c, value) in out.iter_mut().enumerate().take(r) {
        *value = (0..m).map(|a| modes.modal[(a, c)] * mesh[a]).sum();
    }
    let mut zk = [0.0; MAX_COILS];
    for (a, value) in zk.iter_mut().enumerate().take(m) {
        *value = (0..m).map(|b| modes.feedthrough[(a, b)] * mesh[b]).sum();
    }
    for k in 0..coils {
        out[r + k] = (0..m).map(|a| circuit.coil_rows[k * m + a] * zk[a]).sum();
    }
    for p in 0..circuit.loads {
        out[r + coils + p] = (0..m).map(|a| circuit.load_rows[p * m + a] * zk[a]).sum();
    }
    out[r + coils + circuit.loads] = (0..m).map(|a| mesh[a] * zk[a]).sum();
}

fn run(
    machine: &Machine,
    circuit: &MeshCircuit,
    r_ext: f64,
    omega: f64,
    amplitude: f64,
    options: &DynamicOptions,
    ws: &mut Workspace,
) -> Result<Performance, DamperError> {
    let modes = circuit.modes(machine.coil_resistance, r_ext)?;
    let r = modes.rates.len();
    let m = circuit.meshes;
    let coils = machine.layout.coils();
    let loads = circuit.loads;
    let width = r + coils + loads + 1;
    let steps = options.steps_per_cycle;
    let (half, quarter) = (steps / 2, steps / 4);
    let dtheta = core::f64::consts::TAU / steps as f64;
    let h = dtheta / omega;
    ws.cosine.clear();
    ws.cosine
        .extend((0..steps).map(|n| (n as f64 * dtheta).cos()));
    ws.table.clear();
    ws.table.resize((half + 1) * width, 0.0);
    for j in 0..=half {
        let theta = (j as f64 - quarter as f64) * dtheta;
        let x = machine.armature_offset + amplitude * theta.sin();
        constants_row(
            machine,
            circuit,
            &modes,
            x,
            &mut ws.table[j * width..(j + 1) * width],
        );
    }
    // Coil and load-branch currents from modal currents: C J and B J.
    let from_modes = |rows: &[f64], count: usize| -> Vec<f64> {
        let mut out = vec![0.0; count * r];
        for i in 0..count {
            for c in 0..r {
                out[i * r + c] = (0..m).map(|a| rows[i * m + a] * modes.modal[(a, c)]).sum();
            }
        }
        out
    };
    let coil_modes = from_modes(&circuit.coil_rows, coils);
    let load_modes = from_modes(&circuit.load_rows, loads);
    let coefficients = |step: f64| -> Vec<(f64, f64, f64)> {
        modes
            .rates
            .iter()
            .map(|&rate| {
                let (a, c1, c0) = foh_coefficients(step * rate);
                (a, c1 / rate, c0 / rate)
            })
            .collect()
    };
    let foh = coefficients(h);
    let decay: Vec<f64> = modes
        .rates
        .iter()
        .map(|&rate| -(-(h * rate * steps as f64)).exp_m1())
        .collect();
    let v_max = amplitude * omega;
    let table = &ws.table;
    let row_of = |n: usize| &table[table_row(n, steps) * width..][..width];

    // Pass 1: one period from rest gives b; the periodic start is b / (1 - a^N).
    let mut q = vec![0.0; r];
    let mut u_prev: Vec<f64> = row_of(0)[..r].iter().map(|k| -k * v_max).collect();
    for n in 0..steps {
        let k = row_of((n + 1) % steps);
        let vel = -v_max * ws.cosine[(n + 1) % steps];
        for c in 0..r {
            let (a, c1, c0) = foh[c];
            let u = k[c] * vel;
            q[c] = a * q[c] + c1 * u + c0 * u_prev[c];
            u_prev[c] = u;
        }
    }
    for c in 0..r {
        q[c] /= decay[c];
    }

    // Pass 2: record. Currents and force at a sample: modal part plus the algebraic meshes'
    // feedthrough of the velocity.
    let sample = |k: &[f64], q: &[f64], vel: f64, coil_current: &mut [f64]| -> (f64, f64, f64) {
        let force = (0..r).map(|c| q[c] * k[c]).sum::<f64>() - vel * k[r + coils + loads];
        let p_load: f64 = (0..loads)
            .map(|b| {
                let i = (0..r).map(|c| load_modes[b * r + c] * q[c]).sum::<f64>()
                    - vel * k[r + coils + b];
                r_ext * i * i
            })
            .sum();
        let mut p_cu = 0.0;
        for (j, current) in coil_current[..coils].iter_mut().enumerate() {
            let i = (0..r).map(|c| coil_modes[j * r + c] * q[c]).sum::<f64>() - vel * k[r + j];
            *current = i;
            p_cu += machine.coil_resistance * i * i;
        }
        (force, p_load, p_cu)
    };
    let mut sums = CycleSums::default();
    let mut coil_current = [0.0; MAX_COILS];
    ws.force.clear();
    ws.force.resize(steps, 0.0);
    ws.states.clear();
    ws.states.resize(steps * r, 0.0);
    let total_steps = steps * options.cycles;
    for n in 0..total_steps {
        let idx = n % steps;
        let k = row_of(idx);
        let vel = v_max * ws.cosine[idx];
        let next = (idx + 1) % steps;
        let k1 = row_of(next);
        let vel1 = -v_max * ws.cosine[next];
        if n < steps {
            ws.states[n * r..(n + 1) * r].copy_from_slice(&q);
        }
        let (force, p_load, p_cu) = sample(k, &q, vel, &mut coil_current);
        for (j, &i) in coil_current[..coils].iter().enumerate() {
            sums.add_coil(j, i);
        }
        for c in 0..r {
            let (a, c1, c0) = foh[c];
            q[c] = a * q[c] + c1 * (k1[c] * vel1) - c0 * (k[c] * vel);
        }
        sums.add(force, vel, p_load, p_cu);
        if n < steps {
            ws.force[n] = force;
        }
    }
    let f_max = sums.force_max;
    // The peak between samples, as in the uncoupled model: the modes re-run over the two steps
    // around each candidate with sub-steps and the constants at every sub-step.
    let sub_steps = super::dynamic::PEAK_SUBSTEPS;
    let sub = h / sub_steps as f64;
    let sub_foh = coefficients(sub);
    let mut force_max = f_max;
    let mut k = vec![0.0; width];
    for start in refine_candidates(&ws.force, f_max) {
        let mut state = ws.states[start * r..(start + 1) * r].to_vec();
        let t_start = start as f64 * h;
        let at = |t: f64, k: &mut [f64]| {
            let x = machine.armature_offset + amplitude * (omega * t).sin();
            constants_row(machine, circuit, &modes, x, k);
            amplitude * omega * (omega * t).cos()
        };
        let v = at(t_start, &mut k);
        let mut u_prev: Vec<f64> = k[..r].iter().map(|kc| -kc * v).collect();
        for s in 1..=2 * sub_steps {
            let v = at(t_start + s as f64 * sub, &mut k);
            for c in 0..r {
                let (a, c1, c0) = sub_foh[c];
                let u = -k[c] * v;
                state[c] = a * state[c] + c1 * u + c0 * u_prev[c];
                u_prev[c] = u;
            }
            let force = (0..r).map(|c| state[c] * k[c]).sum::<f64>() - v * k[r + coils + loads];
            force_max = force_max.max(force.abs());
        }
    }
    Ok(sums.performance(force_max, v_max, total_steps))
}
