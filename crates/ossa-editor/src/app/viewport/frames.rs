//! Frames of a joint in world space, shared by the bone drawing and the gizmo.

use glam::{Affine3A, Vec3};

use crate::model::skeleton::Skeleton;

/// `world_from_parent` of `bone` (identity for a root).
pub fn world_from_parent(
    skeleton: &Skeleton,
    world_from_bone: &[Affine3A],
    bone: usize,
) -> Affine3A {
    skeleton.bones()[bone]
        .parent
        .map_or(Affine3A::IDENTITY, |p| world_from_bone[p])
}

/// `world_from_joint = world_from_parent · T(translation) · R_pre`: the frame in which the
/// joint's rotation axes live, at the pose `q`.
pub fn world_from_joint(
    skeleton: &Skeleton,
    world_from_bone: &[Affine3A],
    q: &[f64],
    bone: usize,
) -> Affine3A {
    let coords = &q[skeleton.layout().bone_dofs(bone)];
    world_from_parent(skeleton, world_from_bone, bone)
        * skeleton.bones()[bone].parent_from_joint(coords)
}

/// A unit vector perpendicular to `v` (any; stable for axis-aligned inputs).
pub fn any_perpendicular(v: Vec3) -> Vec3 {
    let helper = if v.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    v.cross(helper).normalize_or(Vec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fk::world_transforms;
    use crate::model::rigs;

    #[test]
    fn the_joint_frame_times_the_joint_rotation_is_the_bone_frame() {
        let skeleton = rigs::humanoid();
        let mut q = skeleton.rest_pose();
        for (i, v) in q.iter_mut().enumerate() {
            *v += 0.05 * (i as f64 * 0.7).sin();
        }
        let world = world_transforms(&skeleton, &q);
        for (b, bone) in skeleton.bones().iter().enumerate() {
            let coords = &q[skeleton.layout().bone_dofs(b)];
            let joint = world_from_joint(&skeleton, &world, &q, b);
            let rebuilt = joint
                * Affine3A::from_scale_rotation_translation(
                    bone.scale,
                    bone.joint.rotation_f32(coords),
                    Vec3::ZERO,
                );
            assert!(rebuilt.abs_diff_eq(world[b], 1e-5), "{}", bone.name);
        }
    }

    #[test]
    fn perpendicular_is_unit_and_orthogonal() {
        for v in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::new(0.3, -0.2, 0.9).normalize(),
        ] {
            let p = any_perpendicular(v);
            assert!(p.dot(v).abs() < 1e-6 && (p.length() - 1.0).abs() < 1e-6);
        }
    }
}
