//! A captured limb onto a ball + hinge limb (shoulder + elbow, thigh + knee): a two-bone problem
//! in directions. The upper bone already points along the captured upper direction; it twists
//! about that direction until the hinge's axis is perpendicular to the captured lower direction
//! (the bend then lies in the hinge's plane, on the side the hinge's limits allow), and the hinge
//! turns the lower bone onto it. The twist fades out as the captured limb straightens (a straight
//! limb has no bend plane, the source's own twist is kept there).

use glam::{Affine3A, DQuat, DVec3};

use super::solve::{position, turn_within_limits};
use crate::fk;
use crate::joint::Joint;
use crate::mocap::leg::rotation_of;
use crate::mocap::smoothstep;
use crate::skeleton::Skeleton;

/// Below this sine of the captured bend the plane is faded out (≈ 20°).
const PLANE_DEFINED: f64 = 0.34;

/// The signed angle about `axis` from `from` to `to`, both taken across the axis.
fn angle_about(axis: DVec3, from: DVec3, to: DVec3) -> f64 {
    let (a, b) = (from - axis * axis.dot(from), to - axis * axis.dot(to));
    axis.dot(a.cross(b)).atan2(a.dot(b))
}

/// How far `theta` lies outside `limit` (0 inside or without one).
fn violation(joint: &Joint, theta: f64) -> f64 {
    match joint {
        Joint::Hinge { limit: Some(l), .. } => (l.min - theta).max(theta - l.max).max(0.0),
        _ => 0.0,
    }
}

/// The hinge's axis and the lower bone's direction at angle 0, in world space.
fn hinge_frame(skeleton: &Skeleton, middle: usize, lower_local: DVec3, world: &[Affine3A]) -> (DVec3, DVec3) {
    let bone = &skeleton.bones()[middle];
    let Joint::Hinge { axis, .. } = bone.joint else {
        return (DVec3::ZERO, DVec3::ZERO);
    };
    let parent = bone.parent.map_or(DQuat::IDENTITY, |p| rotation_of(&world[p]));
    let frame = parent * bone.pre_rotation.as_dquat();
    (frame * DVec3::from(axis), frame * lower_local)
}

/// Solves the limb `[upper, middle]` (ball, hinge) for the captured lower direction `lower`
/// (world, unit); `lower_local` is the middle bone's direction to the limb's end in its own
/// frame. `world` must be the FK of `q` and is kept so.
pub(crate) fn solve_hinge_limb(
    skeleton: &Skeleton,
    [upper, middle]: [usize; 2],
    lower_local: DVec3,
    lower: DVec3,
    q: &mut [f64],
    world: &mut [Affine3A],
) {
    let joint = &skeleton.bones()[middle].joint;
    let Some(upper_dir) = (position(world, middle) - position(world, upper)).try_normalize() else {
        return;
    };
    let normal = upper_dir.cross(lower);
    let bent = normal.length();
    let (axis, _) = hinge_frame(skeleton, middle, lower_local, world);
    if bent > 1e-9 && axis != DVec3::ZERO {
        // Of the two twists that put the axis along ±normal, the one whose hinge angle the
        // limits allow (the smaller twist on a tie).
        let twist = [1.0, -1.0]
            .map(|sign: f64| {
                let phi = angle_about(upper_dir, axis, normal * sign);
                let turn = DQuat::from_axis_angle(upper_dir, phi);
                let (_, zero) = hinge_frame(skeleton, middle, lower_local, world);
                let theta = angle_about(turn * axis, turn * zero, lower);
                (violation(joint, theta), phi.abs(), phi)
            })
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)))
            .map_or(0.0, |(_, _, phi)| phi);
        let weight = smoothstep(bent / PLANE_DEFINED);
        let turn = DQuat::from_axis_angle(upper_dir, weight * twist);
        turn_within_limits(skeleton, upper, turn, q, world);
    }
    let (axis, zero) = hinge_frame(skeleton, middle, lower_local, world);
    let range = skeleton.layout().bone_dofs(middle);
    q[range.start] = angle_about(axis, zero, lower);
    joint.enforce_limits(&mut q[range]);
    fk::forward_subtree(skeleton, q, Affine3A::IDENTITY, world, middle);
}
