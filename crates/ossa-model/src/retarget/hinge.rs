//! A captured limb onto a ball + hinge limb (shoulder + elbow, thigh + knee): a two-bone problem
//! in directions. The upper bone points along the captured upper direction and twists about it
//! until the hinge's axis is perpendicular to the captured lower direction (the bend then lies in
//! the hinge's plane, on the side the hinge's limits allow); the hinge turns the lower bone onto
//! it. The twist fades out as the captured limb straightens (a straight limb has no bend plane:
//! the source's own twist is kept there). Where the upper joint's limits clip, the twist is
//! searched for the limb that points nearest the capture.

use glam::{Affine3A, DQuat, DVec3};

use super::limits::{Turned, best_twist};
use super::solve::joint_frame;
use crate::fk;
use crate::joint::{Joint, Limit};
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
fn violation(limit: Option<Limit>, theta: f64) -> f64 {
    limit.map_or(0.0, |l| (l.min - theta).max(theta - l.max).max(0.0))
}

/// The captured limb: the upper bone's wanted world rotation and the directions to reach.
#[derive(Copy, Clone, Debug)]
pub(crate) struct CapturedLimb {
    /// The upper bone's wanted world rotation (pointing along `upper`).
    pub wanted: DQuat,
    /// The upper bone's direction to the middle joint, in its own frame.
    pub upper_local: DVec3,
    /// The middle bone's direction to the limb's end, in its own frame.
    pub lower_local: DVec3,
    /// The captured lower direction (world, unit).
    pub lower: DVec3,
}

/// Solves the limb `[upper, middle]` (ball, hinge) for `limb`; `previous` is the twist the
/// upper joint's limits made it take at the frame before (`None` at the first), the one taken
/// now is returned. `world`
/// must be the FK of `q` and is kept so.
pub(crate) fn solve_hinge_limb(
    skeleton: &Skeleton,
    [upper, middle]: [usize; 2],
    limb: CapturedLimb,
    previous: Option<f64>,
    q: &mut [f64],
    world: &mut [Affine3A],
) -> f64 {
    let bones = skeleton.bones();
    let Joint::Hinge { axis, limit } = bones[middle].joint else {
        return 0.0;
    };
    let pre = bones[middle].pre_rotation.as_dquat();
    let hinge_at = |r: DQuat| (r * pre * DVec3::from(axis), r * pre * limb.lower_local);
    let theta_of = |r: DQuat| {
        let (a, zero) = hinge_at(r);
        let theta = angle_about(a, zero, limb.lower);
        let limited = limit.map_or(theta, |l| l.clamp(theta));
        (limited, DQuat::from_axis_angle(a, limited) * zero)
    };
    let upper_dir = limb.wanted * limb.upper_local;
    let normal = upper_dir.cross(limb.lower);
    let bent = normal.length();
    let mut base = limb.wanted;
    if bent > 1e-9 {
        // Of the two twists that put the axis along ±normal, the one whose hinge angle the
        // limits allow (the smaller twist on a tie).
        let (axis_now, _) = hinge_at(limb.wanted);
        let twist = [1.0, -1.0]
            .map(|sign: f64| {
                let phi = angle_about(upper_dir, axis_now, normal * sign);
                let (a, zero) = hinge_at(DQuat::from_axis_angle(upper_dir, phi) * limb.wanted);
                (
                    violation(limit, angle_about(a, zero, limb.lower)),
                    phi.abs(),
                    phi,
                )
            })
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)))
            .map_or(0.0, |(_, _, phi)| phi);
        let weight = smoothstep(bent / PLANE_DEFINED);
        base = DQuat::from_axis_angle(upper_dir, weight * twist) * limb.wanted;
    }
    let range = skeleton.layout().bone_dofs(upper);
    let error = |t: &Turned| {
        (t.rotation * limb.upper_local).angle_between(upper_dir)
            + theta_of(t.rotation).1.angle_between(limb.lower)
    };
    let frame = joint_frame(skeleton, world, upper);
    let coords = &q[range.clone()];
    let (result, twist) = best_twist(
        &bones[upper],
        coords,
        frame,
        base,
        upper_dir,
        previous,
        error,
    );
    q[range].copy_from_slice(&result.coords[..result.len]);
    let hinge = skeleton.layout().bone_dofs(middle).start;
    q[hinge] = theta_of(result.rotation).0;
    fk::forward_subtree(skeleton, q, Affine3A::IDENTITY, world, upper);
    twist
}
