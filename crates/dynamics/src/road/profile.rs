//! Random road profiles in the distance domain (thesis section 4.1.2, eqs 4.6-4.8), seeded and
//! reproducible, and measured profiles read from (distance, height) pairs.
//!
//! # Method: white slope, integrated (eq 4.8 with `omega_0 -> 0`)
//! ISO 8608 gives the one-sided displacement PSD `G_d(n) = G_d(n0) (n / n0)^-2` with
//! `n0 = 0.1 cycle/m`; the thesis's eq 4.6 with `beta = -2` is the same law with the
//! coefficient `G_r`. A `n^-2` displacement spectrum is a white slope `dy/dx` of one-sided PSD
//! `(2 pi n)^2 G_d(n) = 4 pi^2 G_d(n0) n0^2 = 4 pi G_r` (per cycle/m), which is the thesis's
//! white ground velocity `dy/dt = V dy/dx` of intensity `W = 2 pi G_r V` (eq 4.8). The profile
//! is therefore built as that white slope on a uniform grid of spacing `dx`: independent
//! Gaussian slopes `s_k ~ N(0, 2 pi G_r / dx)` (that PSD times the grid's Nyquist frequency
//! `1 / (2 dx)`: a white process seen through a `dx`-wide zero-order hold), heights `y_(k+1) = y_k + s_k dx` from `y_0 = 0`, and
//! linear interpolation between the nodes. Driven at speed `V`, the ground velocity is
//! piecewise constant, `V s_k` over each `dx / V`, whose spectrum is the white one times
//! `sinc^2(f dx / V)`: exact for `f << V / dx` (with the default `dx = 1 cm` at 60 mph, within
//! 0.1 % up to 50 Hz). The time-domain car is integrated with steps that end on the nodes, so
//! the input is exact between them.
//!
//! Why not a sum of cosines over a band: the exact H2 values of `sweep suspension` integrate the
//! white velocity over every frequency, and the tyre deflection keeps a share of its variance far
//! above the ISO band (0.011-2.83 cycle/m); a white slope reproduces both the class's PSD over
//! the band and the H2 values. The class conversion is the suspension crate's
//! ([`hevis_suspension::Road::coefficient`], `G_r = pi G_d(n0) n0^2`).
//!
//! # Random numbers and seeds
//! xoshiro256++ seeded with `seed`, two uniforms per pair of Gaussians (Box-Muller, the cosine
//! and sine branches), drawn in node order: the profile is a pure function of (road, `dx`,
//! length, seed), the same on every machine and for any thread count.

use hevis_suspension::Road;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::error::{positive, DynamicsError};

/// Default grid spacing of a synthesised profile (m).
pub const DEFAULT_ROAD_STEP_M: f64 = 0.01;

/// Largest number of profile nodes a run accepts (memory bound: 8 bytes each).
pub const MAX_PROFILE_NODES: usize = 200_000_000;

/// A road profile on a uniform grid: heights `y_k` at `x_k = k dx` (m), linear in between.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    step: f64,
    heights: Vec<f64>,
}

impl Profile {
    /// A profile from heights on a uniform grid of spacing `step` (m); at least two nodes, all
    /// finite.
    pub fn from_heights(step: f64, heights: Vec<f64>) -> Result<Self, DynamicsError> {
        positive("road step", step)?;
        if heights.len() < 2 {
            return Err(DynamicsError::BadCount {
                name: "road profile nodes",
                requirement: "at least 2",
                value: heights.len(),
            });
        }
        if let Some(bad) = heights.iter().find(|h| !h.is_finite()) {
            return Err(DynamicsError::BadParameter {
                name: "road height",
                requirement: "finite",
                value: *bad,
            });
        }
        Ok(Self { step, heights })
    }

    /// Synthesises `length` metres of `road` on a grid of `step` metres from `seed` (see the
    /// module documentation).
    pub fn synthesise(
        road: Road,
        step: f64,
        length: f64,
        seed: u64,
    ) -> Result<Self, DynamicsError> {
        positive("road step", step)?;
        positive("road length", length)?;
        let g_r = road.coefficient();
        positive("road G_r", g_r)?;
        let segments = (length / step).ceil();
        if !(segments >= 1.0 && segments < MAX_PROFILE_NODES as f64) {
            return Err(DynamicsError::BadParameter {
                name: "road length / road step",
                requirement: "between 1 and 2e8 nodes",
                value: segments,
            });
        }
        let segments = segments as usize;
        let sigma = (core::f64::consts::TAU * g_r / step).sqrt();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut heights = Vec::with_capacity(segments + 1);
        let mut y = 0.0;
        heights.push(y);
        let mut spare: Option<f64> = None;
        for _ in 0..segments {
            let z = match spare.take() {
                Some(z) => z,
                None => {
                    // Box-Muller on (0, 1]: 1 - u avoids ln 0.
                    let u1: f64 = 1.0 - rng.random::<f64>();
                    let u2: f64 = rng.random::<f64>();
                    let r = (-2.0 * u1.ln()).sqrt();
                    let (s, c) = (core::f64::consts::TAU * u2).sin_cos();
                    spare = Some(r * s);
                    r * c
                }
            };
            y += sigma * z * step;
            heights.push(y);
        }
        Ok(Self { step, heights })
    }

    /// Reads a measured profile from `(distance m, height m)` pairs, distances strictly
    /// increasing, and resamples it linearly on a grid of `step` metres from the first distance.
    pub fn from_samples(samples: &[(f64, f64)], step: f64) -> Result<Self, DynamicsError> {
        positive("road step", step)?;
        if samples.len() < 2 {
            return Err(DynamicsError::BadCount {
                name: "road profile rows",
                requirement: "at least 2",
                value: samples.len(),
            });
        }
        for (k, w) in samples.windows(2).enumerate() {
            if !w[0].0.is_finite() || !w[1].0.is_finite() || w[1].0 <= w[0].0 {
                return Err(DynamicsError::Inconsistent(format!(
                    "road profile distances must increase strictly: row {} has {} m after {} m",
                    k + 2,
                    w[1].0,
                    w[0].0
                )));
            }
        }
        let x0 = samples[0].0;
        let span = samples[samples.len() - 1].0 - x0;
        let nodes = (span / step).floor() as usize + 1;
        if !(2..=MAX_PROFILE_NODES).contains(&nodes) {
            return Err(DynamicsError::BadCount {
                name: "resampled road nodes",
                requirement: "between 2 and 2e8",
                value: nodes,
            });
        }
        let mut heights = Vec::with_capacity(nodes);
        let mut j = 0;
        for k in 0..nodes {
            let x = x0 + k as f64 * step;
            while j + 2 < samples.len() && samples[j + 1].0 < x {
                j += 1;
            }
            let (xa, ya) = samples[j];
            let (xb, yb) = samples[j + 1];
            let t = ((x - xa) / (xb - xa)).clamp(0.0, 1.0);
            heights.push(ya + t * (yb - ya));
        }
        Self::from_heights(step, heights)
    }

    /// Grid spacing `dx` (m).
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Heights at the nodes (m).
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// Length covered (m).
    pub fn length(&self) -> f64 {
        self.step * (self.heights.len() - 1) as f64
    }

    /// Slope of segment `k` (between nodes `k` and `k + 1`).
    #[inline]
    pub fn slope(&self, k: usize) -> f64 {
        (self.heights[k + 1] - self.heights[k]) / self.step
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.heights.len() - 1
    }
}

/// The one-sided displacement PSD of `road` at spatial frequency `n` (cycle/m, m^3):
/// `G_r / (pi n^2)`, i.e. `G_d(n0) (n0 / n)^2` for an ISO class.
pub fn displacement_psd(road: Road, n: f64) -> f64 {
    road.coefficient() / (core::f64::consts::PI * n * n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hevis_suspension::RoadClass;

    #[test]
    fn iso_psd_is_the_class_value_at_n0() {
        let road = Road::Iso8608(RoadClass::C);
        let g = displacement_psd(road, 0.1);
        assert!((g / 256e-6 - 1.0).abs() < 1e-12, "{g}");
    }

    #[test]
    fn same_seed_same_profile() {
        let road = Road::Iso8608(RoadClass::B);
        let a = Profile::synthesise(road, 0.01, 100.0, 7).unwrap();
        let b = Profile::synthesise(road, 0.01, 100.0, 7).unwrap();
        let c = Profile::synthesise(road, 0.01, 100.0, 8).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_eq!(a.segments(), 10_000);
    }

    #[test]
    fn measured_profile_is_resampled_linearly() {
        let p = Profile::from_samples(&[(0.0, 0.0), (1.0, 0.1), (3.0, -0.1)], 0.5).unwrap();
        let expect = [0.0, 0.05, 0.1, 0.05, 0.0, -0.05, -0.1];
        for (h, e) in p.heights().iter().zip(expect) {
            assert!((h - e).abs() < 1e-15);
        }
        assert!(Profile::from_samples(&[(0.0, 0.0), (0.0, 0.1)], 0.5).is_err());
    }
}
