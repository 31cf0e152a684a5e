//! Spherical cubic interpolation (Shoemake's squad) through a sequence of key orientations.

use glam::DQuat;

use super::axis_angle::{quat_to_rotvec, rotvec_to_quat};
use super::interp::slerp;

/// Squad between keys `q0` and `q1` with inner control points `a0`, `a1` (from
/// [`squad_control`]): `slerp(slerp(q0, q1, t), slerp(a0, a1, t), 2t(1 − t))`, no hemisphere
/// flips (make the keys consistent first with [`align_hemispheres`]). Interpolates the keys at
/// t = 0 and 1 and is C¹ across keys.
pub fn squad(q0: DQuat, a0: DQuat, a1: DQuat, q1: DQuat, t: f64) -> DQuat {
    let outer = slerp(q0, q1, t, false);
    let inner = slerp(a0, a1, t, false);
    slerp(outer, inner, 2.0 * t * (1.0 - t), false)
}

/// The inner control point at key `cur` with neighbours `prev` and `next`:
/// `a = cur · exp(−(log(cur⁻¹ next) + log(cur⁻¹ prev)) / 4)`. At an end key pass the key itself
/// as the missing neighbour. The logs take the short way, whatever the neighbours' signs.
pub fn squad_control(prev: DQuat, cur: DQuat, next: DQuat) -> DQuat {
    let inverse = cur.conjugate();
    // quat_to_rotvec is 2·log, and rotvec_to_quat(v) = exp(v/2).
    let to_next = quat_to_rotvec(inverse * next);
    let to_prev = quat_to_rotvec(inverse * prev);
    cur * rotvec_to_quat(-(to_next + to_prev) * 0.25)
}

/// Flips keys in place so that each is in the hemisphere of the one before (`q_i · q_{i+1} ≥ 0`),
/// which squad and other non-flipping interpolations need to take the short way.
pub fn align_hemispheres(keys: &mut [DQuat]) {
    for n in 1..keys.len() {
        if keys[n - 1].dot(keys[n]) < 0.0 {
            keys[n] = -keys[n];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_same_rotation, rotation_distance};
    use super::*;
    use glam::DVec3;

    fn keys() -> [DQuat; 4] {
        let mut keys = [
            DQuat::from_axis_angle(DVec3::new(1.0, 0.0, 0.0), 0.2),
            -DQuat::from_axis_angle(DVec3::new(0.0, 1.0, 1.0).normalize(), 1.1),
            DQuat::from_axis_angle(DVec3::new(1.0, -1.0, 2.0).normalize(), 2.0),
            DQuat::from_axis_angle(DVec3::new(0.0, 0.0, 1.0), -0.5),
        ];
        align_hemispheres(&mut keys);
        keys
    }

    fn controls(k: &[DQuat; 4]) -> [DQuat; 4] {
        [
            squad_control(k[0], k[0], k[1]),
            squad_control(k[0], k[1], k[2]),
            squad_control(k[1], k[2], k[3]),
            squad_control(k[2], k[3], k[3]),
        ]
    }

    /// Angular velocity (world frame) of a curve from a one-sided difference `q(t1) q(t0)⁻¹`.
    fn angular_velocity(q0: DQuat, q1: DQuat, dt: f64) -> DVec3 {
        quat_to_rotvec(q1 * q0.conjugate()) / dt
    }

    #[test]
    fn squad_interpolates_its_keys() {
        let k = keys();
        let a = controls(&k);
        for n in 0..3 {
            assert_same_rotation(squad(k[n], a[n], a[n + 1], k[n + 1], 0.0), k[n], 1e-15);
            assert_same_rotation(squad(k[n], a[n], a[n + 1], k[n + 1], 1.0), k[n + 1], 1e-14);
        }
    }

    #[test]
    fn squad_is_c1_at_inner_keys() {
        let k = keys();
        let a = controls(&k);
        let h = 1e-6;
        for n in 1..3 {
            let left = angular_velocity(squad(k[n - 1], a[n - 1], a[n], k[n], 1.0 - h), k[n], h);
            let right = angular_velocity(k[n], squad(k[n], a[n], a[n + 1], k[n + 1], h), h);
            assert!(left.length() > 0.1);
            assert!(
                (left - right).length() < 1e-4 * left.length(),
                "key {n}: {left:?} vs {right:?}"
            );
        }
        // Plain slerp between the same keys has a kink there: the check above can fail.
        let left = angular_velocity(slerp(k[0], k[1], 1.0 - h, false), k[1], h);
        let right = angular_velocity(k[1], slerp(k[1], k[2], h, false), h);
        assert!((left - right).length() > 0.1);
    }

    #[test]
    fn control_of_evenly_spaced_keys_is_the_key() {
        // Keys on one geodesic at equal spacing: the logs cancel and squad reduces to slerp.
        let step = DQuat::from_rotation_y(0.3);
        let (q0, q1, q2) = (DQuat::IDENTITY, step, step * step);
        assert_same_rotation(squad_control(q0, q1, q2), q1, 1e-15);
        assert!(rotation_distance(squad(q0, q0, q1, q1, 0.4), slerp(q0, q1, 0.4, false)) < 1e-15);
    }

    #[test]
    fn align_hemispheres_keeps_rotations() {
        let mut k = [
            DQuat::IDENTITY,
            -DQuat::from_rotation_x(0.1),
            DQuat::from_rotation_x(0.2),
        ];
        let before = k;
        align_hemispheres(&mut k);
        for (a, b) in k.iter().zip(before) {
            assert_same_rotation(*a, b, 0.0);
        }
        assert!(k.windows(2).all(|w| w[0].dot(w[1]) >= 0.0));
    }
}
