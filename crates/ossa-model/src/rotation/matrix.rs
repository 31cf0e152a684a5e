//! Rotation matrices: how far a matrix is from a rotation, and two ways back to one.

use glam::DMat3;

/// Iteration cap of the polar decomposition (it converges quadratically, in < 10 steps for any
/// reasonable input).
const POLAR_MAX_ITERATIONS: usize = 100;

/// The Frobenius norm `sqrt(Σ m_ij²)`.
pub fn frobenius_norm(m: DMat3) -> f64 {
    m.to_cols_array().iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `‖RᵀR − I‖_F`: zero exactly for orthogonal matrices.
pub fn orthogonality_error(m: DMat3) -> f64 {
    frobenius_norm(m.transpose() * m - DMat3::IDENTITY)
}

/// The determinant (1 for a rotation, -1 for a reflection).
pub fn determinant(m: DMat3) -> f64 {
    m.determinant()
}

/// How far a matrix is from being a rotation.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RotationDefect {
    /// `‖RᵀR − I‖_F`.
    pub orthogonality_error: f64,
    /// `det R` (a rotation has 1).
    pub determinant: f64,
}

impl RotationDefect {
    /// Whether both the orthogonality error and `|det − 1|` are at most `tolerance`.
    pub fn is_rotation(self, tolerance: f64) -> bool {
        self.orthogonality_error <= tolerance && (self.determinant - 1.0).abs() <= tolerance
    }
}

/// The orthogonality error and determinant of `m`; for the lecture's `½(R1 + R2)` both show that
/// the average of two rotations is not a rotation.
pub fn rotation_defect(m: DMat3) -> RotationDefect {
    RotationDefect {
        orthogonality_error: orthogonality_error(m),
        determinant: determinant(m),
    }
}

/// The rotation closest to `m` in the Frobenius norm: the orthogonal factor of the polar
/// decomposition `m = R S`, by Higham's scaled Newton iteration `R ← ½(γR + γ⁻¹R⁻ᵀ)` run to
/// convergence. `None` when `m` is singular, not finite, or has `det ≤ 0` (its closest orthogonal
/// matrix would be a reflection).
pub fn orthonormalize_polar(m: DMat3) -> Option<DMat3> {
    let det = m.determinant();
    if !(det > 0.0 && det.is_finite()) {
        return None;
    }
    let mut r = m;
    for _ in 0..POLAR_MAX_ITERATIONS {
        let inv_t = r.inverse().transpose();
        if !inv_t.is_finite() {
            return None;
        }
        // Higham's Frobenius-norm scaling; it speeds the start and tends to 1 at convergence.
        let gamma = (frobenius_norm(inv_t) / frobenius_norm(r)).sqrt();
        let next = (r * gamma + inv_t * (1.0 / gamma)) * 0.5;
        let step = frobenius_norm(next - r);
        r = next;
        if step <= 1e-15 * frobenius_norm(r) {
            break;
        }
    }
    Some(r)
}

/// Gram–Schmidt on the columns in order x, y, z: keeps the direction of the first column and the
/// plane of the first two. `None` when the columns are (nearly) dependent or `det ≤ 0`.
pub fn orthonormalize_gram_schmidt(m: DMat3) -> Option<DMat3> {
    let det = m.determinant();
    if det.is_nan() || det <= 0.0 {
        return None;
    }
    let x = m.x_axis.try_normalize()?;
    let y = (m.y_axis - x * x.dot(m.y_axis)).try_normalize()?;
    let z = (m.z_axis - x * x.dot(m.z_axis) - y * y.dot(m.z_axis)).try_normalize()?;
    Some(DMat3::from_cols(x, y, z))
}

/// Sweep cap of the one-sided Jacobi SVD (a 3×3 converges in about 5 sweeps).
const JACOBI_MAX_SWEEPS: usize = 30;

/// The singular values of `m`, largest first, by one-sided Jacobi rotations of its columns:
/// small singular values come out with an absolute error of about 1e-16 · σ_max (forming `mᵀm`
/// would square them away). NaN for a non-finite `m`.
pub fn singular_values(m: DMat3) -> [f64; 3] {
    if !m.is_finite() {
        return [f64::NAN; 3];
    }
    let mut cols = [m.x_axis, m.y_axis, m.z_axis];
    for _ in 0..JACOBI_MAX_SWEEPS {
        let mut rotated = false;
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let (a, b) = (cols[p], cols[q]);
            let (alpha, beta, gamma) = (a.length_squared(), b.length_squared(), a.dot(b));
            if gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                continue;
            }
            rotated = true;
            // The rotation that makes columns p and q orthogonal (Golub & Van Loan, 8.6.3).
            let zeta = (beta - alpha) / (2.0 * gamma);
            let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = c * t;
            cols[p] = a * c - b * s;
            cols[q] = a * s + b * c;
        }
        if !rotated {
            break;
        }
    }
    let mut values = cols.map(|c| c.length());
    values.sort_by(|x, y| y.total_cmp(x));
    values
}

/// How many singular values of `m` exceed `tolerance · σ_max` (0 for a zero or non-finite matrix).
pub fn numerical_rank(m: DMat3, tolerance: f64) -> usize {
    let values = singular_values(m);
    let largest = values[0];
    if largest.is_nan() || largest <= 0.0 {
        return 0;
    }
    values.iter().filter(|&&v| v > tolerance * largest).count()
}

#[cfg(test)]
mod tests {
    use super::super::naive_lerp::matrix_lerp;
    use super::super::test_support::unit_quat;
    use super::*;
    use glam::{DQuat, DVec3};
    use proptest::prelude::*;

    fn is_rotation(m: DMat3) -> bool {
        orthogonality_error(m) < 1e-13 && (m.determinant() - 1.0).abs() < 1e-13
    }

    #[test]
    fn the_average_of_two_rotations_is_not_a_rotation() {
        // Quarter turns about z and x: ½(R1 + R2) is far from orthogonal.
        let r1 = DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2);
        let r2 = DMat3::from_rotation_x(std::f64::consts::FRAC_PI_2);
        assert!(is_rotation(r1) && is_rotation(r2));
        let average = matrix_lerp(r1, r2, 0.5);
        let defect = rotation_defect(average);
        // Hand computation: the average is [[½,-½,0],[½,0,-½],[0,½,½]] with det = ¼; its columns
        // have squared length ½ and mutual dots -¼, -¼, ¼, so ‖AᵀA − I‖_F² = 3·¼ + 6·(1/16) = 9/8.
        assert!((defect.determinant - 0.25).abs() < 1e-15, "{defect:?}");
        assert!(
            (defect.orthogonality_error - (9.0f64 / 8.0).sqrt()).abs() < 1e-15,
            "{defect:?}"
        );
        assert!(!defect.is_rotation(1e-3));
        // Both repairs give rotations, and the polar one is the closer of the two.
        let polar = orthonormalize_polar(average).unwrap();
        let gs = orthonormalize_gram_schmidt(average).unwrap();
        assert!(is_rotation(polar) && is_rotation(gs));
        assert!(frobenius_norm(polar - average) <= frobenius_norm(gs - average));
    }

    #[test]
    fn polar_of_a_scaled_rotation_is_the_rotation() {
        let r = DMat3::from_quat(DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 2.0) / 3.0, 0.8));
        let sym = DMat3::from_cols_array(&[2.0, 0.3, 0.1, 0.3, 1.5, 0.2, 0.1, 0.2, 1.0]); // positive definite
        let polar = orthonormalize_polar(r * sym).unwrap();
        assert!(frobenius_norm(polar - r) < 1e-13);
        assert!(frobenius_norm(orthonormalize_polar(r * 7.0).unwrap() - r) < 1e-14);
    }

    #[test]
    fn reflections_and_singular_matrices_are_refused() {
        let reflection = DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0));
        assert_eq!(orthonormalize_polar(reflection), None);
        assert_eq!(orthonormalize_gram_schmidt(reflection), None);
        assert_eq!(orthonormalize_polar(DMat3::ZERO), None);
        assert_eq!(orthonormalize_gram_schmidt(DMat3::ZERO), None);
        assert_eq!(
            orthonormalize_polar(DMat3::from_cols_array(&[f64::NAN; 9])),
            None
        );
        assert_eq!(rotation_defect(reflection).determinant, -1.0);
    }

    #[test]
    fn singular_values_of_known_matrices() {
        let r = DMat3::from_quat(DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 2.0) / 3.0, 0.8));
        let d = DMat3::from_diagonal(DVec3::new(0.5, -3.0, 2.0));
        let values = singular_values(r * d * r.transpose());
        for (v, expected) in values.iter().zip([3.0, 2.0, 0.5]) {
            assert!((v - expected).abs() < 1e-14, "{values:?}");
        }
        // Rank-deficient: u uᵀ has one non-zero singular value; the others are ~1e-16, not 1e-8.
        let u = DVec3::new(1.0, -2.0, 0.5).normalize();
        let outer = DMat3::from_cols(u * u.x, u * u.y, u * u.z);
        let values = singular_values(outer);
        assert!(
            (values[0] - 1.0).abs() < 1e-15 && values[1] < 1e-15,
            "{values:?}"
        );
        assert_eq!(numerical_rank(outer, 1e-9), 1);
        assert_eq!(numerical_rank(r, 1e-9), 3);
        assert_eq!(numerical_rank(DMat3::ZERO, 1e-9), 0);
        assert_eq!(
            numerical_rank(DMat3::from_cols_array(&[f64::NAN; 9]), 1e-9),
            0
        );
    }

    proptest! {
        #[test]
        fn repairs_of_perturbed_rotations(q in unit_quat(), noise in prop::array::uniform9(-0.2f64..0.2)) {
            let r = DMat3::from_quat(q);
            prop_assert!(orthogonality_error(r) < 1e-14);
            let m = r + DMat3::from_cols_array(&noise);
            prop_assume!(m.determinant() > 0.1);
            let polar = orthonormalize_polar(m).unwrap();
            let gs = orthonormalize_gram_schmidt(m).unwrap();
            prop_assert!(is_rotation(polar), "{:?}", rotation_defect(polar));
            prop_assert!(is_rotation(gs), "{:?}", rotation_defect(gs));
            prop_assert!(frobenius_norm(polar - m) <= frobenius_norm(gs - m) + 1e-12);
            // The polar factor is the closest of all rotations: no nearby rotation beats it.
            for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
                for delta in [-1e-3, 1e-3] {
                    let other = polar * DMat3::from_axis_angle(axis, delta);
                    prop_assert!(frobenius_norm(polar - m) <= frobenius_norm(other - m) + 1e-12);
                }
            }
        }
    }
}
