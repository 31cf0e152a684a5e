//! The geometry of the gimbal rings of an Euler chart (pure: glam only, no egui).
//!
//! A rotation written as a product of three axis rotations `R = F₁ F₂ F₃` is a physical gimbal:
//! ring 1 (outer) turns about its axis fixed in the parent, ring 2 is mounted in ring 1 and turns
//! about its axis carried by ring 1, ring 3 (inner) is mounted in ring 2 and carries the bone.
//! Intrinsic `ABC` (a, b, c) is `R_A(a) R_B(b) R_C(c)`: the outer ring is the first letter.
//! Extrinsic `abc` (a, b, c) is `R_c(c) R_b(b) R_a(a)`: the outer ring is the *last* letter (the
//! last rotation about a fixed axis), which is why extrinsic `xyz` and intrinsic `ZYX` are the
//! same gimbal. Each ring's plane holds its own pivot and its child's pivot, so in lock (the middle
//! angle at ±90° Tait–Bryan, 0° or 180° proper) the outer and middle rings lie in one plane and the
//! outer and inner pivots are one line.

use glam::{DQuat, DVec3};

use crate::model::rotation::{EulerOrder, axis_quat};

/// One ring of the gimbal, in the joint frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Ring {
    /// Which of the order's angles (letter order, 0..3) turns this ring.
    pub angle_index: usize,
    /// The coordinate axis of its rotation (0 = x, 1 = y, 2 = z).
    pub axis: usize,
    /// The unit pivot axis, joint frame (fixed in the parent for the outer ring).
    pub pivot: DVec3,
    /// The unit normal of the ring's plane, joint frame.
    pub normal: DVec3,
    /// The ring's orientation (the product of its own and its outer rings' rotations).
    pub frame: DQuat,
}

/// The unit vector of coordinate axis `axis`.
fn unit(axis: usize) -> DVec3 {
    match axis % 3 {
        0 => DVec3::X,
        1 => DVec3::Y,
        _ => DVec3::Z,
    }
}

/// The `(axis, angle index)` of the outer, middle and inner ring of `order`.
pub fn nesting(order: EulerOrder) -> [(usize, usize); 3] {
    let [a, b, c] = order.axes();
    if order.is_intrinsic() {
        [(a, 0), (b, 1), (c, 2)]
    } else {
        [(c, 2), (b, 1), (a, 0)]
    }
}

/// The three rings (outer first) of `order` at Euler `angles` (radians, letter order). The inner
/// ring's frame is the joint rotation `euler_to_quat(order, angles)`.
pub fn gimbal_rings(order: EulerOrder, angles: [f64; 3]) -> [Ring; 3] {
    let nest = nesting(order);
    let mut frame = DQuat::IDENTITY;
    let mut rings = [Ring {
        angle_index: 0,
        axis: 0,
        pivot: DVec3::X,
        normal: DVec3::Z,
        frame,
    }; 3];
    for (k, &(axis, index)) in nest.iter().enumerate() {
        frame *= axis_quat(axis, angles[index % 3]);
        // The plane holds the pivot and the child's pivot (the inner ring: the middle axis).
        let child = if k < 2 { nest[k + 1].0 } else { nest[1].0 };
        rings[k] = Ring {
            angle_index: index,
            axis,
            pivot: frame * unit(axis),
            normal: (frame * unit(axis).cross(unit(child))).normalize_or(DVec3::Z),
            frame,
        };
    }
    rings
}

/// How nearly the outer and middle rings lie in one plane: `|n₁ · n₂|`, 0 when they are
/// perpendicular (far from lock) and 1 in lock (`|sin β|` Tait–Bryan, `|cos β|` proper).
#[cfg(test)]
pub fn coplanarity(rings: &[Ring; 3]) -> f64 {
    rings[0].normal.dot(rings[1].normal).abs().min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotation::euler_to_quat;
    use std::f64::consts::FRAC_PI_2;

    /// The middle angle at which `order` locks.
    fn lock_middle(order: EulerOrder) -> f64 {
        if order.is_proper() { 0.0 } else { FRAC_PI_2 }
    }

    #[test]
    fn the_inner_ring_carries_the_joint_rotation_for_every_order() {
        let angles = [0.4, -0.7, 1.1];
        for order in EulerOrder::ALL {
            let rings = gimbal_rings(order, angles);
            let q = euler_to_quat(order, angles);
            assert!(rings[2].frame.dot(q).abs() > 1.0 - 1e-12, "{order}");
            // The outer pivot is fixed in the parent whatever the angles.
            let outer = nesting(order)[0].0;
            assert!((rings[0].pivot - unit(outer)).length() < 1e-12, "{order}");
        }
    }

    #[test]
    fn intrinsic_outer_ring_is_the_first_letter_extrinsic_the_last() {
        assert_eq!(nesting(EulerOrder::ZYX)[0], (2, 0));
        assert_eq!(nesting(EulerOrder::zyx)[0], (0, 2));
        // Extrinsic xyz and intrinsic ZYX are the same gimbal.
        let a = gimbal_rings(EulerOrder::xyz, [0.1, 0.2, 0.3]);
        let b = gimbal_rings(EulerOrder::ZYX, [0.3, 0.2, 0.1]);
        for (r, s) in a.iter().zip(&b) {
            assert!((r.pivot - s.pivot).length() < 1e-12);
            assert!((r.normal - s.normal).length() < 1e-12);
        }
    }

    #[test]
    fn in_lock_outer_and_middle_rings_are_coplanar_and_outer_and_inner_pivots_align() {
        for order in EulerOrder::ALL {
            let mut angles = [0.5, 0.0, -0.3];
            angles[1] = lock_middle(order);
            let rings = gimbal_rings(order, angles);
            assert!((coplanarity(&rings) - 1.0).abs() < 1e-12, "{order}");
            assert!(
                rings[0].pivot.cross(rings[2].pivot).length() < 1e-12,
                "{order}"
            );
            // Half way from lock the rings are perpendicular.
            angles[1] = lock_middle(order) + FRAC_PI_2;
            let rings = gimbal_rings(order, angles);
            assert!(coplanarity(&rings) < 1e-12, "{order}");
            let beta = 0.3;
            angles[1] = lock_middle(order) + beta;
            let expected = beta.cos();
            assert!((coplanarity(&gimbal_rings(order, angles)) - expected).abs() < 1e-12);
        }
    }
}
