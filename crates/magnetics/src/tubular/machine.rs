//! A built machine (circuit solved, coil wound, layout placed) and its circuit connections,
//! with the small-stroke ("lumped") performance in closed form.
//!
//! # Connections (thesis section 3.3.2, figure 3.7)
//! Every connection reduces to independent first-order channels
//! `L_c di_c/dt + (R_wind,c + R_load,c) i_c = u_c`, `u_c = sum_k W_ck e_k`, with the force on the
//! armature `F = sum_c i_c K_c`, `K_c = sum_k W_ck d lambda_k / dx`:
//! - **standard**: each coil on its own `R_ext`: one channel per coil, `W = I`;
//! - **star** (three-wire, star load of branch `R_ext`): phase `p` is its five coils in series
//!   (signs `s_k`, see [`super::linkage`]); with no neutral the phase currents sum to zero, so the
//!   neutral-point voltage is the mean phase EMF and phase `p` is driven by `e_p - mean(e)`:
//!   `W_pk = s_k ([k in p] - 1/3)`, `R_wind = 5 R`, `L = 5 L_coil`, `R_load = R_ext`;
//! - **delta** (delta load of branch `R_ext` across each phase winding): the same three
//!   differential channels, plus the current circulating round the winding loop, driven by the
//!   sum of the phase EMFs through the windings alone (`W_k = s_k`, `R_wind = 15 R`,
//!   `L = 15 L_coil`, no load). The load power is the star's; the circulating current adds force
//!   and copper loss (which is why delta damps more than star and depends less on the load).
//!
//! Mutual inductance between coils is neglected here (each phase's inductance is the sum of its
//! coils'); [`super::coupled`] solves the same connections with the full inductance matrix.
//!
//! # Small-stroke closed form
//! For a stroke small against the coil and pole lengths, `d lambda_k / dx` is constant at the mean
//! position, every EMF is `-K v` and sinusoidal, and each channel obeys eqs 2.19-2.21 with its own
//! constant: the force phasor is `-V sum_c K_c^2 / (R_c + j w L_c)`. This is the exact limit of
//! the dynamic model as the amplitude goes to zero, and costs no time stepping.

use crate::winding::Winding;

use super::circuit::{CircuitGeometry, CircuitSolution};
use super::error::DamperError;
use super::linkage::{CoilLayout, MAX_COILS};

/// How the coils are connected to the load (thesis figure 3.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, hevis_model::Choice)]
pub enum Connection {
    /// Each coil on its own load `R_ext` (the thesis's "standard configuration").
    #[default]
    Standard,
    /// Phases of series coils in star, to a star load of branch `R_ext`, no neutral wire.
    Star,
    /// Phases of series coils in delta, to a delta load of branch `R_ext`.
    Delta,
}

impl core::str::FromStr for Connection {
    type Err = DamperError;

    /// `"standard"`, `"star"` or `"delta"` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "standard" => Ok(Connection::Standard),
            "star" => Ok(Connection::Star),
            "delta" => Ok(Connection::Delta),
            _ => Err(DamperError::UnknownName {
                what: "connection",
                name: s.to_string(),
            }),
        }
    }
}

/// Largest number of channels (the standard connection has one per coil).
pub const MAX_CHANNELS: usize = MAX_COILS;

/// The scalar circuits a connection decomposes into (see the module documentation): channels
/// `0..differential` share one set of parameters; the delta's circulating channel, if any, is
/// the last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channels {
    /// Number of channels.
    pub count: usize,
    /// Number of channels that carry a load (all but the delta's circulating one).
    pub differential: usize,
    /// Winding resistance of a loaded channel (ohm).
    pub winding_resistance: f64,
    /// Load resistance of a loaded channel (ohm).
    pub load_resistance: f64,
    /// Inductance of a loaded channel (H).
    pub inductance: f64,
    /// Winding resistance of the circulating channel (ohm).
    pub loop_resistance: f64,
    /// Inductance of the circulating channel (H).
    pub loop_inductance: f64,
}

impl Channels {
    /// `(winding resistance, load resistance, inductance)` of channel `c`.
    #[inline]
    pub fn parameters(&self, c: usize) -> (f64, f64, f64) {
        if c < self.differential {
            (
                self.winding_resistance,
                self.load_resistance,
                self.inductance,
            )
        } else {
            (self.loop_resistance, 0.0, self.loop_inductance)
        }
    }
}

/// A damper with its circuit solved and its coils wound: everything that does not depend on
/// the excitation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Machine {
    /// Scaled geometry (m).
    pub geometry: CircuitGeometry,
    /// Magnetic operating point.
    pub circuit: CircuitSolution,
    /// One coil's winding.
    pub winding: Winding,
    /// One coil's resistance (ohm).
    pub coil_resistance: f64,
    /// One coil's inductance (H).
    pub coil_inductance: f64,
    /// Flux profile and coil edges.
    pub layout: CoilLayout,
    /// Mean armature position relative to the stator centre (m, scaled).
    pub armature_offset: f64,
    /// Coils per phase.
    pub coils_per_phase: usize,
}

/// Performance at one excitation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Performance {
    /// Peak force on the armature over a cycle (N).
    pub force_max: f64,
    /// `F_max / v_max` (N s/m), the thesis's "damping coefficient".
    pub damping_peak: f64,
    /// Energy-equivalent damping `E_cycle / (pi w A^2)` (N s/m).
    pub damping_energy: f64,
    /// Mean power in the load resistors (W).
    pub power_load_mean: f64,
    /// RMS of the instantaneous load power (W).
    pub power_load_rms: f64,
    /// Mean copper loss in the windings (W).
    pub power_copper_mean: f64,
    /// `P_load / (P_load + P_copper)`; 0 when no power flows.
    pub efficiency: f64,
    /// RMS current of the most loaded coil (A): the one the thermal network heats most.
    pub coil_current_rms: f64,
    /// Peak current of the most loaded coil (A; the dynamic model's largest sample).
    pub coil_current_peak: f64,
}

impl Machine {
    /// Eq 2.14's voltage (= force) constant of one coil with all its turns "excited":
    /// `N 2 pi (r_w^2 - r_s^2) B_m / tau_i` (V s/m). The thesis's figure of merit; the machine's
    /// real constants are the coil gradients of [`CoilLayout::linkage_gradients`].
    pub fn thesis_voltage_constant(&self) -> f64 {
        self.winding.turns * 2.0 * self.circuit.flux / self.geometry.pole_length
    }

    /// The thesis's machine damping (text after eq 2.21): one coil's eq 2.41 times the number
    /// of magnet-pole pairs (= magnets). Overstates the force about threefold
    /// (docs/thesis-corrections.md, eq 2.14).
    pub fn thesis_damping_short(&self, omega: f64) -> f64 {
        let kv = self.thesis_voltage_constant();
        let z = self.coil_resistance.hypot(omega * self.coil_inductance);
        (self.layout.poles() - 1) as f64 * kv * kv / z
    }

    /// The channels of `connection` with load `r_ext` (ohm).
    pub fn channels(&self, connection: Connection, r_ext: f64) -> Channels {
        let (r, l) = (self.coil_resistance, self.coil_inductance);
        let n = self.coils_per_phase as f64;
        let (count, differential, rw, ll) = match connection {
            Connection::Standard => (self.layout.coils(), self.layout.coils(), r, l),
            Connection::Star => (3, 3, n * r, n * l),
            Connection::Delta => (4, 3, n * r, n * l),
        };
        Channels {
            count,
            differential,
            winding_resistance: rw,
            load_resistance: r_ext,
            inductance: ll,
            loop_resistance: 3.0 * n * r,
            loop_inductance: 3.0 * n * l,
        }
    }

    /// Channel constants `K_c` from the coil gradients `grads` (V s/m).
    #[inline]
    pub fn channel_constants(&self, connection: Connection, grads: &[f64], out: &mut [f64]) {
        let coils = self.layout.coils();
        match connection {
            Connection::Standard => out[..coils].copy_from_slice(&grads[..coils]),
            Connection::Star | Connection::Delta => {
                let mut phase = [0.0; 3];
                for k in 0..coils {
                    phase[k % 3] += CoilLayout::sign(k) * grads[k];
                }
                let mean = (phase[0] + phase[1] + phase[2]) / 3.0;
                for p in 0..3 {
                    out[p] = phase[p] - mean;
                }
                if connection == Connection::Delta {
                    out[3] = 3.0 * mean;
                }
            }
        }
    }

    /// Small-stroke performance (closed form, see the module documentation) at angular
    /// frequency `omega` (rad/s), amplitude `amplitude` (m), with load `r_ext`; also returns the
    /// peak ratio `F_max / v_max` with the loads shorted.
    pub fn small_stroke(
        &self,
        connection: Connection,
        r_ext: f64,
        omega: f64,
        amplitude: f64,
    ) -> (Performance, f64) {
        let mut grads = [0.0; MAX_COILS];
        self.layout
            .linkage_gradients(self.armature_offset, &mut grads);
        self.small_stroke_with_gradients(&grads, connection, r_ext, omega, amplitude)
    }

    /// [`Machine::small_stroke`] with the coil gradients `d lambda_k / dx` at the mean position
    /// given (`grads[..coils]`, V s/m) instead of taken from the layout's flux profile: for
    /// gradients from a field solution (see `crate::fem::tubular`).
    pub fn small_stroke_with_gradients(
        &self,
        grads: &[f64],
        connection: Connection,
        r_ext: f64,
        omega: f64,
        amplitude: f64,
    ) -> (Performance, f64) {
        let mut k = [0.0; MAX_CHANNELS];
        self.channel_constants(connection, grads, &mut k);
        let ch = self.channels(connection, r_ext);
        // Loaded channels share one impedance, so only the sums of K^2 matter.
        let loaded_k2: f64 = k[..ch.differential].iter().map(|x| x * x).sum();
        let loop_k2: f64 = k[ch.differential..ch.count].iter().map(|x| x * x).sum();
        let v = amplitude * omega;
        let x_d = omega * ch.inductance;
        let x_0 = omega * ch.loop_inductance;
        let z2_0 = ch.loop_resistance * ch.loop_resistance + x_0 * x_0;
        // K^2 / Z = K^2 (R - jX) / |Z|^2, summed: force per unit velocity (a phasor).
        let admittance = |r_total: f64| {
            let z2 = r_total * r_total + x_d * x_d;
            let re = loaded_k2 * r_total / z2 + loop_k2 * ch.loop_resistance / z2_0;
            let im = -loaded_k2 * x_d / z2 - loop_k2 * x_0 / z2_0;
            (re, im, z2)
        };
        let (s_re, s_im, _) = admittance(ch.winding_resistance);
        let damping_short = (s_re * s_re + s_im * s_im).sqrt();
        let r_total = ch.winding_resistance + r_ext;
        let (f_re, f_im, z2) = admittance(r_total);
        // Sum over loaded channels of |I_c|^2 = K_c^2 V^2 / |Z|^2; the loop carries K_0^2 V^2 / |Z_0|^2.
        let i2_loaded = loaded_k2 * v * v / z2;
        let i2_loop = loop_k2 * v * v / z2_0;
        let p_load = 0.5 * r_ext * i2_loaded;
        let p_cu = 0.5 * ch.winding_resistance * i2_loaded + 0.5 * ch.loop_resistance * i2_loop;
        // All loaded currents share one phase, so p(t) = P (1 + cos(2 w t + 2 arg I)):
        // RMS = P sqrt(3/2).
        let power_rms = p_load * 1.5f64.sqrt();
        let damping_peak = (f_re * f_re + f_im * f_im).sqrt();
        // The most loaded coil: standard, coil k carries channel k; star, every coil of phase p
        // carries channel p; delta, the winding of phase p carries I_p + I_0 (the
        // circulating current), phasors of different impedances.
        let (z_re, z_im) = (r_total / z2, -x_d / z2);
        let (o_re, o_im) = (ch.loop_resistance / z2_0, -x_0 / z2_0);
        let circulating = if ch.count > ch.differential {
            k[ch.differential]
        } else {
            0.0
        };
        let coil_amplitude = k[..ch.differential]
            .iter()
            .map(|&kc| {
                let re = kc * z_re + circulating * o_re;
                let im = kc * z_im + circulating * o_im;
                re.hypot(im) * v
            })
            .fold(0.0, f64::max);
        let total = p_load + p_cu;
        (
            Performance {
                force_max: damping_peak * v,
                damping_peak,
                damping_energy: f_re,
                power_load_mean: p_load,
                power_load_rms: power_rms,
                power_copper_mean: p_cu,
                efficiency: if total > 0.0 { p_load / total } else { 0.0 },
                coil_current_rms: coil_amplitude * core::f64::consts::FRAC_1_SQRT_2,
                coil_current_peak: coil_amplitude,
            },
            damping_short,
        )
    }
}
