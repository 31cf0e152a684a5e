//! Interpolating between two orientations: slerp (both of the lecture's formulas) and nlerp.

use glam::DQuat;

use super::angle_math::sin_ratio;

/// Flips `q1` to `q0`'s hemisphere when `shortest` and `q0 · q1 < 0`.
fn align(q0: DQuat, q1: DQuat, shortest: bool) -> DQuat {
    if shortest && q0.dot(q1) < 0.0 {
        -q1
    } else {
        q1
    }
}

/// A unit quaternion orthogonal (as a 4-vector) to `q`: the great circle to use when `q1 = -q0`.
fn perpendicular(q: DQuat) -> DQuat {
    DQuat::from_xyzw(q.w, -q.z, q.y, -q.x)
}

/// The angle Ω between unit quaternions as 4-vectors, in [0, π], accurate near 0 and π.
fn arc_angle(q0: DQuat, q1: DQuat) -> f64 {
    2.0 * (q0 - q1).length().atan2((q0 + q1).length())
}

/// The angle (radians, in [0, π]) of the rotation taking unit `a` to unit `b`; `q` and `-q`
/// count as the same rotation. Accurate for tiny and near-π angles (from `atan2`).
pub fn rotation_angle(a: DQuat, b: DQuat) -> f64 {
    let omega = arc_angle(a, b);
    2.0 * omega.min(std::f64::consts::PI - omega)
}

/// Spherical linear interpolation by the sine formula
/// `sin((1−t)Ω)/sin Ω · q0 + sin(tΩ)/sin Ω · q1`, `cos Ω = q0 · q1`; unit inputs expected.
/// With `shortest`, `q1` is flipped when `q0 · q1 < 0`. Stable as Ω → 0; for `q1 = -q0` (no
/// unique arc) it turns through a fixed perpendicular quaternion.
pub fn slerp(q0: DQuat, q1: DQuat, t: f64, shortest: bool) -> DQuat {
    let q1 = align(q0, q1, shortest);
    let omega = arc_angle(q0, q1);
    if omega.sin() < 1e-12 && omega > 1.0 {
        // q1 ≈ -q0: every great circle through both is an answer; pick a fixed one.
        let (s, c) = (t * omega).sin_cos();
        return q0 * c + perpendicular(q0) * s;
    }
    q0 * sin_ratio(1.0 - t, omega) + q1 * sin_ratio(t, omega)
}

/// Spherical linear interpolation by the power formula `(q1 q0⁻¹)^t q0`; agrees with [`slerp`].
pub fn slerp_power(q0: DQuat, q1: DQuat, t: f64, shortest: bool) -> DQuat {
    let q1 = align(q0, q1, shortest);
    // delta = (cos φ, u sin φ) with φ = Ω in [0, π]; delta^t = (cos tφ, u sin tφ).
    let delta = q1 * q0.conjugate();
    let v = delta.xyz();
    let phi = v.length().atan2(delta.w);
    if phi.sin() < 1e-12 && phi > 1.0 {
        return slerp(q0, q1, t, false);
    }
    let (s_over, c) = (sin_ratio(t, phi), (t * phi).cos());
    let power = DQuat::from_xyzw(v.x * s_over, v.y * s_over, v.z * s_over, c);
    power * q0
}

/// Normalized linear interpolation `normalize((1 − t) q0 + t q1)`: the same path as slerp, not at
/// constant speed. Falls back to [`slerp`] where the sum vanishes (`q1 = -q0`, t = ½).
pub fn nlerp(q0: DQuat, q1: DQuat, t: f64, shortest: bool) -> DQuat {
    let q1 = align(q0, q1, shortest);
    let sum = q0 * (1.0 - t) + q1 * t;
    let length = sum.length();
    if length > 1e-9 {
        sum * (1.0 / length)
    } else {
        slerp(q0, q1, t, false)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_same_rotation, rotation_distance, unit_quat};
    use super::*;
    use glam::DVec3;
    use proptest::prelude::*;

    #[test]
    fn shortest_path_flips_the_far_hemisphere() {
        let q0 = DQuat::IDENTITY;
        let q1 = -DQuat::from_rotation_z(0.4); // the same rotation, other hemisphere
        let mid_short = slerp(q0, q1, 0.5, true);
        assert_same_rotation(mid_short, DQuat::from_rotation_z(0.2), 1e-15);
        // The long way round turns by the other 2π - 0.4 (half of it at t = ½).
        let mid_long = slerp(q0, q1, 0.5, false);
        assert_same_rotation(
            mid_long,
            DQuat::from_rotation_z(0.2 - std::f64::consts::PI),
            1e-14,
        );
        assert_same_rotation(slerp_power(q0, q1, 0.5, false), mid_long, 1e-14);
        assert_same_rotation(nlerp(q0, q1, 0.5, true), mid_short, 1e-15);
    }

    #[test]
    fn stable_for_tiny_and_zero_angles() {
        let q0 = DQuat::from_rotation_x(0.3);
        for &tiny in &[0.0, 1e-15, 1e-10, 1e-7] {
            let q1 = DQuat::from_rotation_x(0.3 + tiny);
            for &t in &[0.0, 0.25, 1.0] {
                let expected = DQuat::from_rotation_x(0.3 + tiny * t);
                for q in [
                    slerp(q0, q1, t, true),
                    slerp_power(q0, q1, t, true),
                    nlerp(q0, q1, t, true),
                ] {
                    assert!(q.is_finite() && (q.length() - 1.0).abs() < 1e-15);
                    assert_same_rotation(q, expected, 1e-15);
                }
            }
        }
    }

    #[test]
    fn antipodal_inputs_do_not_break() {
        let q0 = DQuat::from_rotation_y(0.7);
        for q in [
            slerp(q0, -q0, 0.5, false),
            slerp_power(q0, -q0, 0.5, false),
            nlerp(q0, -q0, 0.5, false),
        ] {
            assert!(q.is_finite() && (q.length() - 1.0).abs() < 1e-14, "{q:?}");
        }
        assert_same_rotation(slerp(q0, -q0, 0.5, true), q0, 1e-15);
    }

    #[test]
    fn nlerp_differs_from_slerp_in_the_middle_of_the_half() {
        let q0 = DQuat::IDENTITY;
        let q1 = DQuat::from_rotation_z(2.0);
        // Both are exact at 0, ½ and 1; nlerp lags/leads in between.
        assert_same_rotation(nlerp(q0, q1, 0.5, true), slerp(q0, q1, 0.5, true), 1e-15);
        let gap = rotation_distance(nlerp(q0, q1, 0.25, true), slerp(q0, q1, 0.25, true));
        // Hand computation: nlerp at t=¼ turns by 2·atan(¼ sin 1 / (¾ + ¼ cos 1)) vs 0.5 rad for slerp.
        let nlerp_angle = 2.0 * (0.25 * 1f64.sin()).atan2(0.75 + 0.25 * 1f64.cos());
        assert!((gap - (0.5 - nlerp_angle).abs()).abs() < 1e-14, "{gap}");
        assert!(gap > 0.02);
    }

    #[test]
    fn slerp_has_constant_angular_speed() {
        let q0 = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.4);
        let q1 = DQuat::from_axis_angle(DVec3::new(-3.0, 0.5, 1.0).normalize(), 2.2);
        let total = rotation_distance(q0, q1);
        let steps = 64;
        for n in 0..steps {
            let (t0, t1) = (n as f64 / steps as f64, (n + 1) as f64 / steps as f64);
            let step = rotation_distance(slerp(q0, q1, t0, true), slerp(q0, q1, t1, true));
            assert!(
                (step - total / steps as f64).abs() < 1e-12,
                "step {n}: {step}"
            );
        }
        // nlerp does not: its steps differ across the arc.
        let first = rotation_distance(nlerp(q0, q1, 0.0, true), nlerp(q0, q1, 1.0 / 64.0, true));
        let middle = rotation_distance(
            nlerp(q0, q1, 0.5, true),
            nlerp(q0, q1, 0.5 + 1.0 / 64.0, true),
        );
        assert!((first - middle).abs() > 1e-4);
    }

    proptest! {
        #[test]
        fn both_slerp_formulas_agree(q0 in unit_quat(), q1 in unit_quat(), t in -0.5f64..1.5, shortest in any::<bool>()) {
            let a = slerp(q0, q1, t, shortest);
            let b = slerp_power(q0, q1, t, shortest);
            prop_assert!((a - b).length() < 1e-12, "{a:?} vs {b:?}");
            prop_assert!((a.length() - 1.0).abs() < 1e-13);
        }

        #[test]
        fn slerp_hits_the_ends(q0 in unit_quat(), q1 in unit_quat()) {
            prop_assert!((slerp(q0, q1, 0.0, false) - q0).length() < 1e-14);
            prop_assert!((slerp(q0, q1, 1.0, false) - q1).length() < 1e-14);
            prop_assert!(rotation_distance(slerp(q0, q1, 1.0, true), q1) < 1e-13);
        }

        #[test]
        fn shortest_slerp_never_turns_more_than_pi(q0 in unit_quat(), q1 in unit_quat(), t in 0.0f64..1.0) {
            let total = rotation_distance(q0, q1);
            let part = rotation_distance(q0, slerp(q0, q1, t, true));
            prop_assert!((part - t * total).abs() < 1e-9, "{part} vs {}", t * total);
        }
    }
}
