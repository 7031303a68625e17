//! The scrambled Sobol sequence a sensitivity study draws its base samples from.
//!
//! Sobol's sequence in base 2 with Joe and Kuo's D6 direction numbers (the `sobol` crate's
//! tables), randomised as scipy's `qmc.Sobol(scramble=True)` is: a random linear matrix
//! scramble of each dimension's direction numbers (Matoušek 1998: a lower-triangular binary
//! matrix with a unit diagonal, so each digit of a coordinate becomes its XOR with a random
//! choice of the digits before it) followed by a random digital shift. Both keep the
//! sequence's (t, s) net structure, so every block of `2^m` points from index 0 still fills
//! each dimension's `2^m` equal intervals once, and they remove the sequence's point at the
//! origin and its alignment between dimensions. Point `i` is read from the Gray code of `i`
//! (the first `2^m` points are the same set as in natural order), with 64-bit digits of which
//! the top 53 make the coordinate in `[0, 1)`. The randomisation is a function of the seed and
//! the dimension alone.

use sobol::params::JoeKuoD6;

/// Dimensions the direction-number tables provide.
pub const MAX_DIMS: usize = 1000;

/// A scrambled Sobol sequence of `dims` dimensions.
pub struct ScrambledSobol {
    /// Each dimension's scrambled direction numbers, most significant digit at bit 63.
    directions: Vec<[u64; 64]>,
    /// Each dimension's digital shift.
    shifts: Vec<u64>,
}

/// SplitMix64's finalizer.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A hash of `(seed, a, b)` to 64 bits.
pub(crate) fn hash3(seed: u64, a: u64, b: u64) -> u64 {
    mix(
        mix(mix(seed ^ 0x9E37_79B9_7F4A_7C15).wrapping_add(a) ^ 0xD1B5_4A32_D192_ED03)
            .wrapping_add(b),
    )
}

/// The top 53 bits of `x` as a number in `[0, 1)`.
pub(crate) fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

impl ScrambledSobol {
    /// The sequence in `dims` dimensions (1..=[`MAX_DIMS`]) randomised by `seed`.
    pub fn new(dims: usize, seed: u64) -> ScrambledSobol {
        assert!((1..=MAX_DIMS).contains(&dims), "1 to {MAX_DIMS} dimensions");
        let params = JoeKuoD6::standard();
        let raw = sobol::Sobol::<f64>::init_direction_vals::<u32>(dims, 64, &params);
        let mut directions = Vec::with_capacity(dims);
        let mut shifts = Vec::with_capacity(dims);
        for (d, v) in raw.iter().enumerate() {
            // Row r of the lower-triangular matrix gives output digit r (bit 63 - r): its own
            // input digit and random ones of the digits before it.
            let rows: Vec<u64> = (0..64u64)
                .map(|r| {
                    let above = if r == 0 { 0 } else { !0u64 << (64 - r) };
                    (1u64 << (63 - r)) | (hash3(seed, d as u64, 0x4C4D_5300 + r) & above)
                })
                .collect();
            let mut scrambled = [0u64; 64];
            for (j, &vj) in v.iter().enumerate().take(64) {
                let mut out = 0u64;
                for (r, &row) in rows.iter().enumerate() {
                    out |= (((row & vj).count_ones() as u64) & 1) << (63 - r);
                }
                scrambled[j] = out;
            }
            directions.push(scrambled);
            shifts.push(hash3(seed, d as u64, 0x5348_4946));
        }
        ScrambledSobol { directions, shifts }
    }

    /// Number of dimensions.
    pub fn dims(&self) -> usize {
        self.directions.len()
    }

    /// Coordinate `dim` of point `index`, in `[0, 1)`.
    pub fn coordinate(&self, index: u64, dim: usize) -> f64 {
        let gray = index ^ (index >> 1);
        let mut x = self.shifts[dim];
        let directions = &self.directions[dim];
        let mut bits = gray;
        let mut j = 0;
        while bits != 0 {
            if bits & 1 == 1 {
                x ^= directions[j];
            }
            bits >>= 1;
            j += 1;
        }
        unit(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_power_of_two_block_fills_every_interval_once() {
        let sobol = ScrambledSobol::new(12, 3);
        let n = 1u64 << 10;
        for dim in 0..12 {
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let cell = (sobol.coordinate(i, dim) * n as f64) as usize;
                assert!(!seen[cell], "dim {dim}: interval {cell} twice");
                seen[cell] = true;
            }
        }
    }

    #[test]
    fn the_pairs_are_nets_and_the_seed_matters() {
        // dimensions 0 and 1 of Sobol's sequence form a (0, m, 2)-net: 2^m points put one in
        // every elementary box of area 2^-m, here 2^5 x 2^5 boxes of 1024 points
        let sobol = ScrambledSobol::new(2, 11);
        let mut seen = vec![false; 1024];
        for i in 0..1024u64 {
            let (x, y) = (sobol.coordinate(i, 0), sobol.coordinate(i, 1));
            let cell = (x * 32.0) as usize * 32 + (y * 32.0) as usize;
            assert!(!seen[cell]);
            seen[cell] = true;
        }
        let other = ScrambledSobol::new(2, 12);
        assert_ne!(sobol.coordinate(5, 1), other.coordinate(5, 1));
        assert_ne!(sobol.coordinate(0, 0), 0.0, "no point at the origin");
    }
}
