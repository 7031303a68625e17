//! Unit tests of the elliptic kernels: Legendre's special values and relation, the seam of `E`
//! between the mean and `cel`, closed forms and symmetries of `cel`, its special cases, the
//! fraction form against the plain iteration, and every batch path against the scalar kernel.

use super::batch::{cel_batch, cel_batch_on};
use super::cel::{cel, cel_on};
use super::fraction::{
    cel_fraction, FRACTION_MAX_CS, FRACTION_MAX_P, FRACTION_MIN_CS, FRACTION_MIN_P,
};
use super::landen::{cel_core, THREE_STEP_MIN_KC};
use super::legendre::{ellip_e, ellip_e_kc, ellip_k, ellip_k_kc, ellip_pi, E_AGM_MIN_KC};
use crate::simd::SimdPath;
use core::f64::consts::PI;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

#[test]
fn legendre_special_values() {
    // K(0) = E(0) = pi/2; E(1) = 1; Pi(0|m) = K(m).
    assert!(close(ellip_k(0.0), PI / 2.0, 1e-16));
    assert!(close(ellip_e(0.0), PI / 2.0, 1e-16));
    assert_eq!(ellip_e(1.0), 1.0);
    assert!(ellip_k(1.0).is_infinite());
    assert!(close(ellip_pi(0.0, 0.3), ellip_k(0.3), 1e-15));
    // Legendre's relation E K' + E' K - K K' = pi/2 at m = 0.3 (m' = 0.7).
    let (m, mp) = (0.3, 0.7);
    let rel = ellip_e(m) * ellip_k(mp) + ellip_e(mp) * ellip_k(m) - ellip_k(m) * ellip_k(mp);
    assert!(close(rel, PI / 2.0, 2e-15));
}

/// E by the arithmetic-geometric mean against E through cel on both sides of the switch
/// (both are held to mpmath by the reference tests; this pins the seam).
#[test]
fn e_by_the_mean_joins_e_through_cel() {
    let mut kcs: Vec<f64> = (0..=200)
        .map(|i| E_AGM_MIN_KC + (1.0 - E_AGM_MIN_KC) * i as f64 / 200.0)
        .collect();
    kcs.extend([
        E_AGM_MIN_KC,
        E_AGM_MIN_KC * (1.0 + f64::EPSILON),
        E_AGM_MIN_KC * (1.0 - f64::EPSILON),
    ]);
    for kc in kcs {
        let through_cel = cel(kc, 1.0, 1.0, kc * kc);
        assert!(close(ellip_e_kc(kc), through_cel, 2e-15), "kc = {kc}");
    }
}

#[test]
fn circular_case_closed_form() {
    // kc = 1: cel(1, p, c, s) = pi/2 (c sqrt(p) + s) / (sqrt(p) (1 + sqrt(p))) for p > 0.
    for &p in &[0.01f64, 0.5, 1.0, 3.0, 1e6] {
        let sp = p.sqrt();
        let exact = PI / 2.0 * (0.7 * sp + 0.3) / (sp * (1.0 + sp));
        assert!(close(cel(1.0, p, 0.7, 0.3), exact, 2e-15), "p = {p}");
    }
}

#[test]
fn reciprocal_modulus_symmetry() {
    for &(kc, p, c, s) in &[
        (3.0, 0.4, 1.0, -2.0),
        (1e10, 2.0, 0.5, 0.25),
        (7.0, -3.0, 1.0, 1.0),
    ] {
        let direct = cel(kc, p, c, s);
        let mapped = cel(1.0 / kc, 1.0 / p, s, c) / (kc * p);
        assert!(close(direct, mapped, 1e-15), "{kc} {p}");
    }
}

#[test]
fn special_cases() {
    assert!(cel(0.0, 1.0, 1.0, 1.0).is_infinite());
    assert_eq!(cel(0.0, 2.0, 1.0, -1.0), f64::NEG_INFINITY);
    assert_eq!(cel(0.5, 0.0, 1.0, 2.0), f64::INFINITY);
    assert!(close(cel(0.5, 0.0, 2.0, 0.0), 2.0 * ellip_k_kc(0.5), 1e-16));
    // kc = 0, s = 0: c ∫ cos/(cos² + p sin²) = atan(sqrt(p - 1))/sqrt(p - 1) at p = 2.
    assert!(close(cel(0.0, 2.0, 1.0, 0.0), PI / 4.0, 1e-16));
    // kc = p = 0 (found by fuzzing): c = s = 0 is the zero integrand, c != 0 diverges.
    assert_eq!(cel(0.0, 0.0, 0.0, 0.0), 0.0);
    assert_eq!(cel(0.0, 0.0, -2.0, 0.0), f64::NEG_INFINITY);
    let mut out = [f64::NAN; 2];
    cel_batch(&[0.0, 0.0], &[0.0, 0.0], &[0.0, 1.0], &[0.0, 0.0], &mut out);
    assert_eq!(out, [0.0, f64::INFINITY]);
    assert!(cel(f64::NAN, 1.0, 1.0, 1.0).is_nan());
    assert_eq!(cel(f64::INFINITY, 1.0, 1.0, 1.0), 0.0);
    // An infinite c or s is NaN whatever p (libFuzzer found p = 0 giving +inf for c = -inf).
    for (kc, p, c, s) in [
        (0.5, 0.0, f64::NEG_INFINITY, 4.768371582031249e-5),
        (0.5, 1.0, f64::INFINITY, 0.0),
        (2.0, 0.0, 1.0, f64::INFINITY),
        (0.0, 2.0, f64::INFINITY, 0.0),
        (f64::INFINITY, 1.0, 0.0, f64::NEG_INFINITY),
    ] {
        assert!(cel(kc, p, c, s).is_nan(), "cel({kc}, {p}, {c}, {s})");
        let mut out = [0.0; 1];
        cel_batch(&[kc], &[p], &[c], &[s], &mut out);
        assert!(out[0].is_nan(), "cel_batch({kc}, {p}, {c}, {s})");
    }
    // An infinite p: the integrand vanishes but at phi = 0, so the value is 0 for every kc
    // (libFuzzer found kc > 1 with p = -inf NaN).
    for (kc, p, c, s) in [
        (
            -4.1841788106371644e155,
            f64::NEG_INFINITY,
            -4.27e96,
            -3.16e-31,
        ),
        (3.0, f64::INFINITY, 1.0, 2.0),
        (0.5, f64::NEG_INFINITY, 1.0, 2.0),
    ] {
        assert_eq!(cel(kc, p, c, s), 0.0, "cel({kc}, {p}, {c}, {s})");
    }
}

/// A huge `c` or `s` over a tiny `sqrt(p)` overflowed inside the iteration and came out NaN
/// (libFuzzer, `fuzz/corpus/kernels/overflow_nan`); the value is the signed infinity it tends
/// to, or, where it is finite, the closed form at `kc = 1`:
/// `cel(1, p, c, s) = (pi/2) (c + s/sqrt(p)) / (1 + sqrt(p))`.
#[test]
fn an_overflowing_iteration_gives_the_limit_not_nan() {
    let found = cel(1.0, 4.9328e-320, 3.23280883e-315, 2.9235942034461465e288);
    assert_eq!(found, f64::INFINITY);
    assert_eq!(cel(0.5, 1e-300, 0.0, -1e200), f64::NEG_INFINITY);
    assert_eq!(cel(1.0, 1e-300, 1.0, 1e200), f64::INFINITY);
    let closed = |p: f64, c: f64, s: f64| PI / 2.0 * (c + s / p.sqrt()) / (1.0 + p.sqrt());
    for (p, c, s) in [
        (1e-300, 1.0, 1e100),
        (1e-300, 1e300, 1e145),
        (1e-20, 2.0, -1e290),
    ] {
        let value = cel(1.0, p, c, s);
        assert!(
            close(value, closed(p, c, s), 4e-15),
            "cel(1, {p:e}, {c:e}, {s:e}) = {value:e}"
        );
    }
    let mut out = [f64::NAN; 1];
    cel_batch(
        &[1.0],
        &[4.9328e-320],
        &[3.23280883e-315],
        &[2.9235942034461465e288],
        &mut out,
    );
    assert_eq!(out, [f64::INFINITY]);
    for path in SimdPath::supported() {
        let got = cel_on(
            path,
            1.0,
            4.9328e-320,
            3.23280883e-315,
            2.9235942034461465e288,
        );
        assert_eq!(got, Ok(f64::INFINITY), "{path}");
    }
}

/// The fraction form, fused and plain, against the plain Landen iteration at the corners of its
/// domain, held to 4e-15 of the larger of the c and s parts.
#[test]
fn fraction_path_matches_the_landen_path() {
    let moduli = [THREE_STEP_MIN_KC, 0.0041, 0.01, 0.1, 0.5, 0.999, 1.0];
    let magnitudes = [FRACTION_MIN_P, 1e-6, 0.5, 1.0, 2.0, 1e4, FRACTION_MAX_P];
    let weights = [
        (1.0, 0.0),
        (0.0, 1.0),
        (0.7, -0.3),
        (1.0, 1.0),
        (FRACTION_MIN_CS, 0.0),
        (FRACTION_MAX_CS, -FRACTION_MAX_CS),
    ];
    for &kc in &moduli {
        for &m in &magnitudes {
            for p in [m, -m] {
                let c_part = cel_core(kc, p, 1.0, 0.0);
                let s_part = cel_core(kc, p, 0.0, 1.0);
                for &(c, s) in &weights {
                    let want = cel_core(kc, p, c, s);
                    let scale = (c * c_part).abs().max((s * s_part).abs());
                    // Both roundings: fused (the AVX2 and AVX-512 paths) and plain (portable).
                    for got in [
                        cel_fraction::<true>(kc, p, c, s),
                        cel_fraction::<false>(kc, p, c, s),
                    ] {
                        assert!(
                            (got - want).abs() <= 4e-15 * scale,
                            "kc {kc}, p {p}, c {c}, s {s}: {got} vs {want}"
                        );
                    }
                }
            }
        }
    }
    // Outside the guards the general path answers.
    assert!(cel(0.5, 2.0, f64::INFINITY, 1.0).is_nan());
    assert!(close(
        cel(0.5, 2.0, 1e300, 0.0) / 1e300,
        cel(0.5, 2.0, 1.0, 0.0),
        1e-15
    ));
    assert!(close(
        cel(0.5, 2.0, 1e-250, 0.0) * 1e250,
        cel(0.5, 2.0, 1.0, 0.0),
        1e-15
    ));
}

/// Every batch path this CPU supports against the scalar kernel of the same path (and the
/// process's scalar kernel), on a spread that mixes in special lanes and on one wholly inside the
/// fraction form's domain (so that whole vector groups take it).
#[test]
fn batch_matches_scalar() {
    let spread = |i: usize| {
        let t = i as f64;
        let kc = 10f64.powf(-3.0 + 6.0 * ((t * 0.618).fract()));
        let p = if i % 3 == 0 {
            -(t + 1.0) * 0.37
        } else {
            (t + 1.0) * 0.11
        };
        (kc, p, (t * 0.3).sin(), (t * 0.7).cos())
    };
    let inside = |i: usize| {
        let t = i as f64;
        let kc = 10f64.powf(-2.3 * ((t * 0.618).fract()));
        let m = 10f64.powf(-12.0 + 20.0 * ((t * 0.377).fract()));
        let p = if i % 4 == 1 { -m } else { m };
        (kc, p, (t * 0.3).sin(), (t * 0.7).cos())
    };
    for (name, make, n) in [
        ("spread", &spread as &dyn Fn(usize) -> _, 203),
        ("inside", &inside, 517),
    ] {
        let (mut kc, mut p, mut c, mut s) = (vec![], vec![], vec![], vec![]);
        for i in 0..n {
            let (a, b, x, y) = make(i);
            kc.push(a);
            p.push(b);
            c.push(x);
            s.push(y);
        }
        if name == "spread" {
            kc[5] = 0.0;
            p[7] = 0.0;
            s[7] = 0.0;
        }
        for path in SimdPath::supported() {
            let mut got = vec![0.0; n];
            cel_batch_on(path, &kc, &p, &c, &s, &mut got).expect("a supported path");
            for i in 0..n {
                let want = cel(kc[i], p[i], c[i], s[i]);
                let same_path = cel_on(path, kc[i], p[i], c[i], s[i]).expect("a supported path");
                let scale = (c[i] * cel(kc[i], p[i], 1.0, 0.0))
                    .abs()
                    .max((s[i] * cel(kc[i], p[i], 0.0, 1.0)).abs());
                for (what, want) in [("process scalar", want), ("scalar", same_path)] {
                    assert!(
                        (got[i] - want).abs() <= 4e-15 * scale
                            || (got[i].is_infinite() && want == got[i]),
                        "{name} {path} lane {i}: cel({}, {}, {}, {}) = {} vs {what} {want}",
                        kc[i],
                        p[i],
                        c[i],
                        s[i],
                        got[i]
                    );
                }
            }
        }
    }
}
