//! One frame of the retarget: the source's FK, the root's travel, then every mapped target bone
//! (parents first) turned in world space to its source's rotation relative to the aligned rest,
//! corrected so that its aims point where the source's point, within the target's joint limits.
//! Coordinates are written nearest to the previous frame's (no Euler or quaternion flips between
//! frames).

use glam::{Affine3A, DQuat, DVec3};

use super::fit::{DirectionPair, fit_directions};
use super::hinge::{CapturedLimb, solve_hinge_limb};
use super::limits::{best_twist, turned};
use super::plan::{BonePlan, RetargetPlan};
use super::root::RootPlan;
use crate::fk;
use crate::mocap::leg::rotation_of;
use crate::skeleton::Skeleton;

/// The solve's inputs and buffers (reused from frame to frame).
pub(crate) struct FrameSolver<'a> {
    pub source: &'a Skeleton,
    pub target: &'a Skeleton,
    pub plan: &'a RetargetPlan,
    pub root: Option<RootPlan>,
    pub source_world: Vec<Affine3A>,
    pub world: Vec<Affine3A>,
    /// Per target bone, the twist the limits made it take at the frame before (`None` before
    /// the first frame).
    pub twists: Vec<Option<f64>>,
}

/// Where bone `b` is.
pub(crate) fn position(world: &[Affine3A], b: usize) -> DVec3 {
    glam::Vec3::from(world[b].translation).as_dvec3()
}

/// The direction from bone `from` to bone `to` (`None` when the two meet).
pub(crate) fn source_direction(world: &[Affine3A], from: usize, to: usize) -> Option<DVec3> {
    (position(world, to) - position(world, from)).try_normalize()
}

/// The world rotation of bone `b`'s joint frame: its parent's world rotation times its
/// pre-rotation.
pub(crate) fn joint_frame(skeleton: &Skeleton, world: &[Affine3A], b: usize) -> DQuat {
    let bone = &skeleton.bones()[b];
    let parent = bone
        .parent
        .map_or(DQuat::IDENTITY, |p| rotation_of(&world[p]));
    parent * bone.pre_rotation.as_dquat()
}

impl FrameSolver<'_> {
    /// Solves one frame: `source_pose` in, `q` (the previous frame's on entry) out.
    pub fn solve(&mut self, source_pose: &[f64], q: &mut [f64]) {
        let (source, target) = (self.source, self.target);
        fk::forward(
            source,
            source_pose,
            Affine3A::IDENTITY,
            &mut self.source_world,
        );
        fk::forward(target, q, Affine3A::IDENTITY, &mut self.world);
        if let Some(root) = &self.root {
            root.apply(&self.source_world, target, q, &mut self.world);
        }
        for bone in &self.plan.bones {
            if self.plan.solved_by_limb[bone.target] {
                continue;
            }
            let wanted = self.wanted(bone);
            match (self.captured_limb(bone, wanted), bone.hinge_limb) {
                (Some(limb), Some((middle, _))) => {
                    let bones = [bone.target, middle];
                    let previous = self.twists[bone.target];
                    self.twists[bone.target] = Some(solve_hinge_limb(
                        target,
                        bones,
                        limb,
                        previous,
                        q,
                        &mut self.world,
                    ));
                }
                _ => self.point(bone, wanted, q),
            }
        }
    }

    /// The world rotation `bone` should have: its source's times the plan's offset, turned so
    /// that its aims point where the source's do.
    fn wanted(&self, bone: &BonePlan) -> DQuat {
        let base = rotation_of(&self.source_world[bone.source]) * bone.offset;
        let mut pairs = [DirectionPair {
            now: DVec3::X,
            wanted: DVec3::X,
            weight: 0.0,
        }; 8];
        let mut n = 0;
        for a in bone.aims.iter().take(pairs.len()) {
            if let Some(wanted) = source_direction(&self.source_world, a.source_from, a.source_to) {
                pairs[n] = DirectionPair {
                    now: base * a.local,
                    wanted,
                    weight: 1.0,
                };
                n += 1;
            }
        }
        fit_directions(&pairs[..n]) * base
    }

    /// The captured limb below `bone` when it is the upper bone of a hinge limb.
    fn captured_limb(&self, bone: &BonePlan, wanted: DQuat) -> Option<CapturedLimb> {
        let (middle, end) = bone.hinge_limb?;
        let upper = bone.aims.first()?;
        let aim = self
            .plan
            .of_target(middle)?
            .aims
            .iter()
            .find(|a| a.to == end)?;
        let lower = source_direction(&self.source_world, aim.source_from, aim.source_to)?;
        Some(CapturedLimb {
            wanted,
            upper_local: upper.local,
            lower_local: aim.local,
            lower,
        })
    }

    /// Turns `bone` to `wanted` within its limits (its twist searched when they clip).
    fn point(&mut self, bone: &BonePlan, wanted: DQuat, q: &mut [f64]) {
        let t = bone.target;
        let b = &self.target.bones()[t];
        let range = self.target.layout().bone_dofs(t);
        let frame = joint_frame(self.target, &self.world, t);
        let coords = &q[range.clone()];
        let result = match bone.aims.first() {
            Some(aim) => {
                let axis = wanted * aim.local;
                let previous = self.twists[t];
                let (result, twist) = best_twist(b, coords, frame, wanted, axis, previous, |r| {
                    (r.rotation * aim.local).angle_between(axis)
                });
                self.twists[t] = Some(twist);
                result
            }
            None => turned(b, coords, frame, wanted),
        };
        q[range].copy_from_slice(&result.coords[..result.len]);
        fk::forward_subtree(self.target, q, Affine3A::IDENTITY, &mut self.world, t);
    }
}
