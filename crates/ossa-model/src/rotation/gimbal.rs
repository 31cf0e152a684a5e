//! Gimbal lock as linear algebra: the Jacobian from Euler angle rates to angular velocity, its
//! rank (how many independent directions the three angles still reach) and the rates a given
//! angular velocity needs, which blow up at lock.
//!
//! The Jacobian's columns are unit vectors; the middle one is perpendicular to both others, so
//! with `s` = (first column · third column), `JᵀJ` has eigenvalues 1, 1 + |s|, 1 − |s|:
//! σ_min² = 1 − |s| and |det J| = sqrt(1 − s²). For Tait–Bryan orders s = ±sin β (lock at
//! β = ±90°), for proper Euler orders s = cos β (lock at β = 0° and 180°).

use glam::{DMat3, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};

use super::euler::axis_quat;
use super::euler_chart::GIMBAL_LOCK_TOLERANCE;
use super::euler_order::EulerOrder;
use super::matrix::numerical_rank;

/// The unit vector of coordinate axis `axis` (0 = x, 1 = y, 2 = z).
fn axis_vector(axis: usize) -> DVec3 {
    match axis % 3 {
        0 => DVec3::X,
        1 => DVec3::Y,
        _ => DVec3::Z,
    }
}

/// The world-frame angular velocity per unit rate of each angle (the columns, in letter order) at
/// Euler `angles` (radians) in `order`. Intrinsic `ABC`, `R = R_A(a) R_B(b) R_C(c)`: columns
/// `e_A`, `R_A e_B`, `R_A R_B e_C`. Extrinsic `abc`, `R = R_C(c) R_B(b) R_A(a)`: columns
/// `R_C R_B e_A`, `R_C e_B`, `e_C`.
pub fn euler_rate_jacobian(order: EulerOrder, angles: [f64; 3]) -> DMat3 {
    let [a, b, c] = order.axes();
    if order.is_intrinsic() {
        let qa = axis_quat(a, angles[0]);
        let qab = qa * axis_quat(b, angles[1]);
        DMat3::from_cols(axis_vector(a), qa * axis_vector(b), qab * axis_vector(c))
    } else {
        let qc = axis_quat(c, angles[2]);
        let qcb = qc * axis_quat(b, angles[1]);
        DMat3::from_cols(qcb * axis_vector(a), qc * axis_vector(b), axis_vector(c))
    }
}

/// How many independent directions of turning the three angle rates reach at `angles`: the
/// numerical rank of [`euler_rate_jacobian`] (singular values above `tolerance · σ_max`); 3, and
/// 2 in gimbal lock. With `tolerance` = [`GIMBAL_LOCK_TOLERANCE`] it drops to 2 within about
/// 1.4 × that angle of lock.
pub fn reachable_directions(order: EulerOrder, angles: [f64; 3], tolerance: f64) -> usize {
    numerical_rank(euler_rate_jacobian(order, angles), tolerance)
}

/// How close `angles` are to gimbal lock: 0 when the first and last rings are perpendicular, 1 at
/// lock. It is |cos| of the angle between the first and last rotation axes: |sin β| for
/// Tait–Bryan and |cos β| for proper Euler orders (β the middle angle), and equals 1 − σ_min²
/// of the Jacobian.
pub fn lock_closeness(order: EulerOrder, angles: [f64; 3]) -> f64 {
    let beta = angles[1];
    if order.is_proper() {
        beta.cos().abs()
    } else {
        beta.sin().abs()
    }
}

/// The middle angles (radians) at which `order` locks: ±π/2 for Tait–Bryan, 0 and π for proper
/// Euler orders (and every 2π multiple of these).
pub fn lock_middle_angle(order: EulerOrder) -> [f64; 2] {
    if order.is_proper() {
        [0.0, PI]
    } else {
        [-FRAC_PI_2, FRAC_PI_2]
    }
}

/// The angle rates (radians per unit time, letter order) that turn at world angular velocity
/// `omega` from `angles`; `None` in gimbal lock (|det J| ≤ [`GIMBAL_LOCK_TOLERANCE`], no rates
/// reach the missing axis) or for non-finite input. Near lock they grow like 1/(distance to lock).
pub fn euler_rates_for(order: EulerOrder, angles: [f64; 3], omega: DVec3) -> Option<DVec3> {
    let jacobian = euler_rate_jacobian(order, angles);
    let det = jacobian.determinant();
    if det.is_nan() || det.abs() <= GIMBAL_LOCK_TOLERANCE || !omega.is_finite() {
        return None;
    }
    Some(jacobian.inverse() * omega).filter(|r| r.is_finite())
}

/// Within this many degrees of the lock value a joint counts as *near* gimbal lock.
pub const NEAR_LOCK_DEGREES: f64 = 8.0;

/// Where a joint on an Euler chart stands with respect to gimbal lock.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum GimbalState {
    /// Far from lock.
    Free,
    /// The middle angle is within [`NEAR_LOCK_DEGREES`] of its lock value (degrees away).
    Near(f64),
    /// In lock (as `quat_to_euler` reports it).
    Locked,
}

/// The gimbal state of the rotation given by Euler `angles` (radians) in `order`.
#[must_use]
pub fn gimbal_state(order: EulerOrder, angles: [f64; 3]) -> GimbalState {
    let q = super::euler::euler_to_quat(order, angles);
    let principal = super::euler::quat_to_euler(order, q);
    if principal.gimbal_lock {
        return GimbalState::Locked;
    }
    let middle = principal.angles[1];
    let margin = if order.is_proper() {
        middle.min(std::f64::consts::PI - middle)
    } else {
        std::f64::consts::FRAC_PI_2 - middle.abs()
    };
    let margin_deg = margin.to_degrees();
    if margin_deg <= NEAR_LOCK_DEGREES {
        GimbalState::Near(margin_deg)
    } else {
        GimbalState::Free
    }
}

#[cfg(test)]
mod tests {
    use super::super::axis_angle::quat_to_rotvec;
    use super::super::euler::{euler_to_quat, quat_to_euler};
    use super::super::matrix::singular_values;
    use super::*;

    const ANGLES: [[f64; 3]; 3] = [[0.3, -0.8, 1.9], [-2.5, 0.4, 0.1], [1.0, 2.0, -3.0]];

    #[test]
    fn columns_are_the_angular_velocity_of_each_rate() {
        let h = 1e-7;
        for order in EulerOrder::ALL {
            for angles in ANGLES {
                let jacobian = euler_rate_jacobian(order, angles);
                let q = euler_to_quat(order, angles);
                for n in 0..3 {
                    let mut moved = angles;
                    moved[n] += h;
                    let omega = quat_to_rotvec(euler_to_quat(order, moved) * q.conjugate()) / h;
                    let column = jacobian.col(n);
                    assert!(
                        (omega - column).length() < 1e-6,
                        "{order} {n}: {omega} vs {column}"
                    );
                }
            }
        }
    }

    #[test]
    fn three_directions_away_from_lock_and_exactly_two_at_lock() {
        for order in EulerOrder::ALL {
            for lock in lock_middle_angle(order) {
                for [a, _, c] in ANGLES {
                    let at_lock = [a, lock, c];
                    assert_eq!(
                        reachable_directions(order, at_lock, GIMBAL_LOCK_TOLERANCE),
                        2,
                        "{order}"
                    );
                    assert!(
                        (lock_closeness(order, at_lock) - 1.0).abs() < 1e-15,
                        "{order}"
                    );
                    assert!(
                        quat_to_euler(order, euler_to_quat(order, at_lock)).gimbal_lock,
                        "{order}"
                    );
                    for offset in [-0.5, -1e-3, 1e-3, 0.5] {
                        let near = [a, lock + offset, c];
                        assert_eq!(
                            reachable_directions(order, near, GIMBAL_LOCK_TOLERANCE),
                            3,
                            "{order} {offset}"
                        );
                    }
                }
            }
            let far = if order.is_proper() { FRAC_PI_2 } else { 0.0 };
            assert!(lock_closeness(order, [0.4, far, -0.2]) < 1e-15, "{order}");
        }
    }

    #[test]
    fn closeness_is_one_minus_the_smallest_singular_value_squared() {
        for order in EulerOrder::ALL {
            for [a, _, c] in ANGLES {
                for n in 0..=24 {
                    let beta = -PI + n as f64 * PI / 12.0 + 0.01;
                    let angles = [a, beta, c];
                    let jacobian = euler_rate_jacobian(order, angles);
                    let sigma_min = singular_values(jacobian)[2];
                    let closeness = lock_closeness(order, angles);
                    assert!(
                        (closeness - (1.0 - sigma_min * sigma_min)).abs() < 1e-12,
                        "{order} {beta}"
                    );
                    let det = jacobian.determinant().abs();
                    assert!(
                        (det - (1.0 - closeness * closeness).sqrt()).abs() < 1e-12,
                        "{order}"
                    );
                }
            }
        }
    }

    #[test]
    fn rates_blow_up_approaching_lock() {
        for order in EulerOrder::ALL {
            let lock = lock_middle_angle(order)[1];
            let [a, _, c] = ANGLES[0];
            // The missing axis at lock: perpendicular to the middle ring and the two aligned ones.
            let jacobian = euler_rate_jacobian(order, [a, lock, c]);
            let missing = jacobian.col(1).cross(jacobian.col(2)).normalize();
            assert_eq!(
                euler_rates_for(order, [a, lock, c], missing),
                None,
                "{order}"
            );
            let mut previous = 0.0;
            for k in 1..=8 {
                let delta = 10f64.powi(-k);
                let rates = euler_rates_for(order, [a, lock - delta, c], missing).unwrap();
                let size = rates.length();
                assert!(size > 5.0 * previous, "{order} {delta}: {size}");
                previous = size;
                // |rates| ≈ √2 / δ: the first and third angles spin against each other.
                if k >= 4 {
                    assert!(
                        (size * delta - 2f64.sqrt()).abs() < 1e-3,
                        "{order} {delta}: {size}"
                    );
                }
                let turned = euler_rate_jacobian(order, [a, lock - delta, c]) * rates;
                assert!((turned - missing).length() < 1e-6 * size, "{order}");
            }
        }
    }

    #[test]
    fn tait_bryan_locks_at_ninety_degrees() {
        let tait_bryan = EulerOrder::ZYX;
        assert_eq!(
            gimbal_state(tait_bryan, [0.3, 0.2, -0.4]),
            GimbalState::Free
        );
        assert_eq!(
            gimbal_state(tait_bryan, [0.3, std::f64::consts::FRAC_PI_2, -0.4]),
            GimbalState::Locked
        );
        match gimbal_state(tait_bryan, [0.3, 85f64.to_radians(), -0.4]) {
            GimbalState::Near(d) => assert!((d - 5.0).abs() < 1e-6, "{d}"),
            other => panic!("{other:?}"),
        }
        // The middle angle beyond 90° is the same rotation as one below it: still near.
        assert!(matches!(
            gimbal_state(tait_bryan, [0.0, 95f64.to_radians(), 0.0]),
            GimbalState::Near(_)
        ));
    }

    #[test]
    fn proper_euler_locks_at_zero() {
        let proper = EulerOrder::zxz;
        assert_eq!(gimbal_state(proper, [0.3, 0.0, 0.2]), GimbalState::Locked);
        assert!(matches!(
            gimbal_state(proper, [0.3, 3f64.to_radians(), 0.2]),
            GimbalState::Near(_)
        ));
        assert_eq!(gimbal_state(proper, [0.3, 1.0, 0.2]), GimbalState::Free);
    }
}
