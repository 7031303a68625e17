//! Limits of the force kernels: the dipole far field, the face-pair function's symmetries,
//! Maxwell's far limit and the multipole series against the closed form.

use super::*;
use crate::moments::far_force;

#[test]
fn dipole_far_field() {
    let (r1, h1, r2, h2) = (0.01, 0.01, 0.007, 0.013);
    for &z in &[0.5, 1.0, 3.0] {
        let f = coaxial_cylinders_force(r1, h1, 1.0, r2, h2, 1.0, z);
        let m1 = core::f64::consts::PI * r1 * r1 * h1 / MU0;
        let m2 = core::f64::consts::PI * r2 * r2 * h2 / MU0;
        let dipole = -3.0 * MU0 * m1 * m2 / (2.0 * core::f64::consts::PI * z.powi(4));
        let size = (r1 + h1) / z;
        assert!(
            (f / dipole - 1.0).abs() < 10.0 * size * size,
            "z={z}: {f} vs {dipole}"
        );
    }
}

#[test]
fn face_pair_limits() {
    assert_eq!(face_pair(0.01, 0.02, 0.0), 0.0);
    let far = face_pair(0.01, 0.02, 1e3);
    assert!((far / (core::f64::consts::PI * 1e-4) - 1.0).abs() < 1e-9);
    let eq = face_pair(0.01, 0.01, 1e-3);
    let near_eq = face_pair(0.01, 0.01 * (1.0 + 1e-13), 1e-3);
    assert!((eq - near_eq).abs() < 1e-11 * eq.abs());
    assert_eq!(face_pair(0.01, 0.02, -0.003), -face_pair(0.01, 0.02, 0.003));
}

#[test]
fn maxwell_far_limit() {
    let (a, b, d) = (0.01, 0.02, 10.0);
    let m = loop_mutual_inductance(a, b, d);
    let far = MU0 * core::f64::consts::PI * a * a * b * b / (2.0 * d * d * d);
    assert!((m / far - 1.0).abs() < 1e-5, "{m} {far}");
}

#[test]
fn series_matches_the_closed_form_at_moderate_distance() {
    let a = Body::Magnet(Magnet {
        r_inner: 0.0,
        r_outer: 0.01,
        height: 0.01,
        z_center: 0.0,
        polarization: 1.0,
    });
    let b = Body::Magnet(Magnet {
        r_inner: 0.0,
        r_outer: 0.007,
        height: 0.013,
        z_center: 0.0,
        polarization: 1.0,
    });
    for &dz in &[0.04, 0.06, -0.05] {
        let series = far_force(&a, &b, dz);
        let closed = coaxial_cylinders_force(0.01, 0.01, 1.0, 0.007, 0.013, 1.0, dz);
        assert!(
            (series / closed - 1.0).abs() < 1e-12,
            "dz={dz}: {series} {closed}"
        );
    }
}
