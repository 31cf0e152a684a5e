//! Euler angles that do not jump: among all triples that give a rotation, the one closest to a
//! reference (the previous frame's or the slider's current values).

use glam::DQuat;
use std::f64::consts::PI;

use super::angle_math::{nearest_equivalent_angle, wrap_to_pi};
use super::euler::EulerAngles;
use super::euler_chart::{Chart, Lock};
use super::euler_order::EulerOrder;

fn squared_distance(a: (f64, f64, f64), b: (f64, f64, f64)) -> f64 {
    (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2) + (a.2 - b.2).powi(2)
}

/// The Euler angles of `q` in `order` closest (Euclidean, radians) to `reference`.
///
/// Searched over both branches, every ±2πk per angle and, in gimbal lock, the whole
/// one-parameter family of triples with the same rotation about the aligned axes. Use it for
/// sliders and curves: a continuous rotation gives continuous angles, through ±180° and through
/// lock. The result reproduces `q` (within about the lock tolerance when in lock).
pub fn quat_to_euler_nearest(order: EulerOrder, q: DQuat, reference: [f64; 3]) -> EulerAngles {
    let chart = Chart::new(order);
    let d = chart.decompose(q);
    let r = chart.chart_angles(reference);
    let nearest_beta = || {
        let plus = nearest_equivalent_angle(d.beta, r.1);
        let minus = nearest_equivalent_angle(-d.beta, r.1);
        if (plus - r.1).abs() <= (minus - r.1).abs() {
            plus
        } else {
            minus
        }
    };
    let (alpha, beta, gamma) = match d.lock {
        Lock::None => {
            let near = |(a, b, c): (f64, f64, f64)| {
                (
                    nearest_equivalent_angle(a, r.0),
                    nearest_equivalent_angle(b, r.1),
                    nearest_equivalent_angle(c, r.2),
                )
            };
            let (alpha, gamma) = (d.half_sum - d.half_diff, d.half_sum + d.half_diff);
            let first = near((alpha, d.beta, gamma));
            let second = near((alpha + PI, -d.beta, gamma + PI));
            if squared_distance(first, r) <= squared_distance(second, r) {
                first
            } else {
                second
            }
        }
        Lock::Sum => {
            // α + γ' ≡ 2·half_sum: move both equally from the reference onto that line.
            let t = wrap_to_pi(2.0 * d.half_sum - (r.0 + r.2));
            (r.0 + 0.5 * t, nearest_beta(), r.2 + 0.5 * t)
        }
        Lock::Difference => {
            // γ' − α ≡ 2·half_diff.
            let t = wrap_to_pi(2.0 * d.half_diff - (r.2 - r.0));
            (r.0 - 0.5 * t, nearest_beta(), r.2 + 0.5 * t)
        }
    };
    EulerAngles {
        angles: chart.user_angles(alpha, beta, gamma),
        gimbal_lock: d.lock != Lock::None,
    }
}

#[cfg(test)]
mod tests {
    use super::super::euler::{euler_to_quat, quat_to_euler};
    use super::super::test_support::{rotation_distance, unit_quat};
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    fn max_step(a: [f64; 3], b: [f64; 3]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// Follows `path(t)` with `quat_to_euler_nearest`, starting from the exact angles at t = 0;
    /// returns the largest per-sample jump and the largest reproduction error.
    fn follow(
        order: EulerOrder,
        samples: usize,
        path: impl Fn(f64) -> [f64; 3],
    ) -> (f64, f64, usize) {
        let mut previous = path(0.0);
        let (mut jump, mut error, mut locked) = (0.0f64, 0.0f64, 0);
        for n in 1..=samples {
            let q = euler_to_quat(order, path(n as f64 / samples as f64));
            let e = quat_to_euler_nearest(order, q, previous);
            locked += e.gimbal_lock as usize;
            jump = jump.max(max_step(previous, e.angles));
            error = error.max(rotation_distance(euler_to_quat(order, e.angles), q));
            previous = e.angles;
        }
        (jump, error, locked)
    }

    #[test]
    fn sweep_through_gimbal_lock_is_continuous() {
        const SAMPLES: usize = 200;
        for order in EulerOrder::ALL {
            let lock = if order.is_proper() { 0.0 } else { FRAC_PI_2 };
            // The middle angle crosses lock exactly at the middle sample.
            let path = |t: f64| [0.5 + 1.0 * t, lock + 0.6 * (t - 0.5), -0.3 + 0.8 * t];
            let (jump, error, locked) = follow(order, SAMPLES, path);
            assert!(locked >= 1, "{order}: the sweep never hit lock");
            // Per-sample motion of the path is at most 1/200 rad; allow a few samples' worth.
            assert!(jump < 0.02, "{order}: jump {jump}");
            assert!(error < 1e-9, "{order}: reproduction {error:e}");
        }
    }

    #[test]
    fn sweep_through_180_degrees_unwraps() {
        for order in EulerOrder::ALL {
            let middle = if order.is_proper() { 1.0 } else { 0.3 };
            let path = |t: f64| [2.8 + 0.8 * t, middle, -2.9 - 0.7 * t];
            let mut previous = path(0.0);
            for n in 1..=100 {
                let truth = path(n as f64 / 100.0);
                let e = quat_to_euler_nearest(order, euler_to_quat(order, truth), previous);
                assert!(
                    max_step(e.angles, truth) < 1e-9,
                    "{order}: {:?} vs {truth:?}",
                    e.angles
                );
                previous = e.angles;
            }
            // The principal angles, by contrast, wrap around.
            let end = quat_to_euler(order, euler_to_quat(order, path(1.0)));
            assert!(
                end.angles[0] < 0.0 && end.angles[2] > 0.0,
                "{order}: {:?}",
                end.angles
            );
        }
    }

    #[test]
    fn lock_family_projection_hits_the_reference_when_it_is_on_the_family() {
        let tait_bryan = EulerOrder::ZYX;
        // Rz(a) Ry(90°) Rx(c) only depends on a - c: any (a + s, 90°, c + s) is the same rotation.
        let q = euler_to_quat(tait_bryan, [0.7, FRAC_PI_2, 0.2]);
        let e = quat_to_euler_nearest(tait_bryan, q, [1.7, FRAC_PI_2, 1.2]);
        assert!(e.gimbal_lock);
        assert!(
            max_step(e.angles, [1.7, FRAC_PI_2, 1.2]) < 1e-12,
            "{:?}",
            e.angles
        );
    }

    proptest! {
        #[test]
        fn nearest_reproduces_and_is_no_farther_than_principal(
            idx in 0usize..24,
            q in unit_quat(),
            reference in prop::array::uniform3(-10.0f64..10.0),
        ) {
            let order = EulerOrder::ALL[idx];
            let e = quat_to_euler_nearest(order, q, reference);
            prop_assert!(rotation_distance(euler_to_quat(order, e.angles), q) < 1e-11);
            let principal = quat_to_euler(order, q).angles;
            let dist = |a: [f64; 3]| a.iter().zip(reference).map(|(x, r)| (x - r).powi(2)).sum::<f64>();
            prop_assert!(dist(e.angles) <= dist(principal) + 1e-9);
            // Each angle is within π of its reference value.
            for (x, r) in e.angles.iter().zip(reference) {
                prop_assert!((x - r).abs() <= PI + 1e-9, "{:?} vs {reference:?}", e.angles);
            }
        }

        #[test]
        fn exact_angles_are_found_near_themselves(
            idx in 0usize..24,
            angles in prop::array::uniform3(-6.0f64..6.0),
            noise in prop::array::uniform3(-0.01f64..0.01),
        ) {
            let order = EulerOrder::ALL[idx];
            let reference = [angles[0] + noise[0], angles[1] + noise[1], angles[2] + noise[2]];
            let e = quat_to_euler_nearest(order, euler_to_quat(order, angles), reference);
            let d = chart_distance_to_lock(order, angles[1]);
            // Away from lock the exact triple is the unique nearest one.
            prop_assume!(d > 0.05);
            prop_assert!(max_step(e.angles, angles) < 1e-9, "{order}: {:?} vs {angles:?}", e.angles);
        }
    }

    /// Distance of a middle angle from the nearest lock value of `order`.
    fn chart_distance_to_lock(order: EulerOrder, middle: f64) -> f64 {
        let lock = if order.is_proper() { 0.0 } else { FRAC_PI_2 };
        let m = wrap_to_pi(middle - lock);
        m.abs().min(PI - m.abs())
    }
}
