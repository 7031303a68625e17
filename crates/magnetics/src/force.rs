//! Axial force between coaxial magnets and coils, and the inductance of coaxial coils.
//!
//! # The face-pair kernel
//! A uniformly polarized cylinder (polarization `J`, tesla) is, for its external field, a pair of
//! end faces carrying surface charge `±J/mu0`; a thin solenoid of `N` turns, height `h`, current
//! `I` is the same cylinder with `J = mu0 N I / h` (docs/conventions.md). Robertson, Cazzolato and
//! Zander (IEEE Trans. Magn. 47, 2011; thesis eqs 5.10-5.16) give the axial force between two
//! coaxial cylinders of radii `R1`, `R2` as a signed sum over their four face pairs. With the
//! prefactor corrected (docs/thesis-corrections.md, eq 5.10: the printed `J1 J2 / (4 mu0)` is half
//! the value that the dipole far field and the charge integral require), the force on body 2,
//! centred `dz` above body 1, is
//!
//! ```text
//! F = -(J1 J2 / (2 mu0)) Σ_faces s1 s2 W(R1, R2, z2f - z1f),     s = +1 top face, -1 bottom
//! ```
//!
//! where `W = d1 d2 d3 f_e` in the thesis's notation. Expanding the thesis's
//! `f_e = K - E/d2 + (d1²/d3² - 1) Pi(d4/(1 - d2) | d4)` around `Pi = K + n cel(kc, 1 - n, 0, 1)`
//! cancels its leading terms analytically and leaves a form with no cancellation at coplanar
//! faces (`d1 -> 0`) and no singular characteristic at equal radii (`d2 -> 1`):
//!
//! ```text
//! W(R1, R2, d) = 4 R1 R2 d [cel(kc, 1, 0, 1) - cel(kc, p, 1, 0)] / d3
//! d3² = (R1 + R2)² + d²,  D = (R1 - R2)² + d²,  kc = sqrt(D) / d3,
//! sqrt(p) = (R1 + R2) kc / |R1 - R2|
//! ```
//!
//! Every quantity comes from the geometry directly: `1 - m = kc²` is `D/d3²` and `d2 - 1` is
//! `(R1 - R2)²/d²`, never a difference of nearly equal numbers. `W` is odd and continuous in `d`,
//! `W(0) = 0`, and at equal radii the second integral vanishes (`p = ∞`). Both integrals share one
//! AGM iteration ([`crate::elliptic`]).
//!
//! # Which force: touching and nested bodies
//! The charge integral of two face disks jumps by `4 pi² min(R1, R2)²` as one face passes
//! through the other's plane; `W` is its continuous part. For bodies whose volumes do not
//! intersect the jump terms cancel in the signed sum and `W` gives the force, including the
//! touching limit (a face of one body in the plane of the other's). For bodies nested radially
//! with overlapping z ranges (a coil around its own magnet), `W` gives the force on the
//! equivalent surface currents, which is the Lorentz force on a coil (a coil links `B`, not
//! `mu0 H`) and, through the cancellation of the fictitious inner faces, the force between ring
//! magnets. Bodies whose volumes intersect are rejected by [`axial_force`].
//!
//! # Rings and thick coils
//! A ring magnet is its outer cylinder minus its inner one. A thick coil is the radial integral
//! of thin sheets with `J = mu0 N I / (h (r_o - r_i))` per unit radius, evaluated with a
//! Gauss-Legendre rule of configurable order. The integrand has a kink where the sheet radius
//! crosses the other body's radius, so the radial intervals are split there (and, for two
//! coils, the inner integral at each outer node), which keeps the rule's spectral convergence.
//! The pair is always integrated in one canonical order, so swapping the bodies negates the
//! force exactly (Newton's third law to rounding).
//!
//! # Accuracy
//! Relative error at most `1e-12` against an independent magnetic-charge integral in mpmath
//! (`tests/data/force_pairs.csv`) for separated, touching and nested bodies; the dipole limit
//! `F = -3 mu0 m1 m2 / (2 pi z⁴)` far away. The signed face sum loses about
//! `(distance/size)²` ulps to cancellation far from the bodies (the dipole force falls off
//! faster than each face term).

use crate::body::{check_disjoint, Body, Magnet, Radial};
use crate::elliptic::{cel_lanes, cel_pair_positive, cel_pairs_wide, cel_wide_groups, Lane};
use crate::quadrature::GaussLegendre;
use crate::{GeometryError, MU0};

/// The default Gauss-Legendre order of a thick coil's radial integral (per split interval).
pub const DEFAULT_COIL_ORDER: usize = 8;

/// The continuous face-pair function `W(R1, R2, d)` (m²) of the Robertson force formula.
///
/// Odd in `d`, symmetric in `(R1, R2)`, `W(R1, R2, 0) = 0`, `W -> ±pi min(R1, R2)²` as
/// `d -> ±∞`; zero when either radius is zero.
#[inline]
pub fn face_pair(r1: f64, r2: f64, d: f64) -> f64 {
    if d == 0.0 || r1 == 0.0 || r2 == 0.0 {
        return 0.0;
    }
    let sum = r1 + r2;
    let diff = r1 - r2;
    let d_sq = d * d;
    let d3_sq = sum * sum + d_sq;
    let d3 = d3_sq.sqrt();
    let near = (diff * diff + d_sq).sqrt();
    let kc = near / d3;
    let integrals = if diff == 0.0 {
        // p = ∞: cel(kc, p, 1, 0) -> 0; lane b is given a harmless characteristic.
        let (first, _) = cel_pair_positive(kc, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0);
        first
    } else {
        let sqrt_p = sum * kc / diff.abs();
        let (first, second) = cel_pair_positive(kc, 1.0, 0.0, 1.0, sqrt_p, 1.0, 0.0);
        first - second
    };
    4.0 * r1 * r2 * d * integrals / d3
}

/// Axial force (N) on cylinder 2 from cylinder 1, both uniformly polarized along z (or thin
/// solenoids with `J = mu0 N I / h`), coaxial, body 2 centred `dz` above body 1.
///
/// Radii `r1`, `r2` and heights `h1`, `h2` in metres, polarizations `j1`, `j2` in tesla. Repulsion
/// is positive. This is the raw superposition kernel: it does not check for intersecting
/// volumes (rings and coils are built from intersecting cylinders); use [`axial_force`] for
/// user-given bodies.
#[inline]
pub fn coaxial_cylinders_force(
    r1: f64,
    h1: f64,
    j1: f64,
    r2: f64,
    h2: f64,
    j2: f64,
    dz: f64,
) -> f64 {
    j1 * j2 * unit_cylinders_force(r1, h1, r2, h2, dz)
}

/// Beyond this many times the sum of two bodies' bounding radii, forces come from the
/// multipole series of [`crate::moments`] whenever the signed face sum would lose more than a
/// thousand ulps to cancellation. The face sum's error is about `eps pi min(R)²` per face pair
/// (each `W` is of that size) against a force of dipole size `~3 pi R1² R2² h1 h2 / d⁴`: a loss
/// of `(4/3) d⁴ / (h1 h2 max(R)²)` ulps, large for thin bodies even at moderate distances. The
/// series converges like `(1/2)^order` at this distance.
pub const FAR_FORCE_FACTOR: f64 = 2.0;

/// Beyond this many times the summed bounding radii the series is used whatever the shapes.
pub const FAR_FORCE_ALWAYS: f64 = 4.0;

/// Whether two bodies (heights, larger radius, summed bounding radii) at separation `d` are
/// better served by the multipole series than by the face sum.
#[inline]
fn use_far_series(d: f64, h1: f64, h2: f64, r_max: f64, reach: f64) -> bool {
    let d = d.abs();
    if d <= FAR_FORCE_FACTOR * reach {
        return false;
    }
    let d2 = d * d;
    d > FAR_FORCE_ALWAYS * reach || (4.0 / 3.0) * d2 * d2 > 1000.0 * h1 * h2 * r_max * r_max
}

/// The force of [`coaxial_cylinders_force`] for unit polarizations.
#[inline]
fn unit_cylinders_force(r1: f64, h1: f64, r2: f64, h2: f64, dz: f64) -> f64 {
    let reach = r1.hypot(0.5 * h1) + r2.hypot(0.5 * h2);
    if use_far_series(dz, h1, h2, r1.max(r2), reach) {
        return far_cylinders_force(r1, h1, r2, h2, dz, reach);
    }
    near_cylinders_force(r1, h1, r2, h2, dz)
}

/// The signed face-pair sum for unit polarizations, without the far-field switch (bodies make
/// that decision once for all their sub-cylinders).
#[inline(always)]
pub(crate) fn near_cylinders_force(r1: f64, h1: f64, r2: f64, h2: f64, dz: f64) -> f64 {
    let half_sum = 0.5 * (h1 + h2);
    let half_diff = 0.5 * (h2 - h1);
    let w = face_pairs4(
        r1,
        r2,
        [dz + half_diff, dz - half_diff, dz + half_sum, dz - half_sum],
    );
    -((w[0] + w[1]) - (w[2] + w[3])) / (2.0 * MU0)
}

/// The axial force (N) on magnet `upper` from magnet `lower` and its derivative (N/m) as
/// `upper` moves up, from one shared iteration per cylinder pair.
///
/// `dF/dz = -(J1 J2/(2 mu0)) Σ s1 s2 W'(d)` with `W' = (2/mu0) M` (Maxwell); the magnetic
/// spring's stiffness is its negative. Coils are not accepted (their force is linear in current
/// and follows from [`body_force`]).
pub fn magnet_pair_force_and_slope(lower: &Magnet, upper: &Magnet) -> (f64, f64) {
    // The AVX-512 path runs the AVX2 build here too: the pair's twelve moduli fill three 256-bit
    // vectors exactly, and one and a half 512-bit ones ran slower (the same bits either way).
    #[cfg(target_arch = "x86_64")]
    if crate::simd::has_avx2() {
        // SAFETY: `has_avx2` confirmed AVX2.
        return unsafe { magnet_pair_avx2(lower, upper) };
    }
    magnet_pair_generic(lower, upper)
}

/// [`magnet_pair_force_and_slope`] compiled with AVX2 (see [`body_force_avx2`]).
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn magnet_pair_avx2(lower: &Magnet, upper: &Magnet) -> (f64, f64) {
    magnet_pair_generic(lower, upper)
}

#[inline(always)]
fn magnet_pair_generic(lower: &Magnet, upper: &Magnet) -> (f64, f64) {
    let dz = upper.z_center - lower.z_center;
    let separations = crate::force_batch::separations(lower.height, upper.height, dz);
    let (ro, ri) = (upper.r_outer, upper.r_inner);
    let (lo, li) = (lower.r_outer, lower.r_inner);
    // The four radius pairs in one batch, summed in the order of the pair-by-pair kernel.
    let (w, ws) = crate::force_batch::magnet_face_pairs(
        [(lo, ro), (lo, ri), (li, ro), (li, ri)],
        separations,
    );
    let (mut force, mut slope) = (0.0, 0.0);
    for p in 0..4 {
        // (outer, outer), (outer, inner), (inner, outer), (inner, inner): signs + - for each.
        let (sa, sb) = (
            if p < 2 { 1.0 } else { -1.0 },
            if p % 2 == 0 { 1.0 } else { -1.0 },
        );
        let (w, ws) = (w[p], ws[p]);
        force += sa * sb * ((w[0] + w[1]) - (w[2] + w[3]));
        slope += sa * sb * ((ws[0] + ws[1]) - (ws[2] + ws[3]));
    }
    let factor = -lower.polarization * upper.polarization / (2.0 * MU0);
    (factor * force, factor * slope)
}

/// [`face_pair`] at four separations of one radius pair, the four moduli iterated together.
#[inline(always)]
fn face_pairs4(r1: f64, r2: f64, d: [f64; 4]) -> [f64; 4] {
    if r1 == 0.0 || r2 == 0.0 {
        return [0.0; 4];
    }
    let sum = r1 + r2;
    let diff = r1 - r2;
    let diff_sq = diff * diff;
    let sum_sq = sum * sum;
    let mut kc = [1.0; 4];
    let mut prefactor = [0.0; 4];
    let mut lane_a = [Lane::stepped(1.0, 0.0, 0.0); 4];
    let mut lane_b = [Lane::stepped(1.0, 0.0, 0.0); 4];
    // Separations of exactly zero give W = 0; they are parked on a harmless modulus.
    for i in 0..4 {
        let d_sq = d[i] * d[i];
        let d3_sq = sum_sq + d_sq;
        let d3 = d3_sq.sqrt();
        let near = (diff_sq + d_sq).sqrt();
        let k = if d[i] == 0.0 { 1.0 } else { near / d3 };
        kc[i] = k;
        prefactor[i] = 4.0 * r1 * r2 * d[i] / d3;
        lane_a[i] = Lane::positive(k, 1.0, 0.0, 1.0);
        // Equal radii: p = ∞ and the second integral vanishes; the lane is parked.
        let sqrt_p = if diff == 0.0 {
            1.0
        } else {
            sum * k / diff.abs()
        };
        lane_b[i] = Lane::positive(k, sqrt_p, if diff == 0.0 { 0.0 } else { 1.0 }, 0.0);
    }
    let (a, b) = cel_pairs_wide(kc, lane_a, lane_b);
    let mut out = [0.0; 4];
    for i in 0..4 {
        out[i] = prefactor[i] * (a[i] - b[i]);
    }
    out
}

#[cold]
fn far_cylinders_force(r1: f64, h1: f64, r2: f64, h2: f64, dz: f64, scale: f64) -> f64 {
    use crate::moments::{cylinder_moments, far_force_from_moments, orders_for};
    let orders = orders_for(scale / dz.abs());
    let m1 = cylinder_moments(r1, 0.5 * h1, scale, orders);
    let m2 = cylinder_moments(r2, 0.5 * h2, scale, orders);
    far_force_from_moments(&m1, &m2, orders, scale, dz)
}

/// Axial force (N) on `target` from `source`, after validating both and checking that their
/// volumes do not intersect. Thick coils use the Gauss-Legendre `rule` for their radial
/// integral. Repulsion of an upper target is positive.
pub fn axial_force(
    source: &Body,
    target: &Body,
    rule: &GaussLegendre,
) -> Result<f64, GeometryError> {
    source.validate()?;
    target.validate()?;
    check_disjoint(source, target)?;
    Ok(body_force(source, target, rule))
}

/// The force of [`axial_force`] without validation, for models that build known-good bodies.
pub fn body_force(source: &Body, target: &Body, rule: &GaussLegendre) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::has_avx512() {
        // SAFETY: `has_avx512` confirmed AVX-512F.
        return unsafe { body_force_avx512(source, target, rule) };
    }
    #[cfg(target_arch = "x86_64")]
    if crate::simd::has_avx2() {
        // SAFETY: `has_avx2` confirmed AVX2.
        return unsafe { body_force_avx2(source, target, rule) };
    }
    body_force_generic(source, target, rule)
}

/// [`body_force`] compiled with AVX2 (no FMA: the same operations, so the same bits, as the
/// portable build; only the vectors are wider).
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn body_force_avx2(source: &Body, target: &Body, rule: &GaussLegendre) -> f64 {
    body_force_generic(source, target, rule)
}

/// [`body_force`] compiled with AVX-512F: eight lanes wide, the same operations again (the
/// feature enables fused multiply-add instructions, but Rust never contracts `a * b + c` into
/// one, and these kernels call no `mul_add`), so the same bits as the portable build.
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn body_force_avx512(source: &Body, target: &Body, rule: &GaussLegendre) -> f64 {
    body_force_generic(source, target, rule)
}

#[inline(always)]
fn body_force_generic(source: &Body, target: &Body, rule: &GaussLegendre) -> f64 {
    if source.canonical_key() <= target.canonical_key() {
        ordered_force(source, target, rule)
    } else {
        -ordered_force(target, source, rule)
    }
}

/// Force on `second` from `first`, integrating with `first` outermost.
#[inline(always)]
fn ordered_force(first: &Body, second: &Body, rule: &GaussLegendre) -> f64 {
    let (_, _, h1, z1) = first.extent();
    let (_, _, h2, z2) = second.extent();
    let dz = z2 - z1;
    let reach = crate::moments::bounding_radius(first) + crate::moments::bounding_radius(second);
    let r_max = first.extent().1.max(second.extent().1);
    if use_far_series(dz, h1, h2, r_max, reach) {
        return crate::moments::far_force(first, second, dz);
    }
    // The radial sums visit the radius pairs in an order that does not depend on the values:
    // a first pass records the pairs, they are evaluated in wide batches, and a second pass
    // sums the values in the same order (the same bits as evaluating each pair as visited).
    let mut pairs = [(0.0, 0.0); RECORDED_PAIRS];
    let mut count = 0;
    radial_sum(first.radial(), second.radial(), rule, |r1, r2| {
        if count < RECORDED_PAIRS {
            pairs[count] = (r1, r2);
        }
        count += 1;
        0.0
    });
    if count > RECORDED_PAIRS {
        let f = |r1: f64, r2: f64| near_cylinders_force(r1, h1, r2, h2, dz);
        return radial_sum(first.radial(), second.radial(), rule, f);
    }
    let mut values = [0.0; RECORDED_PAIRS];
    crate::force_batch::near_forces(&pairs[..count], h1, h2, dz, &mut values[..count]);
    let mut next = 0;
    radial_sum(first.radial(), second.radial(), rule, |_, _| {
        next += 1;
        values[next - 1]
    })
}

/// The radius pairs a body pair's force is recorded for and evaluated in batches (more, as for
/// two thick coils at high orders, are evaluated one by one as visited).
const RECORDED_PAIRS: usize = 512;

/// `Σ J1 J2 f(r1, r2)` over the two bodies' radial distributions: the cylinders' sums and the
/// thick coils' Gauss-Legendre integrals (split at the kinks), `first` outermost.
#[inline(always)]
fn radial_sum(
    first: Radial,
    second: Radial,
    rule: &GaussLegendre,
    mut f: impl FnMut(f64, f64) -> f64,
) -> f64 {
    match (first, second) {
        (
            Radial::Cylinders {
                count: n1,
                items: c1,
            },
            Radial::Cylinders {
                count: n2,
                items: c2,
            },
        ) => {
            let mut total = 0.0;
            for &(ra, ja) in &c1[..n1] {
                for &(rb, jb) in &c2[..n2] {
                    total += ja * jb * f(ra, rb);
                }
            }
            total
        }
        (
            Radial::Cylinders { count, items },
            Radial::Spread {
                inner,
                outer,
                density,
            },
        ) => {
            let mut total = 0.0;
            for &(ra, ja) in &items[..count] {
                total += ja * density * split_integral(rule, inner, outer, &[ra], |rb| f(ra, rb));
            }
            total
        }
        (
            Radial::Spread {
                inner,
                outer,
                density,
            },
            Radial::Cylinders { count, items },
        ) => {
            let mut total = 0.0;
            for &(rb, jb) in &items[..count] {
                total += jb * density * split_integral(rule, inner, outer, &[rb], |ra| f(ra, rb));
            }
            total
        }
        (
            Radial::Spread {
                inner: a1,
                outer: b1,
                density: d1,
            },
            Radial::Spread {
                inner: a2,
                outer: b2,
                density: d2,
            },
        ) => {
            if a1 == a2 && b1 == b2 {
                // The sheet-pair force is symmetric in the two radii: the square is twice the
                // triangle below its kinked diagonal.
                let triangle = rule.integrate(a1, b1, |ra| rule.integrate(a1, ra, |rb| f(ra, rb)));
                return 2.0 * d1 * d2 * triangle;
            }
            let outer = |ra: f64| split_integral(rule, a2, b2, &[ra], |rb| f(ra, rb));
            d1 * d2 * split_integral(rule, a1, b1, &[a2, b2], outer)
        }
    }
}

/// `∫_a^b g` with the interval cut at those `breaks` that lie strictly inside it, each piece
/// integrated by `rule`.
fn split_integral(
    rule: &GaussLegendre,
    a: f64,
    b: f64,
    breaks: &[f64],
    mut g: impl FnMut(f64) -> f64,
) -> f64 {
    let mut cuts = [a, b, b, b];
    let mut n = 1;
    for &x in breaks {
        if x > a && x < b {
            cuts[n] = x;
            n += 1;
        }
    }
    cuts[n] = b;
    cuts[..=n].sort_unstable_by(f64::total_cmp);
    let mut total = 0.0;
    for w in cuts[..=n].windows(2) {
        if w[1] > w[0] {
            total += rule.integrate(w[0], w[1], &mut g);
        }
    }
    total
}

/// `U1(R1, R2, d)` (m³), an antiderivative of [`face_pair`] in `d`: `U1(d) - U1(0) = ∫_0^d W`.
///
/// `U1 = 4 R1 R2 / (3 d3) [cel(kc, 1, d3², 3d² - D) - 3 d² cel(kc, p, 1, 0)]` with the same
/// `kc`, `p`, `d3`, `D` as [`face_pair`], so one shared iteration gives it. The `p = 1` integral's
/// first Landen step is done from the geometry: its coefficients are `c + s = 4 R1 R2 + 3 d²` and
/// `s + c kc = 3 d² + 4 R1 R2 sqrt(D) / (d3 + sqrt(D))`, both sums of positive terms. Derived by
/// integrating the Hankel form of `W` and verified against quadrature of `W` in mpmath to 25
/// digits (`scripts/reference_inductance.py`). Even in `d`; `U1(R, R, 0) = 8 R³/3`.
///
/// The mutual inductance of two coaxial current sheets (radii `R1`, `R2`, `N1`, `N2` turns,
/// heights `h1`, `h2`) follows from it: `M = -(mu0 N1 N2 / (2 h1 h2)) Σ_faces s1 s2 U1(z2f - z1f)`.
pub fn face_pair_potential(r1: f64, r2: f64, d: f64) -> f64 {
    let a2 = d * d;
    let sum = r1 + r2;
    let diff = r1 - r2;
    let q = 4.0 * r1 * r2;
    if q == 0.0 {
        return 0.0;
    }
    let d3_sq = sum * sum + a2;
    let near_sq = diff * diff + a2;
    if near_sq == 0.0 {
        return 2.0 * q * r1 / 3.0;
    }
    let d3 = d3_sq.sqrt();
    let near = near_sq.sqrt();
    let kc = near / d3;
    // Lane a is cel(kc, 1, d3², 3d² - D) / d3², stepped analytically.
    let lane_a = Lane::stepped(
        1.0 + kc,
        (q + 3.0 * a2) / d3_sq,
        2.0 * (3.0 * a2 + q * near / (d3 + near)) / d3_sq,
    );
    let value = if diff != 0.0 && a2 != 0.0 {
        let [a, b] = cel_lanes(
            kc,
            [lane_a, Lane::positive(kc, sum * kc / diff.abs(), 1.0, 0.0)],
        );
        d3_sq * a - 3.0 * a2 * b
    } else {
        let [a] = cel_lanes(kc, [lane_a]);
        d3_sq * a
    };
    q / (3.0 * d3) * value
}

/// `V = U1(h) - U1(0)` of [`face_pair_potential`] for `N` radius pairs at once, `N` a multiple
/// of four, `W = 2 N`: each block of four nodes is two groups of moduli (at `d = h` and at
/// `d = 0`) that step as a call of their own for the block would step them, so the values are
/// the same to the bit whatever `N` (all moduli iterated together, as [`face_pairs4`] does for
/// `W`).
#[inline(always)]
fn coincident_sheets<const N: usize, const W: usize>(
    r1: [f64; N],
    r2: [f64; N],
    h: f64,
) -> [f64; N] {
    let a2 = h * h;
    let parked = Lane::stepped(1.0, 0.0, 0.0);
    let (mut kc_h, mut kc_0) = ([1.0; N], [1.0; N]);
    let (mut a_h, mut b_h, mut a_0) = ([parked; N], [parked; N], [parked; N]);
    let (mut scale_h, mut scale_0, mut use_b, mut special) =
        ([0.0; N], [0.0; N], [0.0; N], [f64::NAN; N]);
    for i in 0..N {
        let sum = r1[i] + r2[i];
        let diff = r1[i] - r2[i];
        let q = 4.0 * r1[i] * r2[i];
        // d = h
        let d3_sq = sum * sum + a2;
        let d3 = d3_sq.sqrt();
        let near = (diff * diff + a2).sqrt();
        let k = near / d3;
        kc_h[i] = k;
        a_h[i] = Lane::stepped(
            1.0 + k,
            (q + 3.0 * a2) / d3_sq,
            2.0 * (3.0 * a2 + q * near / (d3 + near)) / d3_sq,
        );
        if diff != 0.0 {
            b_h[i] = Lane::positive(k, sum * k / diff.abs(), 1.0, 0.0);
            use_b[i] = 3.0 * a2;
        }
        scale_h[i] = q / (3.0 * d3);
        // d = 0: the second integral carries a factor d² = 0.
        if diff == 0.0 {
            special[i] = 2.0 * q * r1[i] / 3.0;
        } else {
            let near0 = diff.abs();
            let k0 = near0 / sum;
            kc_0[i] = k0;
            a_0[i] = Lane::stepped(
                1.0 + k0,
                q / (sum * sum),
                2.0 * q * near0 / (sum + near0) / (sum * sum),
            );
        }
        scale_0[i] = q / (3.0 * sum);
    }
    // Node i of block b = i / 4 has its d = h modulus in lane 8b + i % 4 and its d = 0 one four
    // lanes later (the d = 0 group's second lane is parked, as in a call of its own).
    let lane = |i: usize| 8 * (i / 4) + i % 4;
    let mut kc = [0.0; W];
    let (mut first, mut second) = ([parked; W], [parked; W]);
    for i in 0..N {
        (kc[lane(i)], kc[lane(i) + 4]) = (kc_h[i], kc_0[i]);
        (first[lane(i)], first[lane(i) + 4]) = (a_h[i], a_0[i]);
        second[lane(i)] = b_h[i];
    }
    let [x, y] = cel_wide_groups::<W, 2, 4>(kc, [first, second]);
    let mut out = [0.0; N];
    for i in 0..N {
        let (ah, bh, a0) = (x[lane(i)], y[lane(i)], x[lane(i) + 4]);
        let sum = r1[i] + r2[i];
        let d3_sq = sum * sum + a2;
        let u_h = scale_h[i] * (d3_sq * ah - use_b[i] * bh);
        let u_0 = if special[i].is_nan() {
            scale_0[i] * sum * sum * a0
        } else {
            special[i]
        };
        out[i] = u_h - u_0;
    }
    out
}

/// Self-inductance (H) of an air-core coil of `turns` turns spread uniformly over the section
/// `r_inner..r_outer` by `height` (a current sheet when the radii are equal).
///
/// `L = (mu0 N² / (h² w²)) ∫∫ V(ρ1, ρ2) dρ1 dρ2` over the radial build `w`, with
/// `V = U1(h) - U1(0)` the coincident-sheet function of [`face_pair_potential`] (for one sheet,
/// `L = mu0 N² V(R, R, h) / h²`, which is Lorenz's formula). `V` is symmetric with a
/// `δ² ln δ` singularity on the diagonal, so the square is integrated in diagonal coordinates,
/// `2 ∫_0^w (w - u) ∫_0^1 V(s + u, s) dτ du` with `s = r_i + (w - u) τ`, the offset graded as
/// `u = w t³` toward the diagonal and `τ = σ^q` along it, both by Gauss-Legendre. The node counts
/// follow the coil's shape (`n_u` from `h/w`, `n_s` and `q` from `w/r_i`), calibrated against
/// reference values from Neumann's formula (`tests/data/inductance_reference.csv`) to 1e-10;
/// typical coils need 36 to 72 evaluations of `V`. Accuracy: at most 2e-11 relative on the
/// reference coils; very short coils (`h/r` below 1e-2) lose digits to the difference
/// `U1(h) - U1(0)`, about `eps U1(0) / V`.
pub fn coil_self_inductance(r_inner: f64, r_outer: f64, height: f64, turns: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::has_avx512() {
        // SAFETY: `has_avx512` confirmed AVX-512F.
        return unsafe { coil_self_inductance_avx512(r_inner, r_outer, height, turns) };
    }
    #[cfg(target_arch = "x86_64")]
    if crate::simd::has_avx2() {
        // SAFETY: `has_avx2` confirmed AVX2.
        return unsafe { coil_self_inductance_avx2(r_inner, r_outer, height, turns) };
    }
    coil_self_inductance_generic(r_inner, r_outer, height, turns)
}

/// [`coil_self_inductance`] compiled with AVX2 (see [`body_force_avx2`]).
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn coil_self_inductance_avx2(r_inner: f64, r_outer: f64, height: f64, turns: f64) -> f64 {
    coil_self_inductance_generic(r_inner, r_outer, height, turns)
}

/// [`coil_self_inductance`] compiled with AVX-512F (see [`body_force_avx512`]).
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn coil_self_inductance_avx512(r_inner: f64, r_outer: f64, height: f64, turns: f64) -> f64 {
    coil_self_inductance_generic(r_inner, r_outer, height, turns)
}

#[inline(always)]
fn coil_self_inductance_generic(r_inner: f64, r_outer: f64, height: f64, turns: f64) -> f64 {
    let scale = MU0 * turns * turns / (height * height);
    let width = r_outer - r_inner;
    if width == 0.0 {
        let v = face_pair_potential(r_outer, r_outer, height)
            - face_pair_potential(r_outer, r_outer, 0.0);
        return scale * v;
    }
    let n_u = if height >= width {
        12
    } else {
        ((12.0 + 9.0 * (width / height).log10()).ceil() as usize).min(48)
    };
    let (n_s, q) = if r_inner == 0.0 || width > 4.0 * r_inner {
        (
            if width <= 8.0 * r_inner {
                10
            } else if width <= 16.0 * r_inner {
                12
            } else {
                20
            },
            2,
        )
    } else {
        let ratio = width / r_inner;
        let n = [(0.05, 3), (0.2, 4), (0.5, 5), (1.0, 6), (2.0, 7), (4.0, 10)]
            .iter()
            .find(|(limit, _)| ratio <= *limit)
            .map_or(10, |&(_, n)| n);
        (n, 1)
    };
    let (rule_u, rule_s) = (
        crate::quadrature::shared_rule(n_u),
        crate::quadrature::shared_rule(n_s),
    );
    // Every node (offset u, position s, weight) is gathered and evaluated eight at a time, and
    // summed four by four (the order the four-node blocks always had).
    let block = |weight: &[f64], values: &[f64]| (0..4).map(|i| weight[i] * values[i]).sum::<f64>();
    let mut total = 0.0;
    let (mut outer, mut inner, mut weight) = ([0.0; 8], [0.0; 8], [0.0; 8]);
    let mut filled = 0;
    for (t, wt) in rule_u.on_interval(0.0, 1.0) {
        let u = width * t * t * t;
        let du = 3.0 * width * t * t * wt;
        let along = width - u;
        for (sigma, ws) in rule_s.on_interval(0.0, 1.0) {
            let (tau, wtau) = if q == 2 {
                (sigma * sigma, 2.0 * sigma * ws)
            } else {
                (sigma, ws)
            };
            let s = r_inner + along * tau;
            outer[filled] = s + u;
            inner[filled] = s;
            weight[filled] = du * along * wtau;
            filled += 1;
            if filled == 8 {
                let values = coincident_sheets::<8, 16>(outer, inner, height);
                total += block(&weight[..4], &values[..4]);
                total += block(&weight[4..], &values[4..]);
                filled = 0;
            }
        }
    }
    if filled > 0 {
        // Pad the last block of four with copies of its first node at zero weight.
        let start = if filled > 4 { 4 } else { 0 };
        for i in filled..start + 4 {
            (outer[i], inner[i], weight[i]) = (outer[start], inner[start], 0.0);
        }
        if filled > 4 {
            let values = coincident_sheets::<8, 16>(outer, inner, height);
            total += block(&weight[..4], &values[..4]);
            total += block(&weight[4..], &values[4..]);
        } else {
            let (o, n) = (
                [outer[0], outer[1], outer[2], outer[3]],
                [inner[0], inner[1], inner[2], inner[3]],
            );
            let values = coincident_sheets::<4, 8>(o, n, height);
            total += block(&weight[..4], &values);
        }
    }
    scale * 2.0 * total / (width * width)
}

/// `dW/dd`, the derivative of [`face_pair`] with respect to the face separation (m).
///
/// Differentiating the Hankel representation of the disk-disk charge integral gives
/// `dW/dd = (2/mu0) M(R1, R2, d)` with `M` Maxwell's mutual inductance of two loops on the faces'
/// rims ([`loop_mutual_inductance`]); the tests check it against finite differences of `W`.
/// Infinite for touching equal-radius faces (`W ~ d ln d` there).
pub fn face_pair_derivative(r1: f64, r2: f64, d: f64) -> f64 {
    2.0 / MU0 * loop_mutual_inductance(r1, r2, d)
}

/// Mutual inductance (H) of two coaxial circular loops of radii `a`, `b` (m), `d` apart.
///
/// Maxwell's formula `M = mu0 sqrt(ab) [(2/k - k) K - (2/k) E]`, `k² = 4ab / ((a + b)² + d²)`,
/// written as `M = mu0 sqrt(ab) k cel(kc, 1, -1, 1)`, whose first Bulirsch step is done from the
/// geometry (`1 - kc` without cancellation) so that distant loops keep full relative precision
/// (the far limit `mu0 pi a² b² / (2 d³)` is checked in the tests). Coincident loops (`a = b`,
/// `d = 0`) have infinite mutual inductance.
pub fn loop_mutual_inductance(a: f64, b: f64, d: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    let sum_sq = (a + b) * (a + b) + d * d;
    let diff = a - b;
    let near_sq = diff * diff + d * d;
    if near_sq == 0.0 {
        return f64::INFINITY;
    }
    let k = (4.0 * a * b / sum_sq).sqrt();
    let kc = (near_sq / sum_sq).sqrt();
    let one_minus_kc = 4.0 * a * b / sum_sq / (1.0 + kc);
    let (c, _) = crate::elliptic::cel_p1_cos2_minus_sin2(kc, one_minus_kc, 1.0, 1.0, 1.0);
    -MU0 * (a * b).sqrt() * k * c
}

#[cfg(test)]
#[path = "force_tests.rs"]
mod tests;
