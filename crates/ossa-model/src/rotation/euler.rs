//! Euler angles ↔ quaternion and matrix, for all 24 orders, with gimbal-lock detection.

use glam::{DMat3, DQuat};

use super::angle_math::wrap_to_pi;
use super::euler_chart::{Chart, Lock};
use super::euler_order::EulerOrder;

/// Three Euler angles (radians, in the order's letter order) and whether they are in gimbal lock.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct EulerAngles {
    /// The angles in radians, listed in the order of the letters.
    pub angles: [f64; 3],
    /// True when the middle angle is within [`GIMBAL_LOCK_TOLERANCE`](super::GIMBAL_LOCK_TOLERANCE)
    /// of its lock value: first and third axes are aligned and only a combination of them counts.
    pub gimbal_lock: bool,
}

/// The quaternion of a rotation by `angle` (radians) about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
pub fn axis_quat(axis: usize, angle: f64) -> DQuat {
    let (s, c) = (0.5 * angle).sin_cos();
    match axis % 3 {
        0 => DQuat::from_xyzw(s, 0.0, 0.0, c),
        1 => DQuat::from_xyzw(0.0, s, 0.0, c),
        _ => DQuat::from_xyzw(0.0, 0.0, s, c),
    }
}

/// `q * axis_quat(axis, angle)` without the zero terms of the single-axis factor.
fn mul_axis(q: DQuat, axis: usize, angle: f64) -> DQuat {
    let (s, c) = (0.5 * angle).sin_cos();
    // (w, v)(c, s e) = (w c − s v·e, w s e + c v + s v × e).
    match axis % 3 {
        0 => DQuat::from_xyzw(
            q.x * c + q.w * s,
            q.y * c + q.z * s,
            q.z * c - q.y * s,
            q.w * c - q.x * s,
        ),
        1 => DQuat::from_xyzw(
            q.x * c - q.z * s,
            q.y * c + q.w * s,
            q.z * c + q.x * s,
            q.w * c - q.y * s,
        ),
        _ => DQuat::from_xyzw(
            q.x * c + q.y * s,
            q.y * c - q.x * s,
            q.z * c + q.w * s,
            q.w * c - q.z * s,
        ),
    }
}

/// The unit quaternion of Euler `angles` (radians, letter order) in `order`: intrinsic
/// `q_a q_b q_c`, extrinsic `q_c q_b q_a`.
pub fn euler_to_quat(order: EulerOrder, angles: [f64; 3]) -> DQuat {
    let [a, b, c] = order.axes();
    if order.is_intrinsic() {
        mul_axis(
            mul_axis(axis_quat(a, angles[0]), b, angles[1]),
            c,
            angles[2],
        )
    } else {
        mul_axis(
            mul_axis(axis_quat(c, angles[2]), b, angles[1]),
            a,
            angles[0],
        )
    }
}

/// The rotation matrix of Euler `angles` (radians, letter order) in `order`.
pub fn euler_to_mat3(order: EulerOrder, angles: [f64; 3]) -> DMat3 {
    DMat3::from_quat(euler_to_quat(order, angles))
}

/// The principal Euler angles of `q` (any non-zero length) in `order`.
///
/// Ranges: first and third angle in [-π, π]; middle in [-π/2, π/2] (Tait–Bryan) or [0, π]
/// (proper). In gimbal lock the third angle is 0 and the first carries the whole rotation about
/// the aligned axes (scipy's rule); the result reproduces `q` up to about the lock tolerance.
pub fn quat_to_euler(order: EulerOrder, q: DQuat) -> EulerAngles {
    let chart = Chart::new(order);
    let d = chart.decompose(q);
    let (alpha, gamma) = match (d.lock, chart.intrinsic()) {
        (Lock::None, _) => (d.half_sum - d.half_diff, d.half_sum + d.half_diff),
        (Lock::Sum, true) => (0.0, 2.0 * d.half_sum),
        (Lock::Sum, false) => (2.0 * d.half_sum, 0.0),
        (Lock::Difference, true) => (0.0, 2.0 * d.half_diff),
        (Lock::Difference, false) => (-2.0 * d.half_diff, 0.0),
    };
    EulerAngles {
        angles: chart.user_angles(wrap_to_pi(alpha), d.beta, wrap_to_pi(gamma)),
        gimbal_lock: d.lock != Lock::None,
    }
}

/// The principal Euler angles of rotation matrix `m` in `order` (see [`quat_to_euler`]);
/// `m` must be a rotation (orthonormal, determinant 1), e.g. after `orthonormalize_polar`.
pub fn mat3_to_euler(order: EulerOrder, m: DMat3) -> EulerAngles {
    quat_to_euler(order, DQuat::from_mat3(&m))
}

#[cfg(test)]
mod tests {
    use super::super::gimbal::lock_middle_angle;
    use super::super::test_support::{assert_same_rotation, rotation_distance, unit_quat};
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn single_axis_mat(axis: usize, angle: f64) -> DMat3 {
        match axis {
            0 => DMat3::from_rotation_x(angle),
            1 => DMat3::from_rotation_y(angle),
            _ => DMat3::from_rotation_z(angle),
        }
    }

    /// The convention written out with glam's own single-axis matrices.
    fn reference_matrix(order: EulerOrder, angles: [f64; 3]) -> DMat3 {
        let [a, b, c] = order.axes();
        let (ma, mb, mc) = (
            single_axis_mat(a, angles[0]),
            single_axis_mat(b, angles[1]),
            single_axis_mat(c, angles[2]),
        );
        if order.is_intrinsic() {
            ma * mb * mc
        } else {
            mc * mb * ma
        }
    }

    fn in_principal_range(order: EulerOrder, angles: [f64; 3]) -> bool {
        let (lo, hi) = if order.is_proper() {
            (0.0, PI)
        } else {
            (-FRAC_PI_2, FRAC_PI_2)
        };
        angles[0].abs() <= PI && angles[2].abs() <= PI && (lo..=hi).contains(&angles[1])
    }

    /// Maps (u, v, w) in [0,1)^3 to principal angles at least `margin` from lock.
    fn principal_angles(order: EulerOrder, u: [f64; 3], margin: f64) -> [f64; 3] {
        let (lo, hi) = if order.is_proper() {
            (0.0, PI)
        } else {
            (-FRAC_PI_2, FRAC_PI_2)
        };
        let middle = lo + margin + u[1] * (hi - lo - 2.0 * margin);
        [-PI + 2.0 * PI * u[0], middle, -PI + 2.0 * PI * u[2]]
    }

    #[test]
    fn scipy_reference_value() {
        // scipy: Rotation.from_euler("ZYX", [10, 20, 30], degrees=True).as_quat() (scalar last)
        // = [0.23929834, 0.18930786, 0.03813458, 0.95154852].
        let q = euler_to_quat(
            EulerOrder::ZYX,
            [10f64.to_radians(), 20f64.to_radians(), 30f64.to_radians()],
        );
        let expected = DQuat::from_xyzw(0.23929834, 0.18930786, 0.03813458, 0.95154852);
        assert!((q - expected).length() < 1e-8, "{q:?}");
    }

    #[test]
    fn euler_to_quat_matches_single_axis_products_for_every_order() {
        let angles = [0.3, -1.1, 2.4];
        for order in EulerOrder::ALL {
            let m = euler_to_mat3(order, angles);
            let expected = reference_matrix(order, angles);
            let diff = (m - expected)
                .to_cols_array()
                .iter()
                .map(|x| x.abs())
                .fold(0.0, f64::max);
            assert!(diff < 1e-14, "{order}: {diff}");
        }
    }

    proptest! {
        #[test]
        fn sparse_axis_product_equals_the_full_product(q in unit_quat(), axis in 0usize..3, angle in -7.0f64..7.0) {
            prop_assert!((mul_axis(q, axis, angle) - q * axis_quat(axis, angle)).length() < 1e-15);
        }
    }

    #[test]
    fn intrinsic_equals_reversed_extrinsic() {
        let angles = [0.7, 0.2, -2.0];
        for order in EulerOrder::ALL {
            let rev = order.reversed();
            let q = euler_to_quat(order, angles);
            let q_rev = euler_to_quat(rev, [angles[2], angles[1], angles[0]]);
            assert!(rotation_distance(q, q_rev) < 1e-15, "{order} vs {rev}");
        }
        // The example of the convention: intrinsic XYZ == extrinsic zyx with angles reversed.
        let xyz = euler_to_quat(EulerOrder::XYZ, [0.1, 0.2, 0.3]);
        let zyx = euler_to_quat(EulerOrder::zyx, [0.3, 0.2, 0.1]);
        assert!(rotation_distance(xyz, zyx) < 1e-15);
    }

    #[test]
    fn gimbal_lock_is_detected_and_reproduces_the_rotation() {
        for order in EulerOrder::ALL {
            for middle in lock_middle_angle(order) {
                let angles = [0.4, middle, -1.3];
                let q = euler_to_quat(order, angles);
                let e = quat_to_euler(order, q);
                assert!(e.gimbal_lock, "{order} at {middle}");
                assert_eq!(e.angles[2], 0.0, "{order}");
                assert!(
                    (e.angles[1] - middle).abs() < 1e-7 || (e.angles[1] + middle).abs() < 1e-7,
                    "{order}"
                );
                assert_same_rotation(euler_to_quat(order, e.angles), q, 1e-12);
                let from_matrix = mat3_to_euler(order, DMat3::from_quat(q));
                assert!(from_matrix.gimbal_lock, "{order}");
                assert_same_rotation(euler_to_quat(order, from_matrix.angles), q, 1e-12);
            }
        }
    }

    #[test]
    fn gimbal_lock_zyx_matches_hand_computation() {
        // Rz(a) Ry(90°) Rx(c) = Rz(a - c) Ry(90°), and Rz(a) Ry(-90°) Rx(c) = Rz(a + c) Ry(-90°).
        let tait_bryan = EulerOrder::ZYX;
        let deg = |d: f64| d.to_radians();
        let up = quat_to_euler(
            tait_bryan,
            euler_to_quat(tait_bryan, [deg(10.0), deg(90.0), deg(30.0)]),
        );
        let down = quat_to_euler(
            tait_bryan,
            euler_to_quat(tait_bryan, [deg(10.0), deg(-90.0), deg(30.0)]),
        );
        for (got, want) in up.angles.iter().zip([deg(-20.0), deg(90.0), 0.0]) {
            assert!((got - want).abs() < 1e-12, "{up:?}");
        }
        for (got, want) in down.angles.iter().zip([deg(40.0), deg(-90.0), 0.0]) {
            assert!((got - want).abs() < 1e-12, "{down:?}");
        }
    }

    #[test]
    fn identity_is_zero_angles_and_not_in_lock_for_tait_bryan() {
        for order in EulerOrder::ALL {
            let e = quat_to_euler(order, DQuat::IDENTITY);
            assert_same_rotation(euler_to_quat(order, e.angles), DQuat::IDENTITY, 1e-15);
            assert_eq!(e.gimbal_lock, order.is_proper(), "{order}");
        }
    }

    proptest! {
        #[test]
        fn euler_quat_euler_round_trip(idx in 0usize..24, u in prop::array::uniform3(0.0f64..1.0)) {
            let order = EulerOrder::ALL[idx];
            let angles = principal_angles(order, u, 1e-3);
            let e = quat_to_euler(order, euler_to_quat(order, angles));
            prop_assert!(!e.gimbal_lock);
            for (got, want) in e.angles.iter().zip(angles) {
                prop_assert!((got - want).abs() < 1e-10, "{order}: {:?} vs {:?}", e.angles, angles);
            }
        }

        #[test]
        fn euler_mat_euler_round_trip(idx in 0usize..24, u in prop::array::uniform3(0.0f64..1.0)) {
            let order = EulerOrder::ALL[idx];
            let angles = principal_angles(order, u, 1e-3);
            let e = mat3_to_euler(order, euler_to_mat3(order, angles));
            for (got, want) in e.angles.iter().zip(angles) {
                prop_assert!((got - want).abs() < 1e-10, "{order}: {:?} vs {:?}", e.angles, angles);
            }
        }

        #[test]
        fn random_rotations_reproduce(idx in 0usize..24, q in unit_quat()) {
            let order = EulerOrder::ALL[idx];
            let e = quat_to_euler(order, q);
            prop_assert!(in_principal_range(order, e.angles), "{order}: {:?}", e.angles);
            prop_assert!(rotation_distance(euler_to_quat(order, e.angles), q) < 1e-12);
            let m = mat3_to_euler(order, DMat3::from_quat(q));
            prop_assert!(rotation_distance(euler_to_quat(order, m.angles), q) < 1e-12);
        }

        #[test]
        fn near_lock_rotations_reproduce(
            idx in 0usize..24,
            first in -PI..PI,
            third in -PI..PI,
            offset in prop_oneof![Just(0.0), -1e-4f64..1e-4, -1e-6f64..1e-6, -2e-9f64..2e-9],
            which in 0usize..2,
        ) {
            let order = EulerOrder::ALL[idx];
            let angles = [first, lock_middle_angle(order)[which] + offset, third];
            let q = euler_to_quat(order, angles);
            let e = quat_to_euler(order, q);
            // Outside the lock tolerance the decomposition is exact; inside it the scipy rule
            // drops at most about the tolerance.
            let bound = if e.gimbal_lock { 4.0 * super::super::GIMBAL_LOCK_TOLERANCE } else { 1e-11 };
            prop_assert!(rotation_distance(euler_to_quat(order, e.angles), q) < bound,
                "{order}: {:?} from {:?}", e.angles, angles);
            prop_assert!(in_principal_range(order, e.angles));
        }
    }
}
