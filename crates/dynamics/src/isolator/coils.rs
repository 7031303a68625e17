//! The n-stack actuator's coils as the amplifier sees them: every coil at its place in the
//! column, their inductance matrix from the thick-coil closed forms
//! ([`hevis_magnetics::inductance`]), the connection to the amplifier, and the current loop's
//! first-order time constant `L/R` of the equivalent circuit; and one coil's thermal network
//! ([`hevis_magnetics::stack::ThermalSettings`]).
//!
//! # Column and winding sense
//! Every stack is hevis's stack model ([`StackGeometry`], [`StackMaterials`]): a coil from
//! `d + b` to `c`, `e` high, wound from the window at the fill factor. Stack 1 fills
//! `-e <= z <= 0`, stack `k + 1` starts `gap_k` above stack `k` (the static gaps of the
//! equilibrium). Neighbouring magnets are opposed (they repel), and each coil is wound so that
//! a positive current magnetizes it like its own magnet (docs/conventions.md): coil `k` carries
//! `(-1)^(k-1) I` in the physical sense. Seen from the terminals, the pair `(i, j)` therefore has
//! the mutual inductance `L_ij = (-1)^(i+j) M_ij`, `M_ij` the coaxial coils' mutual inductance:
//! neighbours' fluxes oppose.
//!
//! # Connection
//! - [`Connection::Parallel`] (eq 5.26's `k_n` coils on one amplifier, the amplifier's current
//!   `k_n` times the coil current): all coils across the amplifier's terminals. With `v` the
//!   common voltage, `L di/dt + R i = v 1`; the equivalent inductance is
//!   `L_eq = 1 / (1ᵀ L⁻¹ 1)` (two coils: `(L1 L2 - M²) / (L1 + L2 - 2M)`), the equivalent
//!   resistance `R / n`.
//! - [`Connection::Series`]: one current through every coil, `L_eq = 1ᵀ L 1` (two coils:
//!   `L1 + L2 + 2M`), `R_eq = n R`.
//!
//! The current loop's time constant is `tau = L_eq / R_eq`. For series coils it is exact (one
//! current); in parallel it is exact when `1` is an eigenvector of `L` (two identical coils, and
//! any uncoupled set) and otherwise the time constant of the terminals' equivalent inductance
//! (for `n >= 3` the end coils have one neighbour, the middle ones two, and the split of a
//! current step among them is a sum of exponentials).
//!
//! # Domain and accuracy
//! Air core: the prototype's iron parts raise every inductance (the thesis measured its coils
//! with the iron, below 5.2 ms). The matrix is evaluated at the static gaps (the coupling changes
//! with the stroke; at the default 7.5 mm gap a 1 mm stroke changes it by about 3.5 %). Each mutual
//! inductance is accurate to 1e-10 relative ([`hevis_magnetics::inductance`]) and costs about a
//! millisecond: `n (n - 1) / 2` of them per isolator.

use crate::error::DynamicsError;
use hevis_magnetics::inductance::{cholesky, coupling, inductance_matrix};
use hevis_magnetics::stack::{
    stack_coil_network, stack_magnet_volume, stack_winding, StackGeometry, StackMaterials,
    ThermalSettings,
};
use hevis_magnetics::thermal::ThermalNetwork;
use hevis_magnetics::Coil;
use hevis_model::Choice;

/// How the amplifier feeds the coils.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum Connection {
    /// Every coil across the amplifier (eq 5.26's `k_n` coils; the coil current is the force
    /// law's).
    Parallel,
    /// One current through every coil.
    Series,
}

/// The stacks' coils: geometry, winding, connection and thermal settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackCoils {
    /// One stack's geometry (every stack the same).
    pub geometry: StackGeometry,
    /// Wire gauge, fill factor, conductivity and densities (the rest unused here).
    pub materials: StackMaterials,
    /// How the amplifier feeds them.
    pub connection: Connection,
    /// One coil's thermal network settings.
    pub thermal: ThermalSettings,
}

impl Default for StackCoils {
    /// The stack model's defaults: the thesis's configuration-1 optimum (`b/a = 0.6`,
    /// `d/c = 1/12`, `e = 25` mm, `c = 60` mm), AWG 28 at fill factor 0.6 (the thesis's
    /// section 5.1 FEM model; hevis's stack of that winding has a current gain of 255 N/A at
    /// 4 mm, near Table 5.3's 243 N/A), in parallel.
    fn default() -> Self {
        StackCoils {
            geometry: StackGeometry::default(),
            materials: StackMaterials::default(),
            connection: Connection::Parallel,
            thermal: ThermalSettings::default(),
        }
    }
}

/// The coils' circuit at the static gaps.
#[derive(Clone, Debug, PartialEq)]
pub struct CoilCircuit {
    /// Number of coils `n`.
    pub coils: usize,
    /// Turns of one coil.
    pub turns: f64,
    /// Resistance of one coil at 20 C (ohm).
    pub coil_resistance: f64,
    /// The terminal inductance matrix (H, row-major `n x n`, coil 1 the base's), winding sense
    /// included: `L_ij = (-1)^(i+j) M_ij`.
    pub matrix: Vec<f64>,
    /// Coupling coefficients `L_ij / sqrt(L_ii L_jj)` (row-major `n x n`, 1 on the diagonal).
    pub coupling: Vec<f64>,
    /// Inductance seen by the amplifier (H).
    pub equivalent_inductance: f64,
    /// Resistance seen by the amplifier at 20 C (ohm).
    pub equivalent_resistance: f64,
    /// The current loop's first-order time constant `L_eq / R_eq` (s).
    pub time_constant: f64,
}

impl CoilCircuit {
    /// Self-inductance of one coil (H; the base's, all equal).
    pub fn self_inductance(&self) -> f64 {
        self.matrix[0]
    }

    /// The largest `|k|` of neighbouring coils.
    pub fn adjacent_coupling(&self) -> f64 {
        let n = self.coils;
        (0..n - 1)
            .map(|i| self.coupling[i * n + i + 1].abs())
            .fold(0.0, f64::max)
    }

    /// The largest `|k|` of coils two apart (`None` for two coils).
    pub fn next_coupling(&self) -> Option<f64> {
        let n = self.coils;
        (n > 2).then(|| {
            (0..n - 2)
                .map(|i| self.coupling[i * n + i + 2].abs())
                .fold(0.0, f64::max)
        })
    }
}

impl StackCoils {
    /// One stack's winding.
    pub fn winding(&self) -> Result<hevis_magnetics::winding::Winding, DynamicsError> {
        self.geometry.validate()?;
        Ok(stack_winding(&self.geometry, &self.materials)?)
    }

    /// The coils of a column with the pairs' gaps `gaps` (m, bottom first; `n - 1` of them), in
    /// the physical winding sense of each (their currents 0).
    pub fn coils(&self, gaps: &[f64]) -> Result<Vec<Coil>, DynamicsError> {
        let w = self.winding()?;
        let g = &self.geometry;
        let e = g.height;
        let mut bottom = -e;
        let mut out = Vec::with_capacity(gaps.len() + 1);
        for k in 0..=gaps.len() {
            out.push(Coil {
                r_inner: g.magnet_outer_radius(),
                r_outer: g.outer_radius,
                height: e,
                z_center: bottom + 0.5 * e,
                turns: w.turns,
                current: 0.0,
            });
            if let Some(&gap) = gaps.get(k) {
                bottom += e + gap;
            }
        }
        Ok(out)
    }

    /// The circuit of a column with the pairs' gaps `gaps` (m; see the module documentation).
    pub fn circuit(&self, gaps: &[f64]) -> Result<CoilCircuit, DynamicsError> {
        let coils = self.coils(gaps)?;
        let n = coils.len();
        let mut matrix = inductance_matrix(&coils).map_err(|e| {
            DynamicsError::Inconsistent(format!("the stacks' coils at gaps {gaps:?} m: {e}"))
        })?;
        for i in 0..n {
            for j in 0..n {
                if (i + j) % 2 == 1 {
                    matrix[i * n + j] = -matrix[i * n + j];
                }
            }
        }
        let mut k = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                k[i * n + j] = coupling(matrix[i * n + j], matrix[i * n + i], matrix[j * n + j]);
            }
        }
        let r = self.winding()?.resistance();
        let (l_eq, r_eq) = match self.connection {
            Connection::Parallel => (
                parallel_inductance(&matrix, n).ok_or_else(|| {
                    DynamicsError::Inconsistent(format!(
                        "the coils' inductance matrix at gaps {gaps:?} m is not positive definite"
                    ))
                })?,
                r / n as f64,
            ),
            Connection::Series => (series_inductance(&matrix, n), r * n as f64),
        };
        Ok(CoilCircuit {
            coils: n,
            turns: self.winding()?.turns,
            coil_resistance: r,
            matrix,
            coupling: k,
            equivalent_inductance: l_eq,
            equivalent_resistance: r_eq,
            time_constant: l_eq / r_eq,
        })
    }

    /// One coil's thermal network (its copper and its stack's magnet as the capacities).
    pub fn network(&self) -> Result<ThermalNetwork, DynamicsError> {
        let w = self.winding()?;
        Ok(stack_coil_network(
            &self.thermal,
            &self.geometry,
            w.copper_mass(self.materials.copper_density),
            self.materials.magnet_density * stack_magnet_volume(&self.geometry),
        ))
    }
}

/// `1 / (1ᵀ L⁻¹ 1)` (H): the inductance of the coils of the symmetric `n x n` matrix `m` in
/// parallel, by Cholesky (`None` unless `m` is positive definite).
pub fn parallel_inductance(m: &[f64], n: usize) -> Option<f64> {
    let l = cholesky(m, n)?;
    // Solve L y = 1; then 1ᵀ m⁻¹ 1 = |y|².
    let mut y = vec![0.0; n];
    for i in 0..n {
        let mut s = 1.0;
        for k in 0..i {
            s -= l[i * n + k] * y[k];
        }
        y[i] = s / l[i * n + i];
    }
    Some(1.0 / y.iter().map(|v| v * v).sum::<f64>())
}

/// `1ᵀ L 1` (H): the inductance of the coils of the `n x n` matrix `m` in series.
pub fn series_inductance(m: &[f64], n: usize) -> f64 {
    m[..n * n].iter().sum()
}

/// Where the amplifier's current-loop time constant comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum CurrentLoop {
    /// The amplifier's own `tau_a` ([`crate::controller::Amplifier::time_constant`]).
    Given,
    /// `L_eq / R_eq` of the coils at the static gaps ([`StackCoils::circuit`]), replacing it.
    Coils,
}
