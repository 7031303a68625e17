//! The AVX2 body of [`crate::elliptic::cel_batch`]'s fraction form: four lanes per register,
//! four registers interleaved (sixteen elements a group), every operation the scalar
//! `cel_fraction` with FMA performs, in its order, so that a lane's value is bit for bit the
//! scalar [`cel`](crate::elliptic::cel) of the AVX2 path.
//!
//! Why by hand: the compiler vectorizes the portable chunk code only partly (18.6 ns an element
//! against `ellip::cel`'s 58 on the benchmark, 3.1x); written across registers, the group keeps
//! the divider busy with four independent chains. AVX2 has no double-precision estimates, so
//! every square root and the one division run on the divider. Groups with any lane outside the
//! fraction form's domain are left to the chunk code (`elliptic::batch`).

use super::fraction::in_fraction_domain;
use core::arch::x86_64::*;

/// Lanes per register.
const LANES: usize = 4;
/// Registers interleaved.
const CHUNKS: usize = 4;
/// Elements per group.
pub(super) const GROUP: usize = LANES * CHUNKS;

/// Whether every element of the group at `at` is inside the fraction form's domain.
#[inline(always)]
pub(super) fn group_inside(kc: &[f64], p: &[f64], c: &[f64], s: &[f64], at: usize) -> bool {
    (at..at + GROUP).all(|j| in_fraction_domain(kc[j].abs(), p[j], c[j], s[j]))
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
    for _ in 0..super::fraction::FRACTION_STEPS {
        for x in st.iter_mut() {
            step(x);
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

/// `ScaledMeans::advance`, then `Fraction::step` with the new `kk`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn step(st: &mut State) {
    st.half_k = _mm256_sqrt_pd(st.kk);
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
