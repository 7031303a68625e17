//! The three-phase machine as the single circuit of thesis eq 4.1,
//! `L_c di/dt + (R_c + R_l) i = k_v v`, with the same mean force and the same load power at a
//! relative velocity `v`.
//!
//! # The machine
//! `3 n` coils (`n` coils per phase), each of `N` turns, resistance `R` and inductance `L`
//! (mutual inductance neglected, as in `hevis_magnetics::tubular::machine`), each with its own
//! force constant `K_k(x) = d lambda_k / dx` at armature position `x` (thesis eq 2.14 coil by
//! coil: the lumped flux profile of `hevis_magnetics::tubular::linkage`, which varies along the
//! stroke and is not "all turns excited"). A connection makes independent channels
//! `L'_c di_c/dt + (R_w,c + R_l,c) i_c = -K_c(x) v`, `K_c = sum_k W_ck K_k`, force on the
//! armature `F = sum_c K_c i_c`:
//! - **standard** (each coil on its own load `R_ext`): one channel per coil, `K_c = K_k`,
//!   `R_w = R`, `L' = L`, `R_l = R_ext`;
//! - **star** (phases of `n` coils in series with signs `s_k`, star load, no neutral): three
//!   channels `K_p = sum_(k in p) s_k K_k - (1/3) sum_k s_k K_k`, `R_w = n R`, `L' = n L`,
//!   `R_l = R_ext`;
//! - **delta**: the star's three channels plus the current circulating round the winding loop,
//!   `K_0 = sum_k s_k K_k`, `R_w = 3 n R`, `L' = 3 n L`, no load.
//!
//! # Constants at a constant velocity
//! At constant `v` the currents settle to `i_c = -K_c v / (R_w,c + R_l,c)`, so
//! - mean force `F = c_e v` with `c_e = sum_c K_c^2 / (R_w,c + R_l,c)`,
//! - load power `P = v^2 sum_c R_l,c K_c^2 / (R_w,c + R_l,c)^2`.
//!
//! Eq 4.1's circuit gives `F = k_v^2 v / (R_c + R_l)` (eq 4.1 times `k_v`, eq 2.19) and
//! `P = R_l k_v^2 v^2 / (R_c + R_l)^2` (eqs 4.14-4.15). Two conditions for three constants:
//! only `k_v^2 / R_c` is fixed at a given `R_l / R_c`, which is the redundancy of eq 4.18's
//! design vector. The choice made here: **`R_c` is the winding resistance one load sees** (one
//! coil for standard, one phase `n R` for star and delta), so that one load resistor is
//! `R_ext = (R_l / R_c) R_c`, the `--r-ext-ohm` of `hevis sweep damper`. With the load fraction
//! `eta = P / (F v)`:
//!
//! `R_l / R_c = eta / (1 - eta)`, `k_v^2 = c_e R_c (1 + R_l / R_c)`.
//!
//! Writing `S_d = sum_(loaded c) K_c^2` and `S_0 = K_0^2` (delta only), `r` the given load
//! ratio:
//! - standard: `k_v = sqrt(sum_k K_k^2)`, `R_c = R`, `R_l / R_c = r`;
//! - star: `k_v = sqrt(sum_p K_p^2)`, `R_c = n R`, `R_l / R_c = r`;
//! - delta: `R_c = n R`, `c_e R_c = S_d / (1 + r) + S_0 / 3`,
//!   `eta = r S_d / ((1 + r)^2 c_e R_c)`, `R_l / R_c = eta / (1 - eta)` (below `r`: the
//!   circulating current damps but feeds no load), `k_v^2 = c_e R_c (1 + R_l / R_c)`.
//!
//! The single circuit's current `I = f_e / k_v` (eq 4.15) is then the root-sum-square of the
//! channel currents (standard, star), its copper loss `R_c I^2` the machine's, and
//! `R_l I^2` the total power of the loads.
//!
//! # Along the stroke
//! The `K_k(x)` change as the armature moves (a pole crossing a coil edge). For a sinusoidal
//! stroke `x = x_0 + A sin(theta)` the energy-equivalent damping and the mean load power of the
//! coil-by-coil model, with the inductance negligible, are the expressions above with every
//! `K_c^2` replaced by its velocity-weighted mean over the stroke,
//! `<K_c^2>_A = int K_c(x_0 + A sin theta)^2 cos^2 theta d theta / int cos^2 theta d theta`
//! (midpoint rule on [`STROKE_NODES`] nodes of a half cycle). `A = 0` takes the constants at the
//! mean position `x_0`: the small-stroke constants of `hevis sweep damper --model lumped`.
//!
//! # Inductance
//! At fixed constants the force per unit velocity is `sum_c G_c / (1 + s tau_c)`,
//! `G_c = K_c^2 / (R_w,c + R_l,c)`, `tau_c = L'_c / (R_w,c + R_l,c)`; the single circuit's is
//! `c_e / (1 + s L_c / (R_c + R_l))`. For standard and star every loaded channel has the same
//! `tau_c`, so `L_c = L'` (`L` of a coil, `n L` of a phase) makes the single circuit exact at
//! every frequency and `alpha = L_c / R_c` is the coil's `L / R`. For delta the loop's time
//! constant differs; `L_c` matches the first moment, `L_c / (R_c + R_l) = sum G_c tau_c / c_e`
//! (exact at low frequency, an error of second order in `omega (tau_0 - tau_d)` above).
//!
//! # The most loaded winding
//! `rho` = RMS current of the most loaded winding / `I`: `sqrt(max_c <K_c^2> / S_d)` for
//! standard and star; for delta a phase winding carries its channel's current and the loop's,
//! bounded by `(sqrt(max_p <K_p^2>) / (1 + r) + sqrt(S_0) / 3) (1 + R_l / R_c) / k_v`.

use hevis_magnetics::tubular::linkage::MAX_COILS;
use hevis_magnetics::tubular::machine::MAX_CHANNELS;
use hevis_magnetics::tubular::{Connection, Machine};

use crate::error::CodesignError;

/// Nodes of the midpoint rule over half a stroke cycle for `<K_c^2>_A`.
pub const STROKE_NODES: usize = 256;

/// Eq 4.1's constants of a machine under a connection and a load ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleCircuit {
    /// `k_v` (V s/m = N/A).
    pub machine_constant: f64,
    /// `R_c`: the winding resistance one load sees (ohm).
    pub coil_resistance: f64,
    /// `L_c` (H).
    pub coil_inductance: f64,
    /// `R_l / R_c` of the single circuit: the given ratio, lower for delta.
    pub load_ratio: f64,
    /// One load resistor `R_ext` = the given ratio times `R_c` (ohm): per coil (standard) or
    /// per branch (star, delta).
    pub branch_load: f64,
    /// `c_e = F / v` at a constant velocity (N s/m).
    pub electrical_damping: f64,
    /// `eta = P / (F v)`: the share of the dissipated power that reaches the loads.
    pub load_fraction: f64,
    /// RMS current of the most loaded winding over the single circuit's `I`.
    pub winding_current_ratio: f64,
}

/// The velocity-weighted means `<K_c^2>_A` of every channel (`[..count]`), see the module
/// documentation.
fn mean_squares(machine: &Machine, connection: Connection, amplitude: f64) -> [f64; MAX_CHANNELS] {
    let count = machine.channels(connection, 0.0).count;
    let mut grads = [0.0; MAX_COILS];
    let mut k = [0.0; MAX_CHANNELS];
    let mut squares = [0.0; MAX_CHANNELS];
    let x0 = machine.armature_offset;
    if amplitude == 0.0 {
        machine.layout.linkage_gradients(x0, &mut grads);
        machine.channel_constants(connection, &grads, &mut k);
        for c in 0..count {
            squares[c] = k[c] * k[c];
        }
        return squares;
    }
    let mut total_weight = 0.0;
    for j in 0..STROKE_NODES {
        let theta = core::f64::consts::PI * ((j as f64 + 0.5) / STROKE_NODES as f64 - 0.5);
        let weight = theta.cos() * theta.cos();
        total_weight += weight;
        machine
            .layout
            .linkage_gradients(x0 + amplitude * theta.sin(), &mut grads);
        machine.channel_constants(connection, &grads, &mut k);
        for c in 0..count {
            squares[c] += weight * k[c] * k[c];
        }
    }
    for square in &mut squares[..count] {
        *square /= total_weight;
    }
    squares
}

impl SingleCircuit {
    /// The constants of `machine` under `connection` with one load resistor per coil or branch
    /// of `load_ratio` (`R_ext / R_c`, >= 0) times the winding's resistance, averaged over a
    /// sinusoidal stroke of `amplitude` (m, >= 0; 0 = at the mean position).
    pub fn derive(
        machine: &Machine,
        connection: Connection,
        load_ratio: f64,
        amplitude: f64,
    ) -> Result<SingleCircuit, CodesignError> {
        for (name, value) in [
            ("load ratio R_l/R_c", load_ratio),
            ("k_v amplitude", amplitude),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(CodesignError::Invalid {
                    name,
                    requirement: "non-negative and finite",
                    value,
                });
            }
        }
        let squares = mean_squares(machine, connection, amplitude);
        let r_w = machine.channels(connection, 0.0).winding_resistance;
        let ch = machine.channels(connection, load_ratio * r_w);
        let loaded = &squares[..ch.differential];
        let s_d: f64 = loaded.iter().sum();
        let s_0: f64 = squares[ch.differential..ch.count].iter().sum();
        if s_d + s_0 <= 0.0 {
            return Err(CodesignError::NoFlux {
                offset: machine.armature_offset,
                amplitude,
            });
        }
        let r_t = r_w + ch.load_resistance;
        let most = loaded.iter().fold(0.0f64, |a, &b| a.max(b)).sqrt();
        let circuit = if ch.count == ch.differential {
            // Standard and star: one time constant, the given load ratio, k_v^2 = S_d.
            let kv = s_d.sqrt();
            let damping = s_d / r_t;
            let power = ch.load_resistance * s_d / (r_t * r_t);
            SingleCircuit {
                machine_constant: kv,
                coil_resistance: r_w,
                coil_inductance: ch.inductance,
                load_ratio,
                branch_load: ch.load_resistance,
                electrical_damping: damping,
                load_fraction: power / damping,
                winding_current_ratio: most / kv,
            }
        } else {
            // Delta: the circulating loop damps but feeds no load.
            let g_d = s_d / r_t;
            let g_0 = s_0 / ch.loop_resistance;
            let damping = g_d + g_0;
            let power = ch.load_resistance * s_d / (r_t * r_t);
            let eta = power / damping;
            let ratio = eta / (1.0 - eta);
            let kv = (damping * r_w * (1.0 + ratio)).sqrt();
            let tau = (g_d * ch.inductance / r_t + g_0 * ch.loop_inductance / ch.loop_resistance)
                / damping;
            SingleCircuit {
                machine_constant: kv,
                coil_resistance: r_w,
                coil_inductance: tau * r_w * (1.0 + ratio),
                load_ratio: ratio,
                branch_load: ch.load_resistance,
                electrical_damping: damping,
                load_fraction: eta,
                winding_current_ratio: (most / r_t + s_0.sqrt() / ch.loop_resistance)
                    * r_w
                    * (1.0 + ratio)
                    / kv,
            }
        };
        for (column, value) in [
            ("kv_V_s_per_m", circuit.machine_constant),
            ("rc_ohm", circuit.coil_resistance),
            ("lc_H", circuit.coil_inductance),
            ("rl_ratio_used", circuit.load_ratio),
            ("winding_current_ratio", circuit.winding_current_ratio),
        ] {
            if !value.is_finite() {
                return Err(CodesignError::NotFinite { column, value });
            }
        }
        Ok(circuit)
    }

    /// `R_l = (R_l / R_c) R_c` of the single circuit (ohm).
    pub fn load_resistance(&self) -> f64 {
        self.load_ratio * self.coil_resistance
    }

    /// `alpha = L_c / R_c` (s).
    pub fn time_constant(&self) -> f64 {
        self.coil_inductance / self.coil_resistance
    }

    /// The single circuit under the stroke `x = A sin(omega t)`: the energy-equivalent
    /// damping `k_v^2 R_t / |Z|^2` (N s/m) and the mean load power
    /// `R_l k_v^2 (A omega)^2 / (2 |Z|^2)` (W), `Z = R_c + R_l + j omega L_c` (thesis
    /// eqs 2.38-2.40 for one circuit).
    pub fn sinusoidal(&self, omega: f64, amplitude: f64) -> (f64, f64) {
        let r_t = self.coil_resistance + self.load_resistance();
        let x = omega * self.coil_inductance;
        let z2 = r_t * r_t + x * x;
        let k2 = self.machine_constant * self.machine_constant;
        let v = amplitude * omega;
        (
            k2 * r_t / z2,
            0.5 * self.load_resistance() * k2 * v * v / z2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hevis_magnetics::tubular::TubularDamper;

    #[test]
    fn standard_and_star_match_the_closed_form_of_the_damper() {
        // The damper's small-stroke closed form (machine.rs) at a low frequency: its energy
        // damping tends to c_e and its load power to P / v^2 times the mean v^2.
        let machine = TubularDamper::default().build().unwrap();
        for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
            let sc = SingleCircuit::derive(&machine, connection, 0.3, 0.0).unwrap();
            let (omega, a) = (1e-3, 1e-3);
            let (perf, _) = machine.small_stroke(connection, sc.branch_load, omega, a);
            let (damping, power) = sc.sinusoidal(omega, a);
            let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
            assert!(rel(damping, perf.damping_energy) < 1e-9, "{connection:?}");
            assert!(rel(power, perf.power_load_mean) < 1e-9, "{connection:?}");
            assert!(rel(sc.electrical_damping, damping) < 1e-9);
        }
    }

    #[test]
    fn bad_ratio_and_amplitude_are_refused() {
        let machine = TubularDamper::default().build().unwrap();
        for (r, a, needle) in [
            (-1.0, 0.0, "load ratio"),
            (f64::NAN, 0.0, "load ratio"),
            (0.3, -1.0, "amplitude"),
            (0.3, f64::INFINITY, "amplitude"),
        ] {
            let e = SingleCircuit::derive(&machine, Connection::Standard, r, a).unwrap_err();
            assert!(e.to_string().contains(needle), "{e}");
        }
    }
}
