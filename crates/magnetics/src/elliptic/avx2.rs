//! The AVX2 body of [`crate::elliptic::cel_batch`]'s fraction form: four lanes per register,
//! four registers interleaved (sixteen elements a group), the operations of the scalar
//! `cel_fraction` with FMA in its order, except that three of the four means' square roots come
//! from the single-precision estimate refined on the FMA units (to about an ulp; the reference
//! tests hold the batch to the scalar kernel's 2e-15).
//!
//! Why by hand: the compiler vectorizes the portable chunk code only partly (16-19 ns an element
//! against `ellip::cel`'s 51-58 on the benchmark, about 3x), and with every square root on the
//! divider a group is bound by it. Groups with any lane outside the fraction form's domain are
//! left to the chunk code (`elliptic::batch`).

use super::fraction::{FRACTION_MAX_CS, FRACTION_MAX_P, FRACTION_MIN_CS, FRACTION_MIN_P};
use super::landen::THREE_STEP_MIN_KC;
use core::arch::x86_64::*;

/// Lanes per register.
const LANES: usize = 4;
/// Registers interleaved.
const CHUNKS: usize = 4;
/// Elements per group.
pub(super) const GROUP: usize = LANES * CHUNKS;

/// Whether every element of the group at `at` is inside the fraction form's domain
/// (`in_fraction_domain` across registers: `0.004 <= |kc| <= 1`, `1e-12 <= |p| <= 1e8`,
/// `1e-200 <= max(|c|, |s|) <= 1e30`, NaN outside).
///
/// # Safety
/// The CPU must support AVX2, and `at + GROUP` must not exceed any slice's length.
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn group_inside(kc: &[f64], p: &[f64], c: &[f64], s: &[f64], at: usize) -> bool {
    let sign_bit = _mm256_set1_pd(-0.0);
    let within = |x: __m256d, lo: f64, hi: f64| {
        _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_GE_OQ>(x, _mm256_set1_pd(lo)),
            _mm256_cmp_pd::<_CMP_LE_OQ>(x, _mm256_set1_pd(hi)),
        )
    };
    let mut all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    for j in 0..CHUNKS {
        // SAFETY: `at + GROUP <= len` (the caller's contract).
        let load = |x: &[f64]| unsafe { _mm256_loadu_pd(x.as_ptr().add(at + j * LANES)) };
        let (k, q, a, b) = (load(kc), load(p), load(c), load(s));
        let cs = _mm256_max_pd(_mm256_andnot_pd(sign_bit, a), _mm256_andnot_pd(sign_bit, b));
        // max_pd returns its second operand when either is NaN: test both for NaN as well.
        let ordered = _mm256_cmp_pd::<_CMP_ORD_Q>(a, b);
        let inside = _mm256_and_pd(
            _mm256_and_pd(
                within(_mm256_andnot_pd(sign_bit, k), THREE_STEP_MIN_KC, 1.0),
                within(
                    _mm256_andnot_pd(sign_bit, q),
                    FRACTION_MIN_P,
                    FRACTION_MAX_P,
                ),
            ),
            _mm256_and_pd(within(cs, FRACTION_MIN_CS, FRACTION_MAX_CS), ordered),
        );
        all = _mm256_and_pd(all, inside);
    }
    _mm256_movemask_pd(all) == 0xF
}

/// The group of `GROUP` elements at `at`, every one inside the fraction form's domain.
///
/// # Safety
/// The CPU must support AVX2 and FMA, and `at + GROUP` must not exceed any slice's length.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn fraction_group(
    kc: &[f64],
    p: &[f64],
    c: &[f64],
    s: &[f64],
    out: &mut [f64],
    at: usize,
) {
    debug_assert!(at + GROUP <= out.len() && at + GROUP <= kc.len());
    let load = |x: &[f64]| -> [__m256d; CHUNKS] {
        // SAFETY: `at + GROUP <= len` (the caller's contract).
        core::array::from_fn(|j| unsafe { _mm256_loadu_pd(x.as_ptr().add(at + j * LANES)) })
    };
    let (kv, pv, cv, sv) = (load(kc), load(p), load(c), load(s));
    let mut st: [State; CHUNKS] = core::array::from_fn(|j| start(kv[j], pv[j], cv[j], sv[j]));
    // The first step's square root on the divider, the other three on the FMA units (the
    // divider alone would bound the group, as in `elliptic::avx512`).
    for x in st.iter_mut() {
        step::<true>(x);
    }
    for _ in 1..super::fraction::FRACTION_STEPS {
        for x in st.iter_mut() {
            step::<false>(x);
        }
    }
    for (j, x) in st.iter().enumerate() {
        // SAFETY: as for the loads.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(at + j * LANES), finish(x)) };
    }
}

/// `Fraction` and `ScaledMeans` of `elliptic::fraction`, four lanes at a time.
#[derive(Clone, Copy)]
struct State {
    p: __m256d,
    q: __m256d,
    c: __m256d,
    s: __m256d,
    root: __m256d,
    kk: __m256d,
    half_k: __m256d,
    twice_em: __m256d,
    twice_em_before: __m256d,
}

/// `Fraction::start` and `ScaledMeans::new`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn start(kc: __m256d, p: __m256d, c: __m256d, s: __m256d) -> State {
    let sign_bit = _mm256_set1_pd(-0.0);
    let one = _mm256_set1_pd(1.0);
    let k = _mm256_andnot_pd(sign_bit, kc);
    let f = _mm256_mul_pd(k, k);
    let magnitude = _mm256_andnot_pd(sign_bit, p);
    let negative = _mm256_cmp_pd::<_CMP_LT_OQ>(p, _mm256_setzero_pd());
    let x = _mm256_blendv_pd(magnitude, _mm256_add_pd(f, magnitude), negative);
    let y = _mm256_blendv_pd(one, _mm256_add_pd(magnitude, one), negative);
    let alpha = _mm256_blendv_pd(c, _mm256_sub_pd(c, s), negative);
    let beta = _mm256_blendv_pd(s, _mm256_fmsub_pd(c, f, s), negative);
    let root = _mm256_sqrt_pd(_mm256_mul_pd(x, y));
    let twice_em = _mm256_add_pd(_mm256_set1_pd(2.0), _mm256_add_pd(k, k));
    State {
        p: _mm256_fmadd_pd(k, y, x),
        q: root,
        c: _mm256_fmadd_pd(alpha, x, _mm256_mul_pd(beta, y)),
        s: _mm256_mul_pd(_mm256_add_pd(root, root), _mm256_fmadd_pd(alpha, k, beta)),
        root,
        kk: k,
        half_k: _mm256_setzero_pd(),
        twice_em,
        twice_em_before: twice_em,
    }
}

/// `sqrt(x)` for `x` inside single precision's normal range (the means' `kk` stay within
/// `[0.004, 4]`), to about an ulp, on the FMA units: the twelve-bit single-precision estimate of
/// `1/sqrt(x)`, one Newton step to 24 bits, one coupled (Goldschmidt) step for `s ≈ sqrt(x)`,
/// `h ≈ 1/(2 sqrt(x))` to 48 bits, and Newton's correction `s + h (x - s²)` with the residual
/// from one FMA.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn sqrt_refined(x: __m256d) -> __m256d {
    let half = _mm256_set1_pd(0.5);
    let y = _mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(x)));
    let t = _mm256_fnmadd_pd(
        _mm256_mul_pd(half, _mm256_mul_pd(x, y)),
        y,
        _mm256_set1_pd(1.5),
    );
    let y = _mm256_mul_pd(y, t);
    let s = _mm256_mul_pd(x, y);
    let h = _mm256_mul_pd(half, y);
    let r = _mm256_fnmadd_pd(s, h, half);
    let s = _mm256_fmadd_pd(s, r, s);
    let h = _mm256_fmadd_pd(h, r, h);
    _mm256_fmadd_pd(h, _mm256_fnmadd_pd(s, s, x), s)
}

/// `ScaledMeans::advance`, then `Fraction::step` with the new `kk`; `DIVIDER` puts the square
/// root on the divider rather than the FMA units.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn step<const DIVIDER: bool>(st: &mut State) {
    st.half_k = if DIVIDER {
        _mm256_sqrt_pd(st.kk)
    } else {
        sqrt_refined(st.kk)
    };
    st.kk = _mm256_mul_pd(st.half_k, st.twice_em);
    st.twice_em_before = st.twice_em;
    st.twice_em = _mm256_fmadd_pd(_mm256_set1_pd(4.0), st.half_k, st.twice_em);
    let State { p, q, c, s, kk, .. } = *st;
    let kq = _mm256_mul_pd(kk, q);
    let twice = _mm256_fmadd_pd(s, p, _mm256_mul_pd(c, kq));
    st.p = _mm256_fmadd_pd(p, p, _mm256_mul_pd(kq, q));
    st.q = _mm256_mul_pd(p, q);
    st.c = _mm256_fmadd_pd(c, p, _mm256_mul_pd(s, q));
    st.s = _mm256_add_pd(twice, twice);
}

/// `Fraction::finish` with `ScaledMeans::em` and `ScaledMeans::gap`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn finish(st: &State) -> __m256d {
    let em = _mm256_mul_pd(_mm256_set1_pd(0.5), st.twice_em);
    let g_minus_k = _mm256_fmadd_pd(
        _mm256_set1_pd(0.5),
        st.twice_em_before,
        _mm256_mul_pd(_mm256_set1_pd(-2.0), st.half_k),
    );
    let e = _mm256_mul_pd(em, st.q);
    let b = _mm256_add_pd(e, st.p);
    let e_root = _mm256_mul_pd(e, st.root);
    let z = _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(e_root, b));
    let inv_b = _mm256_mul_pd(e_root, z);
    let inv_em = _mm256_mul_pd(_mm256_mul_pd(st.root, st.q), _mm256_mul_pd(b, z));
    let t = _mm256_mul_pd(g_minus_k, inv_em);
    let quarter_delta = _mm256_mul_pd(_mm256_set1_pd(0.25), _mm256_mul_pd(t, t));
    let main = _mm256_fmadd_pd(st.c, em, st.s);
    let tail = _mm256_mul_pd(
        _mm256_fmadd_pd(
            _mm256_mul_pd(st.c, em),
            e,
            _mm256_mul_pd(st.s, _mm256_add_pd(b, e)),
        ),
        inv_b,
    );
    _mm256_mul_pd(
        _mm256_mul_pd(
            _mm256_set1_pd(core::f64::consts::FRAC_PI_2),
            _mm256_mul_pd(z, st.q),
        ),
        _mm256_fmadd_pd(quarter_delta, tail, main),
    )
}
