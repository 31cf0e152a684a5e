//! Forward kinematics: q → `parent_from_bone` for every bone → `world_from_bone`, one forward
//! pass over the flat skeleton without allocation. On CPUs with AVX2 + FMA an intrinsics loop
//! runs (see `avx2`); the portable loop here is its reference.

use glam::{Affine3A, Mat3A, Quat, Vec3A};

use super::joint::{hinge_quat_f32, quat_f32};
use super::skeleton::Skeleton;

#[cfg(target_arch = "x86_64")]
mod avx2;
mod finite;
mod runtime;

pub use finite::{NotFinite, first_not_finite};

pub(crate) use runtime::BoneRuntime;
use runtime::Kernel;

/// Computes `world_from_bone` for every bone from the pose `q` (`world_from_bone.len()` must be
/// the bone count, `q.len()` the layout length). Roots are placed by `world_from_root`.
///
/// # Panics
/// If the slice lengths do not match the skeleton.
pub fn forward(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &mut [Affine3A],
) {
    forward_range(
        skeleton,
        q,
        world_from_root,
        world_from_bone,
        0..skeleton.len(),
    );
}

/// [`forward`] with the roots at the origin into `world_from_bone`, first sized to the bone
/// count (no allocation once it has grown).
pub fn forward_into(skeleton: &Skeleton, q: &[f64], world_from_bone: &mut Vec<Affine3A>) {
    world_from_bone.resize(skeleton.len(), Affine3A::IDENTITY);
    forward(skeleton, q, Affine3A::IDENTITY, world_from_bone);
}

/// Recomputes `world_from_bone` for the subtree of `bone` only (its ancestors' transforms must
/// already be current in `world_from_bone`).
pub fn forward_subtree(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &mut [Affine3A],
    bone: usize,
) {
    forward_range(
        skeleton,
        q,
        world_from_root,
        world_from_bone,
        skeleton.subtree(bone),
    );
}

/// [`forward`] by the portable loop, whatever the CPU (the reference for the vectorized loop).
pub fn forward_portable(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &mut [Affine3A],
) {
    check_lengths(skeleton, q, world_from_bone);
    portable_range(
        skeleton,
        q,
        world_from_root,
        world_from_bone,
        0..skeleton.len(),
    );
}

fn forward_range(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &mut [Affine3A],
    bones: std::ops::Range<usize>,
) {
    check_lengths(skeleton, q, world_from_bone);
    #[cfg(target_arch = "x86_64")]
    if let Some(cpu) = avx2::Avx2Fma::detect() {
        return cpu.forward_range(skeleton, q, world_from_root, world_from_bone, bones);
    }
    portable_range(skeleton, q, world_from_root, world_from_bone, bones);
}

/// The slice lengths every loop relies on.
fn check_lengths(skeleton: &Skeleton, q: &[f64], world_from_bone: &[Affine3A]) {
    assert_eq!(
        world_from_bone.len(),
        skeleton.len(),
        "world_from_bone must have one entry per bone"
    );
    assert_eq!(
        q.len(),
        skeleton.layout().len(),
        "q must match the skeleton's layout"
    );
}

fn portable_range(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &mut [Affine3A],
    bones: std::ops::Range<usize>,
) {
    let all = skeleton.bones();
    let runtime = skeleton.runtime();
    for i in bones {
        let rt = &runtime[i];
        let coords = &q[rt.dof_start as usize..rt.dof_end as usize];
        let parent_from_bone = match rt.kernel {
            Kernel::Fixed => Affine3A {
                matrix3: Mat3A::IDENTITY,
                translation: rt.offset,
            },
            Kernel::Hinge(axis) => rotation_at(hinge_quat_f32(axis, coords[0]), rt.offset),
            Kernel::BallQuaternion => rotation_at(quat_f32(coords), rt.offset),
            Kernel::General => all[i].parent_from_bone(coords),
        };
        let world_from_parent = match all[i].parent {
            Some(p) => world_from_bone[p],
            None => world_from_root,
        };
        world_from_bone[i] = world_from_parent * parent_from_bone;
    }
}

#[inline(always)]
fn rotation_at(r: Quat, t: Vec3A) -> Affine3A {
    Affine3A {
        matrix3: Mat3A::from_quat(r),
        translation: t,
    }
}

/// Convenience: `world_from_bone` for every bone in a new vector (allocates; not for hot paths).
pub fn world_transforms(skeleton: &Skeleton, q: &[f64]) -> Vec<Affine3A> {
    let mut out = vec![Affine3A::IDENTITY; skeleton.len()];
    forward(skeleton, q, Affine3A::IDENTITY, &mut out);
    out
}
