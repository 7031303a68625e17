//! The chunk code of [`crate::field::cylinder_field_batch`]'s AVX2 and portable paths: eight
//! field points at a time, both end faces of each, the sixteen face moduli carried in lockstep
//! through one Landen iteration ([`cel_wide`]) that the compiler vectorizes across them.
//!
//! The arithmetic is the scalar kernel's (`field::cylinder`), operation for operation, with
//! selects in place of its branches: the `p = 1` integral's first step from the geometry (so that
//! `B_r` keeps its relative precision down to the axis), `γ = 0` on the side surface read as the
//! mean of both sides. Points in the far field (multipole series), on an edge circle, or with a
//! non-finite coordinate are parked on a harmless point and then evaluated by the scalar kernel.

use super::cylinder::{cylinder_field, FAR_FIELD_RADII};
use crate::elliptic::{cel_wide, Lane};
use core::f64::consts::FRAC_1_PI;

/// Field points per chunk.
const POINTS: usize = 8;
/// Face moduli per chunk: two faces per point, face `f` of point `i` at `f * POINTS + i`.
const MODULI: usize = 2 * POINTS;

/// `(B_r, B_z)` of the cylinder `radius`, half-height `b`, polarization `polarization` at whole
/// chunks of points; returns how many leading points were done (the caller does the rest).
/// `radius` and `b` must be positive and finite.
#[inline(always)]
pub(super) fn field_chunks(
    radius: f64,
    b: f64,
    polarization: f64,
    r: &[f64],
    z: &[f64],
    br: &mut [f64],
    bz: &mut [f64],
) -> usize {
    let a = radius;
    let whole = r.len() / POINTS * POINTS;
    let far_sq = FAR_FIELD_RADII * FAR_FIELD_RADII * (a * a + b * b);
    for at in (0..whole).step_by(POINTS) {
        let rs: &[f64; POINTS] = r[at..at + POINTS].try_into().expect("a chunk of POINTS");
        let zs: &[f64; POINTS] = z[at..at + POINTS].try_into().expect("a chunk of POINTS");
        let mut direct = [true; POINTS];
        let mut rr = [0.0; POINTS];
        let mut zz = [0.0; POINTS];
        for i in 0..POINTS {
            let (x, y) = (rs[i].abs(), zs[i]);
            let mut ok = x * x + y * y <= far_sq;
            for zf in [y + b, y - b] {
                let d = a - x;
                ok &= zf * zf + d * d != 0.0;
            }
            direct[i] = ok;
            // A parked point: the centre of the cylinder's mid-plane radius, always regular.
            (rr[i], zz[i]) = if ok { (x, y) } else { (0.5 * a, 0.0) };
        }
        let mut kc = [1.0; MODULI];
        let mut alpha = [0.0; MODULI];
        let mut beta = [0.0; MODULI];
        let mut lane_r = [Lane::stepped(1.0, 0.0, 0.0); MODULI];
        let mut lane_z = [Lane::stepped(1.0, 0.0, 0.0); MODULI];
        let mut sum = [0.0; POINTS];
        for i in 0..POINTS {
            let x = rr[i];
            sum[i] = a + x;
            let diff = a - x;
            let gamma = diff / sum[i];
            let side = gamma == 0.0;
            let q = if side { 1.0 } else { gamma.abs() };
            let s = if side { 1.0 } else { gamma };
            let inv_q = 1.0 / q;
            for (f, zf) in [zz[i] + b, zz[i] - b].into_iter().enumerate() {
                let j = f * POINTS + i;
                let sum_sq = zf * zf + sum[i] * sum[i];
                let diff_sq = zf * zf + diff * diff;
                let inv_den = 1.0 / sum_sq.sqrt();
                alpha[j] = a * inv_den;
                beta[j] = zf * inv_den;
                let k = diff_sq.sqrt() * inv_den;
                kc[j] = k;
                let one_minus_kc = 4.0 * a * x / (sum_sq * (1.0 + k));
                lane_r[j] = Lane::stepped(1.0 + k, 0.0, -2.0 * one_minus_kc);
                lane_z[j] = Lane::positive_with_reciprocal(k, q, inv_q, 1.0, s);
            }
        }
        let [c_r, c_z] = cel_wide(kc, [lane_r, lane_z]);
        for i in 0..POINTS {
            let (top, bottom) = (i, POINTS + i);
            let radial = FRAC_1_PI * (alpha[top] * c_r[top] - alpha[bottom] * c_r[bottom]);
            let axial =
                FRAC_1_PI * a / sum[i] * (beta[top] * c_z[top] - beta[bottom] * c_z[bottom]);
            let radial = if rs[i] < 0.0 { -radial } else { radial };
            br[at + i] = polarization * radial;
            bz[at + i] = polarization * axial;
        }
        for i in 0..POINTS {
            if !direct[i] {
                (br[at + i], bz[at + i]) =
                    cylinder_field(radius, 2.0 * b, polarization, r[at + i], z[at + i]);
            }
        }
    }
    whole
}
