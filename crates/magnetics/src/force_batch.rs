//! The face-pair sums of the force kernels gathered into wide batches.
//!
//! A body pair's force is a sum over radius pairs (sheets of a coil's radial rule, cylinders of
//! a ring) of the four-face-pair function of [`crate::force`]; each radius pair is one group of
//! moduli (its face separations) that the Landen iteration runs to the group's own convergence.
//! Here several radius pairs share one batch of [`cel_wide_groups`], which steps every group
//! exactly as its own call would, so every value is the same to the bit as the pair-by-pair
//! kernel's (and so on every SIMD path): the batch only fills wider vectors. Two bodies of equal
//! height have two equal face separations (`dz ± 0`); their face pair is evaluated once and
//! counted twice, which is the same number (`w + w`) for three moduli instead of four.

use crate::elliptic::{cel_wide_groups, Lane};
use crate::MU0;

/// Radius pairs per batch of a ring-magnet pair (its four radius pairs).
pub(crate) const PAIRS: usize = 4;

/// The four face separations of two bodies of heights `h1`, `h2` whose centres are `dz` apart,
/// in the order of the force kernel's signed sum.
#[inline(always)]
pub(crate) fn separations(h1: f64, h2: f64, dz: f64) -> [f64; 4] {
    let half_sum = 0.5 * (h1 + h2);
    let half_diff = 0.5 * (h2 - h1);
    [dz + half_diff, dz - half_diff, dz + half_sum, dz - half_sum]
}

/// The unique separations of `d` (the first two are equal to the bit for equal heights) and
/// where each of the four comes from.
#[inline(always)]
fn deduplicated(d: [f64; 4]) -> Option<[f64; 3]> {
    (d[0].to_bits() == d[1].to_bits()).then_some([d[0], d[2], d[3]])
}

/// The unit-polarization force of [`crate::force`]'s near kernel for every radius pair of
/// `pairs` (heights `h1`, `h2`, centres `dz` apart), into `out`; the same bits as calling it
/// pair by pair.
#[inline(always)]
pub(crate) fn near_forces(pairs: &[(f64, f64)], h1: f64, h2: f64, dz: f64, out: &mut [f64]) {
    let d = separations(h1, h2, dz);
    match deduplicated(d) {
        // Eight radius pairs of three moduli, or four of four: a multiple of eight lanes, which
        // the AVX-512 build fills without a partial vector (twelve lanes ran at half speed).
        Some(unique) => near_forces_grouped::<3, 24, 8>(pairs, unique, [0, 0, 1, 2], out),
        None => near_forces_grouped::<4, 16, 4>(pairs, d, [0, 1, 2, 3], out),
    }
}

#[inline(always)]
fn near_forces_grouped<const G: usize, const W: usize, const P: usize>(
    pairs: &[(f64, f64)],
    d: [f64; G],
    map: [usize; 4],
    out: &mut [f64],
) {
    for (chunk, values) in pairs.chunks(P).zip(out.chunks_mut(P)) {
        // Every lane's radii and separation (pairs past the end have zero radii), then the
        // setup of every lane in one loop that vectorizes.
        let (mut r1s, mut r2s, mut ds) = ([0.0; W], [0.0; W], [0.0; W]);
        let mut zero = [true; P];
        for p in 0..P {
            let (r1, r2) = chunk.get(p).copied().unwrap_or((0.0, 0.0));
            zero[p] = r1 == 0.0 || r2 == 0.0;
            for (j, &dj) in d.iter().enumerate() {
                (r1s[p * G + j], r2s[p * G + j], ds[p * G + j]) = (r1, r2, dj);
            }
        }
        let mut kc = [1.0; W];
        let mut prefactor = [0.0; W];
        let parked = Lane::stepped(1.0, 0.0, 0.0);
        let (mut lane_a, mut lane_b) = ([parked; W], [parked; W]);
        for i in 0..W {
            let (r1, r2, dj) = (r1s[i], r2s[i], ds[i]);
            let sum = r1 + r2;
            let diff = r1 - r2;
            let diff_sq = diff * diff;
            let sum_sq = sum * sum;
            let d_sq = dj * dj;
            let d3_sq = sum_sq + d_sq;
            let d3 = d3_sq.sqrt();
            let near = (diff_sq + d_sq).sqrt();
            // Separations of exactly zero give W = 0; they are parked on a harmless modulus.
            let k = if dj == 0.0 { 1.0 } else { near / d3 };
            kc[i] = k;
            prefactor[i] = 4.0 * r1 * r2 * dj / d3;
            lane_a[i] = Lane::positive(k, 1.0, 0.0, 1.0);
            // Equal radii: p = ∞ and the second integral vanishes; the lane is parked.
            let sqrt_p = if diff == 0.0 {
                1.0
            } else {
                sum * k / diff.abs()
            };
            lane_b[i] = Lane::positive(k, sqrt_p, if diff == 0.0 { 0.0 } else { 1.0 }, 0.0);
        }
        let [a, b] = cel_wide_groups::<W, 2, G>(kc, [lane_a, lane_b]);
        for (p, value) in values.iter_mut().enumerate() {
            let w = if zero[p] {
                [0.0; 4]
            } else {
                map.map(|j| prefactor[p * G + j] * (a[p * G + j] - b[p * G + j]))
            };
            *value = -((w[0] + w[1]) - (w[2] + w[3])) / (2.0 * MU0);
        }
    }
}

/// The face-pair functions `W` and their derivatives `W'` at the separations `d` for the four
/// radius pairs of a ring-magnet pair, in one batch; the same bits as the pair-by-pair kernel
/// of [`crate::force::magnet_pair_force_and_slope`].
#[inline(always)]
pub(crate) fn magnet_face_pairs(
    radii: [(f64, f64); PAIRS],
    d: [f64; 4],
) -> ([[f64; 4]; PAIRS], [[f64; 4]; PAIRS]) {
    match deduplicated(d) {
        Some(unique) => magnet_face_pairs_grouped::<3, 12>(radii, unique, [0, 0, 1, 2]),
        None => magnet_face_pairs_grouped::<4, 16>(radii, d, [0, 1, 2, 3]),
    }
}

#[inline(always)]
fn magnet_face_pairs_grouped<const G: usize, const W: usize>(
    radii: [(f64, f64); PAIRS],
    d: [f64; G],
    map: [usize; 4],
) -> ([[f64; 4]; PAIRS], [[f64; 4]; PAIRS]) {
    let (mut r1s, mut r2s, mut ds) = ([0.0; W], [0.0; W], [0.0; W]);
    let mut zero = [true; PAIRS];
    for (p, &(r1, r2)) in radii.iter().enumerate() {
        zero[p] = r1 == 0.0 || r2 == 0.0;
        for (j, &dj) in d.iter().enumerate() {
            (r1s[p * G + j], r2s[p * G + j], ds[p * G + j]) = (r1, r2, dj);
        }
    }
    let parked = Lane::stepped(1.0, 0.0, 0.0);
    let mut kc = [1.0; W];
    let mut over_d3 = [0.0; W];
    let mut singular = [false; W];
    let (mut a, mut b, mut c) = ([parked; W], [parked; W], [parked; W]);
    for i in 0..W {
        let (r1, r2, dj) = (r1s[i], r2s[i], ds[i]);
        let sum = r1 + r2;
        let diff = r1 - r2;
        let q = 4.0 * r1 * r2;
        let d_sq = dj * dj;
        let d3_sq = sum * sum + d_sq;
        let near = (diff * diff + d_sq).sqrt();
        singular[i] = near == 0.0;
        let inv_d3 = 1.0 / d3_sq.sqrt();
        let k = if singular[i] { 1.0 } else { near * inv_d3 };
        kc[i] = k;
        over_d3[i] = inv_d3;
        a[i] = Lane::positive(k, 1.0, 0.0, 1.0);
        if diff != 0.0 {
            b[i] = Lane::positive(k, sum * k / diff.abs(), 1.0, 0.0);
        }
        // cel(kc, 1, 1, -1) after its first step: cc = 0, ss = -2 (1 - kc), 1 - kc = m/(1 + kc).
        let one_minus_kc = q * inv_d3 * inv_d3 / (1.0 + k);
        c[i] = Lane::stepped(1.0 + k, 0.0, -2.0 * one_minus_kc);
    }
    let [ia, ib, ic] = cel_wide_groups::<W, 3, G>(kc, [a, b, c]);
    let (mut w, mut slope) = ([[0.0; 4]; PAIRS], [[0.0; 4]; PAIRS]);
    for p in 0..PAIRS {
        if zero[p] {
            continue;
        }
        let (r1, r2) = radii[p];
        let q = 4.0 * r1 * r2;
        for (s, &j) in map.iter().enumerate() {
            let i = p * G + j;
            if singular[i] {
                // Touching equal-radius faces: W = 0, W' = +∞ (W ~ d ln d).
                slope[p][s] = f64::INFINITY;
                continue;
            }
            let dj = d[j];
            w[p][s] = q * dj * over_d3[i] * (ia[i] - ib[i]);
            slope[p][s] = -q * over_d3[i] * ic[i];
        }
    }
    (w, slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elliptic::cel_wide;
    use crate::force::near_cylinders_force;

    /// [`crate::force::face_pair`] and its derivative [`crate::force::face_pair_derivative`] at four separations of one radius
    /// pair: the three integrals of each modulus (the two of `W` and Maxwell's `cel(kc, 1, 1, -1)`,
    /// whose first step is done from the geometry) share one iteration. The pair-by-pair form
    /// the kernel had before the batches, which these tests compare the batch with.
    fn face_pairs_with_slopes4(r1: f64, r2: f64, d: [f64; 4]) -> ([f64; 4], [f64; 4]) {
        if r1 == 0.0 || r2 == 0.0 {
            return ([0.0; 4], [0.0; 4]);
        }
        let sum = r1 + r2;
        let diff = r1 - r2;
        let q = 4.0 * r1 * r2;
        let parked = Lane::stepped(1.0, 0.0, 0.0);
        let mut kc = [1.0; 4];
        let mut over_d3 = [0.0; 4];
        let mut singular = [false; 4];
        let (mut a, mut b, mut c) = ([parked; 4], [parked; 4], [parked; 4]);
        for i in 0..4 {
            let d_sq = d[i] * d[i];
            let d3_sq = sum * sum + d_sq;
            let near = (diff * diff + d_sq).sqrt();
            singular[i] = near == 0.0;
            let inv_d3 = 1.0 / d3_sq.sqrt();
            let k = if singular[i] { 1.0 } else { near * inv_d3 };
            kc[i] = k;
            over_d3[i] = inv_d3;
            a[i] = Lane::positive(k, 1.0, 0.0, 1.0);
            if diff != 0.0 {
                b[i] = Lane::positive(k, sum * k / diff.abs(), 1.0, 0.0);
            }
            // cel(kc, 1, 1, -1) after its first step: cc = 0, ss = -2 (1 - kc), 1 - kc = m/(1 + kc).
            let one_minus_kc = q * inv_d3 * inv_d3 / (1.0 + k);
            c[i] = Lane::stepped(1.0 + k, 0.0, -2.0 * one_minus_kc);
        }
        let [ia, ib, ic] = cel_wide(kc, [a, b, c]);
        let (mut w, mut slope) = ([0.0; 4], [0.0; 4]);
        for i in 0..4 {
            if singular[i] {
                // Touching equal-radius faces: W = 0, W' = +∞ (W ~ d ln d).
                slope[i] = f64::INFINITY;
                continue;
            }
            w[i] = q * d[i] * over_d3[i] * (ia[i] - ib[i]);
            slope[i] = -q * over_d3[i] * ic[i];
        }
        (w, slope)
    }

    /// A small deterministic generator (the test needs spread, not statistics).
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Radius pairs as the stack kernels meet them: sheets of a coil (equal radii on the
    /// diagonal, nearly equal beside it), ring cylinders, a zero radius, wide and narrow ones.
    fn radius_pairs(state: &mut u64, n: usize) -> Vec<(f64, f64)> {
        let mut pairs = vec![
            (0.01, 0.01),
            (0.0, 0.02),
            (0.02, 0.0),
            (0.03, 0.03 * (1.0 + 1e-15)),
        ];
        while pairs.len() < n {
            let r1 = 1e-3 + 0.06 * uniform(state);
            let r2 = if uniform(state) < 0.3 {
                r1 * (1.0 + 1e-3 * (uniform(state) - 0.5))
            } else {
                1e-3 + 0.06 * uniform(state)
            };
            pairs.push((r1, r2));
        }
        pairs
    }

    #[test]
    fn batched_forces_are_the_pair_by_pair_kernel_to_the_bit() {
        let mut state = 7;
        // Equal heights at gaps from touching to far, unequal heights, coplanar faces.
        let cases = [
            (0.01, 0.01, 0.01),
            (0.01, 0.01, 0.0104),
            (0.025, 0.025, 0.029),
            (0.003, 0.003, 0.0031),
            (0.02, 0.005, 0.02),
            (0.02, 0.005, 0.0125),
            (0.01, 0.01, 0.2),
        ];
        for &(h1, h2, dz) in &cases {
            for n in [1, 3, 4, 5, 13, 64] {
                let pairs = radius_pairs(&mut state, n);
                let mut out = vec![0.0; pairs.len()];
                near_forces(&pairs, h1, h2, dz, &mut out);
                for (&(r1, r2), &got) in pairs.iter().zip(&out) {
                    let want = near_cylinders_force(r1, h1, r2, h2, dz);
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "r1={r1} r2={r2} h1={h1} h2={h2} dz={dz}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn batched_magnet_pairs_are_the_pair_by_pair_kernel_to_the_bit() {
        let mut state = 11;
        for &(h1, h2, dz) in &[
            (0.025, 0.025, 0.029),
            (0.01, 0.01, 0.0101),
            (0.01, 0.004, 0.0071),
            (0.01, 0.01, 0.01),
        ] {
            for _ in 0..50 {
                let p = radius_pairs(&mut state, 8);
                let radii = [p[4], p[5], p[6], p[7]];
                let d = separations(h1, h2, dz);
                let (w, ws) = magnet_face_pairs(radii, d);
                for (i, &(r1, r2)) in radii.iter().enumerate() {
                    let (w0, ws0) = face_pairs_with_slopes4(r1, r2, d);
                    for s in 0..4 {
                        assert_eq!(w[i][s].to_bits(), w0[s].to_bits(), "W {r1} {r2} {d:?}");
                        assert_eq!(ws[i][s].to_bits(), ws0[s].to_bits(), "W' {r1} {r2} {d:?}");
                    }
                }
            }
        }
        // Touching equal-radius faces.
        let d = separations(0.01, 0.01, 0.01);
        let (w, ws) = magnet_face_pairs([(0.01, 0.01); 4], d);
        let (w0, ws0) = face_pairs_with_slopes4(0.01, 0.01, d);
        assert_eq!(w[2], w0);
        assert_eq!(ws[3], ws0);
    }
}
