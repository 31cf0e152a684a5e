//! One frame of the retarget: the source's FK, the root's travel, then every mapped target bone
//! (parents first) turned in world space to its source's rotation relative to the aligned rest,
//! corrected so that its aims point exactly where the source's point; the target's joint limits
//! are enforced. Coordinates are written nearest to the previous frame's (no Euler or
//! quaternion flips between frames).

use glam::{Affine3A, DQuat, DVec3};

use super::fit::{DirectionPair, fit_directions};
use super::hinge::solve_hinge_limb;
use super::plan::{BonePlan, RetargetPlan};
use super::root::RootPlan;
use crate::fk;
use crate::mocap::leg::{rotation_of, turn_bone};
use crate::skeleton::Skeleton;

/// The solve's inputs and buffers (reused from frame to frame).
pub(crate) struct FrameSolver<'a> {
    pub source: &'a Skeleton,
    pub target: &'a Skeleton,
    pub plan: &'a RetargetPlan,
    pub root: Option<RootPlan>,
    pub source_world: Vec<Affine3A>,
    pub world: Vec<Affine3A>,
}

/// Where bone `b` is.
pub(crate) fn position(world: &[Affine3A], b: usize) -> DVec3 {
    glam::Vec3::from(world[b].translation).as_dvec3()
}

/// The source's direction of an aim at this frame (`None` when its two joints meet).
pub(crate) fn source_direction(world: &[Affine3A], from: usize, to: usize) -> Option<DVec3> {
    (position(world, to) - position(world, from)).try_normalize()
}

/// Turns bone `b` by the world rotation `turn`, then moves its coordinates into its joint's
/// limits; `world` stays the FK of `q`.
pub(crate) fn turn_within_limits(
    skeleton: &Skeleton,
    b: usize,
    turn: DQuat,
    q: &mut [f64],
    world: &mut [Affine3A],
) {
    turn_bone(skeleton, b, turn, q, world);
    let range = skeleton.layout().bone_dofs(b);
    if skeleton.bones()[b].joint.enforce_limits(&mut q[range]) {
        fk::forward_subtree(skeleton, q, Affine3A::IDENTITY, world, b);
    }
}

impl FrameSolver<'_> {
    /// Solves one frame: `source_pose` in, `q` (the previous frame's on entry) out.
    pub fn solve(&mut self, source_pose: &[f64], q: &mut [f64]) {
        fk::forward(
            self.source,
            source_pose,
            Affine3A::IDENTITY,
            &mut self.source_world,
        );
        fk::forward(self.target, q, Affine3A::IDENTITY, &mut self.world);
        if let Some(root) = &self.root {
            root.apply(&self.source_world, self.target, q, &mut self.world);
        }
        for bone in &self.plan.bones {
            if self.plan.solved_by_limb[bone.target] {
                continue;
            }
            self.aim_bone(bone, q);
            if let Some((middle, end)) = bone.hinge_limb {
                let lower = self.plan.of_target(middle).and_then(|m| {
                    let aim = m.aims.iter().find(|a| a.to == end)?;
                    let d = source_direction(&self.source_world, aim.source_from, aim.source_to)?;
                    Some((aim.local, d))
                });
                if let Some((local, d2)) = lower {
                    let limb = [bone.target, middle];
                    solve_hinge_limb(self.target, limb, local, d2, q, &mut self.world);
                }
            }
        }
    }

    /// Turns `bone` to its source's rotation times the plan's offset, its aims corrected onto
    /// the source's directions.
    fn aim_bone(&mut self, bone: &BonePlan, q: &mut [f64]) {
        let base = rotation_of(&self.source_world[bone.source]) * bone.offset;
        let pairs: Vec<DirectionPair> = bone
            .aims
            .iter()
            .filter_map(|a| {
                Some(DirectionPair {
                    now: base * a.local,
                    wanted: source_direction(&self.source_world, a.source_from, a.source_to)?,
                    weight: 1.0,
                })
            })
            .collect();
        let wanted = fit_directions(&pairs) * base;
        let turn = wanted * rotation_of(&self.world[bone.target]).inverse();
        turn_within_limits(self.target, bone.target, turn, q, &mut self.world);
    }
}
