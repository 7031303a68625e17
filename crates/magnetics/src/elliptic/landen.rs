//! The plain Landen iteration of `cel`: Bulirsch's descending Landen (scaled
//! arithmetic-geometric mean) steps with a reciprocal per step, stopped once the scaled means
//! agree to `δ <= 2e-4` and finished with the third-order expansion of the remaining integral
//! (exact to `O(δ⁴)`, below `1e-17` relative).
//!
//! [`cel_core`] is the scalar form for `0 < kc <= 1` and finite nonzero `p`; the lane forms
//! ([`Lane`], [`cel_lanes`], [`cel_pair_positive`], [`cel_p1_cos2_minus_sin2`], [`cel_wide`])
//! carry several integrals of one modulus, or of several moduli in lockstep, through one shared
//! iteration, which is what the field and force kernels build on. See the
//! [module documentation](super) for the domain and accuracy.

use core::f64::consts::FRAC_PI_2;

/// The iteration stops once `δ = ((g - k)/(g + k))² <= DELTA_MAX`, where `g`, `k` are the
/// scaled arithmetic and geometric means: the finish is exact to `O(δ⁴)` (the next term is
/// `35 δ⁴/128` of the integral's scale), so this is below `1e-17` relative. Bulirsch's own
/// finish is exact to `O(δ)` and needs two or three more square roots for typical moduli.
const DELTA_MAX: f64 = 2.0e-4;

/// A safety bound on Landen steps; the slowest modulus, `kc = 1e-300`, needs 9.
const MAX_STEPS: usize = 64;

/// `(c cos² + s sin²)/(cos² + p sin²)` integrated against `1/sqrt(cos² + kc² sin²)` is carried
/// through Bulirsch's Landen iteration as the running numerator coefficients `cc`, `ss` and the
/// square-rooted characteristic `pp`.
#[derive(Clone, Copy)]
pub(crate) struct Lane {
    pub(super) pp: f64,
    pub(super) cc: f64,
    pub(super) ss: f64,
}

impl Lane {
    /// A lane for `p > 0` given `sqrt(p)`, after its first step.
    #[inline(always)]
    pub(crate) fn positive(kc: f64, sqrt_p: f64, c: f64, s: f64) -> Lane {
        let r = 1.0 / sqrt_p;
        Lane::first_step(kc, sqrt_p, c, s * r, r)
    }

    /// [`Lane::positive`] with `1/sqrt(p)` supplied (callers sharing one characteristic among
    /// several moduli form it once).
    #[inline(always)]
    pub(crate) fn positive_with_reciprocal(
        kc: f64,
        sqrt_p: f64,
        inv_sqrt_p: f64,
        c: f64,
        s: f64,
    ) -> Lane {
        Lane::first_step(kc, sqrt_p, c, s * inv_sqrt_p, inv_sqrt_p)
    }

    /// A lane whose state after the first step the caller computed exactly from the geometry
    /// (where the generic step would cancel): for `p = 1` that state is
    /// `pp = 1 + kc, cc = c + s, ss = 2 (s + c kc)`.
    #[inline(always)]
    pub(crate) fn stepped(pp: f64, cc: f64, ss: f64) -> Lane {
        Lane { pp, cc, ss }
    }

    /// The first step from `(pp, cc, ss)` with `r = 1/pp`.
    #[inline(always)]
    fn first_step(kc: f64, pp: f64, cc: f64, ss: f64, r: f64) -> Lane {
        let g = kc * r;
        Lane {
            pp: pp + g,
            cc: cc + ss * r,
            ss: 2.0 * (ss + cc * g),
        }
    }

    /// One Landen step with `kk`, the product of the scaled geometric and arithmetic means.
    #[inline(always)]
    fn step(&mut self, kk: f64) {
        let r = 1.0 / self.pp;
        let f = self.cc;
        self.cc += self.ss * r;
        let g = kk * r;
        self.ss = 2.0 * (self.ss + f * g);
        self.pp += g;
    }

    /// The value once the means agree to `δ = ((g - k)/em)²`, `em = g + k`.
    ///
    /// At that point the remaining integral is exactly `cel(sqrt(1 - δ), P, C, S)` with
    /// `sqrt(P) = pp/em`, `C = cc/em`, `S = ss pp/em³`. Expanding
    /// `1/sqrt(1 - δ sin²) = Σ_j binom(2j, j) (δ sin²/4)^j` and integrating each term in closed
    /// form gives, with `u = 1/(em + pp)`, `y = em u` (so `pp u = 1 - y`) and `a = ss u`,
    /// `(pi/(2 em)) [a + cc y + (δ/4)(cc y² + a (1 + y)) + (3δ²/64)(cc y² (1 + 2y) + a (3 + 3y + 2y²))
    ///  + (5δ³/256)(cc y² (1 + 2y + 2y²) + a (5 + 5y + 4y² + 2y³))]`,
    /// every bracket a sum of like-signed products (the identity `pp u + y = 1` has been used
    /// to remove the cancellations a direct expansion has for large `pp`).
    #[inline(always)]
    pub(super) fn finish(&self, em: f64, g_minus_k: f64) -> f64 {
        let Lane { pp, cc, ss } = *self;
        let den = em + pp;
        let w = 1.0 / (em * den);
        let u = em * w;
        let y = em * u;
        let inv_em = den * w;
        let t = g_minus_k * inv_em;
        let delta = t * t;
        let a = ss * u;
        let cy2 = cc * y * y;
        let first = cy2 + a * (1.0 + y);
        let second = cy2 * (1.0 + 2.0 * y) + a * (3.0 + y * (3.0 + 2.0 * y));
        let third = cy2 * (1.0 + y * (2.0 + 2.0 * y)) + a * (5.0 + y * (5.0 + y * (4.0 + 2.0 * y)));
        let tail = delta
            * (0.25 * first + delta * ((3.0 / 64.0) * second + delta * (5.0 / 256.0) * third));
        FRAC_PI_2 * inv_em * (a + cc * y + tail)
    }
}

/// Runs the Landen/AGM iteration of modulus `kc` until the means agree to [`DELTA_MAX`],
/// advancing every lane (already past its first step) through the same steps; returns the final
/// scaled mean `em` and the last difference `g - k` for the finish.
///
/// Sharing the iteration is what lets the field and force kernels get several integrals of one
/// modulus at the cost of one: the square roots are shared, only a reciprocal is per lane.
#[inline(always)]
fn landen<const N: usize>(kc: f64, lanes: &mut [Lane; N]) -> (f64, f64) {
    let mut k = kc;
    let mut g = 1.0;
    let mut em = 1.0 + kc;
    let mut kk = kc;
    let mut steps = 0;
    while (g - k) * (g - k) > DELTA_MAX * em * em && steps < MAX_STEPS {
        k = 2.0 * kk.sqrt();
        kk = k * em;
        for lane in lanes.iter_mut() {
            lane.step(kk);
        }
        g = em;
        em += k;
        steps += 1;
    }
    (em, g - k)
}

/// `L` integrals for each of `W` moduli at once: the lanes `lanes[l][i]` share modulus `kc[i]`
/// (`0 < kc[i] <= 1`, every lane already past its first step).
///
/// The moduli run in lockstep, struct-of-arrays, until the slowest has converged, so the
/// compiler vectorizes across them; a converged modulus takes the extra steps harmlessly (its
/// means stay equal and the finish sees `δ = 0`). Each step forms the `L` reciprocals of one
/// modulus from a single division of their product (divisions, not multiplications, bound
/// this loop's throughput).
#[inline(always)]
pub(crate) fn cel_wide<const W: usize, const L: usize>(
    kc: [f64; W],
    lanes: [[Lane; W]; L],
) -> [[f64; W]; L] {
    let mut k = kc;
    let mut g = [1.0; W];
    let mut em = [0.0; W];
    let mut kk = kc;
    for i in 0..W {
        em[i] = 1.0 + kc[i];
    }
    let mut pp = [[0.0; W]; L];
    let mut cc = [[0.0; W]; L];
    let mut ss = [[0.0; W]; L];
    for l in 0..L {
        for i in 0..W {
            (pp[l][i], cc[l][i], ss[l][i]) = (lanes[l][i].pp, lanes[l][i].cc, lanes[l][i].ss);
        }
    }
    for _ in 0..MAX_STEPS {
        let mut pending = false;
        for i in 0..W {
            let gap = g[i] - k[i];
            pending |= gap * gap > DELTA_MAX * em[i] * em[i];
        }
        if !pending {
            break;
        }
        for i in 0..W {
            k[i] = 2.0 * kk[i].sqrt();
            kk[i] = k[i] * em[i];
            let mut product = 1.0;
            for row in &pp {
                product *= row[i];
            }
            let inverse = 1.0 / product;
            let mut reciprocal = [inverse; L];
            for (l, r) in reciprocal.iter_mut().enumerate() {
                for (m, row) in pp.iter().enumerate() {
                    if m != l {
                        *r *= row[i];
                    }
                }
            }
            for l in 0..L {
                let f = cc[l][i];
                cc[l][i] += ss[l][i] * reciprocal[l];
                let gl = kk[i] * reciprocal[l];
                ss[l][i] = 2.0 * (ss[l][i] + f * gl);
                pp[l][i] += gl;
            }
            g[i] = em[i];
            em[i] += k[i];
        }
    }
    let mut out = [[0.0; W]; L];
    for l in 0..L {
        for i in 0..W {
            out[l][i] = Lane {
                pp: pp[l][i],
                cc: cc[l][i],
                ss: ss[l][i],
            }
            .finish(em[i], g[i] - k[i]);
        }
    }
    out
}

/// [`cel_wide`] for `W / G` independent groups of `G` moduli in one batch (group `j` is moduli
/// `j G .. (j + 1) G`): each group steps exactly as its own `cel_wide::<G, L>` call would, until
/// its own slowest modulus has converged, and is then frozen (every update is a select), so
/// each value is identical to the bit to the group's own call, whatever else shares the batch.
///
/// This lets a kernel gather many small groups (the face pairs of one radius pair, whose
/// values the existing results and tests are defined by) into wide vectors; a group that
/// converges early only idles in its lanes.
#[inline(always)]
pub(crate) fn cel_wide_groups<const W: usize, const L: usize, const G: usize>(
    kc: [f64; W],
    lanes: [[Lane; W]; L],
) -> [[f64; W]; L] {
    let mut k = kc;
    let mut g = [1.0; W];
    let mut em = [0.0; W];
    let mut kk = kc;
    for i in 0..W {
        em[i] = 1.0 + kc[i];
    }
    let mut pp = [[0.0; W]; L];
    let mut cc = [[0.0; W]; L];
    let mut ss = [[0.0; W]; L];
    for l in 0..L {
        for i in 0..W {
            (pp[l][i], cc[l][i], ss[l][i]) = (lanes[l][i].pp, lanes[l][i].cc, lanes[l][i].ss);
        }
    }
    for _ in 0..MAX_STEPS {
        let mut own = [false; W];
        for i in 0..W {
            let gap = g[i] - k[i];
            own[i] = gap * gap > DELTA_MAX * em[i] * em[i];
        }
        let mut active = [0u64; W];
        let mut any = false;
        for j in 0..W / G {
            let mut pending = false;
            for m in 0..G {
                pending |= own[j * G + m];
            }
            for m in 0..G {
                active[j * G + m] = if pending { u64::MAX } else { 0 };
            }
            any |= pending;
        }
        if !any {
            break;
        }
        for i in 0..W {
            // A bitwise select (exact, and it keeps the loop vectorized on every path).
            let on = active[i];
            let keep =
                |next: f64, now: f64| f64::from_bits((next.to_bits() & on) | (now.to_bits() & !on));
            let k_next = 2.0 * kk[i].sqrt();
            let kk_next = k_next * em[i];
            let mut product = 1.0;
            for row in &pp {
                product *= row[i];
            }
            let inverse = 1.0 / product;
            let mut reciprocal = [inverse; L];
            for (l, r) in reciprocal.iter_mut().enumerate() {
                for (m, row) in pp.iter().enumerate() {
                    if m != l {
                        *r *= row[i];
                    }
                }
            }
            for l in 0..L {
                let f = cc[l][i];
                let c_next = f + ss[l][i] * reciprocal[l];
                let gl = kk_next * reciprocal[l];
                let s_next = 2.0 * (ss[l][i] + f * gl);
                let p_next = pp[l][i] + gl;
                cc[l][i] = keep(c_next, cc[l][i]);
                ss[l][i] = keep(s_next, ss[l][i]);
                pp[l][i] = keep(p_next, pp[l][i]);
            }
            let g_next = em[i];
            let em_next = em[i] + k_next;
            k[i] = keep(k_next, k[i]);
            kk[i] = keep(kk_next, kk[i]);
            g[i] = keep(g_next, g[i]);
            em[i] = keep(em_next, em[i]);
        }
    }
    let mut out = [[0.0; W]; L];
    for l in 0..L {
        for i in 0..W {
            out[l][i] = Lane {
                pp: pp[l][i],
                cc: cc[l][i],
                ss: ss[l][i],
            }
            .finish(em[i], g[i] - k[i]);
        }
    }
    out
}

/// Two integrals for each of `W` moduli: [`cel_wide`] with lanes `a` and `b`.
#[inline(always)]
pub(crate) fn cel_pairs_wide<const W: usize>(
    kc: [f64; W],
    a: [Lane; W],
    b: [Lane; W],
) -> ([f64; W], [f64; W]) {
    let [x, y] = cel_wide(kc, [a, b]);
    (x, y)
}

/// Below this modulus the iteration needs more than three steps to reach [`DELTA_MAX`].
pub(crate) const THREE_STEP_MIN_KC: f64 = 0.004;

/// The iteration for `0 < kc <= 1` and finite nonzero `p`.
///
/// For `kc >= THREE_STEP_MIN_KC` (three steps always suffice there) it runs exactly three
/// steps with a branch-free prelude: a data-dependent step count or characteristic sign would
/// cost a mispredicted branch per call, more than the spare step on moduli that converge sooner
/// (the means stay equal, the finish sees `δ = 0`).
#[inline(always)]
pub(super) fn cel_core(kc: f64, p: f64, c: f64, s: f64) -> f64 {
    let f = kc * kc;
    let inv_g = 1.0 / (1.0 - p);
    let positive = p > 0.0;
    let x = if positive { p } else { (f - p) * inv_g };
    let pp = x.sqrt();
    let r = 1.0 / pp;
    let cc = if positive { c } else { (c - s) * inv_g };
    let ss = if positive {
        s * r
    } else {
        (c * f - s) * inv_g * r
    };
    let mut lane = Lane::first_step(kc, pp, cc, ss, r);
    if kc < THREE_STEP_MIN_KC {
        let mut lanes = [lane];
        let (em, gk) = landen(kc, &mut lanes);
        return lanes[0].finish(em, gk);
    }
    let mut k = kc;
    let mut g = 1.0;
    let mut em = 1.0 + kc;
    let mut kk = kc;
    for _ in 0..3 {
        k = 2.0 * kk.sqrt();
        kk = k * em;
        lane.step(kk);
        g = em;
        em += k;
    }
    lane.finish(em, g - k)
}

/// The integrals of several lanes of one modulus `0 < kc <= 1` from one shared iteration.
#[inline(always)]
pub(crate) fn cel_lanes<const N: usize>(kc: f64, mut lanes: [Lane; N]) -> [f64; N] {
    let (em, gk) = landen(kc, &mut lanes);
    lanes.map(|lane| lane.finish(em, gk))
}

/// Two integrals `cel(kc, pa, ca, sa)` and `cel(kc, pb, cb, sb)` of one modulus from one
/// iteration, for `0 < kc <= 1` and `pa, pb > 0` given by their square roots.
///
/// This is the building block of the force kernel, which needs two characteristics of the same
/// modulus; [`cel_p1_cos2_minus_sin2`] is its variant for the field kernel.
#[inline(always)]
pub(crate) fn cel_pair_positive(
    kc: f64,
    sqrt_pa: f64,
    ca: f64,
    sa: f64,
    sqrt_pb: f64,
    cb: f64,
    sb: f64,
) -> (f64, f64) {
    let ra = 1.0 / sqrt_pa;
    let rb = 1.0 / sqrt_pb;
    let mut lanes = [
        Lane::first_step(kc, sqrt_pa, ca, sa * ra, ra),
        Lane::first_step(kc, sqrt_pb, cb, sb * rb, rb),
    ];
    let (em, gk) = landen(kc, &mut lanes);
    (lanes[0].finish(em, gk), lanes[1].finish(em, gk))
}

/// `∫ (cos²φ - sin²φ) / sqrt(cos²φ + kc² sin²φ) dφ = cel(kc, 1, 1, -1)` together with a second
/// integral `cel(kc, q², c, s)` (q > 0) of the same modulus, for `0 < kc <= 1`.
///
/// `one_minus_kc` must be `1 - kc` computed from the geometry without cancellation. The first
/// integral is `O(1 - kc)` and Bulirsch's first step forms it as `1 + (-1)` and `k - 1`; doing that
/// step analytically (`cc = 0`, `ss = -2 (1 - kc)`) keeps full relative precision as `kc -> 1`,
/// which is where the radial field near the axis and Maxwell's inductance at large distances
/// live.
#[inline(always)]
pub(crate) fn cel_p1_cos2_minus_sin2(
    kc: f64,
    one_minus_kc: f64,
    q: f64,
    c: f64,
    s: f64,
) -> (f64, f64) {
    let r = 1.0 / q;
    let mut lanes = [
        Lane {
            pp: 1.0 + kc,
            cc: 0.0,
            ss: -2.0 * one_minus_kc,
        },
        Lane::first_step(kc, q, c, s * r, r),
    ];
    let (em, gk) = landen(kc, &mut lanes);
    (lanes[0].finish(em, gk), lanes[1].finish(em, gk))
}

/// Landen steps (after the first) that [`landen`] takes for modulus `kc` in `(0, 1]`.
#[inline(always)]
pub(crate) fn landen_steps(kc: f64) -> usize {
    let mut k = kc;
    let mut g = 1.0;
    let mut em = 1.0 + kc;
    let mut kk = kc;
    let mut steps = 0;
    while (g - k) * (g - k) > DELTA_MAX * em * em && steps < MAX_STEPS {
        k = 2.0 * kk.sqrt();
        kk = k * em;
        g = em;
        em += k;
        steps += 1;
    }
    steps
}
