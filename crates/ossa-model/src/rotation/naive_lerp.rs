//! The naive interpolations the lecture warns about: per-angle Euler lerp and element-wise
//! matrix lerp (whose midpoint is in general not a rotation).

use glam::DMat3;

/// Per-component linear interpolation of Euler angles: `(1 − t) a0 + t a1`.
pub fn euler_lerp(a0: [f64; 3], a1: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|n| a0[n] + (a1[n] - a0[n]) * t)
}

/// Element-wise linear interpolation of matrices: `(1 − t) m0 + t m1` (not a rotation in general).
pub fn matrix_lerp(m0: DMat3, m1: DMat3, t: f64) -> DMat3 {
    m0 * (1.0 - t) + m1 * t
}

#[cfg(test)]
mod tests {
    use super::super::euler::euler_to_quat;
    use super::super::euler_order::EulerOrder;
    use super::super::interp::slerp;
    use super::super::test_support::rotation_distance;
    use super::*;

    #[test]
    fn lerps_hit_their_ends() {
        assert_eq!(
            euler_lerp([0.0, 1.0, 2.0], [2.0, 3.0, -2.0], 0.5),
            [1.0, 2.0, 0.0]
        );
        let m0 = DMat3::from_rotation_x(0.3);
        let m1 = DMat3::from_rotation_y(-1.0);
        assert_eq!(matrix_lerp(m0, m1, 0.0), m0);
        assert!(
            (matrix_lerp(m0, m1, 1.0) - m1)
                .to_cols_array()
                .iter()
                .all(|x| x.abs() < 1e-16)
        );
    }

    #[test]
    fn euler_lerp_is_not_the_shortest_path() {
        // XYZ (0, 100°, 0) is also (π, 80°, π): two orientations 20° apart about y whose angles
        // differ by π in two slots. The per-angle midpoint is far from the geodesic one.
        let order = EulerOrder::XYZ;
        let pi = std::f64::consts::PI;
        let a0 = [0.0, 80f64.to_radians(), 0.0];
        let a1 = [pi, 80f64.to_radians(), pi];
        let (q0, q1) = (euler_to_quat(order, a0), euler_to_quat(order, a1));
        let geodesic = slerp(q0, q1, 0.5, true);
        let naive = euler_to_quat(order, euler_lerp(a0, a1, 0.5));
        assert!((rotation_distance(q0, q1) - 20f64.to_radians()).abs() < 1e-12);
        assert!(rotation_distance(naive, geodesic) > 1.0);
    }
}
