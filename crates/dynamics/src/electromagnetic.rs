//! The tubular machine of thesis chapter 2 as a [`ForceElement`]: the coil-by-coil dynamic
//! model of `hevis_magnetics::tubular::dynamic`, driven by any stroke instead of a sinusoid.
//!
//! Each circuit channel `c` of the connection (standard, star, delta; see
//! `hevis_magnetics::tubular::machine`) is one state, its current `i_c`:
//!
//! ```text
//! L_c di_c/dt = -K_c(x0 + x) v - (R_wind,c + R_load,c) i_c,     F_E = sum_c K_c(x0 + x) i_c
//! ```
//!
//! with `K_c` the channel constants from the coils' flux-linkage gradients at the armature
//! position `x0 + x` (`x0` the machine's armature offset), `v` the rod velocity and `F_E` the
//! force on the armature (the rod) along +z: a damping force, `F_E ~ -c_E v`. This is the same
//! model `tubular::dynamic::simulate` integrates with its exact exponential propagator, so a
//! harmonic run of this element through the stiff integrator must agree with it (tested).
//!
//! # Singular cases
//! An open circuit (`R_ext -> infinity`) carries no current: [`Load::Open`] has no states and no
//! force. Coils without inductance (`L = 0`) make the currents algebraic, `i_c = -K_c v / R_c`,
//! and the element has no states then either.

use hevis_hydraulics::ForceElement;
use hevis_magnetics::tubular::linkage::MAX_COILS;
use hevis_magnetics::tubular::machine::{Channels, MAX_CHANNELS};
use hevis_magnetics::tubular::{Connection, Machine};

use crate::error::{non_negative, DynamicsError};

/// What the coils are connected to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Load {
    /// A resistance per coil or per load branch (ohm, >= 0; 0 = short circuit).
    Resistance(f64),
    /// Open circuit: no current, no force.
    Open,
}

impl Load {
    /// A resistive load, checked.
    pub fn resistance(ohm: f64) -> Result<Self, DynamicsError> {
        Ok(Load::Resistance(non_negative(
            "external resistance R_ext",
            ohm,
        )?))
    }
}

/// The tubular machine with a connection and a load, as a force element on the rod.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubularElement {
    machine: Machine,
    connection: Connection,
    load: Load,
    channels: Channels,
}

impl TubularElement {
    /// The element for `machine` (from `TubularDamper::build`) connected as `connection` to
    /// `load`.
    pub fn new(
        machine: Machine,
        connection: Connection,
        load: Load,
    ) -> Result<Self, DynamicsError> {
        let r_ext = match load {
            Load::Resistance(r) => non_negative("external resistance R_ext", r)?,
            Load::Open => 0.0,
        };
        let channels = machine.channels(connection, r_ext);
        Ok(Self {
            machine,
            connection,
            load,
            channels,
        })
    }

    /// The machine.
    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// The connection.
    pub fn connection(&self) -> Connection {
        self.connection
    }

    /// The load.
    pub fn load(&self) -> Load {
        self.load
    }

    fn inductive(&self) -> bool {
        self.channels.inductance > 0.0 && self.channels.loop_inductance > 0.0
    }

    fn carries_current(&self) -> bool {
        matches!(self.load, Load::Resistance(_))
    }

    /// Channel constants `K_c` (V s/m) at stroke `x` (m), in `k[..count]`; returns the count.
    #[inline]
    fn constants(&self, x: f64, k: &mut [f64; MAX_CHANNELS]) -> usize {
        let mut grads = [0.0; MAX_COILS];
        self.machine
            .layout
            .linkage_gradients(self.machine.armature_offset + x, &mut grads);
        self.machine.channel_constants(self.connection, &grads, k);
        self.channels.count
    }

    /// Channel currents at stroke `x`, velocity `v` and state `state` (A), in `out[..count]`.
    pub fn currents(&self, x: f64, v: f64, state: &[f64], out: &mut [f64]) -> usize {
        if !self.carries_current() {
            return 0;
        }
        let mut k = [0.0; MAX_CHANNELS];
        let count = self.constants(x, &mut k);
        if self.inductive() {
            out[..count].copy_from_slice(&state[..count]);
        } else {
            for (c, i) in out[..count].iter_mut().enumerate() {
                let (rw, rl, _) = self.channels.parameters(c);
                *i = -k[c] * v / (rw + rl);
            }
        }
        count
    }

    /// Instantaneous power in the load resistors at this state (W).
    pub fn load_power(&self, x: f64, v: f64, state: &[f64]) -> f64 {
        let mut i = [0.0; MAX_CHANNELS];
        let count = self.currents(x, v, state, &mut i);
        (0..count)
            .map(|c| self.channels.parameters(c).1 * i[c] * i[c])
            .sum()
    }
}

impl ForceElement for TubularElement {
    fn state_len(&self) -> usize {
        if self.carries_current() && self.inductive() {
            self.channels.count
        } else {
            0
        }
    }

    fn initial_state(&self, state: &mut [f64]) {
        state.fill(0.0);
    }

    fn state_scale(&self, scale: &mut [f64]) {
        // A coil's current at a 0.1 m/s stroke velocity is of order K v / R = 0.1 A.
        scale.fill(0.1);
    }

    fn state_rates(&self, x: f64, v: f64, state: &[f64], rates: &mut [f64]) {
        if self.state_len() == 0 {
            return;
        }
        let mut k = [0.0; MAX_CHANNELS];
        let count = self.constants(x, &mut k);
        for c in 0..count {
            let (rw, rl, l) = self.channels.parameters(c);
            rates[c] = (-k[c] * v - (rw + rl) * state[c]) / l;
        }
    }

    fn force(&self, x: f64, v: f64, state: &[f64]) -> f64 {
        if !self.carries_current() {
            return 0.0;
        }
        let mut k = [0.0; MAX_CHANNELS];
        let count = self.constants(x, &mut k);
        let mut force = 0.0;
        for c in 0..count {
            let i = if self.inductive() {
                state[c]
            } else {
                let (rw, rl, _) = self.channels.parameters(c);
                -k[c] * v / (rw + rl)
            };
            force += k[c] * i;
        }
        force
    }
}
