//! The root's travel: the target's hips go where the source's go, scaled by the ratio of hip
//! heights (above each skeleton's rest floor), horizontally about the rest positions.

use glam::{Affine3A, DVec3};

use super::bone_map::ResolvedMap;
use crate::fk;
use crate::joint::Joint;
use crate::skeleton::Skeleton;

/// How the root travels.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RootPlan {
    /// The source bone whose travel is copied (the mapped bone nearest the source's root).
    pub source_bone: usize,
    /// Its target bone.
    pub target_bone: usize,
    /// The target joint that translates to move it (the bone itself or its nearest free
    /// ancestor); `None` when nothing above it translates (the travel is dropped).
    pub mover: Option<usize>,
    /// Target hip height over source hip height.
    pub scale: f64,
    source_rest: DVec3,
    target_rest: DVec3,
    source_floor: f64,
    target_floor: f64,
}

/// The lowest rest height of any bone's origin or tail.
fn rest_floor(skeleton: &Skeleton, world: &[Affine3A]) -> f64 {
    world
        .iter()
        .zip(skeleton.bones())
        .flat_map(|(w, b)| [w.translation.y, w.transform_point3(b.tail).y])
        .fold(f32::INFINITY, f32::min)
        .into()
}

/// Where a skeleton's ground is: its rest floor when the rest pose stands on the world floor
/// (feet within a quarter of the hip height of y = 0, as the humanoid and glTF characters
/// do), else y = 0 — a BVH capture's rest puts the root at the origin and its root channel
/// carries the absolute height above the world floor.
fn ground(rest_floor: f64, hip_height: f64) -> f64 {
    if rest_floor.abs() <= 0.25 * hip_height.abs() {
        rest_floor
    } else {
        0.0
    }
}

fn position(world: &[Affine3A], b: usize) -> DVec3 {
    glam::Vec3::from(world[b].translation).as_dvec3()
}

impl RootPlan {
    /// The plan of `map`'s pair nearest the source's root; `None` for an empty map.
    pub fn new(source: &Skeleton, target: &Skeleton, map: &ResolvedMap) -> Option<RootPlan> {
        let pair = map
            .pairs
            .iter()
            .min_by_key(|p| (source.ancestors(p.source).count(), p.source))?;
        let (sw, tw) = (
            fk::world_transforms(source, &source.rest_pose()),
            fk::world_transforms(target, &target.rest_pose()),
        );
        let (source_rest, target_rest) = (position(&sw, pair.source), position(&tw, pair.target));
        let (source_floor, target_floor) = (rest_floor(source, &sw), rest_floor(target, &tw));
        let (hs, ht) = (source_rest.y - source_floor, target_rest.y - target_floor);
        let scale = if hs > 1e-9 && ht > 1e-9 {
            ht / hs
        } else {
            crate::mocap::skeleton_height(target) / crate::mocap::skeleton_height(source)
        };
        let (source_floor, target_floor) = (ground(source_floor, hs), ground(target_floor, ht));
        let mover = target
            .ancestors(pair.target)
            .find(|&b| matches!(target.bones()[b].joint, Joint::Free { .. }));
        Some(RootPlan {
            source_bone: pair.source,
            target_bone: pair.target,
            mover,
            scale,
            source_rest,
            target_rest,
            source_floor,
            target_floor,
        })
    }

    /// Where the target bone should be when the source bone is at `source`.
    pub fn target_position(&self, source: DVec3) -> DVec3 {
        let d = (source - self.source_rest) * self.scale;
        DVec3::new(
            self.target_rest.x + d.x,
            self.target_floor + self.scale * (source.y - self.source_floor),
            self.target_rest.z + d.z,
        )
    }

    /// Moves the target's mover so that the target bone stands where the source's (in
    /// `source_world`) says; `world` must be the FK of `q` and is kept so.
    pub fn apply(
        &self,
        source_world: &[Affine3A],
        target: &Skeleton,
        q: &mut [f64],
        world: &mut [Affine3A],
    ) {
        let Some(mover) = self.mover else { return };
        let wanted = self.target_position(position(source_world, self.source_bone));
        let delta = wanted - position(world, self.target_bone);
        let parent = target.bones()[mover]
            .parent
            .map_or(Affine3A::IDENTITY, |p| world[p]);
        let local = parent
            .inverse()
            .transform_vector3(delta.as_vec3())
            .as_dvec3();
        let start = target.layout().bone_dofs(mover).start;
        for (c, d) in q[start..start + 3].iter_mut().zip(local.to_array()) {
            *c += d;
        }
        fk::forward_subtree(target, q, Affine3A::IDENTITY, world, mover);
    }
}
