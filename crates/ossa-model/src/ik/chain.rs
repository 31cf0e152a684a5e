//! Which joints take part for a point: the joints above it that can move it, up to a chain length.

use glam::{Affine3A, Vec3};

use crate::joint::Joint;
use crate::skeleton::Skeleton;

/// Whether the joint of bone `joint_bone` can move a point at `local` on bone `point_bone`
/// (a rotation about a bone's own origin does not move that origin).
pub(crate) fn moves_point(
    skeleton: &Skeleton,
    joint_bone: usize,
    point_bone: usize,
    local: Vec3,
    lock_root: bool,
) -> bool {
    let joint = &skeleton.bones()[joint_bone].joint;
    match joint {
        Joint::Fixed => false,
        Joint::Free { .. } => !lock_root,
        Joint::Slider { .. } => true,
        Joint::Hinge { .. } | Joint::Ball { .. } => {
            joint_bone != point_bone || local.length_squared() > 1e-20
        }
    }
}

/// Appends to `out` the bones whose joints take part in moving `local` on `bone`, nearest first:
/// joints with coordinates that move the point, at most `chain_length` of them (0 = all up to the
/// root); `free` joints only when `lock_root` is false. Returns how many such joints there are
/// all the way up to the root (what a longer chain could use).
pub fn push_chain(
    skeleton: &Skeleton,
    bone: usize,
    local: Vec3,
    chain_length: usize,
    lock_root: bool,
    out: &mut Vec<usize>,
) -> usize {
    let mut total = 0;
    for j in skeleton.ancestors(bone) {
        if moves_point(skeleton, j, bone, local, lock_root) {
            if chain_length == 0 || total < chain_length {
                out.push(j);
            }
            total += 1;
        }
    }
    total
}

/// World length of a chain (nearest-first bones of `chain`): the distances from the point to the
/// nearest joint and between consecutive joint centers.
pub(crate) fn chain_world_length(
    world_from_bone: &[Affine3A],
    chain: &[usize],
    point_world: Vec3,
) -> f64 {
    let mut length = 0.0;
    let mut previous = point_world;
    for &j in chain {
        let center = Vec3::from(world_from_bone[j].translation);
        length += (previous - center).length() as f64;
        previous = center;
    }
    length
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fk, rigs};

    #[test]
    fn hand_chain_counts_only_joints_that_move_the_origin() {
        let s = rigs::humanoid();
        let hand = s.bone_index("hand_l").unwrap();
        let name = |v: &[usize]| {
            v.iter()
                .map(|&b| s.bones()[b].name.clone())
                .collect::<Vec<_>>()
        };
        let mut out = Vec::new();
        push_chain(&s, hand, Vec3::ZERO, 2, true, &mut out);
        assert_eq!(name(&out), ["elbow_l", "shoulder_l"]);
        out.clear();
        push_chain(&s, hand, Vec3::X * 0.09, 2, true, &mut out);
        assert_eq!(name(&out), ["hand_l", "elbow_l"]);
        out.clear();
        push_chain(&s, hand, Vec3::ZERO, 0, true, &mut out);
        assert_eq!(
            name(&out),
            ["elbow_l", "shoulder_l", "clavicle_l", "chest", "spine"]
        );
        out.clear();
        push_chain(&s, hand, Vec3::ZERO, 0, false, &mut out);
        assert_eq!(out.last(), Some(&0));
    }

    #[test]
    fn chain_length_of_the_rest_arm() {
        let s = rigs::humanoid();
        let world = fk::world_transforms(&s, &s.rest_pose());
        let hand = s.bone_index("hand_l").unwrap();
        let mut chain = Vec::new();
        push_chain(&s, hand, Vec3::ZERO, 2, true, &mut chain);
        let length = chain_world_length(&world, &chain, world[hand].translation.into());
        assert!((length - 0.53).abs() < 1e-6, "{length}");
    }
}
