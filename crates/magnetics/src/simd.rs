//! The run-time choice of SIMD path for the batch kernels ([`cel_batch`](crate::elliptic::cel_batch),
//! [`cylinder_field_batch`](crate::field::cylinder_field_batch)) and the scalar
//! [`cel`](crate::elliptic::cel).
//!
//! # Paths
//! - [`SimdPath::Avx512`] (x86-64 with AVX-512F): the hand-written AVX-512 bodies, eight lanes per
//!   register, square roots and reciprocals partly from the hardware's fourteen-bit estimates
//!   refined by Newton's method on the FMA units;
//! - [`SimdPath::Avx2`] (x86-64 with AVX2 and FMA): the portable chunk code compiled a second
//!   time with AVX2 and FMA enabled (`#[target_feature]`), so that the compiler vectorizes it four
//!   lanes wide and fuses the multiply-adds the kernels ask for;
//! - [`SimdPath::Portable`]: the same chunk code for the build's baseline target (SSE2 on
//!   x86-64; on aarch64 NEON is part of the baseline, so this path is NEON-vectorized there).
//!
//! No SIMD crate is used: the AVX2 and portable paths are one body of ordinary Rust, marked
//! `#[inline(always)]` and instantiated under two sets of target features, which is all that
//! `multiversion` would generate, and a rewrite in `pulp`'s vocabulary would have changed the
//! kernels' operations (and so their tested bits) without making them faster.
//!
//! # Choice
//! The path is chosen once per process ([`simd_path`]): the best the CPU supports, unless the
//! environment variable [`SIMD_ENV`] (`HEVIS_SIMD=portable|avx2|avx512`) names one. A value
//! that is not a path, or a path this CPU lacks, is never used: the best supported path is taken
//! instead and one line saying so goes to standard error ([`path_from_env`] gives the error
//! itself, for programs that would rather stop). The `_on` functions
//! ([`cel_on`](crate::elliptic::cel_on), [`cel_batch_on`](crate::elliptic::cel_batch_on),
//! [`cylinder_field_batch_on`](crate::field::cylinder_field_batch_on)) take a path explicitly,
//! which is how the tests run every reference on every path the machine has.
//!
//! # Bits
//! The paths agree to a few ulps, not to the bit: the AVX2 and AVX-512 paths fuse multiply-adds
//! that the portable one rounds twice, and the AVX-512 path's refined estimates round
//! differently from the divider. The kernels the device models and sweeps run (the face-pair
//! sums of [`crate::force`], the field kernels behind them) contain no fused or estimated
//! operation, so every sweep gives the same bits on every path and every CPU: on the AVX2 and
//! AVX-512 paths they run a build compiled with AVX2 but not FMA, wider vectors for the same
//! operations.

use std::fmt;
use std::str::FromStr;
use std::sync::OnceLock;
use thiserror::Error;

/// The environment variable that forces a SIMD path: `portable`, `avx2` or `avx512`.
pub const SIMD_ENV: &str = "HEVIS_SIMD";

/// One SIMD path of the batch kernels (see the [module documentation](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SimdPath {
    /// The build's baseline target, compiler-vectorized (SSE2 on x86-64, NEON on aarch64).
    Portable,
    /// AVX2 and FMA (x86-64).
    Avx2,
    /// AVX-512F, with AVX2 and FMA (x86-64).
    Avx512,
}

/// A SIMD path that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SimdError {
    /// A name that is not a path.
    #[error("unknown SIMD path {0:?}: expected portable, avx2 or avx512")]
    Unknown(String),
    /// A path this CPU does not support.
    #[error("SIMD path {path} is not supported by this CPU (supported: {supported})")]
    Unsupported {
        /// The path asked for.
        path: SimdPath,
        /// The paths this CPU supports, comma-separated.
        supported: String,
    },
}

impl SimdPath {
    /// Every path, slowest first.
    pub const ALL: [SimdPath; 3] = [SimdPath::Portable, SimdPath::Avx2, SimdPath::Avx512];

    /// The path's name, as [`SIMD_ENV`] takes it.
    pub fn name(self) -> &'static str {
        match self {
            SimdPath::Portable => "portable",
            SimdPath::Avx2 => "avx2",
            SimdPath::Avx512 => "avx512",
        }
    }

    /// Whether this CPU can run the path.
    pub fn is_supported(self) -> bool {
        match self {
            SimdPath::Portable => true,
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx512 => {
                SimdPath::Avx2.is_supported() && std::arch::is_x86_feature_detected!("avx512f")
            }
            #[cfg(not(target_arch = "x86_64"))]
            SimdPath::Avx2 | SimdPath::Avx512 => false,
        }
    }

    /// The paths this CPU supports, slowest first.
    pub fn supported() -> Vec<SimdPath> {
        SimdPath::ALL
            .into_iter()
            .filter(|p| p.is_supported())
            .collect()
    }

    /// The fastest path this CPU supports.
    pub fn best() -> SimdPath {
        SimdPath::supported().pop().unwrap_or(SimdPath::Portable)
    }

    /// `Ok(self)` if this CPU supports the path, the error naming the supported ones otherwise.
    pub fn check(self) -> Result<SimdPath, SimdError> {
        if self.is_supported() {
            Ok(self)
        } else {
            let names: Vec<_> = SimdPath::supported().iter().map(|p| p.name()).collect();
            Err(SimdError::Unsupported {
                path: self,
                supported: names.join(", "),
            })
        }
    }
}

impl fmt::Display for SimdPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SimdPath {
    type Err = SimdError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SimdPath::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| SimdError::Unknown(s.to_string()))
    }
}

/// The path [`SIMD_ENV`] asks for, checked against this CPU: `Ok(None)` when the variable is
/// unset or empty.
pub fn path_from_env() -> Result<Option<SimdPath>, SimdError> {
    match std::env::var(SIMD_ENV) {
        Ok(v) if !v.trim().is_empty() => v.parse::<SimdPath>()?.check().map(Some),
        Ok(_) => Ok(None),
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(std::env::VarError::NotUnicode(v)) => {
            Err(SimdError::Unknown(v.to_string_lossy().into_owned()))
        }
    }
}

/// The process's path: [`SIMD_ENV`]'s if it names a supported one, the best supported one
/// otherwise (with one line on standard error when the variable was set but unusable). Chosen
/// on the first call and fixed from then on.
pub fn simd_path() -> SimdPath {
    static PATH: OnceLock<SimdPath> = OnceLock::new();
    *PATH.get_or_init(|| match path_from_env() {
        Ok(Some(path)) => path,
        Ok(None) => SimdPath::best(),
        Err(e) => {
            let best = SimdPath::best();
            eprintln!("hevis: {SIMD_ENV}: {e}; using {best}");
            best
        }
    })
}

/// Whether the process's path has AVX2 (the AVX2 and AVX-512 paths): the force kernels then run
/// their AVX2 build, which performs the same operations as the portable one (no fused
/// multiply-add), four lanes wide instead of two.
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) fn has_avx2() -> bool {
    simd_path() != SimdPath::Portable
}

/// Whether the process's path is AVX-512: the force kernels then run their AVX-512F build, the
/// same operations again, eight lanes wide.
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) fn has_avx512() -> bool {
    simd_path() == SimdPath::Avx512
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_names_are_refused() {
        for p in SimdPath::ALL {
            assert_eq!(p.name().parse::<SimdPath>(), Ok(p));
            assert_eq!(p.to_string(), p.name());
        }
        assert_eq!(
            "sse9".parse::<SimdPath>(),
            Err(SimdError::Unknown("sse9".into()))
        );
        assert!(SimdPath::Portable.is_supported());
        assert!(SimdPath::best().is_supported());
        assert!(simd_path().is_supported());
    }
}
