//! Axis–angle and rotation vectors: the exponential and logarithm maps of unit quaternions.

use glam::{DQuat, DVec3};
use std::f64::consts::TAU;

use super::angle_math::sinc;

/// The quaternion `(cos θ/2, u sin θ/2)` of a rotation by `angle` (radians) about `axis`
/// (normalized here); a zero or non-finite axis gives the identity.
pub fn axis_angle_to_quat(axis: DVec3, angle: f64) -> DQuat {
    match axis.try_normalize() {
        Some(u) if angle.is_finite() => {
            let (s, c) = (0.5 * angle).sin_cos();
            DQuat::from_xyzw(u.x * s, u.y * s, u.z * s, c)
        }
        _ => DQuat::IDENTITY,
    }
}

/// The unit axis and angle in [0, π] of `q` (q and -q alike); the identity gives (+x, 0).
pub fn quat_to_axis_angle(q: DQuat) -> (DVec3, f64) {
    let v = quat_to_rotvec(q);
    let angle = v.length();
    if angle > 0.0 {
        (v / angle, angle)
    } else {
        (DVec3::X, 0.0)
    }
}

/// The exponential map: rotation vector `v` (axis × angle, radians) to a unit quaternion.
/// Exact near 0 (Taylor series of sin(θ/2)/θ); a non-finite vector gives the identity.
pub fn rotvec_to_quat(v: DVec3) -> DQuat {
    if !v.is_finite() {
        return DQuat::IDENTITY;
    }
    let angle = v.length();
    let scale = 0.5 * sinc(0.5 * angle);
    let w = (0.5 * angle).cos();
    DQuat::from_xyzw(v.x * scale, v.y * scale, v.z * scale, w)
}

/// Whether `q` is in the canonical hemisphere: w > 0, or w = 0 and the first non-zero of
/// (x, y, z) positive. Exactly one of q and -q is canonical (for q ≠ 0).
fn is_canonical(q: DQuat) -> bool {
    if q.w != 0.0 {
        return q.w > 0.0;
    }
    [q.x, q.y, q.z]
        .into_iter()
        .find(|c| *c != 0.0)
        .is_none_or(|c| c > 0.0)
}

/// The logarithm map: the rotation vector of `q` (any non-zero length) with angle in [0, π].
/// Insensitive to the sign of `q`; accurate near 0 and near π (angle from `atan2`).
pub fn quat_to_rotvec(q: DQuat) -> DVec3 {
    let q = if is_canonical(q) { q } else { -q };
    let v = q.xyz();
    let s = v.length();
    if s == 0.0 || !s.is_finite() || !q.w.is_finite() {
        return DVec3::ZERO;
    }
    let angle = 2.0 * s.atan2(q.w);
    v * (angle / s)
}

/// The rotation vector of `q` closest to `reference`: `(θ + 2πk) u` over all integers k
/// (negative multiples cover the opposite axis). At the identity, whose axis is arbitrary, the
/// candidates are the multiples of 2π along the reference's direction.
pub fn rotvec_nearest(q: DQuat, reference: DVec3) -> DVec3 {
    let principal = quat_to_rotvec(q);
    let angle = principal.length();
    let axis = match (principal / angle).try_normalize() {
        Some(axis) if angle > 0.0 => axis,
        _ => match reference.try_normalize() {
            Some(dir) => dir,
            None => return DVec3::ZERO,
        },
    };
    let along = reference.dot(axis);
    let turns = ((along - angle) / TAU).round();
    axis * (angle + TAU * turns)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_same_rotation, rotation_distance, unit_quat, vec3_in};
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::PI;

    #[test]
    fn axis_angle_matches_glam_and_the_formula() {
        let axis = DVec3::new(1.0, -2.0, 0.5);
        let q = axis_angle_to_quat(axis * 3.0, 1.2);
        let u = axis.normalize();
        assert!((q.w - 0.6f64.cos()).abs() < 1e-15);
        assert!((q.xyz() - u * 0.6f64.sin()).length() < 1e-15);
        assert_same_rotation(q, DQuat::from_axis_angle(u, 1.2), 1e-15);
        assert_eq!(axis_angle_to_quat(DVec3::ZERO, 1.0), DQuat::IDENTITY);
        let (back_axis, back_angle) = quat_to_axis_angle(q);
        assert!((back_axis - u).length() < 1e-15 && (back_angle - 1.2).abs() < 1e-15);
        assert_eq!(quat_to_axis_angle(DQuat::IDENTITY), (DVec3::X, 0.0));
    }

    #[test]
    fn exp_log_near_zero_is_exact() {
        for &angle in &[1e-12, 1e-9, 1e-6, 1e-4, 1e-3] {
            let v = DVec3::new(0.6, -0.8, 0.0) * angle;
            let q = rotvec_to_quat(v);
            assert!((q.length() - 1.0).abs() < 1e-15);
            assert!(
                (q.xyz() - v * 0.5).length() <= 1e-16 * angle + angle.powi(3),
                "{angle}"
            );
            let back = quat_to_rotvec(q);
            assert!((back - v).length() <= 1e-15 * angle, "{angle}: {back:?}");
        }
        assert_eq!(rotvec_to_quat(DVec3::ZERO), DQuat::IDENTITY);
        assert_eq!(quat_to_rotvec(DQuat::IDENTITY), DVec3::ZERO);
    }

    #[test]
    fn exp_log_near_and_at_pi() {
        let axis = DVec3::new(2.0, 3.0, -6.0) / 7.0;
        for &angle in &[PI - 1e-9, PI - 1e-12, PI] {
            let v = axis * angle;
            let back = quat_to_rotvec(rotvec_to_quat(v));
            assert!((back - v).length() < 1e-14, "{angle}: {back:?}");
        }
        // Just past π the principal vector flips to the opposite axis with angle < π.
        let past = quat_to_rotvec(rotvec_to_quat(axis * (PI + 1e-9)));
        assert!((past + axis * (PI - 1e-9)).length() < 1e-14, "{past:?}");
        // At exactly π, q and -q give the same vector.
        let q = DQuat::from_xyzw(axis.x, axis.y, axis.z, 0.0);
        assert_eq!(quat_to_rotvec(q), quat_to_rotvec(-q));
    }

    #[test]
    fn nearest_rotvec_unwraps_and_handles_identity() {
        let axis = DVec3::Z;
        let q = rotvec_to_quat(axis * 3.0);
        // Just past π along +z the principal log says -z (2π - 3.0); the reference asks for +z.
        let q_past = rotvec_to_quat(axis * 3.5);
        assert!((quat_to_rotvec(q_past) - axis * (3.5 - TAU)).length() < 1e-14);
        assert!((rotvec_nearest(q_past, axis * 3.0) - axis * 3.5).length() < 1e-14);
        assert!((rotvec_nearest(q, axis * 10.0) - axis * (3.0 + TAU)).length() < 1e-13);
        assert!(
            (rotvec_nearest(DQuat::IDENTITY, DVec3::new(0.0, 7.0, 0.0))
                - DVec3::new(0.0, TAU, 0.0))
            .length()
                < 1e-14
        );
        assert_eq!(
            rotvec_nearest(DQuat::IDENTITY, DVec3::new(0.0, 1.0, 0.0)),
            DVec3::ZERO
        );
    }

    proptest! {
        #[test]
        fn log_exp_round_trip(q in unit_quat()) {
            let v = quat_to_rotvec(q);
            prop_assert!(v.length() <= PI + 1e-15);
            prop_assert!(rotation_distance(rotvec_to_quat(v), q) < 1e-14);
            prop_assert_eq!(quat_to_rotvec(-q), v);
        }

        #[test]
        fn exp_log_round_trip_inside_pi(v in vec3_in(1.8)) {
            prop_assume!(v.length() < PI - 1e-6);
            prop_assert!((quat_to_rotvec(rotvec_to_quat(v)) - v).length() < 1e-13);
        }

        #[test]
        fn nearest_is_equivalent_and_no_farther(q in unit_quat(), reference in vec3_in(20.0)) {
            let n = rotvec_nearest(q, reference);
            prop_assert!(rotation_distance(rotvec_to_quat(n), q) < 1e-12);
            prop_assert!((n - reference).length() <= (quat_to_rotvec(q) - reference).length() + 1e-12);
        }
    }
}
