//! How well a retarget went: per mapped bone's primary aim (from its joint to the next mapped
//! joint down its chain) and frame, the angle between the target's world direction and the source's.

use glam::Affine3A;

use super::bone_map::ResolvedMap;
use super::plan::RetargetPlan;
use super::solve::source_direction;
use crate::fk;
use crate::mocap::MotionFrames;
use crate::skeleton::Skeleton;

/// The direction errors (radians) of every bone's primary aim at every frame, frame after frame; frames where
/// an aim's joints meet on either side are left out. `source_motion` and `target_motion` must
/// have the same frames.
pub fn direction_errors(
    source: &Skeleton,
    source_motion: &MotionFrames,
    target: &Skeleton,
    target_motion: &MotionFrames,
    map: &ResolvedMap,
) -> Vec<f64> {
    let plan = RetargetPlan::new(source, target, map);
    let mut sw = vec![Affine3A::IDENTITY; source.len()];
    let mut tw = vec![Affine3A::IDENTITY; target.len()];
    let frames = source_motion.frames().min(target_motion.frames());
    let mut errors = Vec::with_capacity(frames * plan.primary_aims().count());
    for f in 0..frames {
        fk::forward(source, source_motion.pose(f), Affine3A::IDENTITY, &mut sw);
        fk::forward(target, target_motion.pose(f), Affine3A::IDENTITY, &mut tw);
        for aim in plan.primary_aims() {
            let s = source_direction(&sw, aim.source_from, aim.source_to);
            let t = source_direction(&tw, aim.from, aim.to);
            if let (Some(s), Some(t)) = (s, t) {
                errors.push(s.angle_between(t));
            }
        }
    }
    errors
}
