//! Demagnetisation check of a magnet: the largest reverse field over its volume against the
//! grade's intrinsic coercivity at the operating temperature.
//!
//! # Model
//! Inside a magnet of polarization `J` (along `±z`), `H = B / mu0 - J / mu0`, with `B` the sum of
//! the fields of every body of the arrangement, the magnet's own included (its own demagnetising
//! field at its operating point, the other magnets', and the coils' at the current given, for
//! the check the peak reverse current). The reverse field is the component of `H` against the
//! magnet's own polarization, `H_rev = -H_z sign(J)`; the magnet loses flux irreversibly where
//! `H_rev` passes the knee of its intrinsic curve, taken at the intrinsic coercivity `H_cJ(T)`
//! (a rigid, square-loop magnet: recoil permeability 1, as in the analytic field kernels). The
//! margin is `H_cJ(T) - max H_rev` (negative: irreversible loss somewhere in the magnet).
//!
//! # Sampling
//! `H_rev` is evaluated on an `n × n` tensor grid of Gauss-Legendre nodes over the magnet's
//! `(r, z)` cross-section, strictly inside it: the field of a uniformly polarized body is
//! logarithmically singular on its edge circles, where a sampled maximum would depend on how
//! close a sample comes. The reported maximum is therefore that of the interior samples; it
//! converges from below as `n` grows (the tests show the convergence; the corners are where the
//! true maximum sits for a ring facing a repelling magnet).
//!
//! # Grade
//! [`MagnetGrade::n42`]: `H_cJ` = 955 kA/m at 20 C (12 kOe, the minimum of the N42 grade in
//! the sintered NdFeB standard IEC 60404-8-1), temperature coefficient -0.6 %/K (typical of N
//! grades between 20 and 150 C); the remanence's -0.12 %/K is [`crate::thermal::NDFEB_BETA`].

use crate::body::{Body, Magnet};
use crate::field::body_field;
use crate::quadrature::{shared_rule, GaussLegendre};
use crate::thermal::REFERENCE_C;
use crate::MU0;

/// A magnet grade's intrinsic coercivity and its temperature coefficient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetGrade {
    /// Intrinsic coercivity `H_cJ` at 20 C (A/m).
    pub coercivity: f64,
    /// Relative change of `H_cJ` per kelvin (1/K).
    pub coercivity_coefficient: f64,
}

impl MagnetGrade {
    /// Sintered NdFeB N42 (see the module documentation).
    pub const fn n42() -> Self {
        MagnetGrade {
            coercivity: 955e3,
            coercivity_coefficient: -0.006,
        }
    }

    /// `H_cJ(T) = H_cJ,20 (1 + coefficient (T - 20))` (A/m), at least 0.
    pub fn coercivity_at(&self, temperature: f64) -> f64 {
        (self.coercivity * (1.0 + self.coercivity_coefficient * (temperature - REFERENCE_C)))
            .max(0.0)
    }
}

impl Default for MagnetGrade {
    fn default() -> Self {
        Self::n42()
    }
}

/// The demagnetisation flags every magnet model's table offers (`--demag-samples`,
/// `--coercivity-kA-per-m`, `--coercivity-coefficient-pct-per-K`), declared once here and
/// spliced into the stack's and the damper's inputs; the defaults are [`MagnetGrade::n42`].
#[derive(Clone, Copy, Debug, PartialEq, hevis_model::Inputs)]
pub struct DemagSettings {
    /// samples across and along the magnet (n x n Gauss nodes) for demag_margin_kA_per_m; 0 = not computed (n = 6 costs about 50 us a point)
    #[input(default = "0", domain = hevis_model::Domain::closed(0.0, 64.0).integers())]
    pub demag_samples: usize,
    /// intrinsic coercivity H_cJ of the magnets at 20 C (kA/m; 955 = N42's minimum)
    #[input(
        unit = "kA/m",
        name = "coercivity_kA_per_m",
        default = MagnetGrade::n42().coercivity / 1e3,
        domain = hevis_model::Domain::positive_up_to(1e6)
    )]
    pub coercivity: f64,
    /// temperature coefficient of H_cJ (%/K; N42 about -0.6)
    #[input(
        unit = "%/K",
        name = "coercivity_coefficient_pct_per_K",
        default = MagnetGrade::n42().coercivity_coefficient * 100.0,
        domain = hevis_model::Domain::closed(-10.0, 10.0)
    )]
    pub coercivity_coefficient: f64,
}

impl DemagSettings {
    /// The grade these settings describe (SI).
    pub fn grade(&self) -> MagnetGrade {
        MagnetGrade {
            coercivity: self.coercivity * 1e3,
            coercivity_coefficient: self.coercivity_coefficient / 100.0,
        }
    }
}

/// The reverse field `H_rev = -H_z sign(J)` (A/m) at `(r, z)` inside `magnet` (one of
/// `bodies`, which hold every source, the magnet included), thick coils integrated by `rule`.
pub fn reverse_field_at(
    magnet: &Magnet,
    bodies: &[Body],
    r: f64,
    z: f64,
    rule: &GaussLegendre,
) -> f64 {
    let bz: f64 = bodies.iter().map(|b| body_field(b, r, z, rule).1).sum();
    let hz = (bz - magnet.polarization) / MU0;
    -hz * magnet.polarization.signum()
}

/// The largest reverse field (A/m) over an `n × n` Gauss-Legendre grid inside `magnet`
/// (`1 <= n <= 64`), with its sample point `(r, z)`.
pub fn max_reverse_field(
    magnet: &Magnet,
    bodies: &[Body],
    n: usize,
    rule: &GaussLegendre,
) -> (f64, f64, f64) {
    let grid = shared_rule(n);
    let (z0, z1) = (
        magnet.z_center - 0.5 * magnet.height,
        magnet.z_center + 0.5 * magnet.height,
    );
    let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
    for (r, _) in grid.on_interval(magnet.r_inner, magnet.r_outer) {
        for (z, _) in grid.on_interval(z0, z1) {
            let h = reverse_field_at(magnet, bodies, r, z, rule);
            if h > best.0 {
                best = (h, r, z);
            }
        }
    }
    best
}

/// `H_cJ(T) - max H_rev` (A/m): negative when part of the magnet is driven past its knee.
pub fn demag_margin(
    grade: &MagnetGrade,
    temperature: f64,
    magnet: &Magnet,
    bodies: &[Body],
    n: usize,
    rule: &GaussLegendre,
) -> f64 {
    grade.coercivity_at(temperature) - max_reverse_field(magnet, bodies, n, rule).0
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::body::Coil;

    /// On-axis closed forms: a solid cylinder's `B_z` and a thick coil's.
    fn cylinder_axis(radius: f64, height: f64, j: f64, z: f64) -> f64 {
        let (a, b) = (z + 0.5 * height, z - 0.5 * height);
        0.5 * j * (a / (a * a + radius * radius).sqrt() - b / (b * b + radius * radius).sqrt())
    }

    /// A thick coil's on-axis `B_z` in closed form.
    pub(crate) fn coil_axis(c: &Coil, z: f64) -> f64 {
        let k = MU0 * c.turns * c.current / (2.0 * c.height * (c.r_outer - c.r_inner));
        let f = |u: f64| {
            u * ((c.r_outer + (c.r_outer * c.r_outer + u * u).sqrt())
                / (c.r_inner + (c.r_inner * c.r_inner + u * u).sqrt()))
            .ln()
        };
        let u = z - c.z_center;
        k * (f(u + 0.5 * c.height) - f(u - 0.5 * c.height))
    }

    #[test]
    fn on_axis_reverse_field_matches_the_closed_forms() {
        let magnet = Magnet {
            r_inner: 0.0,
            r_outer: 0.01,
            height: 0.008,
            z_center: 0.0,
            polarization: 1.3,
        };
        // A coil facing the magnet's top face, driven against it.
        let coil = Coil {
            r_inner: 0.004,
            r_outer: 0.012,
            height: 0.01,
            z_center: 0.011,
            turns: 400.0,
            current: -3.0,
        };
        let bodies = [Body::Magnet(magnet), Body::Coil(coil)];
        let rule = GaussLegendre::new(24).unwrap();
        for &z in &[-0.0039, -0.002, 0.0, 0.002, 0.0039] {
            let bz = cylinder_axis(0.01, 0.008, 1.3, z) + coil_axis(&coil, z);
            let want = -(bz - 1.3) / MU0;
            let got = reverse_field_at(&magnet, &bodies, 0.0, z, &rule);
            assert!(
                (got - want).abs() <= 1e-9 * want.abs(),
                "z = {z}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn a_design_past_the_knee_has_a_negative_margin() {
        // A disc magnet (L/D = 0.4) under a coil of many ampere-turns driven against it, hot.
        let magnet = Magnet {
            r_inner: 0.0,
            r_outer: 0.01,
            height: 0.008,
            z_center: 0.0,
            polarization: 1.3,
        };
        let coil = |current| Coil {
            r_inner: 0.0,
            r_outer: 0.01,
            height: 0.01,
            z_center: 0.0095,
            turns: 500.0,
            current,
        };
        let rule = GaussLegendre::new(16).unwrap();
        let grade = MagnetGrade::n42();
        let cold = [Body::Magnet(magnet), Body::Coil(coil(0.0))];
        let margin_cold = demag_margin(&grade, 20.0, &magnet, &cold, 6, &rule);
        let driven = [Body::Magnet(magnet), Body::Coil(coil(-10.0))];
        let margin_hot = demag_margin(&grade, 120.0, &magnet, &driven, 6, &rule);
        eprintln!("margins: cold, no current {margin_cold}; 120 C at -10 A {margin_hot} A/m");
        assert!(margin_cold > 0.0, "{margin_cold}");
        assert!(margin_hot < 0.0, "{margin_hot}");
        // The sampled maximum grows toward the edge circles as the grid refines.
        let coarse = max_reverse_field(&magnet, &cold, 4, &rule).0;
        let fine = max_reverse_field(&magnet, &cold, 12, &rule).0;
        assert!(fine > coarse, "{coarse} {fine}");
    }

    #[test]
    fn coercivity_follows_temperature() {
        let g = MagnetGrade::n42();
        assert_eq!(g.coercivity_at(20.0), 955e3);
        assert!((g.coercivity_at(120.0) - 955e3 * 0.4).abs() < 1e-6);
        assert_eq!(g.coercivity_at(1000.0), 0.0);
    }

    #[test]
    fn a_repelling_neighbour_demagnetises_and_an_attracting_one_does_not() {
        let magnet = |z, j| Magnet {
            r_inner: 0.005,
            r_outer: 0.03,
            height: 0.02,
            z_center: z,
            polarization: j,
        };
        let bottom = magnet(0.0, 1.3);
        let rule = GaussLegendre::new(8).unwrap();
        let alone = max_reverse_field(&bottom, &[Body::Magnet(bottom)], 6, &rule).0;
        let repelled = max_reverse_field(
            &bottom,
            &[Body::Magnet(bottom), Body::Magnet(magnet(0.024, -1.3))],
            6,
            &rule,
        )
        .0;
        let attracted = max_reverse_field(
            &bottom,
            &[Body::Magnet(bottom), Body::Magnet(magnet(0.024, 1.3))],
            6,
            &rule,
        )
        .0;
        assert!(
            repelled > alone && alone > attracted,
            "{repelled} {alone} {attracted}"
        );
        // The reverse field never exceeds what two coplanar opposing faces can give, 2 J / mu0.
        assert!(repelled < 2.0 * 1.3 / MU0);
    }
}
