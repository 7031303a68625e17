//! [`cel_batch`], `cel` over arrays: the run-time dispatch (AVX-512, AVX2, portable; see
//! [`crate::simd`]) and the chunk code of the AVX2 and portable paths, eight lanes at a time
//! with no per-lane branch. A chunk wholly inside the fraction form's domain runs
//! [`super::fraction`] across its lanes; any other chunk runs the plain iteration a fixed number
//! of steps, set by its smallest `kc`, and recomputes its irregular lanes with the scalar
//! [`cel`]. Values agree with [`cel`] to a few ulps.

#[cfg(doc)]
use super::cel::cel;
use super::cel::cel_generic;
use super::fraction::{in_fraction_domain, Fraction, ScaledMeans, FRACTION_STEPS};
use super::landen::{landen_steps, Lane};
use crate::simd::{simd_path, SimdError, SimdPath};

/// Lanes processed together by [`cel_batch`]: eight doubles fill one AVX-512 register.
const BATCH_LANES: usize = 8;

/// [`cel`] over arrays: `out[i] = cel(kc[i], p[i], c[i], s[i])`.
///
/// The inputs are processed in chunks of eight lanes with no per-lane branch. A chunk whose
/// lanes are all inside the fraction form's domain (see the [module documentation](super)) runs
/// the scalar kernel's fraction form across its lanes; any other chunk runs the plain iteration
/// a fixed number of times, set by its smallest `kc` (the slowest to converge). On the process's
/// SIMD path ([`simd_path`]): on AVX-512 four chunks run interleaved in 512-bit registers, with
/// some square roots and every reciprocal from the hardware estimates refined by Newton's method
/// on the FMA units (see `elliptic::avx512`); on AVX2 and on the portable path the compiler
/// vectorizes the same chunk code (with and without FMA). Lanes outside the iteration's home
/// domain (`kc = 0`, `p = 0`, non-finite inputs) are recomputed by the scalar [`cel`]. Values
/// agree with [`cel`] to a few ulps.
///
/// # Panics
/// If the slices do not all have the same length.
pub fn cel_batch(kc: &[f64], p: &[f64], c: &[f64], s: &[f64], out: &mut [f64]) {
    // SAFETY: `simd_path` returns only paths this CPU supports.
    unsafe { cel_batch_path(simd_path(), kc, p, c, s, out) }
}

/// [`cel_batch`] on the given SIMD path; an error if this CPU does not support it.
///
/// # Panics
/// If the slices do not all have the same length.
pub fn cel_batch_on(
    path: SimdPath,
    kc: &[f64],
    p: &[f64],
    c: &[f64],
    s: &[f64],
    out: &mut [f64],
) -> Result<(), SimdError> {
    let path = path.check()?;
    // SAFETY: `check` confirmed that this CPU supports the path.
    unsafe { cel_batch_path(path, kc, p, c, s, out) };
    Ok(())
}

/// [`cel_batch`] on `path`.
///
/// # Safety
/// The CPU must support `path`.
unsafe fn cel_batch_path(
    path: SimdPath,
    kc: &[f64],
    p: &[f64],
    c: &[f64],
    s: &[f64],
    out: &mut [f64],
) {
    let n = out.len();
    assert!(
        kc.len() == n && p.len() == n && c.len() == n && s.len() == n,
        "cel_batch: all slices must have the same length"
    );
    match path {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the caller guarantees AVX-512F, AVX2 and FMA.
        SimdPath::Avx512 => unsafe { cel_batch_avx512(kc, p, c, s, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the caller guarantees AVX2 and FMA.
        SimdPath::Avx2 => unsafe { cel_batch_avx2(kc, p, c, s, out) },
        _ => cel_batch_generic::<false>(kc, p, c, s, out),
    }
}

/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn cel_batch_avx512(kc: &[f64], p: &[f64], c: &[f64], s: &[f64], out: &mut [f64]) {
    // SAFETY: this function is entered only on CPUs with AVX-512F.
    let done = unsafe { super::avx512::cel_chunks(kc, p, c, s, out) };
    for i in done..out.len() {
        out[i] = cel_generic::<true>(kc[i], p[i], c[i], s[i]);
    }
}

/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn cel_batch_avx2(kc: &[f64], p: &[f64], c: &[f64], s: &[f64], out: &mut [f64]) {
    use super::avx2::{fraction_group, group_inside, GROUP};
    let n = out.len();
    let whole = n / GROUP * GROUP;
    for at in (0..whole).step_by(GROUP) {
        // SAFETY (both calls): the caller guarantees AVX2 and FMA; `at + GROUP <= whole <= n`,
        // and every slice has length `n` (checked by `cel_batch_path`).
        if unsafe { group_inside(kc, p, c, s, at) } {
            unsafe { fraction_group(kc, p, c, s, out, at) };
        } else {
            let r = at..at + GROUP;
            let (k, q, a, b) = (&kc[r.clone()], &p[r.clone()], &c[r.clone()], &s[r.clone()]);
            cel_batch_generic::<true>(k, q, a, b, &mut out[r]);
        }
    }
    let r = whole..n;
    let (k, q, a, b) = (&kc[r.clone()], &p[r.clone()], &c[r.clone()], &s[r.clone()]);
    cel_batch_generic::<true>(k, q, a, b, &mut out[r]);
}

/// The chunk code of the AVX2 (`FMA = true`) and portable paths.
#[inline(always)]
pub(super) fn cel_batch_generic<const FMA: bool>(
    kc: &[f64],
    p: &[f64],
    c: &[f64],
    s: &[f64],
    out: &mut [f64],
) {
    let whole = out.len() / BATCH_LANES * BATCH_LANES;
    let (out_chunks, out_tail) = out.split_at_mut(whole);
    for (i, chunk) in out_chunks.chunks_exact_mut(BATCH_LANES).enumerate() {
        let range = i * BATCH_LANES..(i + 1) * BATCH_LANES;
        let inside = range
            .clone()
            .all(|j| in_fraction_domain(kc[j].abs(), p[j], c[j], s[j]));
        let (k, q, a, b) = (
            lanes(&kc[range.clone()]),
            lanes(&p[range.clone()]),
            lanes(&c[range.clone()]),
            lanes(&s[range]),
        );
        let chunk = chunk
            .first_chunk_mut()
            .expect("chunks_exact_mut yields BATCH_LANES");
        if inside {
            cel_fraction_chunk::<FMA>(k, q, a, b, chunk);
        } else {
            cel_chunk::<FMA>(k, q, a, b, chunk);
        }
    }
    for (j, o) in out_tail.iter_mut().enumerate() {
        let i = whole + j;
        *o = cel_generic::<FMA>(kc[i], p[i], c[i], s[i]);
    }
}

#[inline(always)]
fn lanes(x: &[f64]) -> &[f64; BATCH_LANES] {
    x.first_chunk().expect("a chunk of BATCH_LANES")
}

/// [`cel_fraction`](super::fraction::cel_fraction) on a chunk of lanes, from the same pieces, laid
/// out so that the compiler vectorizes it (the per-lane function, called in a loop, it does not).
/// Every lane must be inside the fraction form's domain.
#[inline(always)]
fn cel_fraction_chunk<const FMA: bool>(
    kc: &[f64; BATCH_LANES],
    p: &[f64; BATCH_LANES],
    c: &[f64; BATCH_LANES],
    s: &[f64; BATCH_LANES],
    out: &mut [f64; BATCH_LANES],
) {
    // Struct-of-arrays, one operation across all lanes at a time: each loop vectorizes (with
    // an array of the structs it does not: 13.5 ns a lane against 7.7).
    let mut lanes = FractionLanes::default();
    let mut root = [0.0; BATCH_LANES];
    for i in 0..BATCH_LANES {
        let k = kc[i].abs();
        let (state, r) = Fraction::start::<FMA>(k, p[i], c[i], s[i]);
        root[i] = r;
        lanes.set(i, state, ScaledMeans::new(k));
    }
    for _ in 0..FRACTION_STEPS {
        for i in 0..BATCH_LANES {
            let (mut state, mut means) = lanes.get(i);
            state.step::<FMA>(means.advance::<FMA>());
            lanes.set(i, state, means);
        }
    }
    for i in 0..BATCH_LANES {
        let (state, means) = lanes.get(i);
        out[i] = state.finish::<FMA>(root[i], means.em(), means.gap::<FMA>());
    }
}

/// A chunk's [`Fraction`] and [`ScaledMeans`], field by field across the lanes.
#[derive(Default)]
struct FractionLanes {
    p: [f64; BATCH_LANES],
    q: [f64; BATCH_LANES],
    c: [f64; BATCH_LANES],
    s: [f64; BATCH_LANES],
    kk: [f64; BATCH_LANES],
    half_k: [f64; BATCH_LANES],
    twice_em: [f64; BATCH_LANES],
    twice_em_before: [f64; BATCH_LANES],
}

impl FractionLanes {
    #[inline(always)]
    fn get(&self, i: usize) -> (Fraction, ScaledMeans) {
        (
            Fraction {
                p: self.p[i],
                q: self.q[i],
                c: self.c[i],
                s: self.s[i],
            },
            ScaledMeans {
                kk: self.kk[i],
                half_k: self.half_k[i],
                twice_em: self.twice_em[i],
                twice_em_before: self.twice_em_before[i],
            },
        )
    }

    #[inline(always)]
    fn set(&mut self, i: usize, state: Fraction, means: ScaledMeans) {
        (self.p[i], self.q[i], self.c[i], self.s[i]) = (state.p, state.q, state.c, state.s);
        (self.kk[i], self.half_k[i], self.twice_em[i]) = (means.kk, means.half_k, means.twice_em);
        self.twice_em_before[i] = means.twice_em_before;
    }
}

#[inline(always)]
fn cel_chunk<const FMA: bool>(
    kc: &[f64; BATCH_LANES],
    p: &[f64; BATCH_LANES],
    c: &[f64; BATCH_LANES],
    s: &[f64; BATCH_LANES],
    out: &mut [f64; BATCH_LANES],
) {
    // Branch-free prelude: fold |kc| > 1 onto 1/|kc|, map p < 0 onto its positive equivalent,
    // and park irregular lanes on harmless values (they are recomputed below).
    let mut k0 = [1.0; BATCH_LANES];
    let mut scale = [1.0; BATCH_LANES];
    let mut scale_p = [1.0; BATCH_LANES];
    let mut pp = [1.0; BATCH_LANES];
    let mut cc = [0.0; BATCH_LANES];
    let mut ss = [0.0; BATCH_LANES];
    let mut irregular = [false; BATCH_LANES];
    for i in 0..BATCH_LANES {
        let a = kc[i].abs();
        let bad = !(a > 0.0 && a.is_finite() && p[i] != 0.0 && p[i].is_finite())
            || !(c[i].is_finite() && s[i].is_finite());
        irregular[i] = bad;
        let flip = a > 1.0;
        let k = if bad {
            1.0
        } else if flip {
            1.0 / a
        } else {
            a
        };
        let pi = if bad {
            1.0
        } else if flip {
            1.0 / p[i]
        } else {
            p[i]
        };
        let (ci, si) = if flip { (s[i], c[i]) } else { (c[i], s[i]) };
        // 1/(|kc| p) as the reciprocals already formed, applied one after the other (their
        // product alone can underflow when the value does not).
        scale[i] = if flip && !bad { k } else { 1.0 };
        scale_p[i] = if flip && !bad { pi } else { 1.0 };
        // Both branches of the prelude (see `Lane::start`), then a select: no data-dependent
        // branch.
        let f = k * k;
        let inv_g = 1.0 / (1.0 - pi);
        let positive = pi > 0.0;
        let p0 = if positive {
            pi.abs().sqrt()
        } else {
            ((f - pi) * inv_g).sqrt()
        };
        let r = 1.0 / p0;
        let c0 = if positive { ci } else { (ci - si) * inv_g };
        let s0 = if positive {
            si * r
        } else {
            (ci * f - si) * inv_g * r
        };
        let g = k * r;
        pp[i] = p0 + g;
        cc[i] = c0 + s0 * r;
        ss[i] = 2.0 * (s0 + c0 * g);
        k0[i] = k;
    }
    let k_min = k0.iter().copied().fold(1.0, f64::min);
    let steps = landen_steps(k_min);

    let mut k = k0;
    let mut g = [1.0; BATCH_LANES];
    let mut em = [0.0; BATCH_LANES];
    let mut kk = k0;
    for i in 0..BATCH_LANES {
        em[i] = 1.0 + k0[i];
    }
    for _ in 0..steps {
        for i in 0..BATCH_LANES {
            k[i] = 2.0 * kk[i].sqrt();
            kk[i] = k[i] * em[i];
            let r = 1.0 / pp[i];
            let f = cc[i];
            cc[i] += ss[i] * r;
            let gi = kk[i] * r;
            ss[i] = 2.0 * (ss[i] + f * gi);
            pp[i] += gi;
            g[i] = em[i];
            em[i] += k[i];
        }
    }
    for i in 0..BATCH_LANES {
        let lane = Lane {
            pp: pp[i],
            cc: cc[i],
            ss: ss[i],
        };
        out[i] = lane.finish(em[i], g[i] - k[i]) * scale[i] * scale_p[i];
    }
    for i in 0..BATCH_LANES {
        if irregular[i] {
            out[i] = cel_generic::<FMA>(kc[i], p[i], c[i], s[i]);
        }
    }
}
