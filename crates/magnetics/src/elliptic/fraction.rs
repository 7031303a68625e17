//! The fraction form of the Landen iteration, shared by the scalar [`cel`](super::cel::cel) and
//! [`cel_batch`](super::batch::cel_batch): its domain bounds, Bulirsch's scaled means, the
//! Landen state carried as fractions (prelude, step, first-order finish), and the two arithmetic
//! helpers the kernels share (`fused`, `within`).
//!
//! For `0.004 <= kc <= 1`, `1e-12 <= |p| <= 1e8` and `1e-200 <= max(|c|, |s|) <= 1e30` it costs
//! five square roots and one division a call: four steps and a first-order finish, no branch on
//! the sign of `p`, held to the plain iteration to `4e-15` of the larger of the c and s parts at
//! the corners of that domain (see [`cel_fraction`] and the [module documentation](super)).

use super::landen::THREE_STEP_MIN_KC;
use core::f64::consts::FRAC_PI_2;

/// Whether [`cel_fraction`] takes `(kc, p, c, s)`, `kc` already made non-negative.
#[inline(always)]
pub(super) fn in_fraction_domain(kc: f64, p: f64, c: f64, s: f64) -> bool {
    within(kc, THREE_STEP_MIN_KC, 1.0)
        && within(p.abs(), FRACTION_MIN_P, FRACTION_MAX_P)
        && within(c.abs().max(s.abs()), FRACTION_MIN_CS, FRACTION_MAX_CS)
}

/// `lo <= x <= hi` for `x`, `lo`, `hi` non-negative or NaN (NaN is outside), in one
/// subtraction and one comparison.
#[inline(always)]
pub(super) fn within(x: f64, lo: f64, hi: f64) -> bool {
    x.to_bits().wrapping_sub(lo.to_bits()) <= hi.to_bits() - lo.to_bits()
}

/// Smallest `|p|` [`cel_fraction`] takes. Over its four steps the characteristic's fractions
/// and the finish's products stay between `1e-284` and `1e283` for every `kc` in
/// `[THREE_STEP_MIN_KC, 1]` and `|p|` in range; the numerator fractions stay between `1e-87`
/// and `1e277` times `max(|c|, |s|)` (the test `fraction_path_matches_the_landen_path` walks
/// the corners).
pub(crate) const FRACTION_MIN_P: f64 = 1e-12;
/// Largest `|p|` [`cel_fraction`] takes (see [`FRACTION_MIN_P`]).
pub(crate) const FRACTION_MAX_P: f64 = 1e8;
/// Smallest `max(|c|, |s|)` [`cel_fraction`] takes: below about `1e-221` a numerator fraction
/// could be subnormal. (A NaN `c` or `s` passes this test through `max` and gives NaN, as the
/// general path would.)
pub(crate) const FRACTION_MIN_CS: f64 = 1e-200;
/// Largest `max(|c|, |s|)` [`cel_fraction`] takes: above about `2e31` a numerator fraction
/// could overflow.
pub(crate) const FRACTION_MAX_CS: f64 = 1e30;

/// `a b + c`, fused on the SIMD paths with FMA (`FMA = true`: one rounding, one instruction,
/// compiled inside a function with the `fma` target feature) and plain on the portable path (a
/// software `fma` call would cost more than it saves). Either way the kernels keep their accuracy
/// bounds; a given path is deterministic.
#[inline(always)]
pub(crate) fn fused<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// [`cel_core`](super::landen::cel_core) with the Landen state carried as fractions, for
/// `THREE_STEP_MIN_KC <= kc <= 1`, `FRACTION_MIN_P <= |p| <= FRACTION_MAX_P` and
/// `FRACTION_MIN_CS <= max(|c|, |s|) <= FRACTION_MAX_CS`.
///
/// Why: the plain iteration spends a square root and a reciprocal per step, and both run on the
/// one divider. Writing `pp = P/Q`, `cc = C/D`, `ss = S/D` turns a step into products,
/// `P' = P² + kk Q²`, `Q' = P Q`, `C' = C P + S Q`, `S' = 2 (S P + C kk Q)`, `D' = D P`, and
/// one division is left, in the finish. Both signs of `p` share one prelude, which is the
/// first step done in closed form: with `X = |p|, Y = 1` for `p > 0` and
/// `X = kc² - p, Y = 1 - p` for `p < 0` (Bulirsch's map of the principal value,
/// `pp² = X/Y`), and `(α, β) = (c, s)` or `(c - s, c kc² - s)`, the state after one step is
/// `P = X + kc Y`, `Q = sqrt(X Y)`, `C = α X + β Y`, `S = 2 Q (β + α kc)` and `D = Q²`; as `D`
/// then gains the same factors as `Q`, `D = sqrt(X Y) Q` throughout and is not carried. Four
/// more steps bring the scaled means within `δ <= 2e-9` (at `kc = 0.004`), so the finish needs
/// only its first-order term, `(π/2) [S + C em + (δ/4)(C em e + S (b + e))/b] / (em sqrt(XY) b)`
/// with `e = em Q`, `b = e + P` (the expansion of [`Lane::finish`](super::landen::Lane) multiplied
/// through by the fractions' denominators). Every sum but `C P + S Q` and `α X + β Y` (the c and s
/// parts, which the plain iteration sums too) has terms of one sign, so the fractions round like
/// the plain step; the bounds on `p` keep them inside the exponent range, where their degree grows
/// to sixteen. About 1.3 times faster than the plain iteration on random inputs.
#[inline(always)]
pub(super) fn cel_fraction<const FMA: bool>(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    let (mut state, root) = Fraction::start::<FMA>(kc, p, c, s);
    let mut means = ScaledMeans::new(kc);
    for _ in 0..FRACTION_STEPS {
        state.step::<FMA>(means.advance::<FMA>());
    }
    state.finish::<FMA>(root, means.em(), means.gap::<FMA>())
}

/// Landen steps of [`cel_fraction`] after the prelude's.
pub(super) const FRACTION_STEPS: usize = 4;

/// Bulirsch's scaled means of modulus `kc`, carried as `twice_em = 2 em` so that a step is one
/// square root, one product and one fused update: `k = 2 sqrt(kk)`, `kk' = k em`,
/// `em' = em + k`.
#[derive(Clone, Copy)]
pub(super) struct ScaledMeans {
    pub(super) kk: f64,
    pub(super) half_k: f64,
    pub(super) twice_em: f64,
    pub(super) twice_em_before: f64,
}

impl ScaledMeans {
    #[inline(always)]
    pub(super) fn new(kc: f64) -> Self {
        let twice_em = 2.0 + (kc + kc);
        ScaledMeans {
            kk: kc,
            half_k: 0.0,
            twice_em,
            twice_em_before: twice_em,
        }
    }

    /// One step; returns the new `kk` for the lanes' step.
    #[inline(always)]
    pub(super) fn advance<const FMA: bool>(&mut self) -> f64 {
        self.half_k = self.kk.sqrt();
        self.kk = self.half_k * self.twice_em;
        self.twice_em_before = self.twice_em;
        self.twice_em = fused::<FMA>(4.0, self.half_k, self.twice_em);
        self.kk
    }

    /// The arithmetic mean `em` after the last step.
    #[inline(always)]
    pub(super) fn em(&self) -> f64 {
        0.5 * self.twice_em
    }

    /// `g - k` of the last step, the means' remaining gap.
    #[inline(always)]
    pub(super) fn gap<const FMA: bool>(&self) -> f64 {
        fused::<FMA>(0.5, self.twice_em_before, -2.0 * self.half_k)
    }
}

/// The Landen state `pp = p/q`, `cc = c/d`, `ss = s/d` of [`cel_fraction`], where
/// `d = sqrt(X Y) q` is implied.
#[derive(Clone, Copy)]
pub(super) struct Fraction {
    pub(super) p: f64,
    pub(super) q: f64,
    pub(super) c: f64,
    pub(super) s: f64,
}

impl Fraction {
    /// The state after the first step, in closed form (see [`cel_fraction`]), and
    /// `sqrt(X Y)`.
    #[inline(always)]
    pub(super) fn start<const FMA: bool>(kc: f64, p: f64, c: f64, s: f64) -> (Fraction, f64) {
        let f = kc * kc;
        let magnitude = p.abs();
        // 0 or 1 and ±1 rather than branches: the sign of p is data, and a mispredicted
        // branch costs more than these four fused operations.
        let negative = if p < 0.0 { 1.0 } else { 0.0 };
        let sign = 1.0f64.copysign(p);
        let x = fused::<FMA>(negative, f, magnitude);
        let y = fused::<FMA>(negative, magnitude, 1.0);
        let alpha = fused::<FMA>(-negative, s, c);
        let beta = fused::<FMA>(negative * c, f, sign * s);
        let root = (x * y).sqrt();
        let state = Fraction {
            p: fused::<FMA>(kc, y, x),
            q: root,
            c: fused::<FMA>(alpha, x, beta * y),
            s: (root + root) * fused::<FMA>(alpha, kc, beta),
        };
        (state, root)
    }

    /// [`Lane::step`](super::landen::Lane) on the fractions.
    #[inline(always)]
    pub(super) fn step<const FMA: bool>(&mut self, kk: f64) {
        let Fraction { p, q, c, s } = *self;
        let kq = kk * q;
        let twice = fused::<FMA>(s, p, c * kq);
        *self = Fraction {
            p: fused::<FMA>(p, p, kq * q),
            q: p * q,
            c: fused::<FMA>(c, p, s * q),
            s: twice + twice,
        };
    }

    /// The first-order finish once the means agree to `δ = ((g - k)/em)²` (see
    /// [`cel_fraction`]): one division `z = 1/(em root q b)` gives `1/b = em root q z` and
    /// `1/em = root q b z`.
    #[inline(always)]
    pub(super) fn finish<const FMA: bool>(&self, root: f64, em: f64, g_minus_k: f64) -> f64 {
        let Fraction { p, q, c, s } = *self;
        let e = em * q;
        let b = e + p;
        let e_root = e * root;
        let z = 1.0 / (e_root * b);
        let inv_b = e_root * z;
        let inv_em = (root * q) * (b * z);
        let t = g_minus_k * inv_em;
        let quarter_delta = 0.25 * (t * t);
        let main = fused::<FMA>(c, em, s);
        let tail = fused::<FMA>(c * em, e, s * (b + e)) * inv_b;
        FRAC_PI_2 * (z * q) * fused::<FMA>(quarter_delta, tail, main)
    }
}
