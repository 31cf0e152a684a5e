//! The common core of every Euler order: the order seen as a proper-Euler chart about fixed axes,
//! and the quaternion decomposition of Bernardes & Viollet (2022, "Quaternion to Euler angles
//! conversion: a direct, general and computationally efficient method"), the method scipy uses.
//!
//! Any order is first rewritten as fixed-axis rotations applied in sequence, `R = R_k(γ) R_j(β)
//! R_i(α)` (intrinsic `ABC` (a, b, c) is fixed-axis `C, B, A` with (c, b, a)). A Tait–Bryan
//! sequence (i, j, k distinct) is turned into the proper sequence (i, j, i) by a quarter turn about
//! j, which shifts the middle angle by π/2 and flips the sign of the last angle when (i, j, k) is
//! an odd permutation. In that proper chart the angles are (α, β', γ') with β' in [0, π].

use glam::DQuat;
use std::f64::consts::FRAC_PI_2;

use super::euler_order::EulerOrder;

/// How far (radians) the middle angle may be from its lock value (±π/2 Tait–Bryan, 0 or π proper)
/// before the order counts as in gimbal lock. In lock only α + γ' (or γ' − α) is defined; with the
/// scipy rule (third angle zero) the result then reproduces the rotation to within about this
/// angle. 1e-9 rad flags every numerically exact lock (conversion noise is ~1e-15) while keeping
/// the lock answer's reproduction error below 1e-9 rad.
pub const GIMBAL_LOCK_TOLERANCE: f64 = 1e-9;

/// Which degenerate case, if any, the middle angle is in.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(super) enum Lock {
    /// Not in gimbal lock: all three angles are defined.
    None,
    /// β' ≈ 0: only α + γ' = 2·half_sum is defined.
    Sum,
    /// β' ≈ π: only γ' − α = 2·half_diff is defined.
    Difference,
}

/// An Euler order as the fixed-axis proper chart (i, j, k) described in the module docs.
#[derive(Copy, Clone, Debug)]
pub(super) struct Chart {
    i: usize,
    j: usize,
    k: usize,
    /// +1 when (i, j, k) is an even permutation of (x, y, z), -1 otherwise.
    sign: f64,
    proper: bool,
    intrinsic: bool,
}

/// The proper-chart decomposition of a quaternion.
#[derive(Copy, Clone, Debug)]
pub(super) struct Decomposition {
    /// (α + γ') / 2.
    pub half_sum: f64,
    /// (γ' − α) / 2.
    pub half_diff: f64,
    /// β' in [0, π].
    pub beta: f64,
    /// The degenerate case of β'.
    pub lock: Lock,
}

fn other_axis(i: usize, j: usize) -> usize {
    (0..3).find(|&a| a != i && a != j).unwrap_or(0)
}

fn component(q: DQuat, axis: usize) -> f64 {
    match axis {
        0 => q.x,
        1 => q.y,
        _ => q.z,
    }
}

impl Chart {
    /// The chart of `order`; axis indices are taken modulo 3 so that no input can panic.
    pub fn new(order: EulerOrder) -> Chart {
        let [a, b, c] = order.axes();
        let (i, j, last) = if order.is_intrinsic() {
            (c, b, a)
        } else {
            (a, b, c)
        };
        let proper = i == last;
        let k = if proper { other_axis(i, j) } else { last };
        let sign = if j == (i + 1) % 3 { 1.0 } else { -1.0 };
        Chart {
            i,
            j,
            k,
            sign,
            proper,
            intrinsic: order.is_intrinsic(),
        }
    }

    /// Whether the order's angles are listed in reverse of the fixed-axis application order.
    pub fn intrinsic(&self) -> bool {
        self.intrinsic
    }

    /// Decomposes `q` (any non-zero scale) into the proper chart.
    pub fn decompose(&self, q: DQuat) -> Decomposition {
        // The sums of squares below need |q| far from under/overflow; rescale extreme inputs.
        let length_squared = q.length_squared();
        let q = if (1e-100..=1e100).contains(&length_squared) {
            q
        } else {
            let largest = q.x.abs().max(q.y.abs()).max(q.z.abs()).max(q.w.abs());
            if largest > 0.0 && largest.is_finite() {
                q / largest
            } else {
                q
            }
        };
        let (qi, qj, qk) = (
            component(q, self.i),
            component(q, self.j),
            component(q, self.k) * self.sign,
        );
        let (a, b, c, d) = if self.proper {
            (q.w, qi, qj, qk)
        } else {
            (q.w - qj, qi + qk, qj + q.w, qk - qi)
        };
        // sqrt instead of hypot (slow): the terms are at most 2|q|, a moderate size here.
        let beta = 2.0 * (c * c + d * d).sqrt().atan2((a * a + b * b).sqrt());
        let half_sum = b.atan2(a);
        let half_diff = d.atan2(c);
        let lock = if beta <= GIMBAL_LOCK_TOLERANCE {
            Lock::Sum
        } else if beta >= std::f64::consts::PI - GIMBAL_LOCK_TOLERANCE {
            Lock::Difference
        } else {
            Lock::None
        };
        Decomposition {
            half_sum,
            half_diff,
            beta,
            lock,
        }
    }

    /// Proper-chart angles (α, β', γ') to the order's angles in letter order.
    pub fn user_angles(&self, alpha: f64, beta: f64, gamma: f64) -> [f64; 3] {
        let (beta, gamma) = if self.proper {
            (beta, gamma)
        } else {
            (beta - FRAC_PI_2, gamma * self.sign)
        };
        if self.intrinsic {
            [gamma, beta, alpha]
        } else {
            [alpha, beta, gamma]
        }
    }

    /// The order's angles in letter order to proper-chart angles (α, β', γ'); inverse of `user_angles`.
    pub fn chart_angles(&self, angles: [f64; 3]) -> (f64, f64, f64) {
        let (alpha, beta, gamma) = if self.intrinsic {
            (angles[2], angles[1], angles[0])
        } else {
            (angles[0], angles[1], angles[2])
        };
        if self.proper {
            (alpha, beta, gamma)
        } else {
            (alpha, beta + FRAC_PI_2, gamma * self.sign)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_and_chart_angles_are_inverse_for_every_order() {
        for order in EulerOrder::ALL {
            let chart = Chart::new(order);
            let (a, b, c) = chart.chart_angles([0.1, -0.7, 2.3]);
            let back = chart.user_angles(a, b, c);
            for (x, y) in back.iter().zip([0.1, -0.7, 2.3]) {
                assert!((x - y).abs() < 1e-15, "{order}");
            }
        }
    }

    #[test]
    fn chart_axes_form_a_permutation() {
        for order in EulerOrder::ALL {
            let chart = Chart::new(order);
            let mut axes = [chart.i, chart.j, chart.k];
            axes.sort();
            assert_eq!(axes, [0, 1, 2], "{order}");
        }
    }

    #[test]
    fn scale_of_the_quaternion_does_not_matter() {
        let q = DQuat::from_xyzw(0.1, -0.5, 0.3, 0.8).normalize();
        for order in EulerOrder::ALL {
            let chart = Chart::new(order);
            let unit = chart.decompose(q);
            for scale in [1e-200, 1e-20, 3.0, 1e150] {
                let scaled = chart.decompose(q * scale);
                assert!((scaled.beta - unit.beta).abs() < 1e-15, "{order} {scale}");
                assert!(
                    (scaled.half_sum - unit.half_sum).abs() < 1e-15,
                    "{order} {scale}"
                );
                assert!(
                    (scaled.half_diff - unit.half_diff).abs() < 1e-15,
                    "{order} {scale}"
                );
            }
        }
    }

    #[test]
    fn invalid_axes_are_no_order() {
        // A closed enum: an order with out-of-range or repeated neighbouring axes cannot exist.
        assert_eq!(EulerOrder::from_axes([7, 7, 9], true), None);
        assert_eq!(EulerOrder::from_axes([0, 0, 1], false), None);
        assert_eq!(
            EulerOrder::from_axes([2, 1, 0], true),
            Some(EulerOrder::ZYX)
        );
    }
}
