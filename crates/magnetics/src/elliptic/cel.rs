//! The scalar `cel(kc, p, c, s)`: the common case through the fraction form
//! ([`super::fraction`]), every other one through the plain iteration ([`super::landen`]) or,
//! outside `0 < kc <= 1` with finite nonzero `p`, through the special cases: the reciprocal-modulus
//! map for `|kc| > 1`, the closed forms at `kc = 0` or `p = 0` with `s = 0`, the signed infinities
//! of the divergent cases, and NaN. See the [module documentation](super) for the domain.

use super::fraction::{cel_fraction, in_fraction_domain};
use super::landen::cel_core;
use crate::simd::{simd_path, SimdError, SimdPath};

/// Bulirsch's generalized complete elliptic integral `cel(kc, p, c, s)` (thesis eq 5.9).
///
/// See the [module documentation](super) for the domain, the principal value for `p < 0` and the
/// divergent cases. Runs on the process's SIMD path ([`simd_path`]): with FMA on the AVX2 and
/// AVX-512 paths, without on the portable one (the values agree to a few ulps).
#[inline]
pub fn cel(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    // SAFETY: `simd_path` returns only paths this CPU supports.
    unsafe { cel_path(simd_path(), kc, p, c, s) }
}

/// [`cel`] on the given SIMD path; an error if this CPU does not support it.
pub fn cel_on(path: SimdPath, kc: f64, p: f64, c: f64, s: f64) -> Result<f64, SimdError> {
    let path = path.check()?;
    // SAFETY: `check` confirmed that this CPU supports the path.
    Ok(unsafe { cel_path(path, kc, p, c, s) })
}

/// [`cel`] on `path`.
///
/// # Safety
/// The CPU must support `path`.
#[inline(always)]
pub(crate) unsafe fn cel_path(path: SimdPath, kc: f64, p: f64, c: f64, s: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if path != SimdPath::Portable {
        // SAFETY: the AVX2 and AVX-512 paths both require AVX2 and FMA (`SimdPath::is_supported`),
        // which the caller guarantees.
        return unsafe { cel_fma(kc, p, c, s) };
    }
    let _ = path;
    cel_generic::<false>(kc, p, c, s)
}

/// [`cel_generic`] with fused multiply-adds.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn cel_fma(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    cel_generic::<true>(kc, p, c, s)
}

/// [`cel`] with (`FMA = true`, inside a function with the `fma` feature) or without fused
/// multiply-adds.
#[inline(always)]
pub(super) fn cel_generic<const FMA: bool>(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    // The common case inline, every other one behind a call: the checks are integer range
    // tests on the bit patterns (non-negative doubles order like their bits), on the inputs
    // alone so that no branch waits for the value.
    if in_fraction_domain(kc.abs(), p, c, s) {
        return cel_fraction::<FMA>(kc.abs(), p, c, s);
    }
    cel_general(kc.abs(), p, c, s)
}

/// Every case but the common one: `kc` below `THREE_STEP_MIN_KC` or above 1, `p` outside the
/// fraction form's range, and the special values.
#[inline(never)]
fn cel_general(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    if kc > 0.0 && kc <= 1.0 && p != 0.0 && p.is_finite() && c.is_finite() && s.is_finite() {
        let value = cel_core(kc, p, c, s);
        if !value.is_finite() {
            return cel_rescaled(kc, p, c, s);
        }
        return value;
    }
    cel_special(kc, p, c, s)
}

/// `cel` of finite arguments whose iteration overflowed: for `p > 0` the first step forms
/// `c + s/p` and `s/sqrt(p)`, which overflow for a tiny `p` (libFuzzer's
/// `cel(1, 4.9e-320, 3.2e-315, 2.9e288)` came out NaN; its value is `+inf`) even where the
/// value, about `s/sqrt(p)`, is finite. `cel` is linear in `(c, s)`, so the iteration runs on
/// `(c, s)` divided first by `max(|c|, |s|)`, then by as much again as keeps `s/p` below
/// `1e300`, and the value is multiplied back: that product overflows, if at all, to the
/// signed infinity the value tends to.
#[cold]
fn cel_rescaled(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    let first = c.abs().max(s.abs());
    let (c, s) = (c / first, s / first);
    // |s| <= 1 and 1/sqrt(|p|) <= 4.5e161 keep both factors finite.
    let r = 1.0 / p.abs().sqrt();
    let second = ((s.abs() * r) * (r * 1e-300)).max(1.0);
    let value = cel_core(kc, p, c / second, s / second);
    // The smaller factor first, so that the product overflows only where the value does.
    if first < 1.0 {
        value * first * second
    } else {
        value * second * first
    }
}

/// The cases outside the iteration's home domain `0 < kc <= 1`, finite nonzero `p`.
#[cold]
fn cel_special(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    // An infinite c or s has no limit defined for every p (libFuzzer found
    // cel(0.5, 0, -inf, 4.8e-5) = +inf, the divergent s part's sign taken over c's).
    if kc.is_nan() || p.is_nan() || c.is_nan() || s.is_nan() || c.is_infinite() || s.is_infinite() {
        return f64::NAN;
    }
    if kc.is_infinite() {
        return 0.0;
    }
    if kc > 1.0 {
        // φ -> pi/2 - φ swaps the roles of cos and sin.
        if p == 0.0 {
            // cel(kc, 0, c, s) with s = 0 is c K(kc); otherwise divergent.
            return if s == 0.0 {
                c * cel(kc, 1.0, 1.0, 1.0)
            } else {
                f64::INFINITY.copysign(s)
            };
        }
        if p.is_infinite() {
            // As for kc <= 1 below (libFuzzer found the map's 1/p = -0 giving inf / inf).
            return if p > 0.0 { 0.0 } else { -0.0 };
        }
        // Divide in two steps: kc p can overflow when the value itself does not.
        return cel(1.0 / kc, 1.0 / p, s, c) / kc / p;
    }
    if kc == 0.0 {
        if s != 0.0 {
            let sign_p = if p < 0.0 { -1.0 } else { 1.0 };
            return f64::INFINITY.copysign(s * sign_p);
        }
        // c ∫ cos φ / (cos²φ + p sin²φ) dφ = c ∫_0^1 du / (1 - (1 - p) u²)
        let integral = cos_over_quadratic(p);
        // c = s = 0: the integrand vanishes identically, also where the integral diverges
        // (p = 0), so the value is 0, not 0 times infinity.
        return if c == 0.0 && integral.is_infinite() {
            c
        } else {
            c * integral
        };
    }
    // 0 < kc <= 1 here, so p is 0 or infinite, or c or s is infinite.
    if p == 0.0 {
        return if s == 0.0 {
            c * cel_core(kc, 1.0, 1.0, 1.0)
        } else {
            f64::INFINITY.copysign(s)
        };
    }
    if p.is_infinite() {
        // The integrand vanishes except at φ = 0, where it is bounded: the integral tends to 0.
        return if p > 0.0 { 0.0 } else { -0.0 };
    }
    debug_assert!(
        false,
        "cel_special({kc}, {p}, {c}, {s}): every case is handled above"
    );
    f64::NAN
}

/// `∫_0^1 du / (1 - (1 - p) u²)` (principal value for `p < 0`), the `kc = 0, s = 0` limit.
fn cos_over_quadratic(p: f64) -> f64 {
    if p == 0.0 {
        return f64::INFINITY;
    }
    if p > 1.0 {
        let q = (p - 1.0).sqrt();
        return q.atan() / q;
    }
    if p == 1.0 {
        return 1.0;
    }
    // p < 1: q = sqrt(1 - p). For 0 < p < 1 the integral is atanh(q)/q; for p < 0 (a pole in
    // (0, 1)) the principal value is acoth(q)/q. Both are ln((1 + q)/sqrt(|p|))/q, which keeps
    // full precision as p -> 0 (where 1 - q would cancel); near p = 1, atanh(q) is better.
    let q = (1.0 - p).sqrt();
    if p > 0.0 && q < 0.5 {
        q.atanh() / q
    } else if p > 0.0 {
        ((1.0 + q) / p.sqrt()).ln() / q
    } else {
        // (1 + q)/sqrt(-p) = 1 + (1 + 1/(q + sqrt(-p)))/sqrt(-p): ln_1p keeps p -> -∞ exact.
        let root = (-p).sqrt();
        ((1.0 + 1.0 / (q + root)) / root).ln_1p() / q
    }
}
