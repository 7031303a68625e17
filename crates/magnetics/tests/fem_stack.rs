//! The actuator stack by finite elements: configuration 1 against the analytic stack model
//! (Robertson's force kernel, validated against mpmath), and the thesis's findings about
//! configuration 2 and the final design's iron (section 5.1.1, figures 5.3b and 5.4).

use hevis_magnetics::fem::stack::{StackFem, StackIron};
use hevis_magnetics::fem::{IronLaw, StudyOptions, TopologyCache};
use hevis_magnetics::quadrature::GaussLegendre;
use hevis_magnetics::stack::{StackGeometry, StackMaterials, StackPair};

fn fem<'c>(geometry: StackGeometry, iron: StackIron, cache: &'c TopologyCache) -> StackFem<'c> {
    StackFem::new(
        geometry,
        StackMaterials::default(),
        iron,
        StudyOptions::default(),
        cache,
    )
    .expect("valid design")
}

fn close(what: &str, got: f64, want: f64, tolerance: f64) {
    let error = ((got - want) / want).abs();
    assert!(error < tolerance, "{what}: {got} vs {want} ({error:.1e})");
}

#[test]
fn configuration_1_matches_the_analytic_model_within_1e_3() {
    let rule = GaussLegendre::new(12).expect("order");
    let cache = TopologyCache::new();
    let designs = [
        (StackGeometry::default(), 0.004),
        (
            StackGeometry {
                magnet_ratio: 0.3,
                bore_ratio: 0.4,
                height: 0.01,
                ..StackGeometry::default()
            },
            0.002,
        ),
        (
            StackGeometry {
                magnet_ratio: 0.8,
                height: 0.02,
                ..StackGeometry::default()
            },
            0.008,
        ),
    ];
    for (geometry, gap) in designs {
        let pair = StackPair::new(geometry, StackMaterials::default(), &rule).expect("valid");
        let want = pair.coefficients(gap);
        let imax = StackMaterials::default().max_current;
        let report = fem(geometry, StackIron::default(), &cache)
            .evaluate(gap, 0.5)
            .expect("solve");
        close("F0", report.f0.value, want.f0, 1e-3);
        close("F(+Imax)", report.f_plus.value, want.at(imax), 1e-3);
        close("F(-Imax)", report.f_minus.value, want.at(-imax), 1e-3);
        close("k1", report.k1.value, want.k1, 1e-3);
        close("k2", report.k2.value, want.k2, 1e-3);
        close("force at 0.5 A", report.force.value, want.at(0.5), 1e-3);
        close(
            "force variation",
            report.force_variation.value,
            want.at(imax) - want.at(-imax),
            1e-3,
        );
        close("mid-gap plane", report.force_plane, want.at(0.5), 1e-3);
        // linear: one factorization, no Newton steps beyond the solve
        assert_eq!(report.newton_iterations, 1);
        let inductance = pair.report(gap, 0.0).coil_inductance;
        close(
            "air-core inductance",
            report.coil_inductance,
            inductance,
            1e-3,
        );
        for e in [report.f0, report.k1, report.force_variation] {
            assert!(e.error >= 0.0 && e.error.is_finite());
        }
    }
}

#[test]
fn configuration_2_cuts_the_zero_current_force_far_more_than_the_force_variation() {
    // Figure 5.3b: as f/e grows, F0 drops significantly and the force variation only slightly.
    let cache = TopologyCache::new();
    let mut previous: Option<(f64, f64)> = None;
    let mut first = None;
    let mut last = (0.0, 0.0);
    for f_over_e in [0.0, 0.105, 0.2, 0.3] {
        let geometry = StackGeometry {
            iron_ratio: f_over_e,
            ..StackGeometry::default()
        };
        let r = fem(geometry, StackIron::default(), &cache)
            .evaluate(0.004, 0.0)
            .expect("solve");
        assert!(
            r.newton_iterations <= 12,
            "Newton took {}",
            r.newton_iterations
        );
        let (f0, variation) = (r.f0.value, r.force_variation.value);
        if let Some((p0, pv)) = previous {
            assert!(
                f0 < p0 && variation < pv,
                "f/e {f_over_e}: {f0} {variation}"
            );
            // relative drop of F0 at least twice that of the variation, step by step
            assert!(
                (p0 - f0) / p0 > 2.0 * (pv - variation) / pv,
                "f/e {f_over_e}"
            );
        }
        first.get_or_insert((f0, variation));
        previous = Some((f0, variation));
        last = (f0, variation);
        eprintln!(
            "f/e {f_over_e}: F0 {f0:.1} N, force variation {variation:.1} N, B_max in iron {:.2} T",
            r.iron_flux_density_max
        );
    }
    let (f0_0, v_0) = first.expect("cases");
    assert!(
        last.0 < 0.3 * f0_0,
        "F0 falls by more than 70% at f/e = 0.3"
    );
    assert!(
        last.1 > 0.6 * v_0,
        "the force variation keeps more than 60%"
    );
}

#[test]
fn back_iron_and_coil_yoke_raise_the_force_variation() {
    // The final design (figure 5.4): "the additional iron parts help to increase the force
    // variation by ~15%". Its dimensions are not given; 1 mm plates and yoke give about +18%.
    let cache = TopologyCache::new();
    let geometry = StackGeometry {
        iron_ratio: 0.105,
        ..StackGeometry::default()
    };
    let bare = fem(geometry, StackIron::default(), &cache)
        .evaluate(0.004, 0.0)
        .expect("solve");
    let iron = StackIron {
        back_iron: 0.001,
        yoke: 0.001,
        ..StackIron::default()
    };
    let with = fem(geometry, iron, &cache)
        .evaluate(0.004, 0.0)
        .expect("solve");
    let gain = with.force_variation.value / bare.force_variation.value - 1.0;
    eprintln!(
        "back iron and yoke of 1 mm: force variation {:+.1}%",
        100.0 * gain
    );
    assert!(gain > 0.05 && gain < 0.4, "gain {gain}");
    assert!(with.newton_iterations <= 12);
    assert!(with.iron_mass > bare.iron_mass);
}

#[test]
fn saturating_iron_error_estimate_is_honest() {
    let cache = TopologyCache::new();
    let geometry = StackGeometry {
        iron_ratio: 0.105,
        ..StackGeometry::default()
    };
    let report = fem(geometry, StackIron::default(), &cache)
        .evaluate(0.004, 0.0)
        .expect("solve");
    let fine = StackFem::new(
        geometry,
        StackMaterials::default(),
        StackIron::default(),
        StudyOptions {
            mesh: hevis_magnetics::fem::MeshOptions {
                density: 2.0,
                ..Default::default()
            },
            estimate: false,
            ..Default::default()
        },
        &cache,
    )
    .expect("valid")
    .evaluate(0.004, 0.0)
    .expect("solve");
    for (name, e, reference) in [
        ("F0", report.f0, fine.f0.value),
        ("F(+Imax)", report.f_plus, fine.f_plus.value),
        ("F(-Imax)", report.f_minus, fine.f_minus.value),
    ] {
        // the density-2 value has about a quarter of the default mesh's error
        let error = (e.value - reference).abs() * 4.0 / 3.0;
        assert!(
            error <= 3.0 * e.error && e.error <= 10.0 * error.max(1e-6 * e.value.abs()),
            "{name}: error {error} estimate {}",
            e.error
        );
        assert!(
            e.error < 1e-3 * e.value.abs(),
            "{name}: estimate {}",
            e.error
        );
    }
}

#[test]
fn equilibrium_matches_the_analytic_one_in_configuration_1() {
    let rule = GaussLegendre::new(12).expect("order");
    let cache = TopologyCache::new();
    let geometry = StackGeometry::default();
    let materials = StackMaterials::default();
    let pair = StackPair::new(geometry, materials, &rule).expect("valid");
    let analytic = pair.report(0.004, 0.0).equilibrium.expect("equilibrium");
    let model = fem(geometry, StackIron::default(), &cache);
    let found = model
        .equilibrium(materials.static_load, materials.search, 0.004)
        .expect("solve")
        .expect("equilibrium");
    close("equilibrium gap", found.gap, analytic.gap, 1e-3);
    close("stiffness", found.stiffness, analytic.stiffness, 2e-3);
}

#[test]
fn linear_iron_keeps_the_force_quadratic_in_the_current() {
    let cache = TopologyCache::new();
    let geometry = StackGeometry {
        iron_ratio: 0.2,
        ..StackGeometry::default()
    };
    let iron = StackIron {
        iron: IronLaw::Linear {
            relative_permeability: 1000.0,
        },
        ..StackIron::default()
    };
    let model = fem(geometry, iron, &cache);
    let r = model.evaluate(0.004, 1.3).expect("solve");
    let direct = model.evaluate(0.004, 0.0).expect("solve");
    // the interpolated force at 1.3 A equals F0 + k1 I + k2 I^2 of the three solved currents
    let quadratic = direct.f0.value + (direct.k1.value + direct.k2.value * 1.3) * 1.3;
    assert!((r.force.value - quadratic).abs() < 1e-9 * quadratic.abs());
    assert_eq!(r.newton_iterations, 1);
}
