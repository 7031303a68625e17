//! Base (shaker) motions for the isolator: harmonic, and band-limited random with a seed.
//!
//! The random excitation is a random-phase multisine: `N` sinusoids at the centres of `N` equal
//! bins spanning `[f_lo, f_hi]`, all with the same acceleration amplitude (a flat acceleration
//! spectral density over the band, as a shaker's random profile), phases drawn uniformly from a
//! xoshiro256++ stream seeded by the user. It is Gaussian-like for large `N` (central limit),
//! band-limited exactly, periodic with period `N / (f_hi - f_lo)`, and its displacement,
//! velocity and acceleration are exact at any time (no filtering, no interpolation), so a run is
//! deterministic for a seed. The amplitude is set by the RMS displacement.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::error::{positive, DynamicsError};

/// A prescribed base motion.
pub trait BaseMotion: Send + Sync {
    /// Displacement (m), velocity (m/s) and acceleration (m/s^2) at `t` (s).
    fn at(&self, t: f64) -> [f64; 3];
    /// The highest frequency present (Hz), which bounds the integrator's step.
    fn highest_frequency(&self) -> f64;
}

/// `x(t) = X sin(2 pi f t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicBase {
    amplitude: f64,
    frequency: f64,
    omega: f64,
}

impl HarmonicBase {
    /// Amplitude `X` (m, zero-to-peak) and frequency (Hz), both positive.
    pub fn new(amplitude: f64, frequency: f64) -> Result<Self, DynamicsError> {
        let frequency = positive("frequency", frequency)?;
        Ok(Self {
            amplitude: positive("amplitude", amplitude)?,
            frequency,
            omega: core::f64::consts::TAU * frequency,
        })
    }
    /// `X` (m).
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }
    /// Frequency (Hz).
    pub fn frequency(&self) -> f64 {
        self.frequency
    }
    /// Angular frequency (rad/s).
    pub fn angular_frequency(&self) -> f64 {
        self.omega
    }
    /// Acceleration amplitude `X w^2` (m/s^2).
    pub fn acceleration_amplitude(&self) -> f64 {
        self.amplitude * self.omega * self.omega
    }
}

impl BaseMotion for HarmonicBase {
    #[inline]
    fn at(&self, t: f64) -> [f64; 3] {
        let (s, c) = (self.omega * t).sin_cos();
        let x = self.amplitude * s;
        [
            x,
            self.amplitude * self.omega * c,
            -self.omega * self.omega * x,
        ]
    }
    fn highest_frequency(&self) -> f64 {
        self.frequency
    }
}

/// Band-limited random base motion (random-phase multisine, see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct RandomBase {
    /// Angular frequencies (rad/s).
    omegas: Vec<f64>,
    /// Displacement amplitudes (m).
    amplitudes: Vec<f64>,
    phases: Vec<f64>,
    band: (f64, f64),
}

impl RandomBase {
    /// `components` sinusoids over `[low, high]` Hz with RMS displacement `rms_displacement`
    /// (m) and phases from `seed`.
    pub fn new(
        low: f64,
        high: f64,
        components: usize,
        rms_displacement: f64,
        seed: u64,
    ) -> Result<Self, DynamicsError> {
        let low = positive("random band low frequency", low)?;
        let high = positive("random band high frequency", high)?;
        if high <= low {
            return Err(DynamicsError::Inconsistent(format!(
                "the random band's high frequency {high} Hz must be above its low frequency {low} Hz"
            )));
        }
        if components == 0 {
            return Err(DynamicsError::BadCount {
                name: "random components",
                requirement: "at least 1",
                value: 0,
            });
        }
        positive("RMS displacement", rms_displacement)?;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let width = (high - low) / components as f64;
        let omegas: Vec<f64> = (0..components)
            .map(|k| core::f64::consts::TAU * (low + (k as f64 + 0.5) * width))
            .collect();
        let phases: Vec<f64> = (0..components)
            .map(|_| core::f64::consts::TAU * rng.random::<f64>())
            .collect();
        // Equal acceleration amplitudes a0: displacement amplitudes a0 / w^2, scaled so that
        // sqrt(sum A_k^2 / 2) is the RMS displacement asked for.
        let shape: Vec<f64> = omegas.iter().map(|w| 1.0 / (w * w)).collect();
        let norm = (shape.iter().map(|a| a * a).sum::<f64>() / 2.0).sqrt();
        let amplitudes = shape.iter().map(|a| a * rms_displacement / norm).collect();
        Ok(Self {
            omegas,
            amplitudes,
            phases,
            band: (low, high),
        })
    }

    /// The band (Hz).
    pub fn band(&self) -> (f64, f64) {
        self.band
    }

    /// The components: `(angular frequency rad/s, displacement amplitude m, phase rad)`, with
    /// `x(t) = sum A_k sin(w_k t + phi_k)`.
    pub fn components(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.omegas
            .iter()
            .zip(&self.amplitudes)
            .zip(&self.phases)
            .map(|((&w, &a), &p)| (w, a, p))
    }

    /// The period after which the motion repeats, `N / (f_hi - f_lo)` (s).
    pub fn period(&self) -> f64 {
        self.omegas.len() as f64 / (self.band.1 - self.band.0)
    }

    /// The long-run RMS acceleration `sqrt(sum (A_k w_k^2)^2 / 2)` (m/s^2).
    pub fn rms_acceleration(&self) -> f64 {
        let s: f64 = self
            .omegas
            .iter()
            .zip(&self.amplitudes)
            .map(|(w, a)| (a * w * w).powi(2))
            .sum();
        (s / 2.0).sqrt()
    }
}

impl BaseMotion for RandomBase {
    fn at(&self, t: f64) -> [f64; 3] {
        let (mut x, mut v, mut a) = (0.0, 0.0, 0.0);
        for ((&w, &amp), &phase) in self.omegas.iter().zip(&self.amplitudes).zip(&self.phases) {
            let (s, c) = (w * t + phase).sin_cos();
            x += amp * s;
            v += amp * w * c;
            a -= amp * w * w * s;
        }
        [x, v, a]
    }
    fn highest_frequency(&self) -> f64 {
        self.band.1
    }
}
