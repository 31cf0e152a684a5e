//! Analytic Jacobians of a bone point's world position and of a bone's world orientation with
//! respect to every coordinate of q.

use glam::{Affine3A, DMat3, DVec3, Vec3};

use super::joint::{DofMotion, MAX_JOINT_DOFS};
use super::skeleton::Skeleton;

/// Writes `∂p/∂q_k` for every coordinate `k` into `columns` (length = layout length), where `p`
/// is `point` (in `bone`'s frame) in world space. Coordinates that do not move `bone` get zero.
/// `world_from_bone` must be the FK result for `q` (with the same `world_from_root`).
///
/// For a rotational coordinate with angular axis `ω` in its joint frame `J` the column is
/// `J_lin (ω × J_lin⁻¹ (p − o_J))`, which is `(J_lin ω) × (p − o_J)` when `J` is rigid; for a
/// translational coordinate with direction `a` in the parent frame it is `P_lin a`.
pub fn position_jacobian(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &[Affine3A],
    bone: usize,
    point: Vec3,
    columns: &mut [DVec3],
) {
    let p = world_from_bone[bone].transform_point3(point).as_dvec3();
    // Without scale anywhere on the chain every joint frame is rigid and the cheap form holds.
    let rigid = skeleton.is_unscaled() && is_rigid(&mat3(&world_from_root));
    fill(
        skeleton,
        q,
        world_from_root,
        world_from_bone,
        bone,
        columns,
        |motion, frame| match motion {
            DofMotion::Rotation(w) => {
                let (l, r) = (&frame.joint_linear, p - frame.joint_origin);
                if rigid || is_rigid(l) {
                    (*l * w).cross(r)
                } else {
                    *l * w.cross(l.inverse() * r)
                }
            }
            DofMotion::Translation(a) => frame.parent_linear * a,
        },
    );
}

/// Writes the world angular velocity of `bone` per unit change of each coordinate into
/// `columns` (zero for translations and for coordinates that do not move it). Exact for rigid
/// parent chains; with scaled parents the axis is mapped by the parent's linear part.
pub fn orientation_jacobian(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &[Affine3A],
    bone: usize,
    columns: &mut [DVec3],
) {
    fill(
        skeleton,
        q,
        world_from_root,
        world_from_bone,
        bone,
        columns,
        |motion, frame| match motion {
            DofMotion::Rotation(w) => frame.joint_linear * w,
            DofMotion::Translation(_) => DVec3::ZERO,
        },
    );
}

/// A joint's frames in world space, in double precision, shared by the columns of its
/// coordinates.
struct Frame {
    /// Linear part of `world_from_joint`.
    joint_linear: DMat3,
    /// The joint center in world space.
    joint_origin: DVec3,
    /// Linear part of `world_from_parent` (translations move along its axes).
    parent_linear: DMat3,
}

fn fill(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &[Affine3A],
    bone: usize,
    columns: &mut [DVec3],
    column: impl Fn(DofMotion, &Frame) -> DVec3,
) {
    let layout = skeleton.layout();
    assert_eq!(columns.len(), layout.len(), "one column per coordinate");
    columns.fill(DVec3::ZERO);
    let bones = skeleton.bones();
    let mut motions = [DofMotion::Translation(DVec3::ZERO); MAX_JOINT_DOFS];
    for j in skeleton.ancestors(bone) {
        let range = layout.bone_dofs(j);
        if range.is_empty() {
            continue;
        }
        let b = &bones[j];
        let coords = &q[range.clone()];
        let world_from_parent = match b.parent {
            Some(p) => world_from_bone[p],
            None => world_from_root,
        };
        let world_from_joint = world_from_parent * b.parent_from_joint(coords);
        let frame = Frame {
            joint_linear: mat3(&world_from_joint),
            joint_origin: world_from_joint.translation.as_dvec3(),
            parent_linear: mat3(&world_from_parent),
        };
        b.joint.motions(coords, &mut motions);
        for (k, motion) in motions[..range.len()].iter().enumerate() {
            columns[range.start + k] = column(*motion, &frame);
        }
    }
}

fn mat3(a: &Affine3A) -> DMat3 {
    DMat3::from_cols(
        a.matrix3.x_axis.as_dvec3(),
        a.matrix3.y_axis.as_dvec3(),
        a.matrix3.z_axis.as_dvec3(),
    )
}

/// Whether `m` is a proper rotation (orthonormal with determinant +1); mirrors are not rigid here
/// because `(L ω) × r` flips sign under them.
fn is_rigid(m: &DMat3) -> bool {
    if m.determinant() <= 0.0 {
        return false;
    }
    let g = m.transpose() * *m;
    let d = g - DMat3::IDENTITY;
    d.x_axis
        .abs()
        .max_element()
        .max(d.y_axis.abs().max_element())
        .max(d.z_axis.abs().max_element())
        < 1e-5
}
