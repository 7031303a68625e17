//! The coil-by-coil machine with the full inductance matrix: mutual inductance between the
//! stator's coils in the circuit equations of every connection (thesis section 3.3.2, figure
//! 3.7), in the small-stroke closed form.
//!
//! # Inductance matrix
//! The coils are identical, coaxial and contiguous (window `r_a..r_c` by `tau / 3`), so the
//! matrix is Toeplitz: `M_ij = k_|i-j| L_coil`, with `L_coil` the chosen self-inductance estimate
//! ([`super::InductanceModel`]) and `k_d` the coupling coefficient of two coils `d` apart
//! computed for the air-core windings ([`crate::inductance`], the sheet integral of the cel
//! closed form, checked against Neumann's formula to 6e-11). Carrying the air-core coupling
//! over to an iron-cored self-inductance assumes iron raises self and mutual flux alike; it is
//! the documented choice because the thesis leaves the magnetic path open (its eq 2.43), and it
//! keeps the matrix positive definite (`D K D` with `K` positive definite). Zero coupling
//! (`k_d = 0` for `d > 0`) is exactly the uncoupled model of [`super::machine`].
//!
//! # Circuit equations
//! With mesh currents `j` and coil currents `i = C j`, the loop equations are
//! `(C^T M C) dj/dt + (C^T R C + R_L) j = C^T e`, `e_k = -(d lambda_k / dx) v`, and the force is
//! `F = g^T C j`. The meshes:
//! - **standard**: one per coil, `C = I`, a load `R_ext` in each;
//! - **star** (no neutral): two meshes through phases (a, b) and (b, c); phase currents
//!   `P j` with `P = [[1, 0], [-1, 1], [0, -1]]`, coil `k` carrying `s_k` times its phase's;
//!   a load `R_ext` in each phase's line;
//! - **delta**: a mesh through each phase winding and the load branch across it, and one round
//!   the winding triangle; winding `p` carries `j_p + j_3`, load branch `p` carries `j_p`.
//!
//! In the small-stroke limit the EMFs are sinusoidal phasors and the complex system
//! `Z J = -V C^T g`, `Z = C^T (R + jwM) C + R_L`, is solved by Gaussian elimination with partial
//! pivoting (at most 48 meshes). The force phasor is `-V g^T C Z^-1 C^T g`; the load power
//! `Σ_b R_ext |I_b|² / 2`, its RMS `sqrt(P² + |Σ_b R_ext I_b²|² / 8)` (the currents no longer
//! share one phase), the copper loss `Σ_k R |i_k|² / 2`.

use super::error::DamperError;
use super::linkage::{CoilLayout, MAX_COILS};
use super::machine::{Connection, Machine, Performance};
use crate::body::Coil;
use crate::inductance;

/// Coupling coefficients `k_d` of two of the machine's coils `d` apart, `d = 0..coils`
/// (`k_0 = 1`), of the air-core windings.
pub fn coil_coupling(machine: &Machine) -> Result<Vec<f64>, DamperError> {
    let w = machine.winding.window;
    let coil = |z: f64| Coil {
        r_inner: w.inner_radius,
        r_outer: w.outer_radius,
        height: w.length,
        z_center: z,
        turns: 1.0,
        current: 0.0,
    };
    let first = coil(0.0);
    let l = inductance::self_inductance(&first).map_err(geometry)?;
    let mut k = vec![1.0; machine.layout.coils()];
    for (d, value) in k.iter_mut().enumerate().skip(1) {
        let m =
            inductance::mutual_inductance(&first, &coil(d as f64 * w.length)).map_err(geometry)?;
        *value = m / l;
    }
    Ok(k)
}

fn geometry(e: crate::GeometryError) -> DamperError {
    DamperError::Invalid {
        name: "coil window for the mutual inductance",
        requirement: match e {
            crate::GeometryError::BadOrder { .. } => "a valid quadrature order",
            _ => "a valid coaxial coil",
        },
        value: f64::NAN,
    }
}

/// The machine's inductance matrix (H, row-major `coils × coils`): `k_|i-j| L_coil` from the
/// coupling coefficients `coupling` of [`coil_coupling`] (or any others, `coupling[0] = 1`).
pub fn inductance_matrix(machine: &Machine, coupling: &[f64]) -> Vec<f64> {
    let n = machine.layout.coils();
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = coupling[i.abs_diff(j)] * machine.coil_inductance;
        }
    }
    m
}

/// The machine's inductance matrix with the air-core coupling of its coils:
/// [`inductance_matrix`] of [`coil_coupling`].
pub fn air_core_matrix(machine: &Machine) -> Result<Vec<f64>, DamperError> {
    Ok(inductance_matrix(machine, &coil_coupling(machine)?))
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct C64 {
    re: f64,
    im: f64,
}

impl C64 {
    const ZERO: C64 = C64 { re: 0.0, im: 0.0 };
    fn new(re: f64, im: f64) -> Self {
        C64 { re, im }
    }
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C64) -> C64 {
        C64::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn scale(self, s: f64) -> C64 {
        C64::new(self.re * s, self.im * s)
    }
    fn div(self, o: C64) -> C64 {
        let d = o.re * o.re + o.im * o.im;
        C64::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn norm_sq(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
}

/// Solves `a x = b` (`a` row-major `n × n`, overwritten) by Gaussian elimination with partial
/// pivoting; `None` when singular.
fn solve(a: &mut [C64], b: &mut [C64], n: usize) -> Option<()> {
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| {
            a[x * n + col]
                .norm_sq()
                .total_cmp(&a[y * n + col].norm_sq())
        })?;
        if a[pivot * n + col].norm_sq() == 0.0 {
            return None;
        }
        if pivot != col {
            for j in 0..n {
                a.swap(pivot * n + j, col * n + j);
            }
            b.swap(pivot, col);
        }
        let p = a[col * n + col];
        for row in col + 1..n {
            let f = a[row * n + col].div(p);
            if f == C64::ZERO {
                continue;
            }
            for j in col..n {
                a[row * n + j] = a[row * n + j].sub(f.mul(a[col * n + j]));
            }
            b[row] = b[row].sub(f.mul(b[col]));
        }
    }
    for row in (0..n).rev() {
        let mut s = b[row];
        for j in row + 1..n {
            s = s.sub(a[row * n + j].mul(b[j]));
        }
        b[row] = s.div(a[row * n + row]);
    }
    Some(())
}

/// The mesh matrix `C` (coils × meshes) and the load-branch matrix `B` (loads × meshes) of a
/// connection (see the module documentation).
pub(super) fn meshes(connection: Connection, coils: usize) -> (usize, Vec<f64>, usize, Vec<f64>) {
    const P: [[f64; 2]; 3] = [[1.0, 0.0], [-1.0, 1.0], [0.0, -1.0]];
    match connection {
        Connection::Standard => {
            let mut c = vec![0.0; coils * coils];
            for k in 0..coils {
                c[k * coils + k] = 1.0;
            }
            (coils, c.clone(), coils, c)
        }
        Connection::Star => {
            let mut c = vec![0.0; coils * 2];
            for k in 0..coils {
                for j in 0..2 {
                    c[k * 2 + j] = CoilLayout::sign(k) * P[k % 3][j];
                }
            }
            (2, c, 3, P.iter().flatten().copied().collect())
        }
        Connection::Delta => {
            let mut c = vec![0.0; coils * 4];
            for k in 0..coils {
                c[k * 4 + k % 3] = CoilLayout::sign(k);
                c[k * 4 + 3] = CoilLayout::sign(k);
            }
            let mut b = vec![0.0; 3 * 4];
            for p in 0..3 {
                b[p * 4 + p] = 1.0;
            }
            (4, c, 3, b)
        }
    }
}

/// Small-stroke performance of the machine with the inductance matrix `matrix` (H, row-major
/// `coils × coils`, symmetric) at angular frequency `omega`, amplitude `amplitude`, load
/// `r_ext`, with the coil gradients `grads[..coils]` (V s/m); also the peak ratio
/// `F_max / v_max` with the loads shorted. Errors if the circuit matrix is singular (only
/// possible for a matrix that is not positive semi-definite, or no resistance and no
/// inductance).
pub fn small_stroke(
    machine: &Machine,
    matrix: &[f64],
    grads: &[f64],
    connection: Connection,
    r_ext: f64,
    omega: f64,
    amplitude: f64,
) -> Result<(Performance, f64), DamperError> {
    let coils = machine.layout.coils();
    let r = machine.coil_resistance;
    let (m, c, loads, b) = meshes(connection, coils);
    // C^T g and C^T (R + j w M) C, the latter independent of the load.
    let kvec: Vec<f64> = (0..m)
        .map(|j| (0..coils).map(|k| c[k * m + j] * grads[k]).sum())
        .collect();
    let mut winding = vec![C64::ZERO; m * m];
    for a in 0..m {
        for bb in 0..m {
            let mut re = 0.0;
            let mut im = 0.0;
            for k in 0..coils {
                let ck = c[k * m + a];
                if ck == 0.0 {
                    continue;
                }
                re += ck * r * c[k * m + bb];
                for l in 0..coils {
                    im += ck * omega * matrix[k * coils + l] * c[l * m + bb];
                }
            }
            winding[a * m + bb] = C64::new(re, im);
        }
    }
    let v = amplitude * omega;
    let run = |load: f64| -> Result<(C64, Vec<C64>), DamperError> {
        let mut z = winding.clone();
        for a in 0..m {
            for bb in 0..m {
                let rl: f64 = (0..loads).map(|p| b[p * m + a] * b[p * m + bb]).sum();
                z[a * m + bb] = z[a * m + bb].add(C64::new(load * rl, 0.0));
            }
        }
        // J per unit velocity: Z J = C^T g (the sign of the EMF is carried by the force's).
        let mut j: Vec<C64> = kvec.iter().map(|&x| C64::new(x, 0.0)).collect();
        solve(&mut z, &mut j, m).ok_or(DamperError::Invalid {
            name: "circuit matrix of the coupled coils",
            requirement: "non-singular",
            value: machine.coil_inductance,
        })?;
        let d = (0..m).fold(C64::ZERO, |acc, a| acc.add(j[a].scale(kvec[a])));
        Ok((d, j))
    };
    let (short, _) = run(0.0)?;
    let (d, j) = run(r_ext)?;
    // Branch (or coil) `i`'s current phasor from the mesh currents, rows of width `m`.
    let current = |rows: &[f64], i: usize| -> C64 {
        (0..m).fold(C64::ZERO, |acc, a| acc.add(j[a].scale(rows[i * m + a] * v)))
    };
    let mut p_load = 0.0;
    let mut osc = C64::ZERO;
    for p in 0..loads {
        let ib = current(&b, p);
        p_load += 0.5 * r_ext * ib.norm_sq();
        osc = osc.add(ib.mul(ib).scale(0.5 * r_ext));
    }
    let p_cu: f64 = (0..coils).map(|k| 0.5 * r * current(&c, k).norm_sq()).sum();
    let coil_amplitude = (0..coils)
        .map(|k| current(&c, k).norm_sq())
        .fold(0.0, f64::max)
        .sqrt();
    let damping_peak = d.norm_sq().sqrt();
    let total = p_load + p_cu;
    Ok((
        Performance {
            force_max: damping_peak * v,
            damping_peak,
            damping_energy: d.re,
            power_load_mean: p_load,
            power_load_rms: (p_load * p_load + 0.5 * osc.norm_sq()).sqrt(),
            power_copper_mean: p_cu,
            efficiency: if total > 0.0 { p_load / total } else { 0.0 },
            coil_current_rms: coil_amplitude * core::f64::consts::FRAC_1_SQRT_2,
            coil_current_peak: coil_amplitude,
        },
        short.norm_sq().sqrt(),
    ))
}

/// [`small_stroke`] with the gradients of the machine's flux profile at its mean position.
pub fn small_stroke_at_mean(
    machine: &Machine,
    matrix: &[f64],
    connection: Connection,
    r_ext: f64,
    omega: f64,
    amplitude: f64,
) -> Result<(Performance, f64), DamperError> {
    let mut grads = [0.0; MAX_COILS];
    machine
        .layout
        .linkage_gradients(machine.armature_offset, &mut grads);
    small_stroke(machine, matrix, &grads, connection, r_ext, omega, amplitude)
}
