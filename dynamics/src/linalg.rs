//! Fixed-size linear algebra on stack arrays, for the models and the per-cycle paths that use
//! them: a Cholesky solve with M(q) and its inverse, products of a matrix and a vector, dot and cross products.
//! Nothing here allocates.

use core::fmt;

/// Why a Cholesky factorization failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotPositiveDefinite {
    /// Index of the first non-positive (or non-finite) pivot.
    pub pivot: usize,
    /// The value of that pivot before its square root.
    pub value: f64,
}

impl fmt::Display for NotPositiveDefinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "matrix is not positive definite (pivot {} = {})",
            self.pivot,
            crate::number::Short::of(self.value)
        )
    }
}

impl core::error::Error for NotPositiveDefinite {}

/// Solves `a · x = b` for a symmetric positive definite `a` (only its lower triangle is read)
/// by the factorization a = L D Lᵀ (the square-root-free Cholesky: L unit lower triangular,
/// D diagonal and positive). The factorization computes one reciprocal per pivot and the
/// substitutions only multiply, which keeps the chain of dependent divisions short.
///
/// Up to 3 unknowns it runs left-looking (each entry of L from a dot product of the ones
/// before it); beyond, right-looking (each pivot's column updates the trailing matrix at
/// once), whose updates are independent of each other: about twice as fast for 7 unknowns.
/// The two orders round differently; the 3-joint results are those of the left-looking one.
pub fn cholesky_solve<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<[f64; N], NotPositiveDefinite> {
    if N <= 3 {
        left_looking(a, b)
    } else {
        right_looking(a, b)
    }
}

/// 1/d_j of the pivot d_j in column j, or the error when it is not positive (a NaN pivot is
/// not finite, so it is rejected too).
fn inverse_pivot(j: usize, pivot: f64) -> Result<f64, NotPositiveDefinite> {
    if !pivot.is_finite() || pivot <= 0.0 {
        return Err(NotPositiveDefinite {
            pivot: j,
            value: pivot,
        });
    }
    Ok(1.0 / pivot)
}

/// [`cholesky_solve`] left-looking.
fn left_looking<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<[f64; N], NotPositiveDefinite> {
    // l[i][k] for k < i holds L; `scaled[i][k]` = L_ik d_k, `inverse_d[k]` = 1/d_k.
    let mut l = [[0.0; N]; N];
    let mut scaled = [[0.0; N]; N];
    let mut inverse_d = [0.0; N];
    for j in 0..N {
        inverse_d[j] = inverse_pivot(j, a[j][j] - dot_prefix(&l[j], &scaled[j], j))?;
        for i in j + 1..N {
            scaled[i][j] = a[i][j] - dot_prefix(&l[i], &scaled[j], j);
            l[i][j] = scaled[i][j] * inverse_d[j];
        }
    }
    // L y = b, then Lᵀ x = D⁻¹ y.
    let mut x = *b;
    for i in 0..N {
        x[i] -= dot_prefix(&l[i], &x, i);
    }
    for i in (0..N).rev() {
        let later: f64 = (i + 1..N).map(|k| l[k][i] * x[k]).sum();
        x[i] = x[i] * inverse_d[i] - later;
    }
    Ok(x)
}

/// [`cholesky_solve`] right-looking.
#[allow(
    clippy::needless_range_loop,
    reason = "the update reads row k and writes row i of the same matrix"
)]
fn right_looking<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<[f64; N], NotPositiveDefinite> {
    // The lower triangle of `w` holds the trailing matrix, updated in place: after column j,
    // w[i][k] (k > j) is a_ik − Σ_{m≤j} L_im d_m L_km and w[i][j] is L_ij d_j. The upper
    // triangle stores L transposed: w[j][i] = L_ij.
    let mut w = *a;
    let mut inverse_d = [0.0; N];
    for j in 0..N {
        inverse_d[j] = inverse_pivot(j, w[j][j])?;
        for i in j + 1..N {
            let l_ij = w[i][j] * inverse_d[j];
            for k in j + 1..=i {
                w[i][k] -= l_ij * w[k][j];
            }
            w[j][i] = l_ij;
        }
    }
    // L y = b by columns, then x = D⁻¹ y and Lᵀ x by columns.
    let mut x = *b;
    for k in 0..N {
        let x_k = x[k];
        for i in k + 1..N {
            x[i] -= w[k][i] * x_k;
        }
    }
    for (x, inverse) in x.iter_mut().zip(inverse_d) {
        *x *= inverse;
    }
    for i in (0..N).rev() {
        let x_i = x[i];
        for k in 0..i {
            x[k] -= w[k][i] * x_i;
        }
    }
    Ok(x)
}

/// The inverse of a symmetric positive definite `a` (only its lower triangle is read), a
/// column per unit vector by [`cholesky_solve`].
pub fn cholesky_inverse<const N: usize>(
    a: &[[f64; N]; N],
) -> Result<[[f64; N]; N], NotPositiveDefinite> {
    let mut inverse = [[0.0; N]; N];
    for j in 0..N {
        let mut unit = [0.0; N];
        unit[j] = 1.0;
        let column = cholesky_solve(a, &unit)?;
        for (row, x) in inverse.iter_mut().zip(column) {
            row[j] = x;
        }
    }
    Ok(inverse)
}

/// Σ_{k<len} x_k y_k.
fn dot_prefix<const N: usize>(x: &[f64; N], y: &[f64; N], len: usize) -> f64 {
    x[..len].iter().zip(&y[..len]).map(|(x, y)| x * y).sum()
}

/// The matrix product a b.
pub fn mat_mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Dot product xᵀy.
pub fn dot<const N: usize>(x: &[f64; N], y: &[f64; N]) -> f64 {
    x.iter().zip(y).map(|(x, y)| x * y).sum()
}

/// `a · x` for a square matrix stored by rows.
pub fn mat_vec<const N: usize>(a: &[[f64; N]; N], x: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| dot(&a[i], x))
}

/// `aᵀ · x` for a square matrix stored by rows.
pub fn mat_t_vec<const N: usize>(a: &[[f64; N]; N], x: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|j| (0..N).map(|i| a[i][j] * x[i]).sum())
}

/// The cross product a × b of two 3-vectors.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean norm ‖x‖.
pub fn norm<const N: usize>(x: &[f64; N]) -> f64 {
    crate::math::sqrt(dot(x, x))
}

/// Whether every entry is finite.
pub fn all_finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cholesky_solve_inverts_a_spd_matrix() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let x_true = [1.0, -2.0, 0.5];
        let b = mat_vec(&a, &x_true);
        let x = cholesky_solve(&a, &b).unwrap();
        for (x, x_true) in x.iter().zip(x_true) {
            assert_relative_eq!(*x, x_true, epsilon = 1e-13);
        }
    }

    /// Both orders solve the same system (the 7×7 one right-looking).
    #[test]
    fn cholesky_solve_inverts_a_seven_by_seven_spd_matrix() {
        let a: [[f64; 7]; 7] = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                if i == j {
                    4.0 + i as f64
                } else {
                    1.0 / (1.0 + (i + j) as f64)
                }
            })
        });
        let x_true: [f64; 7] = core::array::from_fn(|i| 1.0 - 0.3 * i as f64);
        let x = cholesky_solve(&a, &mat_vec(&a, &x_true)).unwrap();
        for (x, x_true) in x.iter().zip(x_true) {
            assert_relative_eq!(*x, x_true, epsilon = 1e-13);
        }
        let mut indefinite = a;
        indefinite[4][4] = -1.0;
        assert_eq!(cholesky_solve(&indefinite, &x_true).unwrap_err().pivot, 4);
    }

    #[test]
    fn cholesky_solve_rejects_indefinite_and_nan() {
        let indefinite = [[1.0, 2.0], [2.0, 1.0]];
        assert_eq!(
            cholesky_solve(&indefinite, &[1.0, 1.0]).unwrap_err().pivot,
            1
        );
        let nan = [[f64::NAN, 0.0], [0.0, 1.0]];
        assert_eq!(cholesky_solve(&nan, &[1.0, 1.0]).unwrap_err().pivot, 0);
    }

    #[test]
    fn transpose_product_matches_definition() {
        let a = [[1.0, 2.0], [3.0, 4.0]];
        assert_eq!(mat_t_vec(&a, &[1.0, 1.0]), [4.0, 6.0]);
    }
}
