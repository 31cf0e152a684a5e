//! Generalized coordinates: the layout of q (one entry per coordinate, grouped by bone, in bone
//! order) and the rules for setting a coordinate.

use std::collections::HashMap;
use std::ops::Range;

use super::joint::{DofKind, Joint};
use super::skeleton::Bone;

/// One generalized coordinate: what the editor shows as a slider and `ossa inspect` prints.
#[derive(Clone, Debug, PartialEq)]
pub struct DofInfo {
    /// `bone.suffix`, e.g. `hip.tx`, `knee_l.angle`, `shoulder_l.x`, `neck.qw`.
    pub name: String,
    /// The bone whose joint this coordinate drives.
    pub bone: usize,
    /// What the number means.
    pub kind: DofKind,
    /// Lower limit, if any.
    pub min: Option<f64>,
    /// Upper limit, if any.
    pub max: Option<f64>,
    /// Value at rest.
    pub rest: f64,
}

/// The layout of q: every coordinate in order, and each bone's contiguous slice of it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DofLayout {
    dofs: Vec<DofInfo>,
    bone_ranges: Vec<Range<usize>>,
    /// Index of each bone by name; a coordinate is found among its bone's (a pose or clip file
    /// names thousands, and one map entry per coordinate was most of a large rig's load).
    bone_by_name: HashMap<String, usize>,
}

impl DofLayout {
    /// The layout of `bones` (bone order, each joint's coordinates in its own order), whose
    /// names `bone_by_name` indexes (the skeleton has checked that they are unique).
    pub(crate) fn new(bones: &[Bone], bone_by_name: HashMap<String, usize>) -> DofLayout {
        let mut dofs = Vec::with_capacity(bones.iter().map(|b| b.rest.len()).sum());
        let mut bone_ranges = Vec::with_capacity(bones.len());
        for (index, bone) in bones.iter().enumerate() {
            let start = dofs.len();
            for (i, (kind, suffix, limit)) in bone.joint.describe_dofs().enumerate() {
                let mut name = String::with_capacity(bone.name.len() + 1 + suffix.len());
                name.push_str(&bone.name);
                name.push('.');
                name.push_str(suffix);
                dofs.push(DofInfo {
                    name,
                    bone: index,
                    kind,
                    min: limit.map(|l| l.min),
                    max: limit.map(|l| l.max),
                    rest: bone.rest[i],
                });
            }
            bone_ranges.push(start..dofs.len());
        }
        DofLayout {
            dofs,
            bone_ranges,
            bone_by_name,
        }
    }

    /// Index of the bone called `name`.
    pub(crate) fn bone_index(&self, name: &str) -> Option<usize> {
        self.bone_by_name.get(name).copied()
    }

    /// Every coordinate, in the order of q.
    pub fn dofs(&self) -> &[DofInfo] {
        &self.dofs
    }

    /// Number of coordinates (the length of q).
    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    /// Whether q is empty (a skeleton of fixed joints only).
    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    /// The slice of q that belongs to `bone`.
    pub fn bone_dofs(&self, bone: usize) -> Range<usize> {
        self.bone_ranges[bone].clone()
    }

    /// Index in q of the coordinate called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        // Suffixes have no dot, so the bone's name is everything before the last one.
        let (bone, _) = name.rsplit_once('.')?;
        let mut range = self.bone_ranges.get(self.bone_index(bone)?)?.clone();
        range.find(|&d| self.dofs[d].name == name)
    }
}

/// Sets coordinate `dof` of `pose` to `value`, keeping the owning joint valid:
/// - quaternion components: the value is clamped to [−1, 1] and the other three components are
///   scaled by a common factor so that the quaternion stays unit length (if they are all zero,
///   the remaining weight goes to the next component in w, x, y, z order);
/// - other coordinates are clamped to their limits (when `clamp` is true) and set as given.
///
/// Non-finite values are refused (the pose is unchanged) and `false` is returned.
pub fn set_coordinate(
    layout: &DofLayout,
    bones: &[Bone],
    pose: &mut [f64],
    dof: usize,
    value: f64,
    clamp: bool,
) -> bool {
    if !value.is_finite() || dof >= layout.len() {
        return false;
    }
    let info = &layout.dofs()[dof];
    match info.kind {
        DofKind::QuaternionComponent => {
            let range = layout.bone_dofs(info.bone);
            let lead = if matches!(bones[info.bone].joint, Joint::Free { .. }) {
                3
            } else {
                0
            };
            let q = &mut pose[range.start + lead..range.start + lead + 4];
            let k = dof - range.start - lead;
            set_quaternion_component(q, k, value);
        }
        _ => {
            let mut v = value;
            if clamp {
                if let Some(min) = info.min {
                    v = v.max(min);
                }
                if let Some(max) = info.max {
                    v = v.min(max);
                }
            }
            pose[dof] = v;
        }
    }
    true
}

/// Sets component `k` of the quaternion `q` (`[w, x, y, z]`) to `value` and rescales the others
/// so that `|q| = 1` (see [`set_coordinate`]).
pub fn set_quaternion_component(q: &mut [f64], k: usize, value: f64) {
    let v = value.clamp(-1.0, 1.0);
    let rest_norm2: f64 = (0..4).filter(|&i| i != k).map(|i| q[i] * q[i]).sum();
    let target = (1.0 - v * v).max(0.0).sqrt();
    if rest_norm2 > 1e-24 {
        let s = target / rest_norm2.sqrt();
        for (i, c) in q.iter_mut().enumerate() {
            if i != k {
                *c *= s;
            }
        }
    } else {
        for (i, c) in q.iter_mut().enumerate() {
            *c = if i == (k + 1) % 4 { target } else { 0.0 };
        }
    }
    q[k] = v;
}

/// Moves every joint of `pose` into its limits and renormalizes quaternions; returns whether
/// anything changed.
pub fn enforce_limits(layout: &DofLayout, bones: &[Bone], pose: &mut [f64]) -> bool {
    let mut changed = false;
    for (b, bone) in bones.iter().enumerate() {
        let r = layout.bone_dofs(b);
        if !r.is_empty() {
            changed |= bone.joint.enforce_limits(&mut pose[r]);
        }
    }
    changed
}

/// Whether every joint of `pose` is within its limits (tolerance `eps`).
pub fn within_limits(layout: &DofLayout, bones: &[Bone], pose: &[f64], eps: f64) -> bool {
    bones
        .iter()
        .enumerate()
        .all(|(b, bone)| bone.joint.within_limits(&pose[layout.bone_dofs(b)], eps))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_component_keeps_unit_norm() {
        let mut q = [1.0, 0.0, 0.0, 0.0];
        set_quaternion_component(&mut q, 1, 0.6);
        assert_eq!(q, [0.8, 0.6, 0.0, 0.0]);
        set_quaternion_component(&mut q, 0, 2.0);
        assert_eq!(q, [1.0, 0.0, 0.0, 0.0]);
        let mut q = [0.5, 0.5, 0.5, 0.5];
        set_quaternion_component(&mut q, 3, -0.2);
        let n: f64 = q.iter().map(|c| c * c).sum();
        assert!((n - 1.0).abs() < 1e-12);
        assert_eq!(q[3], -0.2);
        assert!((q[0] - q[1]).abs() < 1e-15 && (q[1] - q[2]).abs() < 1e-15);
    }
}
