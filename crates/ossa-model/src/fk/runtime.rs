//! The flat per-bone records the FK loops read ([`BoneRuntime`]), built once per skeleton from
//! its editable bones, like ozz-animation's runtime skeleton.

use std::ops::Range;

use glam::{Vec3, Vec3A};

use crate::joint::{Chart, Joint};
use crate::skeleton::Bone;

/// What the FK loop needs of one bone, packed so that the loop touches no `Bone`: where its
/// coordinates are, and a kernel for the common joints (identity pre-rotation, unit scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BoneRuntime {
    /// First coordinate of the bone in q.
    pub dof_start: u32,
    /// One past its last coordinate.
    pub dof_end: u32,
    /// Joint center `c` in parent coordinates.
    pub offset: Vec3A,
    /// How to build `parent_from_bone`.
    pub kernel: Kernel,
}

impl BoneRuntime {
    /// The record of `bone`, whose coordinates are `dofs` in q.
    pub fn new(bone: &Bone, dofs: Range<usize>) -> BoneRuntime {
        BoneRuntime {
            dof_start: dofs.start as u32,
            dof_end: dofs.end as u32,
            offset: bone.offset.into(),
            kernel: Kernel::of(bone),
        }
    }
}

/// The FK kernel of one bone. All but `General` assume identity pre-rotation and unit scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kernel {
    /// `T(c)`.
    Fixed,
    /// `T(c) R(θ, a)`.
    Hinge(Vec3),
    /// `T(c) R(q)`, quaternion chart.
    BallQuaternion,
    /// Anything else: [`Bone::parent_from_bone`].
    General,
}

impl Kernel {
    /// The kernel that builds `bone`'s `parent_from_bone`.
    fn of(bone: &Bone) -> Kernel {
        if !bone.is_plain() {
            return Kernel::General;
        }
        match &bone.joint {
            Joint::Fixed => Kernel::Fixed,
            Joint::Hinge { axis, .. } => Kernel::Hinge(glam::DVec3::from(*axis).as_vec3()),
            Joint::Ball {
                chart: Chart::Quaternion,
                ..
            } => Kernel::BallQuaternion,
            _ => Kernel::General,
        }
    }
}
