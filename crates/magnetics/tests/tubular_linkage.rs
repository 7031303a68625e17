//! The coil flux-linkage profiles: flux per pole, limits and the gradient/linkage consistency.

use hevis_magnetics::tubular::linkage::MAX_COILS;
use hevis_magnetics::tubular::*;

mod common;
use common::rel;

fn layout(profile: FluxProfile) -> CoilLayout {
    let tau = 25.4e-3;
    CoilLayout::new(4, 5, 0.75 * tau, 0.25 * tau, 5e-4, 275.0, profile, 1.0).unwrap()
}

#[test]
fn square_profile_plateaus_are_the_magnet_fluxes() {
    let l = layout(FluxProfile::Square);
    let tau = 25.4e-3;
    let length = 4.0 * 0.25 * tau + 3.0 * 0.75 * tau;
    let start = -0.5 * length;
    // Over magnet j (centre at start + j tau + tau_i + tau_m / 2) the flux is (-1)^j phi.
    for j in 0..3 {
        let centre = start + j as f64 * tau + 0.25 * tau + 0.375 * tau;
        let want = if j % 2 == 0 { 5e-4 } else { -5e-4 };
        assert!(rel(l.turn_flux(centre), want) < 1e-12, "magnet {j}");
    }
    assert_eq!(l.turn_flux(start - 1e-3), 0.0);
    assert!(l.turn_flux(-start + 1e-3).abs() < 1e-18);
    // Across an interior pole the flux changes by 2 phi, across an end pole by phi.
    let pole = |j: usize| (start + j as f64 * tau, start + j as f64 * tau + 0.25 * tau);
    let (a, b) = pole(1);
    assert!(rel(l.turn_flux(b) - l.turn_flux(a), -1e-3) < 1e-12);
    let (a, b) = pole(0);
    assert!(rel(l.turn_flux(b) - l.turn_flux(a), 5e-4) < 1e-12);
}

#[test]
fn smoothing_keeps_the_flux_per_pole_and_tends_to_square() {
    let square = layout(FluxProfile::Square);
    let tau = 25.4e-3;
    let length = 4.0 * 0.25 * tau + 3.0 * 0.75 * tau;
    let start = -0.5 * length;
    let w = 3e-3;
    let smooth = layout(FluxProfile::Smoothed { half_width: w });
    // Far from any pole edge (more than w), the smoothed plateau equals the square one, so the
    // flux change across a pole region widened by w each side is the same: the flux per pole is
    // kept.
    for j in 0..4 {
        let a = start + j as f64 * tau - w - 1e-4;
        let b = start + j as f64 * tau + 0.25 * tau + w + 1e-4;
        let ds = smooth.turn_flux(b) - smooth.turn_flux(a);
        let dq = square.turn_flux(b) - square.turn_flux(a);
        assert!((ds - dq).abs() < 1e-15, "pole {j}: {ds} vs {dq}");
    }
    // As w -> 0 the smoothed profile becomes the square one.
    let tiny = layout(FluxProfile::Smoothed { half_width: 1e-9 });
    for k in -400..=400 {
        let u = k as f64 * 1e-4;
        assert!((tiny.turn_flux(u) - square.turn_flux(u)).abs() < 1e-10);
    }
}

#[test]
fn gradients_are_the_derivative_of_the_linkage() {
    for profile in [
        FluxProfile::Square,
        FluxProfile::Smoothed { half_width: 4e-3 },
    ] {
        let l = layout(profile);
        let mut grads = [0.0; MAX_COILS];
        for x in [-7.3e-3, -1.1e-3, 0.0, 2.9e-3, 11.0e-3] {
            l.linkage_gradients(x, &mut grads);
            let h = 1e-7;
            for (k, g) in grads.iter().enumerate().take(l.coils()) {
                let fd = (l.linkage(k, x + h) - l.linkage(k, x - h)) / (2.0 * h);
                assert!(
                    (fd - g).abs() < 1e-6 * (1.0 + g.abs()),
                    "{profile:?} coil {k} x {x}"
                );
            }
        }
    }
}

#[test]
fn balanced_three_phase_for_a_long_armature() {
    // With many poles the middle of the machine is periodic in 2 tau. With the series signs, the
    // phase linkages R, G, B are 0, 240, 120 electrical degrees apart: the fundamentals of the
    // three sum to zero and only the triplen harmonics (which add in phase) remain in the sum.
    let tau = 25.4e-3;
    let l = CoilLayout::new(
        16,
        5,
        0.5 * tau,
        0.5 * tau,
        5e-4,
        100.0,
        FluxProfile::Smoothed { half_width: 5e-3 },
        1.0,
    )
    .unwrap();
    let samples = 96;
    let (mut sum_fund, mut r_fund) = ((0.0, 0.0), (0.0, 0.0));
    let (mut sum_h2, mut sum_h3) = ((0.0, 0.0), (0.0, 0.0));
    for step in 0..samples {
        let theta = core::f64::consts::TAU * step as f64 / samples as f64;
        let x = theta / core::f64::consts::TAU * 2.0 * tau;
        let mut phase = [0.0; 3];
        for k in 3..12 {
            phase[k % 3] += CoilLayout::sign(k) * l.linkage(k, x);
        }
        let total = phase[0] + phase[1] + phase[2];
        let acc = |a: &mut (f64, f64), v: f64, n: f64| {
            a.0 += v * (n * theta).cos();
            a.1 += v * (n * theta).sin();
        };
        acc(&mut sum_fund, total, 1.0);
        acc(&mut r_fund, phase[0], 1.0);
        acc(&mut sum_h2, total, 2.0);
        acc(&mut sum_h3, total, 3.0);
    }
    let mag = |a: (f64, f64)| a.0.hypot(a.1);
    assert!(mag(r_fund) > 0.0);
    assert!(
        mag(sum_fund) < 1e-9 * mag(r_fund),
        "{} vs {}",
        mag(sum_fund),
        mag(r_fund)
    );
    assert!(mag(sum_h2) < 1e-9 * mag(r_fund));
    assert!(mag(sum_h3) > 1e-3 * mag(r_fund), "triplens add up");
}
