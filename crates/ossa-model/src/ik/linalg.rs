//! Small dense f64 linear algebra for the IK solvers: Cholesky factorization and solves of
//! symmetric positive definite systems stored row-major in caller-owned slices (no allocation),
//! and the eigen-decomposition of a symmetric 4×4 matrix (Jacobi rotations) for best-fit
//! rotations.

/// Factors the symmetric positive definite `n × n` matrix `a` (row-major, only the lower
/// triangle is read) in place into its Cholesky factor `L` (lower triangle, `a = L Lᵀ`).
/// Returns false, leaving `a` partly overwritten, if `a` is not numerically positive definite.
///
/// # Panics
/// If `a.len() < n * n`.
pub(crate) fn cholesky_in_place(a: &mut [f64], n: usize) -> bool {
    assert!(a.len() >= n * n, "matrix slice too short");
    for j in 0..n {
        let mut diagonal = a[j * n + j];
        for k in 0..j {
            diagonal -= a[j * n + k] * a[j * n + k];
        }
        if diagonal <= 0.0 || !diagonal.is_finite() {
            return false;
        }
        let pivot = diagonal.sqrt();
        a[j * n + j] = pivot;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / pivot;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place (`b` becomes `x`) with the factor from [`cholesky_in_place`].
///
/// # Panics
/// If the slices are shorter than `n * n` and `n`.
pub(crate) fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    assert!(l.len() >= n * n && b.len() >= n, "slices too short");
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// Eigenvalues and eigenvectors of a symmetric 4×4 matrix by cyclic Jacobi rotations.
/// Returns `(values, vectors)` where `vectors[k]` is the unit eigenvector of `values[k]`,
/// sorted by decreasing eigenvalue.
pub(crate) fn symmetric_eigen4(m: [[f64; 4]; 4]) -> ([f64; 4], [[f64; 4]; 4]) {
    let mut a = m;
    // Columns of v are the eigenvectors.
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..32 {
        let off: f64 = (0..4)
            .flat_map(|i| (0..4).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let scale: f64 = (0..4).map(|i| a[i][i] * a[i][i]).sum::<f64>() + off;
        if off <= 1e-24 * scale.max(1e-300) {
            break;
        }
        for p in 0..3 {
            for q in p + 1..4 {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (rp, rq) = (a[p], a[q]);
                a[p] = std::array::from_fn(|k| c * rp[k] - s * rq[k]);
                a[q] = std::array::from_fn(|k| s * rp[k] + c * rq[k]);
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let mut order = [0usize, 1, 2, 3];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let values = order.map(|k| a[k][k]);
    let vectors = order.map(|k| [v[0][k], v[1][k], v[2][k], v[3][k]]);
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_a_known_system() {
        // A = [[4, 2, 0], [2, 5, 3], [0, 3, 6]], x = [1, -2, 3] → b = A x.
        let a0 = [4.0, 2.0, 0.0, 2.0, 5.0, 3.0, 0.0, 3.0, 6.0];
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a0[i * 3 + j] * x[j]).sum())
            .collect();
        let mut a = a0;
        assert!(cholesky_in_place(&mut a, 3));
        assert_eq!(a[0], 2.0);
        cholesky_solve(&a, 3, &mut b);
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn cholesky_refuses_indefinite_and_nan() {
        let mut a = [1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky_in_place(&mut a, 2));
        let mut a = [f64::NAN, 0.0, 0.0, 1.0];
        assert!(!cholesky_in_place(&mut a, 2));
    }

    #[test]
    fn eigen4_reconstructs_the_matrix() {
        let m = [
            [4.0, 1.0, -2.0, 0.5],
            [1.0, 3.0, 0.0, 1.0],
            [-2.0, 0.0, -1.0, 2.0],
            [0.5, 1.0, 2.0, 0.0],
        ];
        let (values, vectors) = symmetric_eigen4(m);
        assert!(values.windows(2).all(|w| w[0] >= w[1]));
        for i in 0..4 {
            for j in 0..4 {
                let r: f64 = (0..4)
                    .map(|k| values[k] * vectors[k][i] * vectors[k][j])
                    .sum();
                assert!(
                    (r - m[i][j]).abs() < 1e-10,
                    "entry {i},{j}: {r} vs {}",
                    m[i][j]
                );
            }
        }
        let trace: f64 = values.iter().sum();
        assert!((trace - 6.0).abs() < 1e-12);
    }
}
