//! Swing–twist decomposition: a rotation as a twist about a bone's axis followed by a swing of
//! that axis (what twist limits and twist bones need).

use glam::{DQuat, DVec3};

/// Below this squared length of the twist's (w, projected vector) the twist is undefined (the
/// swing is a half turn that sends the axis to its opposite); the twist is then the identity.
const DEGENERATE_TWIST: f64 = 1e-24;

/// Splits `q` into `(swing, twist)` with `q = swing * twist`: `twist` rotates about `twist_axis`
/// (normalized here), `swing` about an axis perpendicular to it. When the swing is a half turn
/// (the twist is undefined) the twist is the identity; a zero axis gives `(q, identity)`.
pub fn swing_twist(q: DQuat, twist_axis: DVec3) -> (DQuat, DQuat) {
    let Some(axis) = twist_axis.try_normalize() else {
        return (q, DQuat::IDENTITY);
    };
    let projected = axis * q.xyz().dot(axis);
    let unnormalized = DQuat::from_xyzw(projected.x, projected.y, projected.z, q.w);
    let length_squared = unnormalized.length_squared();
    let twist = if length_squared > DEGENERATE_TWIST {
        unnormalized * (1.0 / length_squared.sqrt())
    } else {
        DQuat::IDENTITY
    };
    (q * twist.conjugate(), twist)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_same_rotation, unit_quat, vec3_in};
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn known_split() {
        // Twist 0.7 about y, then swing 0.4 about x.
        let swing = DQuat::from_rotation_x(0.4);
        let twist = DQuat::from_rotation_y(0.7);
        let (s, t) = swing_twist(swing * twist, DVec3::Y * 3.0);
        assert_same_rotation(s, swing, 1e-15);
        assert_same_rotation(t, twist, 1e-15);
    }

    #[test]
    fn half_turn_swing_is_robust() {
        // A half turn about x sends y to -y: the twist about y is undefined.
        let q = DQuat::from_rotation_x(std::f64::consts::PI);
        let (s, t) = swing_twist(q, DVec3::Y);
        assert!(s.is_finite() && t.is_finite());
        assert_same_rotation(s * t, q, 1e-15);
        // Slightly off the half turn the split is still exact.
        let q = DQuat::from_rotation_x(std::f64::consts::PI - 1e-9) * DQuat::from_rotation_y(0.3);
        let (s, t) = swing_twist(q, DVec3::Y);
        assert_same_rotation(s * t, q, 1e-15);
        assert!(s.xyz().dot(DVec3::Y).abs() < 1e-15);
        assert_eq!(swing_twist(q, DVec3::ZERO), (q, DQuat::IDENTITY));
    }

    proptest! {
        #[test]
        fn reconstructs_and_twist_is_about_the_axis(q in unit_quat(), axis in vec3_in(1.0)) {
            prop_assume!(axis.length() > 0.1);
            let (swing, twist) = swing_twist(q, axis);
            let u = axis.normalize();
            prop_assert!((swing * twist - q).length() < 1e-14);
            prop_assert!(((twist.length()) - 1.0).abs() < 1e-14);
            // The twist's vector part is parallel to the axis, the swing's perpendicular to it.
            prop_assert!(twist.xyz().cross(u).length() < 1e-14);
            prop_assert!(swing.xyz().dot(u).abs() < 1e-14);
            // The twist leaves the axis fixed.
            prop_assert!((twist * u - u).length() < 1e-14);
        }
    }
}
