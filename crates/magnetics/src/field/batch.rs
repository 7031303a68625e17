//! [`cylinder_field_batch`], the cylinder's field at many points: the run-time dispatch (see
//! [`crate::simd`]) to the AVX-512 body (`field::avx512`), to the chunk code (`field::chunks`)
//! compiled for AVX2 and FMA or for the portable baseline, and the scalar [`cylinder_field`] for
//! every point those do not take.

use super::cylinder::cylinder_field;
use crate::simd::{simd_path, SimdError, SimdPath};

/// [`cylinder_field`] at many points: `(br[i], bz[i])` at `(r[i], z[i])`.
///
/// The same values as the point-by-point kernel to a few ulps, several times faster per point,
/// on the process's SIMD path ([`simd_path`]): on AVX-512, 32 points are evaluated together,
/// both faces of each and both integrals of each face sharing one vectorized Landen iteration
/// (`field::avx512`); on AVX2 and on the portable path, eight points together through the same
/// iteration vectorized by the compiler (`field::chunks`). Far-field points, points on an edge
/// circle, and the remainder use [`cylinder_field`].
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
    // SAFETY: `simd_path` returns only paths this CPU supports.
    unsafe { field_batch_path(simd_path(), radius, height, polarization, r, z, br, bz) }
}

/// [`cylinder_field_batch`] on the given SIMD path; an error if this CPU does not support it.
///
/// # Panics
/// If the slices do not all have the same length.
#[allow(clippy::too_many_arguments)]
pub fn cylinder_field_batch_on(
    path: SimdPath,
    radius: f64,
    height: f64,
    polarization: f64,
    r: &[f64],
    z: &[f64],
    br: &mut [f64],
    bz: &mut [f64],
) -> Result<(), SimdError> {
    let path = path.check()?;
    // SAFETY: `check` confirmed that this CPU supports the path.
    unsafe { field_batch_path(path, radius, height, polarization, r, z, br, bz) };
    Ok(())
}

/// [`cylinder_field_batch`] on `path`.
///
/// # Safety
/// The CPU must support `path`.
#[allow(clippy::too_many_arguments)]
unsafe fn field_batch_path(
    path: SimdPath,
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
    if radius > 0.0 && height > 0.0 && radius.is_finite() && height.is_finite() {
        let b = 0.5 * height;
        done = match path {
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx512 => {
                // SAFETY: the caller guarantees AVX-512F; the lengths are equal.
                let done = unsafe { super::avx512::field_chunks(radius, b, r, z, br, bz) };
                for i in 0..done {
                    br[i] *= polarization;
                    bz[i] *= polarization;
                }
                done
            }
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the caller guarantees AVX2 and FMA.
            SimdPath::Avx2 => unsafe { field_chunks_avx2(radius, b, polarization, r, z, br, bz) },
            _ => super::chunks::field_chunks(radius, b, polarization, r, z, br, bz),
        };
    }
    for i in done..n {
        (br[i], bz[i]) = cylinder_field(radius, height, polarization, r[i], z[i]);
    }
}

/// The chunk code compiled with AVX2 and FMA.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn field_chunks_avx2(
    radius: f64,
    b: f64,
    polarization: f64,
    r: &[f64],
    z: &[f64],
    br: &mut [f64],
    bz: &mut [f64],
) -> usize {
    super::chunks::field_chunks(radius, b, polarization, r, z, br, bz)
}
