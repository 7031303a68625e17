//! Legendre's complete integrals K, E and Pi, by parameter `m = k²` and by complementary modulus
//! `kc = sqrt(1 - m)` (the `_kc` forms, for `m` near 1).
//!
//! `K = π / (2 AGM(1, kc))` by Gauss's arithmetic-geometric mean (Abramowitz and Stegun 17.6);
//! `E` from the same mean for `m <= 0.9` (A&S 17.6.3-4) and as `cel(kc, 1, 1, kc²)` above, where
//! the mean's form loses digits to cancellation; `Pi(n|m) = cel(kc, 1 - n, 1, 1)`. `m > 1` gives
//! NaN; `K(1) = ∞`, `E(1) = 1`. Held to mpmath to the same `2e-15` as `cel` (see the
//! [module documentation](super)).

use super::cel::cel;
use super::fraction::{fused, within};
use core::f64::consts::FRAC_PI_2;

/// Complete elliptic integral of the first kind `K(m)`, parameter `m = k²` (`m <= 1`).
///
/// `K(1) = ∞`; `m > 1` is outside the real domain and gives NaN. For `m` near 1 prefer
/// [`ellip_k_kc`] with a complementary modulus computed without cancellation.
#[inline]
pub fn ellip_k(m: f64) -> f64 {
    if m > 1.0 {
        return f64::NAN;
    }
    ellip_k_kc((1.0 - m).sqrt())
}

/// `K` as a function of the complementary modulus `kc = sqrt(1 - m)`.
///
/// By Gauss's arithmetic-geometric mean, `K = π / (2 AGM(1, kc))`: one square root a step and
/// no division until the end, where `cel`'s iteration divides every step (`cel(kc, 1, 1, 1)` is
/// the same value, and takes over outside `0 < kc <= 1`). The mean is stopped once `a - b` is
/// below `1e-8 a`: the last arithmetic mean is then within `(a - b)² / (16 a)`, far below an
/// ulp (see `gauss_mean`). Each step is well conditioned, so the result keeps a few ulps; the mpmath reference
/// tests hold it to the same 2e-15 as `cel`.
#[inline]
pub fn ellip_k_kc(kc: f64) -> f64 {
    let kc = kc.abs();
    if !(kc > 0.0 && kc <= 1.0) {
        return cel(kc, 1.0, 1.0, 1.0);
    }
    FRAC_PI_2 / gauss_mean(kc).0
}

/// Gauss's arithmetic-geometric mean `AGM(1, kc)` for `0 < kc <= 1`, and the sum
/// `sum_(n>=1) 2^(n-1) c_n²` of its half-differences `c_n = (a_(n-1) - b_(n-1))/2`
/// (Abramowitz and Stegun 17.6.3-4: `K = π/(2 AGM)`, `E = K (1 - m/2 - sum)`).
///
/// The mean is stopped once `a - b` is below `1e-8 a`: the last arithmetic mean is then within
/// `(a - b)² / (16 a)`, far below an ulp, and so is the sum's next term. Callers that use only
/// the mean let the compiler drop the sum.
#[inline(always)]
fn gauss_mean(kc: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, kc);
    let mut sum = 0.0;
    let mut weight = 1.0;
    loop {
        let c = 0.5 * (a - b);
        sum = fused::<false>(weight, c * c, sum);
        if a - b <= 1e-8 * a {
            return (0.5 * (a + b), sum);
        }
        weight *= 2.0;
        let mean = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = mean;
    }
}

/// Complete elliptic integral of the second kind `E(m)`, parameter `m = k²` (`m <= 1`).
///
/// `E(1) = 1`; `m > 1` gives NaN.
#[inline]
pub fn ellip_e(m: f64) -> f64 {
    if m > 1.0 {
        return f64::NAN;
    }
    ellip_e_kc((1.0 - m).sqrt())
}

/// `E` as a function of the complementary modulus `kc = sqrt(1 - m)`.
#[inline]
pub fn ellip_e_kc(kc: f64) -> f64 {
    let kc = kc.abs();
    if within(kc, E_AGM_MIN_KC, 1.0) {
        // E = K (1 - m/2 - sum) from the same mean as K. The bracket is E/K, at least 0.4
        // here, so its cancellation costs at most a factor 2.5 in relative error.
        let (mean, sum) = gauss_mean(kc);
        let half_m = 0.5 * (1.0 - kc) * (1.0 + kc);
        return FRAC_PI_2 / mean * (1.0 - (half_m + sum));
    }
    if kc == 0.0 {
        return 1.0;
    }
    cel(kc, 1.0, 1.0, kc * kc)
}

/// Smallest `kc` (`m <= 0.9`) for which [`ellip_e_kc`] takes the arithmetic-geometric mean.
pub(super) const E_AGM_MIN_KC: f64 = 0.316_227_766_016_837_94;

/// Complete elliptic integral of the third kind `Pi(n|m)`, characteristic `n`, parameter `m`.
///
/// Any real `n`: `n > 1` gives the Cauchy principal value, `n = 1` gives `+∞`, large negative
/// `n` is accurate (the integral is `cel(kc, 1 - n, 1, 1)`). `m > 1` gives NaN.
#[inline]
pub fn ellip_pi(n: f64, m: f64) -> f64 {
    if m > 1.0 {
        return f64::NAN;
    }
    ellip_pi_kc(n, (1.0 - m).sqrt())
}

/// `Pi(n|m)` as a function of the characteristic `n` and complementary modulus `kc`.
#[inline]
pub fn ellip_pi_kc(n: f64, kc: f64) -> f64 {
    cel(kc, 1.0 - n, 1.0, 1.0)
}
