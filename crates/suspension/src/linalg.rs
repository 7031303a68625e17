//! Small dense kernels on nalgebra fixed-size matrices: Lyapunov and Sylvester solvers, diagonal
//! balancing, the matrix arctangent behind frequency-limited Gramians, and a Routh-Hurwitz test.
//!
//! All are allocation-free (stack matrices) and return `None` where a stable model cannot make
//! them fail (a singular system), so callers turn that into a typed error.

use nalgebra::{SMatrix, SVector};

/// Solves the continuous Lyapunov equation `A P + P A^T + Q = 0` for symmetric `Q`.
///
/// The `N (N + 1) / 2` independent entries of the symmetric `P` are solved for at once by LU with
/// partial pivoting (`K` must equal `N (N + 1) / 2`). Unique whenever no two eigenvalues of `A`
/// sum to zero, in particular for Hurwitz `A`. Cost `O(K^3)`: meant for `N <= 6`.
pub fn lyapunov<const N: usize, const K: usize>(
    a: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
) -> Option<SMatrix<f64, N, N>> {
    debug_assert_eq!(K, N * (N + 1) / 2);
    let index = |i: usize, j: usize| {
        let (lo, hi) = if i <= j { (i, j) } else { (j, i) };
        lo * N - lo * (lo + 1) / 2 + hi
    };
    let mut system = [[0.0f64; K]; K];
    let mut rhs = [0.0f64; K];
    for i in 0..N {
        for j in i..N {
            let row = index(i, j);
            for k in 0..N {
                system[row][index(k, j)] += a[(i, k)];
                system[row][index(i, k)] += a[(j, k)];
            }
            rhs[row] = -q[(i, j)];
        }
    }
    let solution = solve_rows(system, rhs)?;
    let mut p = SMatrix::<f64, N, N>::zeros();
    for i in 0..N {
        for j in 0..N {
            p[(i, j)] = solution[index(i, j)];
        }
    }
    finite(p)
}

/// Solves the Sylvester equation `A X + X B^T + Q = 0` with `X` of size `N x M` (`K = N M`).
/// Unique whenever no eigenvalue of `A` plus one of `B` is zero (both Hurwitz suffices).
pub fn sylvester<const N: usize, const M: usize, const K: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, M, M>,
    q: &SMatrix<f64, N, M>,
) -> Option<SMatrix<f64, N, M>> {
    debug_assert_eq!(K, N * M);
    let index = |i: usize, j: usize| i * M + j;
    let mut system = [[0.0f64; K]; K];
    let mut rhs = [0.0f64; K];
    for i in 0..N {
        for j in 0..M {
            let row = index(i, j);
            for k in 0..N {
                system[row][index(k, j)] += a[(i, k)];
            }
            for k in 0..M {
                system[row][index(i, k)] += b[(j, k)];
            }
            rhs[row] = -q[(i, j)];
        }
    }
    let solution = solve_rows(system, rhs)?;
    let mut x = SMatrix::<f64, N, M>::zeros();
    for i in 0..N {
        for j in 0..M {
            x[(i, j)] = solution[index(i, j)];
        }
    }
    finite(x)
}

/// Gaussian elimination with partial pivoting on a row-major stack array. `None` for a
/// singular or non-finite system. Systems of up to 15 unknowns (all this crate solves) go
/// through [`solve_padded`], larger ones through [`solve_rows_generic`]; both give the same
/// values.
pub fn solve_rows<const K: usize>(m: [[f64; K]; K], r: [f64; K]) -> Option<[f64; K]> {
    if K < PADDED_WIDTH {
        solve_padded(m, r)
    } else {
        solve_rows_generic(m, r)
    }
}

/// Row width of [`solve_padded`]: four AVX2 vectors.
const PADDED_WIDTH: usize = 16;

/// [`solve_rows_generic`] on rows padded to 16 lanes, the right-hand side in the last one, so
/// that every row update is the same four whole vectors, without a branch: no remainder loop,
/// no length that changes with the pivot column, no test for a zero factor (the generic loop
/// was scalar and mispredicted on the sparse Lyapunov systems). The entries an update touches
/// left of the pivot column are never read again, and the others see the generic operations
/// plus, where the generic loop skips a row, a subtraction of zero; the solution therefore has
/// the same values, at most the sign of a zero differing (tested).
pub fn solve_padded<const K: usize>(m: [[f64; K]; K], r: [f64; K]) -> Option<[f64; K]> {
    const W: usize = PADDED_WIDTH;
    assert!(K < W, "solve_padded takes at most {} unknowns", W - 1);
    let mut a = [[0.0f64; W]; K];
    for (row, (values, rhs)) in a.iter_mut().zip(m.iter().zip(&r)) {
        row[..K].copy_from_slice(values);
        row[W - 1] = *rhs;
    }
    for col in 0..K {
        let mut pivot_row = col;
        let mut pivot = a[col][col].abs();
        for (row, values) in a.iter().enumerate().skip(col + 1) {
            let v = values[col].abs();
            if v > pivot {
                pivot = v;
                pivot_row = row;
            }
        }
        if !(pivot > 0.0 && pivot.is_finite()) {
            return None;
        }
        a.swap(col, pivot_row);
        // A copy of the pivot row: the compiler cannot otherwise tell that the rows it updates
        // do not overlap it, and would not vectorise the update.
        let pivot_values: [f64; W] = a[col];
        let inv = 1.0 / pivot_values[col];
        // No test for a zero factor: the systems are sparse in a pattern no branch predictor
        // learns, and subtracting zero times a finite pivot row changes nothing but the sign
        // of a zero.
        for values in a.iter_mut().skip(col + 1) {
            let factor = values[col] * inv;
            for (v, p) in values.iter_mut().zip(&pivot_values) {
                *v -= factor * p;
            }
        }
    }
    let mut x = [0.0f64; K];
    for col in (0..K).rev() {
        let mut sum = a[col][W - 1];
        for k in col + 1..K {
            sum -= a[col][k] * x[k];
        }
        x[col] = sum / a[col][col];
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// Gaussian elimination with partial pivoting on a row-major stack array, any size.
pub fn solve_rows_generic<const K: usize>(
    mut m: [[f64; K]; K],
    mut r: [f64; K],
) -> Option<[f64; K]> {
    for col in 0..K {
        let mut pivot_row = col;
        let mut pivot = m[col][col].abs();
        for (row, values) in m.iter().enumerate().skip(col + 1) {
            let v = values[col].abs();
            if v > pivot {
                pivot = v;
                pivot_row = row;
            }
        }
        if !(pivot > 0.0 && pivot.is_finite()) {
            return None;
        }
        m.swap(col, pivot_row);
        r.swap(col, pivot_row);
        let (upper, lower) = m.split_at_mut(col + 1);
        let pivot_values = &upper[col];
        let inv = 1.0 / pivot_values[col];
        for (offset, values) in lower.iter_mut().enumerate() {
            let factor = values[col] * inv;
            if factor != 0.0 {
                for (v, p) in values[col + 1..].iter_mut().zip(&pivot_values[col + 1..]) {
                    *v -= factor * p;
                }
                r[col + 1 + offset] -= factor * r[col];
            }
        }
    }
    for col in (0..K).rev() {
        let mut sum = r[col];
        for k in col + 1..K {
            sum -= m[col][k] * r[k];
        }
        r[col] = sum / m[col][col];
    }
    if r.iter().all(|v| v.is_finite()) {
        Some(r)
    } else {
        None
    }
}

/// Solves `M x = r` by Gaussian elimination with partial pivoting, in place on stack copies.
/// `None` for a singular (or non-finite) system.
pub fn lu_solve<const K: usize>(
    mut m: SMatrix<f64, K, K>,
    mut r: SVector<f64, K>,
) -> Option<SVector<f64, K>> {
    for col in 0..K {
        let mut pivot_row = col;
        let mut pivot = m[(col, col)].abs();
        for row in col + 1..K {
            let v = m[(row, col)].abs();
            if v > pivot {
                pivot = v;
                pivot_row = row;
            }
        }
        if !(pivot > 0.0 && pivot.is_finite()) {
            return None;
        }
        if pivot_row != col {
            m.swap_rows(col, pivot_row);
            r.swap_rows(col, pivot_row);
        }
        let inv = 1.0 / m[(col, col)];
        for row in col + 1..K {
            let factor = m[(row, col)] * inv;
            if factor != 0.0 {
                for k in col + 1..K {
                    m[(row, k)] -= factor * m[(col, k)];
                }
                r[row] -= factor * r[col];
            }
        }
    }
    for col in (0..K).rev() {
        let mut sum = r[col];
        for k in col + 1..K {
            sum -= m[(col, k)] * r[k];
        }
        r[col] = sum / m[(col, col)];
    }
    Some(r)
}

/// Determinant by Gaussian elimination with partial pivoting.
pub fn determinant<const K: usize>(mut m: SMatrix<f64, K, K>) -> f64 {
    let mut det = 1.0;
    for col in 0..K {
        let mut pivot_row = col;
        for row in col + 1..K {
            if m[(row, col)].abs() > m[(pivot_row, col)].abs() {
                pivot_row = row;
            }
        }
        if m[(pivot_row, col)] == 0.0 {
            return 0.0;
        }
        if pivot_row != col {
            m.swap_rows(col, pivot_row);
            det = -det;
        }
        let p = m[(col, col)];
        det *= p;
        for row in col + 1..K {
            let factor = m[(row, col)] / p;
            for k in col + 1..K {
                m[(row, k)] -= factor * m[(col, k)];
            }
        }
    }
    det
}

/// Inverse by one LU factorisation with partial pivoting (nalgebra's, allocation-free on fixed
/// sizes), `None` if singular or not finite. The band-limited objectives spend most of their
/// time here (Newton's square root and the arctangent's quadrature invert 8x8 matrices some
/// 60 times); solving against each column of the identity in turn factorised the matrix once
/// per column, `O(K^4)`.
pub fn inverse<const K: usize>(m: &SMatrix<f64, K, K>) -> Option<SMatrix<f64, K, K>> {
    m.try_inverse().and_then(finite)
}

fn finite<const R: usize, const C: usize>(m: SMatrix<f64, R, C>) -> Option<SMatrix<f64, R, C>> {
    if m.iter().all(|v| v.is_finite()) {
        Some(m)
    } else {
        None
    }
}

/// Diagonal balancing (Parlett and Reinsch 1969): returns `d` (powers of two, hence exact) such
/// that `D^-1 A D` with `D = diag(d)` has rows and columns of comparable norm. The quarter car's
/// entries span eleven decades (`k_v^2 / L_c` against `1 / m_s`); balancing keeps the Lyapunov
/// and matrix-function kernels at full precision.
pub fn balance<const N: usize>(a: &SMatrix<f64, N, N>) -> SVector<f64, N> {
    let mut d = SVector::<f64, N>::repeat(1.0);
    let mut m = *a;
    for _sweep in 0..32 {
        let mut converged = true;
        for i in 0..N {
            let mut column = 0.0;
            let mut row = 0.0;
            for j in 0..N {
                if j != i {
                    column += m[(j, i)].abs();
                    row += m[(i, j)].abs();
                }
            }
            if column == 0.0 || row == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let sum = column + row;
            let (mut c, mut r) = (column, row);
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if (c + r) < 0.95 * sum {
                converged = false;
                d[i] *= f;
                for j in 0..N {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}

/// `D^-1 A D` for `D = diag(d)`.
pub fn similarity<const N: usize>(
    a: &SMatrix<f64, N, N>,
    d: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|i, j| a[(i, j)] * d[j] / d[i])
}

/// Gauss-Legendre nodes and weights on `[0, 1]`, 8 points.
const GAUSS_8: [(f64, f64); 8] = [
    (0.019_855_071_751_231_884, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_6, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_180_99),
    (0.591_717_321_247_824_9, 0.181_341_891_689_180_99),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// Principal square root of a matrix with no eigenvalue on the closed negative real axis, by the
/// Denman-Beavers iteration with determinant scaling (Higham, Functions of Matrices, 6.3).
pub fn sqrtm<const N: usize>(z: &SMatrix<f64, N, N>) -> Option<SMatrix<f64, N, N>> {
    let mut y = *z;
    let mut w = SMatrix::<f64, N, N>::identity();
    for iteration in 0..100 {
        let y_inv = inverse(&y)?;
        let w_inv = inverse(&w)?;
        let (yn, wn) = if iteration < 6 {
            // Scaling by |det(Y) det(W)|^(-1/(2N)) brings the eigenvalues near the unit circle.
            let det = (determinant(y) * determinant(w)).abs();
            let mu = if det.is_finite() && det > 0.0 {
                det.powf(-1.0 / (2.0 * N as f64))
            } else {
                1.0
            };
            ((y * mu + w_inv / mu) * 0.5, (w * mu + y_inv / mu) * 0.5)
        } else {
            ((y + w_inv) * 0.5, (w + y_inv) * 0.5)
        };
        let change = (yn - y).norm() / yn.norm();
        y = yn;
        w = wn;
        if change < 1e-15 * (N as f64) {
            break;
        }
    }
    finite(y)
}

/// Matrix arctangent of a real matrix whose eigenvalues lie off the imaginary axis beyond `+-i`
/// (here: in the open right half plane), by argument halving
/// `atan(X) = 2 atan(X (I + sqrt(I + X^2))^-1)` until `||X||_1 <= 1/4`, then 8-point
/// Gauss-Legendre on `atan(X) = int_0^1 X (I + t^2 X^2)^-1 dt` (error below 1e-17 there).
pub fn atanm<const N: usize>(x: &SMatrix<f64, N, N>) -> Option<SMatrix<f64, N, N>> {
    let identity = SMatrix::<f64, N, N>::identity();
    let mut y = *x;
    let mut doublings = 0;
    while y.lp_norm(1) > 0.25 {
        if doublings > 60 {
            return None;
        }
        let root = sqrtm(&(identity + y * y))?;
        y = inverse(&(identity + root))? * y;
        doublings += 1;
    }
    let y2 = y * y;
    let mut sum = SMatrix::<f64, N, N>::zeros();
    for &(t, weight) in GAUSS_8.iter() {
        sum += inverse(&(identity + y2 * (t * t)))? * (y * weight);
    }
    finite(sum * 2f64.powi(doublings))
}

/// `S(omega) = (1 / 2 pi) int_{-omega}^{omega} (j nu I - A)^-1 d nu = (1 / pi) atan(-omega A^-1)`
/// for Hurwitz `A`: the factor of Gawronski and Juang's frequency-limited Gramian
/// `P(omega) = S P + P S^T` (their `(j / 2 pi) ln((A + j omega I)(A - j omega I)^-1)`, in real
/// arithmetic). `S(0) = 0`, `S(inf) = I / 2`.
pub fn gramian_factor<const N: usize>(
    a: &SMatrix<f64, N, N>,
    omega: f64,
) -> Option<SMatrix<f64, N, N>> {
    if omega == 0.0 {
        return Some(SMatrix::zeros());
    }
    if omega == f64::INFINITY {
        return Some(SMatrix::identity() * 0.5);
    }
    let a_inv = inverse(a)?;
    Some(atanm(&(a_inv * (-omega)))? / core::f64::consts::PI)
}

/// Routh-Hurwitz test: whether every root of `sum_k c[k] s^k` (ascending coefficients, leading
/// coefficient last, degree at most 15) lies in the open left half plane. A zero or negative entry
/// in the first column of the Routh array means a root on or right of the imaginary axis.
pub fn is_hurwitz(ascending: &[f64]) -> Result<(), String> {
    let degree = ascending.len().saturating_sub(1);
    if degree == 0 {
        return Ok(());
    }
    if degree > 15 {
        return Err(format!("degree {degree} is beyond the supported 15"));
    }
    let lead = ascending[degree];
    if !(lead.is_finite() && lead != 0.0) {
        return Err("the characteristic polynomial's leading coefficient is zero".into());
    }
    const W: usize = 9;
    let mut rows = [[0.0f64; W]; 17];
    for k in 0..=degree {
        let c = ascending[degree - k] / lead;
        if !c.is_finite() {
            return Err("a coefficient of the characteristic polynomial is not finite".into());
        }
        rows[k % 2][k / 2] = c;
    }
    for i in 2..=degree {
        let pivot = rows[i - 1][0];
        if !(pivot > 0.0) {
            return Err(format!(
                "Routh array entry {pivot} in row {} is not positive",
                i - 1
            ));
        }
        for k in 0..W - 1 {
            rows[i][k] = (pivot * rows[i - 2][k + 1] - rows[i - 2][0] * rows[i - 1][k + 1]) / pivot;
        }
    }
    let last = rows[degree][0];
    if !(last > 0.0) || !(rows[0][0] > 0.0) {
        return Err(format!(
            "Routh array entry {last} in row {degree} is not positive"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn atan_of_diagonal_matches_scalar() {
        let x = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.1, 3.0, 250.0));
        let a = atanm(&x).unwrap();
        for (i, v) in [0.1f64, 3.0, 250.0].iter().enumerate() {
            assert!(
                (a[(i, i)] - v.atan()).abs() < 1e-15,
                "{} {}",
                a[(i, i)],
                v.atan()
            );
        }
    }

    #[test]
    fn lyapunov_scalar_and_sylvester() {
        let a = SMatrix::<f64, 1, 1>::new(-2.0);
        let q = SMatrix::<f64, 1, 1>::new(3.0);
        let p = lyapunov::<1, 1>(&a, &q).unwrap();
        assert!((p[(0, 0)] - 0.75).abs() < 1e-15);
        let b = SMatrix::<f64, 1, 1>::new(-4.0);
        let x = sylvester::<1, 1, 1>(&a, &b, &q).unwrap();
        assert!((x[(0, 0)] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn padded_elimination_gives_the_generic_bits() {
        // A deterministic pseudo-random stream (SplitMix64), with exact zeros sprinkled in as
        // in the Lyapunov systems, whose rows are mostly zero.
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            let u = (z >> 11) as f64 / (1u64 << 53) as f64;
            if u < 0.4 {
                0.0
            } else {
                (u - 0.7) * 10f64.powi((z % 7) as i32 - 3)
            }
        };
        fn check<const K: usize>(next: &mut impl FnMut() -> f64) {
            let mut m = [[0.0; K]; K];
            let mut r = [0.0; K];
            for (i, (row, rhs)) in m.iter_mut().zip(r.iter_mut()).enumerate() {
                for value in row.iter_mut() {
                    *value = next();
                }
                row[i] += 2.0 + next().abs();
                *rhs = next();
            }
            let generic = solve_rows_generic(m, r).expect("diagonally boosted");
            let padded = solve_padded(m, r).expect("diagonally boosted");
            // `==`: the same values, a zero's sign aside.
            assert_eq!(generic, padded, "K = {K}");
        }
        for _ in 0..200 {
            check::<15>(&mut next);
            check::<6>(&mut next);
            check::<1>(&mut next);
        }
        assert!(solve_padded([[0.0; 3]; 3], [1.0; 3]).is_none());
    }

    #[test]
    fn routh_hurwitz() {
        // (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6
        assert!(is_hurwitz(&[6.0, 11.0, 6.0, 1.0]).is_ok());
        // s^3 + s^2 + s + 10 has roots in the right half plane.
        assert!(is_hurwitz(&[10.0, 1.0, 1.0, 1.0]).is_err());
        // s^2 + 1: marginal.
        assert!(is_hurwitz(&[1.0, 0.0, 1.0]).is_err());
    }
}
