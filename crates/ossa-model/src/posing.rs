//! Turning and moving one joint by a rotation or translation given in its own frames, written
//! back into its coordinates the way the sliders do (the chart nearest to the current values,
//! then the joint's limits). The gizmo drags and the G / R modal transforms of the editor share
//! these.
//!
//! A hinge takes only the part of a rotation about its axis (the twist of the rotation about the
//! hinge axis); a ball or free joint takes the whole rotation. A slider takes the part of a
//! translation along its rail; a free joint takes all of it; other joints take none.

use glam::{DQuat, DVec3};

use crate::joint::{Joint, MAX_JOINT_DOFS};

/// Above this |cos| between a rotation axis and a hinge axis the two count as parallel (the
/// gizmo's hinge ring axis comes through single precision).
const PARALLEL: f64 = 1.0 - 1e-5;

/// The angle of the part of the rotation (`axis`, `angle`) about the unit `hinge` axis (the
/// twist of a swing-twist split). Exact and unbounded (no wrap at ±π) when the axes are
/// parallel, so that a typed 200° stays 200°.
pub fn twist_angle(axis: DVec3, angle: f64, hinge: DVec3) -> f64 {
    let along = axis.normalize_or_zero().dot(hinge.normalize_or_zero());
    if along.abs() >= PARALLEL {
        return angle * along.signum();
    }
    let half = angle * 0.5;
    let twist = 2.0 * (half.sin() * along).atan2(half.cos());
    // Keep the sense of turns beyond a half turn about a nearly parallel axis.
    if twist.abs() > std::f64::consts::PI {
        twist - std::f64::consts::TAU * twist.signum()
    } else {
        twist
    }
}

/// Writes into `out` the coordinates of `joint` turned from `start` by `angle` radians about
/// `axis` (a direction in the joint frame, where the joint's rotation axes live): the rotation
/// composed before the joint's own, `R' = R(axis, angle) · R(start)`. `out` holds the current
/// coordinates (the reference for the chart) and the same length as `start`. Limits apply when
/// `enforce_limits`. Returns false (and leaves `out` alone) for a joint that cannot rotate.
pub fn rotate_joint(
    joint: &Joint,
    start: &[f64],
    (axis, angle): (DVec3, f64),
    enforce_limits: bool,
    out: &mut [f64],
) -> bool {
    let n = start.len().min(out.len()).min(MAX_JOINT_DOFS);
    if n < joint.dof_count() || !angle.is_finite() {
        return false;
    }
    let mut reference = [0.0; MAX_JOINT_DOFS];
    reference[..n].copy_from_slice(&out[..n]);
    let axis = axis.normalize_or(DVec3::X);
    let turn = DQuat::from_axis_angle(axis, angle);
    match joint {
        Joint::Hinge { axis: hinge, .. } => {
            out[0] = start[0] + twist_angle(axis, angle, DVec3::from(*hinge));
        }
        Joint::Ball { chart, .. } => {
            chart.from_quat_nearest(turn * chart.to_quat(&start[..n]), &reference[..n], out);
        }
        Joint::Free { chart } => {
            out[..3].copy_from_slice(&start[..3]);
            chart.from_quat_nearest(
                turn * chart.to_quat(&start[3..n]),
                &reference[3..n],
                &mut out[3..n],
            );
        }
        Joint::Fixed | Joint::Slider { .. } => return false,
    }
    if enforce_limits {
        joint.enforce_limits(&mut out[..n]);
    }
    true
}

/// Whether `joint` has translation coordinates (a slider or a free root).
pub fn translates(joint: &Joint) -> bool {
    matches!(joint, Joint::Slider { .. } | Joint::Free { .. })
}

/// Writes into `out` the coordinates of `joint` moved from `start` by `delta`, a vector in the
/// parent frame (the frame of the joint's translation coordinates): a slider takes the part
/// along its rail, a free root all of it. Limits apply when `enforce_limits`. Returns false
/// (and leaves `out` alone) for a joint without translation.
pub fn translate_joint(
    joint: &Joint,
    start: &[f64],
    delta: DVec3,
    enforce_limits: bool,
    out: &mut [f64],
) -> bool {
    let n = start.len().min(out.len()).min(MAX_JOINT_DOFS);
    if n < joint.dof_count() || !delta.is_finite() {
        return false;
    }
    match joint {
        Joint::Slider { axis, .. } => {
            let axis = DVec3::from(*axis);
            out[0] = start[0] + delta.dot(axis) / axis.length_squared().max(1e-12);
        }
        Joint::Free { .. } => {
            out[..n].copy_from_slice(&start[..n]);
            for (c, d) in out.iter_mut().zip(delta.to_array()) {
                *c += d;
            }
        }
        _ => return false,
    }
    if enforce_limits {
        joint.enforce_limits(&mut out[..n]);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint::{BallLimits, Chart, Limit};
    use crate::rotation::EulerOrder;

    fn ball() -> Joint {
        Joint::Ball {
            chart: Chart::Euler {
                order: EulerOrder::XYZ,
            },
            limits: BallLimits::None,
        }
    }

    #[test]
    fn a_ball_joint_takes_the_whole_rotation() {
        let joint = ball();
        let start = [0.1, -0.2, 0.3];
        let mut out = start;
        let axis = DVec3::new(1.0, 2.0, -0.5).normalize();
        assert!(rotate_joint(&joint, &start, (axis, 0.7), false, &mut out));
        let expected = DQuat::from_axis_angle(axis, 0.7) * joint.rotation(&start);
        let got = joint.rotation(&out);
        assert!(
            got.dot(expected).abs() > 1.0 - 1e-12,
            "{got:?} vs {expected:?}"
        );
    }

    #[test]
    fn a_hinge_takes_only_the_turn_about_its_axis() {
        let joint = Joint::Hinge {
            axis: [0.0, 0.0, 1.0],
            limit: None,
        };
        let mut out = [0.2];
        // About its own axis: exact and beyond a half turn.
        assert!(rotate_joint(
            &joint,
            &[0.2],
            (DVec3::Z, 3.5),
            false,
            &mut out
        ));
        assert!((out[0] - 3.7).abs() < 1e-12, "{out:?}");
        // About the opposite axis: the opposite sense.
        rotate_joint(&joint, &[0.2], (-DVec3::Z, 0.5), false, &mut out);
        assert!((out[0] + 0.3).abs() < 1e-12, "{out:?}");
        // About a perpendicular axis: nothing.
        rotate_joint(&joint, &[0.2], (DVec3::X, 1.0), false, &mut out);
        assert!((out[0] - 0.2).abs() < 1e-12, "{out:?}");
        // About a tilted axis: the twist of the rotation about the hinge axis.
        let axis = DVec3::new(1.0, 0.0, 1.0).normalize();
        rotate_joint(&joint, &[0.0], (axis, 1.0), false, &mut out);
        let q = DQuat::from_axis_angle(axis, 1.0);
        let twist = 2.0 * q.z.atan2(q.w);
        assert!((out[0] - twist).abs() < 1e-12, "{} vs {twist}", out[0]);
    }

    #[test]
    fn limits_apply_when_enforced() {
        let joint = Joint::Hinge {
            axis: [1.0, 0.0, 0.0],
            limit: Some(Limit { min: 0.0, max: 1.0 }),
        };
        let mut out = [0.5];
        rotate_joint(&joint, &[0.5], (DVec3::X, 2.0), true, &mut out);
        assert_eq!(out, [1.0]);
        rotate_joint(&joint, &[0.5], (DVec3::X, 2.0), false, &mut out);
        assert!((out[0] - 2.5).abs() < 1e-12);
    }

    #[test]
    fn sliders_take_the_part_along_the_rail_free_roots_all_of_it() {
        let slider = Joint::Slider {
            axis: [0.0, 1.0, 0.0],
            limit: None,
        };
        let mut out = [0.1];
        assert!(translate_joint(
            &slider,
            &[0.1],
            DVec3::new(3.0, 0.25, -1.0),
            false,
            &mut out
        ));
        assert!((out[0] - 0.35).abs() < 1e-12);
        let free = Joint::Free {
            chart: Chart::Quaternion,
        };
        let start = [1.0, 2.0, 3.0, 1.0, 0.0, 0.0, 0.0];
        let mut out = start;
        assert!(translate_joint(
            &free,
            &start,
            DVec3::new(0.5, -0.5, 0.0),
            true,
            &mut out
        ));
        assert_eq!(out, [1.5, 1.5, 3.0, 1.0, 0.0, 0.0, 0.0]);
        let mut out = [0.0; 3];
        assert!(!translate_joint(
            &ball(),
            &[0.0; 3],
            DVec3::X,
            false,
            &mut out
        ));
        assert!(!rotate_joint(
            &slider,
            &[0.0],
            (DVec3::X, 1.0),
            false,
            &mut [0.0]
        ));
    }

    #[test]
    fn bad_input_changes_nothing() {
        let mut out = [0.0; 3];
        assert!(!rotate_joint(
            &ball(),
            &[0.0; 3],
            (DVec3::X, f64::NAN),
            false,
            &mut out
        ));
        assert!(!rotate_joint(
            &ball(),
            &[0.0; 2],
            (DVec3::X, 1.0),
            false,
            &mut out
        ));
        assert_eq!(out, [0.0; 3]);
    }
}
