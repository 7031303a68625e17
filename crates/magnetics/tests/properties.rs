//! Property tests of the magnetics kernels: symmetries, superposition, scaling, Newton's third
//! law and thick-coil quadrature convergence, on random geometries.

use hevis_magnetics::field::{cylinder_field, ring_field, thick_coil_field};
use hevis_magnetics::force::{axial_force, body_force, coaxial_cylinders_force};
use hevis_magnetics::quadrature::GaussLegendre;
use hevis_magnetics::{Body, Coil, Magnet};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn magnet(ri: f64, ro: f64, h: f64, z: f64, j: f64) -> Body {
    Body::Magnet(Magnet {
        r_inner: ri,
        r_outer: ro,
        height: h,
        z_center: z,
        polarization: j,
    })
}

fn coil(ri: f64, ro: f64, h: f64, z: f64, turns: f64, current: f64) -> Body {
    Body::Coil(Coil {
        r_inner: ri,
        r_outer: ro,
        height: h,
        z_center: z,
        turns,
        current,
    })
}

/// A random body of either kind with sizes in millimetre scale (metres).
fn any_body() -> impl Strategy<Value = Body> {
    (
        0usize..3,
        0.0f64..0.02,
        0.002f64..0.03,
        0.002f64..0.03,
        -2.0f64..2.0,
    )
        .prop_map(|(kind, ri, width, h, j)| match kind {
            0 => magnet(0.0, width, h, 0.0, j),
            1 => magnet(ri, ri + width, h, 0.0, j),
            _ => coil(ri, ri + width, h, 0.0, 250.0, j),
        })
}

fn place(body: Body, z: f64) -> Body {
    match body {
        Body::Magnet(m) => Body::Magnet(Magnet { z_center: z, ..m }),
        Body::Coil(c) => Body::Coil(Coil { z_center: z, ..c }),
    }
}

fn height(body: &Body) -> f64 {
    body.extent().2
}

proptest! {
    // A fixed seed: the same cases on every run, so CI cannot turn red by chance (a failure
    // found by a run with PROPTEST_RNG_SEED set is kept in the regressions file).
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: RngSeed::Fixed(20261212),
        ..ProptestConfig::default()
    })]

    /// Swapping source and target negates the force to rounding (the pair is always integrated
    /// in one canonical order).
    #[test]
    fn newtons_third_law(a in any_body(), b in any_body(), gap in 0.0f64..0.05) {
        let rule = GaussLegendre::new(8).unwrap();
        let upper = place(b, 0.5 * (height(&a) + height(&b)) + gap);
        let f_ab = axial_force(&a, &upper, &rule).unwrap();
        let f_ba = axial_force(&upper, &a, &rule).unwrap();
        prop_assert!((f_ab + f_ba).abs() <= 1e-15 * f_ab.abs().max(1e-300), "{f_ab} {f_ba}");
    }

    /// A cylinder is the sum of two stacked halves, for the field and for the force.
    #[test]
    fn axial_superposition(a in 0.002f64..0.03, h in 0.002f64..0.03, r in 0.0f64..0.06,
                           z in -0.06f64..0.06, frac in 0.1f64..0.9) {
        let (h1, h2) = (frac * h, (1.0 - frac) * h);
        let (z1, z2) = (-0.5 * h + 0.5 * h1, 0.5 * h - 0.5 * h2);
        let whole = cylinder_field(a, h, 1.0, r, z);
        let lower = cylinder_field(a, h1, 1.0, r, z - z1);
        let upper = cylinder_field(a, h2, 1.0, r, z - z2);
        let scale = whole.0.hypot(whole.1).max(lower.0.hypot(lower.1)).max(1e-3);
        // Points near the shared face are legitimate; the sum is exact wherever all are finite.
        if whole.0.is_finite() && lower.0.is_finite() && upper.0.is_finite() {
            prop_assert!((whole.0 - lower.0 - upper.0).abs() <= 1e-12 * scale);
            prop_assert!((whole.1 - lower.1 - upper.1).abs() <= 1e-12 * scale);
        }
        // Force on a target cylinder above both halves.
        let dz = 0.5 * h + 0.01 + 0.5 * 0.01;
        let f_whole = coaxial_cylinders_force(a, h, 1.0, 0.008, 0.01, 1.0, dz);
        let f_parts = coaxial_cylinders_force(a, h1, 1.0, 0.008, 0.01, 1.0, dz - z1)
            + coaxial_cylinders_force(a, h2, 1.0, 0.008, 0.01, 1.0, dz - z2);
        prop_assert!((f_whole - f_parts).abs() <= 1e-12 * f_whole.abs());
    }

    /// B_r is odd and B_z even in z; B_r vanishes on the axis exactly.
    #[test]
    fn reflection_symmetry(a in 0.002f64..0.03, h in 0.002f64..0.03, r in 0.0f64..0.1,
                           z in 0.0f64..0.1) {
        let up = cylinder_field(a, h, 1.3, r, z);
        let down = cylinder_field(a, h, 1.3, r, -z);
        if up.0.is_finite() {
            prop_assert_eq!(up.0, -down.0);
            prop_assert_eq!(up.1, down.1);
        }
        prop_assert_eq!(cylinder_field(a, h, 1.3, 0.0, z).0, 0.0);
    }

    /// Lengths scaled by s leave the field unchanged and scale the magnet force by s². (Heights
    /// stay above half the radius: for thin disks a couple of radii apart the face terms of the
    /// force cancel to about eps·d⁴/(h1 h2 R²), a few thousand ulps, see the force module.)
    #[test]
    fn scaling(a in 0.002f64..0.03, hr in 0.5f64..5.0, s in 0.1f64..10.0,
               r in 0.0f64..0.05, z in 0.02f64..0.05) {
        let h = hr * a;
        let b1 = cylinder_field(a, h, 1.0, r, z + 0.5 * h);
        let b2 = cylinder_field(s * a, s * h, 1.0, s * r, s * (z + 0.5 * h));
        // Two evaluations, each within 1e-13 of |B| (the face terms of thin disks cancel a few
        // hundred ulps at a few radii): they agree to twice that.
        let scale = b1.0.hypot(b1.1);
        prop_assert!((b1.0 - b2.0).abs() <= 2e-13 * scale && (b1.1 - b2.1).abs() <= 2e-13 * scale);
        let f1 = coaxial_cylinders_force(a, h, 1.0, 0.7 * a, h, 1.0, h + z);
        let f2 = coaxial_cylinders_force(s * a, s * h, 1.0, 0.7 * s * a, s * h, 1.0, s * (h + z));
        prop_assert!((f2 / (s * s) - f1).abs() <= 1e-12 * f1.abs());
    }

    /// A ring is its outer cylinder minus its inner one, in force as in field.
    #[test]
    fn ring_superposition(ri in 0.001f64..0.02, w in 0.001f64..0.02, h in 0.002f64..0.03,
                          r in 0.0f64..0.05, z in 0.001f64..0.05) {
        let ring = ring_field(ri, ri + w, h, 1.0, r, z + 0.5 * h);
        let outer = cylinder_field(ri + w, h, 1.0, r, z + 0.5 * h);
        let inner = cylinder_field(ri, h, 1.0, r, z + 0.5 * h);
        prop_assert_eq!(ring.0, outer.0 - inner.0);
        let rule = GaussLegendre::new(8).unwrap();
        let target = magnet(0.0, 0.01, 0.01, h + 0.005 + z, 1.0);
        let f_ring = body_force(&magnet(ri, ri + w, h, 0.0, 1.0), &target, &rule);
        let f_outer = body_force(&magnet(0.0, ri + w, h, 0.0, 1.0), &target, &rule);
        let f_inner = body_force(&magnet(0.0, ri, h, 0.0, 1.0), &target, &rule);
        // The difference of two cylinders cancels for a thin ring far away (w = 1 mm at
        // r = 11 mm lost four digits): the measure is the largest contribution.
        let scale = f_outer.abs().max(f_inner.abs()).max(f_ring.abs());
        prop_assert!((f_ring - (f_outer - f_inner)).abs() <= 1e-12 * scale);
    }

    /// Thick-coil quadrature converges: orders 16 and 24 agree to 1e-9 when the bodies are
    /// at least a fifth of the coil's radial build apart, and the field outside the winding to
    /// 1e-8. (Inside the winding the split integrand keeps `x log x` end terms and converges
    /// algebraically.)
    #[test]
    fn thick_coil_convergence(ri in 0.005f64..0.02, w in 0.002f64..0.02, h in 0.002f64..0.02,
                              gap_frac in 0.2f64..2.0) {
        let source = magnet(0.0, ri, h, 0.0, 1.3);
        let target = coil(ri, ri + w, h, h + gap_frac * w, 300.0, 1.0);
        let f16 = body_force(&source, &target, &GaussLegendre::new(16).unwrap());
        let f24 = body_force(&source, &target, &GaussLegendre::new(24).unwrap());
        prop_assert!((f16 - f24).abs() <= 1e-9 * f24.abs(), "{f16} {f24}");
        let r = ri + 1.3 * w;
        let b16 = thick_coil_field(ri, ri + w, h, 300.0, 1.0, r, 0.1 * h, &GaussLegendre::new(16).unwrap());
        let b24 = thick_coil_field(ri, ri + w, h, 300.0, 1.0, r, 0.1 * h, &GaussLegendre::new(24).unwrap());
        let scale = b24.0.hypot(b24.1);
        prop_assert!((b16.0 - b24.0).abs() <= 1e-8 * scale && (b16.1 - b24.1).abs() <= 1e-8 * scale);
    }
}
