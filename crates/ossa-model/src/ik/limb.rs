//! Limbs: where a dragged bone's default IK chain stops (Blender-like "the limb, not the whole
//! body"), the three-bone limb (upper, middle, end: shoulder, elbow, hand) a bone belongs to, where
//! its pole sits by default, and turning a limb about its root-to-end line so that its middle
//! joint faces a pole.
//!
//! The default chain of a dragged point stops at the first bone whose parent branches: the
//! clavicle for a humanoid arm (the shoulder on a rig without clavicles, like the Fox), the thigh
//! for a leg, the neck for the head.

use glam::{Affine3A, DQuat, DVec3, Vec3};

use super::chain::moves_point;
use super::motion::{rotate_joint, world_from_joint};
use crate::fk;
use crate::joint::Joint;
use crate::skeleton::Skeleton;

/// Whether `bone` has more than one child.
pub fn branches(skeleton: &Skeleton, bone: usize) -> bool {
    let bones = skeleton.bones();
    skeleton
        .subtree(bone)
        .skip(1)
        .filter(|&c| bones[c].parent == Some(bone))
        .nth(1)
        .is_some()
}

/// The top of `bone`'s limb: the first bone at or above `bone` whose parent branches (or a root).
pub fn limb_top(skeleton: &Skeleton, bone: usize) -> usize {
    let bones = skeleton.bones();
    skeleton
        .ancestors(bone)
        .find(|&b| bones[b].parent.is_none_or(|p| branches(skeleton, p)))
        .unwrap_or(bone)
}

/// How many joints move `local` on `bone` from `bone` up to its [`limb_top`] (the default IK
/// chain length of a drag; see [`push_chain`](super::push_chain) for which joints count).
pub fn limb_chain_length(skeleton: &Skeleton, bone: usize, local: Vec3, lock_root: bool) -> usize {
    let top = limb_top(skeleton, bone);
    let mut count = 0;
    for j in skeleton.ancestors(bone) {
        if moves_point(skeleton, j, bone, local, lock_root) {
            count += 1;
        }
        if j == top {
            break;
        }
    }
    count
}

/// A limb: three bones in a row whose middle joint bends (shoulder, elbow, hand; thigh, knee,
/// foot). The end bone's origin is the limb's end point (wrist, ankle).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Limb {
    /// The ball joint at the limb's root (shoulder, thigh).
    pub upper: usize,
    /// The middle joint (elbow, knee).
    pub middle: usize,
    /// The bone at the limb's end (hand, foot); its origin is where the limb reaches.
    pub end: usize,
}

fn rotates(skeleton: &Skeleton, bone: usize) -> bool {
    matches!(
        skeleton.bones()[bone].joint,
        Joint::Ball { .. } | Joint::Hinge { .. } | Joint::Free { .. }
    )
}

fn is_hinge(skeleton: &Skeleton, bone: usize) -> bool {
    matches!(skeleton.bones()[bone].joint, Joint::Hinge { .. })
}

/// The only child of `bone`, if it has exactly one.
fn only_child(skeleton: &Skeleton, bone: usize) -> Option<usize> {
    let bones = skeleton.bones();
    let mut children = skeleton
        .subtree(bone)
        .skip(1)
        .filter(|&c| bones[c].parent == Some(bone));
    let first = children.next()?;
    children.next().is_none().then_some(first)
}

/// The limb `bone` belongs to, as its end, middle or upper bone: a hinge with a rotating parent
/// and a child (elbow, knee), found from the hand, the elbow or the shoulder; on rigs without
/// hinges (ball joints only, like the Fox) `bone` with its parent and grandparent. The limb's
/// upper bone never lies above the end's [`limb_top`] (so a head has no limb: the neck is its top).
pub fn limb_of(skeleton: &Skeleton, bone: usize) -> Option<Limb> {
    let bones = skeleton.bones();
    let parent = |b: usize| bones[b].parent;
    let make = |upper: usize, middle: usize, end: usize| {
        let top = limb_top(skeleton, end);
        let inside = skeleton
            .ancestors(end)
            .take_while(|&b| b != top)
            .any(|b| b == upper)
            || upper == top;
        (inside && rotates(skeleton, upper) && rotates(skeleton, middle)).then_some(Limb {
            upper,
            middle,
            end,
        })
    };
    let hinge_limb = |middle: usize, end: usize| {
        if !is_hinge(skeleton, middle) {
            return None;
        }
        make(parent(middle)?, middle, end)
    };
    if let Some(m) = parent(bone)
        && let Some(limb) = hinge_limb(m, bone)
    {
        return Some(limb);
    }
    if let Some(c) = only_child(skeleton, bone)
        && let Some(limb) = hinge_limb(bone, c)
    {
        return Some(limb);
    }
    if let Some(m) = only_child(skeleton, bone)
        && let Some(e) = only_child(skeleton, m)
        && let Some(limb) = hinge_limb(m, e)
    {
        return Some(limb);
    }
    let m = parent(bone)?;
    let u = parent(m)?;
    if is_hinge(skeleton, u) || bones[u].parent.is_some_and(|g| is_hinge(skeleton, g)) {
        return None;
    }
    make(u, m, bone)
}

/// World positions of a limb's upper, middle and end joints.
pub fn limb_points(world_from_bone: &[Affine3A], limb: Limb) -> [Vec3; 3] {
    [limb.upper, limb.middle, limb.end].map(|b| Vec3::from(world_from_bone[b].translation))
}

/// The unit direction, perpendicular to the line from the limb's root to its end, from that line
/// to the middle joint (where the elbow or knee points). For a straight limb: the side the
/// middle hinge moves to when it bends within its limits (for a ball middle joint, the upper
/// bone's own bend is unknown: `None`). `None` for a degenerate limb.
pub fn bend_direction(
    skeleton: &Skeleton,
    world_from_bone: &[Affine3A],
    limb: Limb,
) -> Option<Vec3> {
    let [root, middle, end] = limb_points(world_from_bone, limb);
    let line = (end - root).normalize_or_zero();
    if line == Vec3::ZERO {
        return None;
    }
    let off = middle - root;
    let perpendicular = off - line * line.dot(off);
    let reach = (middle - root).length() + (end - middle).length();
    if perpendicular.length() > 1e-3 * reach {
        return Some(perpendicular.normalize());
    }
    let Joint::Hinge { axis, limit } = &skeleton.bones()[limb.middle].joint else {
        return None;
    };
    // A positive bend turns the lower bone towards axis × lower: the middle joint then lies on the
    // other side of the root-to-end line.
    let sign = limit.map_or(1.0, |l| if l.min + l.max >= 0.0 { 1.0 } else { -1.0 });
    let axis = world_from_bone[limb.middle].transform_vector3(DVec3::from(*axis).as_vec3());
    let side = -(axis.cross(end - middle)) * sign as f32;
    let side = side - line * line.dot(side);
    let side = side.normalize_or_zero();
    (side != Vec3::ZERO).then_some(side)
}

/// Where a limb's pole goes when the user has not placed one: in the direction the middle joint
/// points ([`bend_direction`]), half the limb's length away from it.
pub fn default_pole(skeleton: &Skeleton, world_from_bone: &[Affine3A], limb: Limb) -> Option<Vec3> {
    let [root, middle, end] = limb_points(world_from_bone, limb);
    let reach = (middle - root).length() + (end - middle).length();
    bend_direction(skeleton, world_from_bone, limb).map(|d| middle + d * (reach * 0.5))
}

/// The world rotation of a transform (scale removed).
fn rotation_of(a: &Affine3A) -> DQuat {
    let (_, rotation, _) = a.to_scale_rotation_translation();
    rotation.as_dquat().normalize()
}

/// Turns the limb about the line from its root to its end so that the middle joint faces `pole`
/// (world): the upper joint rotates, within its limits; the end point stays (up to those limits).
/// With `hold_end` the end bone's joint turns back so that its world orientation is unchanged too
/// (a hand keeps its orientation while the elbow swings). `world_from_bone` must be the FK of `q`
/// and is kept so. Returns whether `q` changed.
pub fn swivel_to_pole(
    skeleton: &Skeleton,
    world_from_root: Affine3A,
    q: &mut [f64],
    world_from_bone: &mut [Affine3A],
    limb: Limb,
    pole: Vec3,
    hold_end: bool,
) -> bool {
    let bones = skeleton.bones();
    let [root, middle, end] = limb_points(world_from_bone, limb).map(|p| p.as_dvec3());
    let ball = &bones[limb.upper];
    let range = skeleton.layout().bone_dofs(limb.upper);
    let world_from_parent = ball.parent.map_or(world_from_root, |p| world_from_bone[p]);
    let joint_from_world = world_from_joint(ball, &q[range.clone()], world_from_parent).inverse();
    let v = joint_from_world
        .transform_vector3(end - root)
        .normalize_or_zero();
    let bend = joint_from_world.transform_vector3(middle - root);
    let toward = joint_from_world.transform_vector3(pole.as_dvec3() - root);
    let (bend, toward) = (bend - v * v.dot(bend), toward - v * v.dot(toward));
    if v == DVec3::ZERO || bend.length() <= 1e-9 || toward.length() <= 1e-9 {
        return false;
    }
    let twist = v.dot(bend.cross(toward)).atan2(bend.dot(toward));
    if twist.abs() < 1e-12 {
        return false;
    }
    let end_before = rotation_of(&world_from_bone[limb.end]);
    rotate_joint(
        &ball.joint,
        &mut q[range.clone()],
        DQuat::from_axis_angle(v, twist),
    );
    ball.joint.enforce_limits(&mut q[range]);
    fk::forward_subtree(skeleton, q, world_from_root, world_from_bone, limb.upper);
    if hold_end {
        hold_rotation(
            skeleton,
            world_from_root,
            q,
            world_from_bone,
            limb.end,
            end_before,
        );
    }
    true
}

/// Turns `bone`'s joint so that its world rotation becomes `wanted` (as near as its limits allow).
fn hold_rotation(
    skeleton: &Skeleton,
    world_from_root: Affine3A,
    q: &mut [f64],
    world_from_bone: &mut [Affine3A],
    bone: usize,
    wanted: DQuat,
) {
    let b = &skeleton.bones()[bone];
    let range = skeleton.layout().bone_dofs(bone);
    let world_from_parent = b.parent.map_or(world_from_root, |p| world_from_bone[p]);
    let frame = world_from_joint(b, &q[range.clone()], world_from_parent);
    let (_, joint_rotation, _) = frame.to_scale_rotation_translation();
    let now = rotation_of(&world_from_bone[bone]);
    // In world: wanted = change · now; in the joint frame: J⁻¹ · change · J.
    let change = wanted * now.inverse();
    let local = joint_rotation.inverse() * change * joint_rotation;
    rotate_joint(&b.joint, &mut q[range.clone()], local.normalize());
    b.joint.enforce_limits(&mut q[range]);
    fk::forward_subtree(skeleton, q, world_from_root, world_from_bone, bone);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigs;

    fn names(s: &Skeleton, limb: Limb) -> [&str; 3] {
        [limb.upper, limb.middle, limb.end].map(|b| s.bones()[b].name.as_str())
    }

    #[test]
    fn humanoid_limbs_stop_below_the_branching_bone() {
        let s = rigs::humanoid();
        let b = |n: &str| s.bone_index(n).unwrap();
        let tail = |n: &str| s.bones()[b(n)].tail;
        assert_eq!(limb_top(&s, b("hand_l")), b("clavicle_l"));
        assert_eq!(limb_top(&s, b("foot_r")), b("thigh_r"));
        assert_eq!(limb_top(&s, b("head")), b("neck"));
        assert_eq!(limb_top(&s, b("chest")), b("spine"));
        // hand, elbow, shoulder, clavicle: no chest, no spine.
        assert_eq!(limb_chain_length(&s, b("hand_l"), tail("hand_l"), true), 4);
        assert_eq!(limb_chain_length(&s, b("hand_l"), Vec3::ZERO, true), 3);
        assert_eq!(limb_chain_length(&s, b("foot_l"), tail("foot_l"), true), 3);
        assert_eq!(limb_chain_length(&s, b("head"), tail("head"), true), 2);
        for bone in ["shoulder_l", "elbow_l", "hand_l"] {
            let limb = limb_of(&s, b(bone)).unwrap();
            assert_eq!(
                names(&s, limb),
                ["shoulder_l", "elbow_l", "hand_l"],
                "{bone}"
            );
        }
        let leg = limb_of(&s, b("foot_r")).unwrap();
        assert_eq!(names(&s, leg), ["thigh_r", "knee_r", "foot_r"]);
        assert_eq!(limb_of(&s, b("head")), None);
        assert_eq!(limb_of(&s, b("spine")), None);
    }
}
