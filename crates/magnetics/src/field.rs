//! The magnetic flux density of axially polarized cylinders, solenoids, rings and thick coils.
//!
//! # Formula
//! Derby and Olbert, "Cylindrical magnets and ideal solenoids", Am. J. Phys. 78 (2010) 229;
//! thesis eqs 5.1-5.8. For a cylinder of radius `a`, half-height `b`, polarization `J` (a magnet;
//! an ideal solenoid of `N` turns, length `2b`, current `I` has `J = mu0 N I / (2b)`), centred at
//! the origin, at the point `(r, z)`:
//!
//! ```text
//! B_r = B0 [α+ C(k+, 1, 1, -1) - α- C(k-, 1, 1, -1)]
//! B_z = B0 a/(a + r) [β+ C(k+, γ², 1, γ) - β- C(k-, γ², 1, γ)]
//! B0 = J/pi,  z± = z ± b,  α± = a / sqrt(z±² + (r + a)²),  β± = z± / sqrt(z±² + (r + a)²),
//! γ = (a - r)/(a + r),  k± = sqrt(z±² + (a - r)²) / sqrt(z±² + (r + a)²)
//! ```
//!
//! with `C = cel` ([`crate::elliptic`]). The thesis's eq 5.2 prints `B0/(a + r)`: the factor `a`
//! is missing there (it is needed for the on-axis limit, which the tests check).
//!
//! # Evaluation
//! Each end face costs one AGM iteration that yields both of its integrals (the square roots are
//! shared; only the divisions are per integral). Near the axis `C(k, 1, 1, -1) = O(r)` and
//! Bulirsch's first step would form it by cancellation; that step is done analytically from
//! `1 - k = (4 a r / (z² + (a + r)²)) / (1 + k)`, so `B_r` keeps full relative precision down to
//! `r = 0`, where it is exactly zero. Far away (distance above [`FAR_FIELD_RADII`] times the
//! bounding radius `sqrt(a² + b²)`) the two faces' terms cancel to many digits, and the field is
//! summed instead from the exterior multipole expansion of the face charges (odd orders only),
//! carried until the terms fall below `1e-17` of the sum.
//!
//! # Singular geometry
//! - On the side surface `r = a` (where `γ = 0` and `C` has `p = 0, s = 0`) the value is the mean
//!   of the limits from inside and outside: `B_r` is continuous there and `B_z` jumps by `J`.
//! - On an edge circle (`r = a`, `z = ±b`) the field is singular. Policy: `B_r` is the infinity of
//!   the sign of its logarithmic divergence (`+sign(J)` at the top edge), and `B_z` is its finite
//!   limit along the face plane. The CLI reports such points explicitly.
//! - A zero radius or height gives zero field; a negative or non-finite one gives NaN (the body
//!   types in [`crate::force`] validate user input before it gets here).
//!
//! # Accuracy
//! Relative error at most `1e-13` of `|B|` against the same formula evaluated in mpmath at 60
//! digits (`tests/data/field_cylinder.csv`), at points `1e-9` radius from the axis, `1e-6` radius
//! from the faces and side surface, and out to `1e4` radii.

use crate::elliptic::{cel_p1_cos2_minus_sin2, cel_pairs_wide, Lane};
use crate::quadrature::GaussLegendre;
use crate::{Body, MU0};
use core::f64::consts::FRAC_1_PI;

/// Beyond this many bounding radii the field is summed from its multipole expansion.
pub const FAR_FIELD_RADII: f64 = 4.0;

/// `(B_r, B_z)` in tesla of a solid cylinder with axial polarization `polarization` (T), radius
/// `radius` (m) and height `height` (m), centred at the origin, at radius `r` and height `z` (m).
///
/// `r` is a radial distance; a negative `r` is read as the point at `|r|` on the opposite side
/// of the axis, so `B_r` changes sign (a Cartesian component along the line through the axis).
#[inline]
pub fn cylinder_field(radius: f64, height: f64, polarization: f64, r: f64, z: f64) -> (f64, f64) {
    if !(radius > 0.0 && height > 0.0) {
        return if radius == 0.0 || height == 0.0 {
            (0.0, 0.0)
        } else {
            (f64::NAN, f64::NAN)
        };
    }
    let (br, bz) = unit_cylinder_field(radius, 0.5 * height, r.abs(), z);
    let br = if r < 0.0 { -br } else { br };
    (polarization * br, polarization * bz)
}

/// [`cylinder_field`] at many points: `(br[i], bz[i])` at `(r[i], z[i])`.
///
/// The same values as the point-by-point kernel to a few ulps, several times faster per point:
/// on CPUs with AVX-512 (detected at run time) 32 points are evaluated together, both faces of
/// each and both integrals of each face sharing one vectorized Landen iteration
/// (`field_avx512`); far-field points, points on an edge circle, and the remainder use
/// [`cylinder_field`].
///
/// # Panics
/// If the slices do not all have the same length.
pub fn cylinder_field_batch(
    radius: f64,
    height: f64,
    polarization: f64,
    r: &[f64],
    z: &[f64],
    br: &mut [f64],
    bz: &mut [f64],
) {
    let n = r.len();
    assert!(
        z.len() == n && br.len() == n && bz.len() == n,
        "cylinder_field_batch: all slices must have the same length"
    );
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    {
        if radius > 0.0 && height > 0.0 && std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F, checked just above; the lengths are equal.
            done = unsafe { crate::field_avx512::field_chunks(radius, 0.5 * height, r, z, br, bz) };
            for i in 0..done {
                br[i] *= polarization;
                bz[i] *= polarization;
            }
        }
    }
    for i in done..n {
        (br[i], bz[i]) = cylinder_field(radius, height, polarization, r[i], z[i]);
    }
}

/// `(B_r, B_z)` of an ideal solenoid (a current sheet) of `turns` turns carrying `current` (A),
/// radius `radius` and length `length`, centred at the origin.
#[inline]
pub fn solenoid_field(
    radius: f64,
    length: f64,
    turns: f64,
    current: f64,
    r: f64,
    z: f64,
) -> (f64, f64) {
    cylinder_field(radius, length, MU0 * turns * current / length, r, z)
}

/// `(B_r, B_z)` of an axially polarized ring magnet: the cylinder of radius `r_outer` minus the
/// cylinder of radius `r_inner`, both of height `height`, centred at the origin.
#[inline]
pub fn ring_field(
    r_inner: f64,
    r_outer: f64,
    height: f64,
    polarization: f64,
    r: f64,
    z: f64,
) -> (f64, f64) {
    let (bro, bzo) = cylinder_field(r_outer, height, polarization, r, z);
    if r_inner == 0.0 {
        return (bro, bzo);
    }
    let (bri, bzi) = cylinder_field(r_inner, height, polarization, r, z);
    (bro - bri, bzo - bzi)
}

/// `(B_r, B_z)` of a thick coil: `turns` turns spread uniformly over the rectangular section
/// `r_inner..r_outer` by `height`, carrying `current`, centred at the origin.
///
/// The coil is the radial integral of thin sheets, each an ideal solenoid with
/// `J = mu0 N I / (h (r_outer - r_inner))` per unit radius, integrated by the Gauss-Legendre
/// `rule`. When the point lies inside the winding's radial range the integral is split at `r`,
/// where the sheets' `B_z` jumps, so the rule only ever sees a smooth integrand.
pub fn thick_coil_field(
    r_inner: f64,
    r_outer: f64,
    height: f64,
    turns: f64,
    current: f64,
    r: f64,
    z: f64,
    rule: &GaussLegendre,
) -> (f64, f64) {
    let width = r_outer - r_inner;
    if width == 0.0 {
        return solenoid_field(r_outer, height, turns, current, r, z);
    }
    let density = MU0 * turns * current / (height * width);
    let rho = r.abs();
    let mut sum = (0.0, 0.0);
    let mut add_span = |a: f64, b: f64| {
        for (x, w) in rule.on_interval(a, b) {
            let (br, bz) = cylinder_field(x, height, 1.0, rho, z);
            sum.0 += w * br;
            sum.1 += w * bz;
        }
    };
    if rho > r_inner && rho < r_outer {
        add_span(r_inner, rho);
        add_span(rho, r_outer);
    } else {
        add_span(r_inner, r_outer);
    }
    let br = if r < 0.0 { -sum.0 } else { sum.0 };
    (density * br, density * sum.1)
}

/// `(B_r, B_z)` of a [`Body`] (a ring or solid magnet, or a thin or thick coil, centred at its
/// `z_center`) at `(r, z)`; thick coils use the Gauss-Legendre `rule` for their radial integral.
pub fn body_field(body: &Body, r: f64, z: f64, rule: &GaussLegendre) -> (f64, f64) {
    match *body {
        Body::Magnet(m) => ring_field(
            m.r_inner,
            m.r_outer,
            m.height,
            m.polarization,
            r,
            z - m.z_center,
        ),
        Body::Coil(c) => thick_coil_field(
            c.r_inner,
            c.r_outer,
            c.height,
            c.turns,
            c.current,
            r,
            z - c.z_center,
            rule,
        ),
    }
}

/// Field of the unit-polarization cylinder `a`, half-height `b` at `r >= 0`.
#[inline]
fn unit_cylinder_field(a: f64, b: f64, r: f64, z: f64) -> (f64, f64) {
    let bounding_sq = a * a + b * b;
    let distance_sq = r * r + z * z;
    if distance_sq > FAR_FIELD_RADII * FAR_FIELD_RADII * bounding_sq {
        return multipole_field(a, b, r, z);
    }
    let faces = [z + b, z - b];
    let sum = a + r;
    let diff = a - r;
    let mut kc = [1.0; 2];
    let mut alpha = [0.0; 2];
    let mut beta = [0.0; 2];
    let mut lane_r = [Lane::stepped(1.0, 0.0, 0.0); 2];
    let mut lane_z = [Lane::stepped(1.0, 0.0, 0.0); 2];
    // On the side surface γ = 0: C(k, 0, 1, 0) = K(k) = C(k, 1, 1, 1), the mean of both sides.
    let gamma = diff / sum;
    let (q, s) = if gamma == 0.0 {
        (1.0, 1.0)
    } else {
        (gamma.abs(), gamma)
    };
    let inv_q = 1.0 / q;
    for i in 0..2 {
        let zf = faces[i];
        let sum_sq = zf * zf + sum * sum;
        let diff_sq = zf * zf + diff * diff;
        if diff_sq == 0.0 {
            return edge_field(a, b, r, z);
        }
        let inv_den = 1.0 / sum_sq.sqrt();
        alpha[i] = a * inv_den;
        beta[i] = zf * inv_den;
        let k = diff_sq.sqrt() * inv_den;
        kc[i] = k;
        // The p = 1 integral's first Landen step from the geometry: 1 - kc without cancellation.
        let one_minus_kc = 4.0 * a * r / (sum_sq * (1.0 + k));
        lane_r[i] = Lane::stepped(1.0 + k, 0.0, -2.0 * one_minus_kc);
        lane_z[i] = Lane::positive_with_reciprocal(k, q, inv_q, 1.0, s);
    }
    let (c_r, c_z) = cel_pairs_wide(kc, lane_r, lane_z);
    let br = FRAC_1_PI * (alpha[0] * c_r[0] - alpha[1] * c_r[1]);
    let bz = FRAC_1_PI * a / sum * (beta[0] * c_z[0] - beta[1] * c_z[1]);
    (br, bz)
}

/// The field at a point on an edge circle (see the module's singular-geometry policy), face by
/// face.
#[cold]
fn edge_field(a: f64, b: f64, r: f64, z: f64) -> (f64, f64) {
    let (r_plus, z_plus) = face_terms(a, r, z + b);
    let (r_minus, z_minus) = face_terms(a, r, z - b);
    (
        FRAC_1_PI * (r_plus - r_minus),
        FRAC_1_PI * a / (a + r) * (z_plus - z_minus),
    )
}

/// One end face's contribution `(α C(k, 1, 1, -1), β C(k, γ², 1, γ))` at axial offset `zf`.
#[inline(always)]
fn face_terms(a: f64, r: f64, zf: f64) -> (f64, f64) {
    let sum_sq = zf * zf + (a + r) * (a + r);
    let diff = a - r;
    let diff_sq = zf * zf + diff * diff;
    let den = sum_sq.sqrt();
    let alpha = a / den;
    if diff_sq == 0.0 {
        // On an edge circle: C(0, 1, 1, -1) diverges to -∞; β = 0 there and the face term of
        // B_z takes its limit along the face plane, 0.
        return (f64::NEG_INFINITY, 0.0);
    }
    let kc = diff_sq.sqrt() / den;
    let one_minus_kc = 4.0 * a * r / sum_sq / (1.0 + kc);
    let beta = zf / den;
    let gamma = diff / (a + r);
    // On the side surface γ = 0: C(k, 0, 1, 0) = K(k) = C(k, 1, 1, 1), the mean of both sides.
    let (q, s) = if gamma == 0.0 {
        (1.0, 1.0)
    } else {
        (gamma.abs(), gamma)
    };
    let (c_r, c_z) = cel_p1_cos2_minus_sin2(kc, one_minus_kc, q, 1.0, s);
    (alpha * c_r, beta * c_z)
}

/// Exterior multipole expansion of the unit-polarization cylinder (valid beyond its bounding
/// sphere; used beyond [`FAR_FIELD_RADII`] of it).
///
/// With the axial moments `q_l` of [`crate::moments`] (odd `l` only) and
/// `A_l = mu0 q_l / (4 pi)`, the scalar potential is `Σ A_l P_l(cos θ) / R^(l+1)` and
/// `B_z = Σ A_l (l + 1) P_{l+1}(cos θ) / R^(l+2)`, `B_r = Σ A_l sin θ P'_{l+1}(cos θ) / R^(l+2)`,
/// summed until a term's bound falls below `1e-17` of the sum.
fn multipole_field(a: f64, b: f64, r: f64, z: f64) -> (f64, f64) {
    let distance = (r * r + z * z).sqrt();
    let bound = (a * a + b * b).sqrt();
    let moments =
        crate::moments::cylinder_moments(a, b, bound, crate::moments::orders_for(bound / distance));
    let u = z / distance;
    let sin_theta = r / distance;
    let ratio = bound / distance;
    let ratio_sq = ratio * ratio;
    let mut scale = ratio * ratio_sq * 0.25 * FRAC_1_PI; // (bound/R)^(l+2) / (4 pi), l = 1
                                                         // Legendre P_j(u) and P'_j(u) for j = l + 1, advanced by the three-term recurrence.
    let (mut p_prev, mut p_cur) = (1.0, u); // P_0, P_1
    let (mut dp_prev, mut dp_cur) = (0.0, 1.0); // P'_0, P'_1
    let mut j = 1usize;
    let (mut br, mut bz) = (0.0, 0.0);
    for (i, &moment) in moments.iter().enumerate() {
        let l = 2 * i + 1;
        while j < l + 1 {
            let jf = j as f64;
            let p_next = ((2.0 * jf + 1.0) * u * p_cur - jf * p_prev) / (jf + 1.0);
            let dp_next = dp_prev + (2.0 * jf + 1.0) * p_cur;
            (p_prev, p_cur) = (p_cur, p_next);
            (dp_prev, dp_cur) = (dp_cur, dp_next);
            j += 1;
        }
        bz += moment * (l as f64 + 1.0) * p_cur * scale;
        br += moment * sin_theta * dp_cur * scale;
        let bound_next = moment.abs() * (l as f64 + 3.0) * (l as f64 + 3.0) * scale * ratio_sq;
        if bound_next <= 1e-17 * (bz.abs() + br.abs()) {
            break;
        }
        scale *= ratio_sq;
    }
    (br, bz)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on_axis(a: f64, b: f64, j: f64, z: f64) -> f64 {
        0.5 * j
            * ((z + b) / ((z + b).powi(2) + a * a).sqrt()
                - (z - b) / ((z - b).powi(2) + a * a).sqrt())
    }

    #[test]
    fn axis_limit_and_exact_zero_radial_field() {
        for &z in &[0.0, 0.003, 0.0049, 0.02, -0.011] {
            let (br, bz) = cylinder_field(0.01, 0.01, 1.3, 0.0, z);
            assert_eq!(br, 0.0);
            let want = on_axis(0.01, 0.005, 1.3, z);
            assert!(
                (bz - want).abs() <= 2e-15 * want.abs(),
                "z={z}: {bz} vs {want}"
            );
        }
    }

    #[test]
    fn multipole_and_direct_agree_at_the_switch() {
        let (a, h) = (0.01f64, 0.02f64);
        let bound = (a * a + 0.25 * h * h).sqrt();
        for &angle in &[0.1f64, 0.7, 1.3, 1.5707] {
            let dist = FAR_FIELD_RADII * bound;
            let (r, z) = (dist * angle.sin(), dist * angle.cos());
            let direct = unit_cylinder_field(a, 0.5 * h, r * 0.999_999, z * 0.999_999);
            let series = multipole_field(a, 0.5 * h, r * 1.000_001, z * 1.000_001);
            let mag = direct.0.hypot(direct.1);
            assert!(
                (direct.0 - series.0).abs() < 1e-5 * mag,
                "{direct:?} {series:?}"
            );
            assert!(
                (direct.1 - series.1).abs() < 1e-5 * mag,
                "{direct:?} {series:?}"
            );
        }
    }

    #[test]
    fn side_surface_is_the_mean_of_both_sides() {
        let (a, h, j) = (0.01, 0.02, 1.0);
        let inside = cylinder_field(a, h, j, a * (1.0 - 1e-12), 0.002);
        let outside = cylinder_field(a, h, j, a * (1.0 + 1e-12), 0.002);
        let on = cylinder_field(a, h, j, a, 0.002);
        assert!((on.1 - 0.5 * (inside.1 + outside.1)).abs() < 1e-9);
        assert!(
            (inside.1 - outside.1 - j).abs() < 1e-9,
            "jump {}",
            inside.1 - outside.1
        );
        assert!((on.0 - inside.0).abs() < 1e-9);
    }

    #[test]
    fn edge_policy() {
        let (br, bz) = cylinder_field(0.01, 0.02, 1.0, 0.01, 0.01);
        assert_eq!(br, f64::INFINITY);
        assert!(bz.is_finite());
        let (br, _) = cylinder_field(0.01, 0.02, 1.0, 0.01, -0.01);
        assert_eq!(br, f64::NEG_INFINITY);
    }
}
