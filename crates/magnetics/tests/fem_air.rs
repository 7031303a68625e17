//! The finite-element solver in air against hevis's analytic kernels (Derby-Olbert field,
//! Robertson force, Maxwell inductance), which are themselves validated against mpmath.

use hevis_magnetics::fem::{
    Boundary, ElementOrder, FemError, FemModel, Material, MeshOptions, Problem, Rect, Region,
    SolverOptions, TopologyCache,
};
use hevis_magnetics::quadrature::GaussLegendre;
use hevis_magnetics::{Body, Coil, Magnet};

const R: f64 = 0.01;
const H: f64 = 0.01;
const J: f64 = 1.3;
const GAP: f64 = 0.002;

fn magnet(label: &str, z_center: f64, polarization: f64) -> Region {
    Region::new(
        label,
        Rect::ring(0.0, R, H, z_center),
        Material::Magnet {
            polarization,
            recoil_permeability: 1.0,
        },
    )
}

fn analytic_magnet(z_center: f64, polarization: f64) -> Body {
    Body::Magnet(Magnet {
        r_inner: 0.0,
        r_outer: R,
        height: H,
        z_center,
        polarization,
    })
}

fn model(problem: &Problem, options: &MeshOptions, level: u32) -> FemModel {
    FemModel::new(
        problem,
        options,
        level,
        SolverOptions::default(),
        &TopologyCache::new(),
    )
    .expect("valid problem")
}

#[test]
fn on_axis_field_of_a_magnet_within_5e_4() {
    let problem = Problem::new(vec![magnet("magnet", 0.0, J)]);
    let mut fem = model(&problem, &MeshOptions::default(), 1);
    let solution = fem.solve_nominal().expect("linear solve");
    let rule = GaussLegendre::new(8).expect("order");
    let body = analytic_magnet(0.0, J);
    let mut worst: f64 = 0.0;
    // inside, on the faces, and above the magnet up to one magnet height
    for k in 0..=30 {
        let z = -0.5 * H + k as f64 * (1.5 * H) / 30.0;
        let (_, bz) = hevis_magnetics::field::body_field(&body, 0.0, z, &rule);
        let got = fem.field_recovered(&solution, 0.0, z);
        assert_eq!(got[0], 0.0, "B_r vanishes on the axis");
        let error = (got[1] - bz).abs() / bz.abs();
        worst = worst.max(error);
        assert!(error < 5e-4, "z = {z}: {} vs {bz} ({error:e})", got[1]);
    }
    eprintln!("on-axis field: worst relative error {worst:.2e}");
}

#[test]
fn field_off_axis_within_5e_4_of_its_magnitude() {
    let problem = Problem::new(vec![magnet("magnet", 0.0, J)]);
    let mut fem = model(&problem, &MeshOptions::default(), 1);
    let solution = fem.solve_nominal().expect("linear solve");
    let rule = GaussLegendre::new(8).expect("order");
    let body = analytic_magnet(0.0, J);
    for &(r, z) in &[
        (0.003, 0.0),
        (0.006, 0.004),
        (0.012, 0.0),
        (0.008, 0.007),
        (0.015, 0.009),
        (0.002, -0.008),
    ] {
        let (br, bz) = hevis_magnetics::field::body_field(&body, r, z, &rule);
        let got = fem.field_recovered(&solution, r, z);
        let error = (got[0] - br).hypot(got[1] - bz) / br.hypot(bz);
        assert!(
            error < 5e-4,
            "({r}, {z}): {got:?} vs ({br}, {bz}) ({error:e})"
        );
    }
}

fn two_magnets(upper_polarization: f64) -> (Problem, f64) {
    let (zl, zu) = (-0.5 * (H + GAP), 0.5 * (H + GAP));
    let problem = Problem::new(vec![
        magnet("lower", zl, J),
        magnet("upper", zu, upper_polarization),
    ]);
    let rule = GaussLegendre::new(8).expect("order");
    let exact = hevis_magnetics::force::axial_force(
        &analytic_magnet(zl, J),
        &analytic_magnet(zu, upper_polarization),
        &rule,
    )
    .expect("disjoint");
    (problem, exact)
}

#[test]
fn force_between_two_magnets_within_5e_4_with_an_honest_error_estimate() {
    for upper in [J, -J] {
        let (problem, exact) = two_magnets(upper);
        let mut fine = model(&problem, &MeshOptions::default(), 1);
        let mut coarse = model(&problem, &MeshOptions::default(), 0);
        let (sf, sc) = (
            fine.solve_nominal().expect("solve"),
            coarse.solve_nominal().expect("solve"),
        );
        let f = fine.force_eggshell(&sf, &[1]).expect("force");
        let fc = coarse.force_eggshell(&sc, &[1]).expect("force");
        let error = (f - exact).abs();
        assert!(error < 5e-4 * exact.abs(), "eggshell {f} vs {exact}");
        // Richardson estimate for second-order convergence
        let estimate = (f - fc).abs() / 3.0;
        assert!(
            error < 2.0 * estimate && estimate < 4.0 * error,
            "estimate {estimate} against the true error {error}"
        );
        // the lower magnet feels the opposite force
        let f_lower = fine.force_eggshell(&sf, &[0]).expect("force");
        assert!((f + f_lower).abs() < 5e-4 * exact.abs(), "{f} vs {f_lower}");
        // stress on the mid-gap plane, out to the boundary
        let domain = fine.mesh().domain();
        let plane = Rect::new(0.0, domain.r_max, 0.0, domain.z_max);
        let f_plane = fine.force_contour(&sf, plane).expect("contour");
        assert!(
            (f_plane - exact).abs() < 5e-4 * exact.abs(),
            "plane {f_plane} vs {exact}"
        );
        // repulsion is positive on the upper body
        assert_eq!(f > 0.0, upper < 0.0);
        eprintln!(
            "force {exact}: eggshell {f} ({:.1e}), plane {f_plane}, estimate {estimate:.1e}",
            error / exact.abs()
        );
    }
}

#[test]
fn moving_the_far_boundary_changes_the_force_by_less_than_1e_4() {
    let (problem, _) = two_magnets(J);
    let force = |far_factor: f64| {
        let options = MeshOptions {
            far_factor,
            ..MeshOptions::default()
        };
        let mut fem = model(&problem, &options, 1);
        let s = fem.solve_nominal().expect("solve");
        fem.force_eggshell(&s, &[1]).expect("force")
    };
    let base = MeshOptions::default().far_factor;
    let (f1, f2) = (force(base), force(2.0 * base));
    assert!(((f1 - f2) / f1).abs() < 1e-4, "{f1} vs {f2}");
    eprintln!(
        "far boundary x2: relative change {:.1e}",
        ((f1 - f2) / f1).abs()
    );
}

#[test]
fn coil_force_flux_linkage_and_energy_in_air() {
    // a thick coil above the magnet
    let coil = Coil {
        r_inner: 0.012,
        r_outer: 0.02,
        height: 0.008,
        z_center: 0.011,
        turns: 300.0,
        current: 2.0,
    };
    let problem = Problem::new(vec![
        magnet("magnet", 0.0, J),
        Region::new(
            "coil",
            Rect::ring(coil.r_inner, coil.r_outer, coil.height, coil.z_center),
            Material::Coil {
                turns: coil.turns,
                current: coil.current,
            },
        ),
    ]);
    let rule = GaussLegendre::new(16).expect("order");
    let exact =
        hevis_magnetics::force::axial_force(&analytic_magnet(0.0, J), &Body::Coil(coil), &rule)
            .expect("disjoint");
    let mut fem = model(&problem, &MeshOptions::default(), 1);
    let s = fem.solve_nominal().expect("solve");
    let egg = fem.force_eggshell(&s, &[1]).expect("force");
    let lorentz = fem.force_lorentz(&s, &[1]);
    assert!(
        (egg - exact).abs() < 5e-4 * exact.abs(),
        "eggshell {egg} vs {exact}"
    );
    assert!(
        (lorentz - exact).abs() < 5e-4 * exact.abs(),
        "Lorentz {lorentz} vs {exact}"
    );

    // coil alone: flux linkage L I and energy L I^2 / 2
    let alone = Problem::new(vec![problem.regions[1].clone()]);
    let mut fem = model(&alone, &MeshOptions::default(), 1);
    let s = fem.solve_nominal().expect("solve");
    let inductance = hevis_magnetics::force::coil_self_inductance(
        coil.r_inner,
        coil.r_outer,
        coil.height,
        coil.turns,
    );
    let linkage = fem.flux_linkage(&s, 0);
    let energy = fem.energy(&s);
    let li = inductance * coil.current;
    assert!(
        (linkage - li).abs() < 5e-4 * li,
        "linkage {linkage} vs {li}"
    );
    let w = 0.5 * li * coil.current;
    assert!((energy - w).abs() < 5e-4 * w, "energy {energy} vs {w}");
}

#[test]
fn first_order_elements_agree_to_a_looser_tolerance() {
    let (problem, exact) = two_magnets(-J);
    let options = MeshOptions {
        order: ElementOrder::Linear,
        ..MeshOptions::default()
    };
    let mut fem = model(&problem, &options, 1);
    let s = fem.solve_nominal().expect("solve");
    let f = fem.force_eggshell(&s, &[1]).expect("force");
    assert!((f - exact).abs() < 1e-2 * exact.abs(), "{f} vs {exact}");
}

#[test]
fn levels_are_nested() {
    let (problem, _) = two_magnets(J);
    let options = MeshOptions::default();
    let (coarse, fine) = (model(&problem, &options, 0), model(&problem, &options, 1));
    let (c, f) = (coarse.mesh(), fine.mesh());
    assert_eq!(2 * (c.r.lines.len() - 1), f.r.lines.len() - 1);
    assert_eq!(2 * (c.z.lines.len() - 1), f.z.lines.len() - 1);
    for (k, x) in c.z.lines.iter().enumerate() {
        assert!((f.z.lines[2 * k] - x).abs() <= 1e-12 * x.abs().max(1e-3));
    }
    // at least two cells of the default level between any two consecutive geometry lines,
    // so at least two second-order elements across every gap
    for axis in [&f.r, &f.z] {
        for w in axis.break_line.windows(2) {
            assert!(w[1] - w[0] >= 2, "an interval with {} cells", w[1] - w[0]);
        }
    }
    // lines on every region edge
    for region in &problem.regions {
        for z in [region.rect.z_min, region.rect.z_max] {
            assert!(
                f.z.lines.iter().any(|l| (l - z).abs() < 1e-15),
                "line at {z}"
            );
        }
        assert!(f
            .r
            .lines
            .iter()
            .any(|l| (l - region.rect.r_max).abs() < 1e-15));
    }
}

#[test]
fn nearby_designs_share_one_topology() {
    // a sweep over the gap: small changes keep the line counts, so the mesh moves smoothly
    // and the symbolic factorization is reused
    let cache = TopologyCache::new();
    let options = MeshOptions::default();
    let mut cells = Vec::new();
    for gap in [0.0020, 0.00201, 0.00203] {
        let problem = Problem::new(vec![
            magnet("lower", -0.5 * (H + gap), J),
            magnet("upper", 0.5 * (H + gap), -J),
        ]);
        let fem =
            FemModel::new(&problem, &options, 1, SolverOptions::default(), &cache).expect("valid");
        cells.push(fem.mesh().cells());
    }
    assert!(cells.windows(2).all(|w| w[0] == w[1]), "{cells:?}");
    assert_eq!(cache.len(), 1, "one topology for the three designs");
}

fn geometry_error(problem: &Problem) -> String {
    match FemModel::new(
        problem,
        &MeshOptions::default(),
        1,
        SolverOptions::default(),
        &TopologyCache::new(),
    ) {
        Err(FemError::Geometry(message)) => message,
        Err(other) => panic!("expected a geometry error, got {other}"),
        Ok(_) => panic!("expected a geometry error"),
    }
}

#[test]
fn bad_geometry_is_refused_with_one_line() {
    let overlapping = Problem::new(vec![magnet("a", 0.0, J), magnet("b", 0.004, J)]);
    let message = geometry_error(&overlapping);
    assert!(
        message.contains("'a'") && message.contains("'b'") && message.contains("overlap"),
        "{message}"
    );

    let mut outside = Problem::new(vec![magnet("a", 0.0, J)]);
    outside.boundary = Boundary::Box {
        r_max: 0.05,
        z_min: -0.05,
        z_max: 0.004,
    };
    let message = geometry_error(&outside);
    assert!(message.contains("outside the domain"), "{message}");

    let thin = Problem::new(vec![magnet("a", 0.0, J), magnet("b", H + 1e-7, J)]);
    let message = geometry_error(&thin);
    assert!(
        message.contains("thinner than the mesh can resolve"),
        "{message}"
    );
    for m in [
        geometry_error(&overlapping),
        geometry_error(&outside),
        geometry_error(&thin),
    ] {
        assert!(!m.contains('\n'), "one line: {m}");
    }
}
