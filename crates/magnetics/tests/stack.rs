//! The actuator stack model against an independent assembly of its parts, the exactness of its
//! quadratic current law, and the thesis's qualitative findings for configuration 1
//! (section 5.1.1 and figure 5.2, as docs/conventions.md states them).

use hevis_magnetics::force::{body_force, coaxial_cylinders_force};
use hevis_magnetics::quadrature::GaussLegendre;
use hevis_magnetics::stack::{CoilOrders, StackError, StackGeometry, StackMaterials, StackPair};
use hevis_magnetics::{Body, MU0};

fn geometry(b_over_a: f64, d_over_c: f64, e: f64) -> StackGeometry {
    StackGeometry {
        outer_radius: 0.06,
        bore_ratio: d_over_c,
        magnet_ratio: b_over_a,
        height: e,
        iron_ratio: 0.0,
    }
}

/// The force on the top stack summed over every pair of equivalent cylinders, with the coils cut
/// into `sheets` thin sheets each (Gauss-Legendre nodes over the whole build, the inner sheet
/// integral split at each outer node): an assembly that shares only the cylinder kernel with the
/// model.
fn direct_sum(pair: &StackPair, gap: f64, current: f64, rule: &GaussLegendre) -> f64 {
    let bodies = pair.bodies(gap, current);
    let cylinders = |body: &Body, split_at: Option<f64>| -> Vec<(f64, f64, f64, f64)> {
        match *body {
            Body::Magnet(m) => vec![
                (m.r_outer, m.height, m.polarization, m.z_center),
                (m.r_inner, m.height, -m.polarization, m.z_center),
            ],
            Body::Coil(c) => {
                let density = MU0 * c.turns * c.current / (c.height * (c.r_outer - c.r_inner));
                let mut pieces = vec![(c.r_inner, c.r_outer)];
                if let Some(x) = split_at.filter(|&x| x > c.r_inner && x < c.r_outer) {
                    pieces = vec![(c.r_inner, x), (x, c.r_outer)];
                }
                let mut out = Vec::new();
                for (a, b) in pieces {
                    for (x, w) in rule.on_interval(a, b) {
                        out.push((x, c.height, density * w, c.z_center));
                    }
                }
                out
            }
        }
    };
    let mut total = 0.0;
    for lower in &bodies[..2] {
        for upper in &bodies[2..] {
            for (r1, h1, j1, z1) in cylinders(lower, None) {
                for (r2, h2, j2, z2) in cylinders(upper, Some(r1)) {
                    if r1 > 0.0 && r2 > 0.0 {
                        total += coaxial_cylinders_force(r1, h1, j1, r2, h2, j2, z2 - z1);
                    }
                }
            }
        }
    }
    total
}

#[test]
fn model_matches_a_direct_sum_over_all_cylinder_pairs() {
    let rule = GaussLegendre::new(24).unwrap();
    for (ba, dc, e, gap) in [
        (0.6, 1.0 / 12.0, 0.025, 0.004),
        (0.3, 0.4, 0.01, 0.0015),
        (0.8, 0.2, 0.02, 0.02),
    ] {
        let pair = StackPair::new(geometry(ba, dc, e), StackMaterials::default(), &rule).unwrap();
        let c = pair.coefficients(gap);
        for current in [-2.0, 0.0, 0.7, 2.5] {
            let direct = direct_sum(&pair, gap, current, &rule);
            let model = c.at(current);
            assert!(
                (model - direct).abs() <= 1e-9 * direct.abs(),
                "b/a={ba} I={current}: {model} vs {direct}"
            );
        }
    }
}

#[test]
fn both_magnet_coil_pairs_are_equal_and_force_is_quadratic_in_current() {
    let rule = GaussLegendre::new(8).unwrap();
    let pair = StackPair::new(StackGeometry::default(), StackMaterials::default(), &rule).unwrap();
    let gap = 0.004;
    let force_at = |i: f64| {
        let [m1, c1, m2, c2] = pair.bodies(gap, i);
        body_force(&m1, &m2, &rule)
            + body_force(&m1, &c2, &rule)
            + body_force(&c1, &m2, &rule)
            + body_force(&c1, &c2, &rule)
    };
    let [m1, c1, m2, c2] = pair.bodies(gap, 1.0);
    let a = body_force(&m1, &c2, &rule);
    let b = body_force(&c1, &m2, &rule);
    assert!(
        (a - b).abs() <= 1e-13 * a.abs(),
        "mirror symmetry: {a} vs {b}"
    );
    let c = pair.coefficients(gap);
    let (f0, fp, fm) = (force_at(0.0), force_at(1.0), force_at(-1.0));
    // A quadratic is determined exactly by three points: central differences are exact here.
    assert!((c.f0 - f0).abs() <= 1e-13 * f0.abs());
    assert!((c.k1 - 0.5 * (fp - fm)).abs() <= 1e-12 * c.k1.abs());
    assert!((c.k2 - 0.5 * (fp + fm - 2.0 * f0)).abs() <= 1e-9 * c.k2.abs());
    assert!((c.at(2.3) - force_at(2.3)).abs() <= 1e-12 * force_at(2.3).abs());
    assert!(
        c.k1 > 0.0 && c.k2 > 0.0,
        "positive current raises the repulsion: {c:?}"
    );
}

#[test]
fn equilibrium_and_stiffness() {
    let rule = GaussLegendre::new(8).unwrap();
    let materials = StackMaterials::default();
    let pair = StackPair::new(StackGeometry::default(), materials, &rule).unwrap();
    let report = pair.report(0.004, 0.0);
    let eq = report.equilibrium.expect("the thesis design floats 600 N");
    let (f, slope) = pair.magnet_force_and_slope(eq.gap);
    assert!(
        (f - 600.0).abs() <= 1e-9 * 600.0,
        "F0 at the equilibrium: {f}"
    );
    let h = 1e-6;
    let fd = (pair.magnet_force_and_slope(eq.gap + h).0
        - pair.magnet_force_and_slope(eq.gap - h).0)
        / (2.0 * h);
    assert!((slope - fd).abs() <= 1e-6 * fd.abs(), "{slope} vs {fd}");
    assert!((eq.stiffness + slope).abs() <= 1e-12 * slope.abs());
    let mass = 600.0 / materials.gravity;
    assert!(
        (eq.natural_frequency - (eq.stiffness / mass).sqrt() / (2.0 * core::f64::consts::PI)).abs()
            < 1e-12
    );
    // A load the spring cannot lift anywhere in the range has no equilibrium.
    let heavy = StackMaterials {
        static_load: 1e6,
        ..materials
    };
    let pair = StackPair::new(StackGeometry::default(), heavy, &rule).unwrap();
    assert!(pair.report(0.004, 0.0).equilibrium.is_none());
}

fn argmax(values: &[(f64, f64)]) -> f64 {
    values
        .iter()
        .copied()
        .fold((f64::NAN, f64::NEG_INFINITY), |best, v| {
            if v.1 > best.1 {
                v
            } else {
                best
            }
        })
        .0
}

#[test]
fn thesis_findings_for_configuration_1() {
    let rule = GaussLegendre::new(8).unwrap();
    let materials = StackMaterials::default();
    let eval = |ba: f64, dc: f64, e: f64| {
        let pair = StackPair::new(geometry(ba, dc, e), materials, &rule).unwrap();
        let c = pair.coefficients(0.004);
        (c.f0, c.at(2.0) - c.at(-2.0))
    };
    // Force variation peaks near b/a = 0.6.
    let by_ba: Vec<(f64, f64)> = (1..20)
        .map(|i| i as f64 * 0.05)
        .map(|ba| (ba, eval(ba, 1.0 / 12.0, 0.025).1))
        .collect();
    let best = argmax(&by_ba);
    assert!((0.55..=0.65).contains(&best), "b/a optimum {best}");
    // Zero-current force peaks near d/c = 0.4 (a ring beats a solid magnet of the same diameter).
    let by_dc: Vec<(f64, f64)> = (1..19)
        .map(|i| i as f64 * 0.05)
        .map(|dc| (dc, eval(0.6, dc, 0.025).0))
        .collect();
    let best = argmax(&by_dc);
    assert!((0.35..=0.45).contains(&best), "d/c optimum {best}");
    // Force variation grows with e and falls with d/c; F0 grows with b/a and e.
    let es = [0.005, 0.01, 0.015, 0.02, 0.025];
    for w in es.windows(2) {
        let (a, b) = (eval(0.6, 1.0 / 12.0, w[0]), eval(0.6, 1.0 / 12.0, w[1]));
        assert!(b.1 > a.1 && b.0 > a.0, "e {w:?}: {a:?} {b:?}");
    }
    for w in [0.05, 0.2, 0.4, 0.6, 0.8].windows(2) {
        assert!(
            eval(0.6, w[1], 0.025).1 < eval(0.6, w[0], 0.025).1,
            "d/c {w:?}"
        );
    }
    for w in [0.2, 0.4, 0.6, 0.8].windows(2) {
        assert!(
            eval(w[1], 1.0 / 12.0, 0.025).0 > eval(w[0], 1.0 / 12.0, 0.025).0,
            "b/a {w:?}"
        );
    }
}

#[test]
fn configuration_2_and_bad_geometry_are_refused() {
    let rule = GaussLegendre::new(8).unwrap();
    let with_iron = StackGeometry {
        iron_ratio: 0.105,
        ..StackGeometry::default()
    };
    let err = StackPair::new(with_iron, StackMaterials::default(), &rule).unwrap_err();
    assert!(matches!(err, StackError::IronNeedsFem(_)));
    assert!(err.to_string().contains("finite-element"));
    for bad in [
        geometry(0.0, 0.1, 0.02),
        geometry(1.0, 0.1, 0.02),
        geometry(0.5, 1.2, 0.02),
        geometry(0.5, 0.1, -0.01),
    ] {
        assert!(
            StackPair::new(bad, StackMaterials::default(), &rule).is_err(),
            "{bad:?}"
        );
    }
}

/// What the coils' quadrature order costs in accuracy. The sheet integrals are analytic, with
/// their nearest singularity (two sheets of equal radius, or a sheet and a magnet's side, face to
/// face) one gap away from the coil's radial build `w`, so Gauss-Legendre converges geometrically
/// at a rate set by `w / gap`: the errors below, against order 48 (converged to about 1e-13
/// where order 40 and 48 are compared), are the figures the README's accuracy table states for
/// the default order 8 and for order 16 at the default 4 mm gap.
#[test]
fn the_coil_orders_accuracy_follows_the_build_over_the_gap() {
    let gap = 0.004;
    let reference_rule = GaussLegendre::new(48).unwrap();
    let rules = [
        (8, GaussLegendre::new(8).unwrap()),
        (16, GaussLegendre::new(16).unwrap()),
    ];
    let mut worst = [[0.0f64; 2]; 3];
    for ba in [0.05, 0.3, 0.6, 0.95] {
        for dc in [0.05, 1.0 / 12.0, 0.3, 0.6, 0.9] {
            for e in [0.003, 0.01, 0.025] {
                let g = geometry(ba, dc, e);
                let build = (g.outer_radius - g.magnet_outer_radius()) / gap;
                let reference = StackPair::new(g, StackMaterials::default(), &reference_rule)
                    .unwrap()
                    .coefficients(gap);
                for (order, rule) in &rules {
                    let c = StackPair::new(g, StackMaterials::default(), rule)
                        .unwrap()
                        .coefficients(gap);
                    let e1 = ((c.k1 - reference.k1) / reference.k1).abs();
                    let e2 = ((c.k2 - reference.k2) / reference.k2).abs();
                    assert!(c.f0 == reference.f0, "F0 has no coil");
                    let band = if build <= 2.0 { 0 } else { 1 };
                    for (k, err) in [(0, e1), (1, e2)] {
                        if *order == 8 {
                            worst[band][k] = worst[band][k].max(err);
                        } else {
                            worst[2][k] = worst[2][k].max(err);
                        }
                    }
                    assert!(build <= 14.0, "b/a={ba} d/c={dc}: w/gap = {build}");
                }
            }
        }
    }
    // Order 8: coils up to two gaps wide, then up to fourteen; order 16 up to fourteen.
    assert!(worst[0][0] <= 2e-8 && worst[0][1] <= 2e-8, "{worst:?}");
    assert!(worst[1][0] <= 2e-3 && worst[1][1] <= 5e-4, "{worst:?}");
    assert!(worst[1][0] >= 1e-4, "the bound is not loose: {worst:?}");
    assert!(worst[2][0] <= 1e-6 && worst[2][1] <= 1e-6, "{worst:?}");
}

/// The orders `StackPair::with_tolerance` chooses hold k1 and k2 to the tolerance on designs
/// drawn at random from a box wider than the rule's calibration grid (outer radius 10-200 mm,
/// gaps 0.3-30 mm, heights 1-50 mm), against order 64 wherever order 48 agrees with it to a
/// hundredth of the tolerance (the reference is converged) and no order was clamped.
#[test]
fn coil_orders_meet_their_tolerance() {
    let reference_rule = GaussLegendre::new(64).unwrap();
    let check_rule = GaussLegendre::new(48).unwrap();
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut uniform = |lo: f64, hi: f64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let materials = StackMaterials {
        awg: 40.0,
        ..StackMaterials::default()
    };
    let mut checked = 0;
    for _ in 0..150 {
        let geometry = StackGeometry {
            outer_radius: uniform(0.01, 0.2),
            bore_ratio: uniform(0.02, 0.9),
            magnet_ratio: uniform(0.02, 0.95),
            height: uniform(0.001, 0.05),
            iron_ratio: 0.0,
        };
        let gap = (uniform(0.3e-3f64.ln(), 0.03f64.ln())).exp();
        let Ok(reference) = StackPair::new(geometry, materials, &reference_rule) else {
            continue;
        };
        let exact = reference.coefficients(gap);
        let check = StackPair::new(geometry, materials, &check_rule)
            .unwrap()
            .coefficients(gap);
        for tolerance in [1e-4, 1e-6, 1e-8] {
            let pair = StackPair::with_tolerance(geometry, materials, tolerance).unwrap();
            let orders = pair.coil_orders(gap);
            let converged = ((check.k1 - exact.k1) / exact.k1).abs() <= tolerance / 100.0
                && ((check.k2 - exact.k2) / exact.k2).abs() <= tolerance / 100.0;
            if orders.clamped || !converged {
                continue;
            }
            let c = pair.coefficients(gap);
            let e1 = ((c.k1 - exact.k1) / exact.k1).abs();
            let e2 = ((c.k2 - exact.k2) / exact.k2).abs();
            assert!(
                e1 <= tolerance && e2 <= tolerance,
                "{geometry:?} gap {gap}: {orders:?} at {tolerance}: k1 {e1:e}, k2 {e2:e}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 300, "only {checked} designs checked");
    assert_eq!(
        CoilOrders::for_tolerance(&StackGeometry::default(), 0.004, 1e-6),
        StackPair::with_tolerance(StackGeometry::default(), StackMaterials::default(), 1e-6)
            .unwrap()
            .coil_orders(0.004)
    );
    assert!(
        StackPair::with_tolerance(StackGeometry::default(), StackMaterials::default(), 0.0)
            .is_err()
    );
}
