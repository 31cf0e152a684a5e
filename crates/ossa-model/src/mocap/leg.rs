//! Legs and analytic two-bone leg IK for cleanup: per frame, the knee bends (about its own axis,
//! so it stays in the motion's plane) until hip and ankle are as far apart as the goal, the hip
//! aims the ankle at the goal and twists so that the knee's bend axis lies as captured (the
//! captured knee, the pole, only until a bent knee was seen: through a straight leg the knee's
//! offset from the hip-to-goal line flips side, the bend axis does not), and the ankle turns to the wanted orientation. Bones stretch only when the goal is out of reach and
//! their joints translate (position channels), by at most `max_stretch`.

use glam::{Affine3A, DQuat, DVec3};

use super::feet::{ContactKind, Foot};
use super::{MocapError, smoothstep};
use crate::fk;
use crate::ik::motion::rotate_joint;
use crate::ik::two_bone::interior_angle;
use crate::joint::Joint;
use crate::skeleton::Skeleton;

/// A leg: hip, knee and ankle joints, and which feet (indices into the feet list) are its heel
/// and toe.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) struct Leg {
    /// The hip joint's bone (thigh).
    pub upper: usize,
    /// The knee joint's bone (shin).
    pub middle: usize,
    /// The ankle joint's bone (foot).
    pub end: usize,
    /// The heel contact, if one of the feet.
    pub heel: Option<usize>,
    /// The toe contact, if one of the feet.
    pub toe: Option<usize>,
}

fn rotates(joint: &Joint) -> bool {
    matches!(
        joint,
        Joint::Ball { .. } | Joint::Free { .. } | Joint::Hinge { .. }
    )
}

/// The ankle above contact joint `foot`: the nearest bone at or above it named ankle or foot,
/// else the toe's parent or the heel itself.
fn ankle_of(skeleton: &Skeleton, foot: &Foot) -> Option<usize> {
    let bones = skeleton.bones();
    let named = skeleton.ancestors(foot.bone).find(|&b| {
        let lower = bones[b].name.to_ascii_lowercase();
        (lower.contains("ankle") || lower.contains("foot")) && !lower.contains("toe")
    });
    named.or(match foot.kind {
        ContactKind::Toe => bones[foot.bone].parent,
        ContactKind::Heel => Some(foot.bone),
    })
}

/// The legs of `feet`, one per ankle; a foot without a rotating knee and hip above is refused.
pub(crate) fn legs_of(skeleton: &Skeleton, feet: &[Foot]) -> Result<Vec<Leg>, MocapError> {
    let bones = skeleton.bones();
    let mut legs: Vec<Leg> = Vec::new();
    for (i, foot) in feet.iter().enumerate() {
        let no_leg = || MocapError::NoLeg(foot.name.clone());
        let end = ankle_of(skeleton, foot).ok_or_else(no_leg)?;
        let middle = bones[end].parent.ok_or_else(no_leg)?;
        let upper = bones[middle].parent.ok_or_else(no_leg)?;
        if !rotates(&bones[middle].joint) || !rotates(&bones[upper].joint) {
            return Err(no_leg());
        }
        let leg = match legs.iter_mut().find(|l| l.end == end) {
            Some(leg) => leg,
            None => {
                legs.push(Leg {
                    upper,
                    middle,
                    end,
                    heel: None,
                    toe: None,
                });
                legs.last_mut().ok_or_else(no_leg)?
            }
        };
        match foot.kind {
            ContactKind::Toe if leg.toe.is_none() => leg.toe = Some(i),
            ContactKind::Heel if leg.heel.is_none() => leg.heel = Some(i),
            _ => {}
        }
    }
    Ok(legs)
}

/// What a leg carries from frame to frame: the knee's bend axis (in the shin's frame) for a
/// straight knee, and the last twist for an ill-defined knee plane.
#[derive(Copy, Clone, Debug, Default)]
pub(crate) struct LegState {
    /// The knee's bend axis in the shin's frame (zero until a bent knee is seen).
    pub bend_axis: DVec3,
    /// The last twist about the hip-to-goal line, radians.
    pub twist: f64,
}

/// Where one leg should go at one frame (world space).
#[derive(Copy, Clone, Debug)]
pub(crate) struct LegGoal {
    /// Where the ankle's origin should be.
    pub end: DVec3,
    /// The ankle's world rotation change from the captured one (identity: keep the foot's
    /// captured orientation).
    pub turn: DQuat,
    /// The captured knee: the knee stays in the plane of hip, goal and this point.
    pub pole: DVec3,
}

/// The rotation part of a world transform, in double precision.
pub(crate) fn rotation_of(m: &Affine3A) -> DQuat {
    DQuat::from_mat3(&glam::Mat3::from(m.matrix3).as_dmat3()).normalize()
}

/// Where bone `b`'s origin is.
pub(crate) fn origin(world: &[Affine3A], b: usize) -> DVec3 {
    glam::Vec3::from(world[b].translation).as_dvec3()
}

/// Turns bone `b` by the world rotation `turn` about its origin, in its joint's chart, and updates
/// the world transforms of its subtree.
pub(crate) fn turn_bone(
    skeleton: &Skeleton,
    b: usize,
    turn: DQuat,
    q: &mut [f64],
    world: &mut [Affine3A],
) {
    let bone = &skeleton.bones()[b];
    let parent = bone
        .parent
        .map_or(DQuat::IDENTITY, |p| rotation_of(&world[p]));
    let frame = parent * bone.pre_rotation.as_dquat();
    let delta = frame.inverse() * turn * frame;
    let range = skeleton.layout().bone_dofs(b);
    rotate_joint(&bone.joint, &mut q[range], delta);
    fk::forward_subtree(skeleton, q, Affine3A::IDENTITY, world, b);
}

/// Scales the translation coordinates of bone `b` (a joint with position channels) by `factor`.
fn stretch_bone(skeleton: &Skeleton, b: usize, factor: f64, q: &mut [f64]) {
    let start = skeleton.layout().bone_dofs(b).start;
    for c in &mut q[start..start + 3] {
        *c *= factor;
    }
}

/// Whether the leg's bones can stretch: its knee and ankle joints translate.
pub(crate) fn stretchable(skeleton: &Skeleton, leg: &Leg) -> bool {
    let free = |b: usize| matches!(skeleton.bones()[b].joint, Joint::Free { .. });
    free(leg.middle) && free(leg.end)
}

/// Lengthens the shin and foot bones (by at most `1 + max_stretch`, where they can stretch) so
/// the leg reaches `d` from its hip; updates `world` below the hip. Returns the stretch (1: none).
fn stretch_to_reach(
    skeleton: &Skeleton,
    leg: &Leg,
    d: f64,
    max_stretch: f64,
    q: &mut [f64],
    world: &mut [Affine3A],
) -> f64 {
    let (p, k, a) = (
        origin(world, leg.upper),
        origin(world, leg.middle),
        origin(world, leg.end),
    );
    let reach = (k - p).length() + (a - k).length();
    if d <= reach || reach <= 1e-12 || !stretchable(skeleton, leg) {
        return 1.0;
    }
    let stretch = (d / reach).min(1.0 + max_stretch);
    stretch_bone(skeleton, leg.middle, stretch, q);
    stretch_bone(skeleton, leg.end, stretch, q);
    fk::forward_subtree(skeleton, q, Affine3A::IDENTITY, world, leg.upper);
    stretch
}

/// The twist about the hip-to-goal line `to_goal` (from `hip`) that puts the knee back in the
/// motion's own plane, and how well that plane is defined (0 to 1). The plane is given by the
/// knee's bend axis `bend_axis` (in the shin's frame, carried through straight-knee frames so it
/// never flips) as captured (`captured_shin`, the shin's captured world rotation) against as now;
/// before any bent knee was seen, by the captured knee `pole`. `None` when neither gives a plane.
fn plane_twist(
    to_goal: DVec3,
    bend_axis: DVec3,
    captured_shin: DQuat,
    world: &[Affine3A],
    leg: &Leg,
    hip: DVec3,
    pole: DVec3,
) -> Option<(f64, f64)> {
    let across = |v: DVec3| v - to_goal * to_goal.dot(v);
    let (now, wanted, scale) = if bend_axis.length_squared() > 0.5 {
        let shin = rotation_of(&world[leg.middle]);
        (
            across(shin * bend_axis),
            across(captured_shin * bend_axis),
            0.2,
        )
    } else {
        let knee = origin(world, leg.middle) - hip;
        (across(knee), across(pole - hip), 0.05 * knee.length())
    };
    if now.length() <= 1e-9 {
        return None;
    }
    let angle = to_goal.dot(now.cross(wanted)).atan2(now.dot(wanted));
    Some((angle, smoothstep(wanted.length() / scale.max(1e-12))))
}

/// Solves one leg for `goal` (`world` current for `q` on entry and exit); `state` carries what
/// the next frame needs. Returns the stretch applied (1: none).
pub(crate) fn solve_leg(
    skeleton: &Skeleton,
    leg: &Leg,
    goal: &LegGoal,
    max_stretch: f64,
    q: &mut [f64],
    world: &mut [Affine3A],
    state: &mut LegState,
) -> f64 {
    let bend_axis = &mut state.bend_axis;
    let foot = rotation_of(&world[leg.end]);
    let p = origin(world, leg.upper);
    let d = (goal.end - p).length();
    let stretch = stretch_to_reach(skeleton, leg, d, max_stretch, q, world);
    let (k, a) = (origin(world, leg.middle), origin(world, leg.end));
    let (l1, l2) = ((k - p).length(), (a - k).length());
    let (u, v) = (p - k, a - k);
    let normal = u.cross(v);
    // The knee's bend axis, kept in the shin's own frame: from the captured bend where the knee
    // is bent by more than ~6°, else from the frames before (a straight knee has none).
    let shin = rotation_of(&world[leg.middle]);
    if normal.length() > 0.1 * l1 * l2 {
        *bend_axis = shin.inverse() * normal.normalize();
    }
    let bend = interior_angle(l1, l2, d) - u.angle_between(v);
    if bend_axis.length_squared() > 0.5 && bend.abs() > 1e-12 {
        turn_bone(
            skeleton,
            leg.middle,
            DQuat::from_axis_angle(shin * *bend_axis, bend),
            q,
            world,
        );
    }
    let to_end = (origin(world, leg.end) - p).normalize_or_zero();
    let to_goal = (goal.end - p).normalize_or_zero();
    if to_end != DVec3::ZERO && to_goal != DVec3::ZERO {
        let aim = DQuat::from_rotation_arc(to_end, to_goal);
        turn_bone(skeleton, leg.upper, aim, q, world);
        let own = plane_twist(to_goal, *bend_axis, shin, world, leg, p, goal.pole);
        let twist = own.map_or(state.twist, |(angle, defined)| {
            defined * angle + (1.0 - defined) * state.twist
        });
        state.twist = twist;
        turn_bone(
            skeleton,
            leg.upper,
            DQuat::from_axis_angle(to_goal, twist),
            q,
            world,
        );
    }
    let now = rotation_of(&world[leg.end]);
    turn_bone(
        skeleton,
        leg.end,
        goal.turn * foot * now.inverse(),
        q,
        world,
    );
    stretch
}
