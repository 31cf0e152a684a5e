//! The skeleton: a flat list of bones, parents before children, in depth-first order so that a
//! bone's subtree is a contiguous index range and FK is one forward loop.

use std::collections::HashMap;
use std::ops::Range;

use glam::{Affine3A, Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::dofs::DofLayout;
use super::fk::BoneRuntime;
use super::joint::{Chart, Joint};

/// The most bones a skeleton may have. Every loader refuses files with more (before building
/// anything per bone), so that a hostile or broken file cannot ask for unbounded memory.
pub const MAX_BONES: usize = 100_000;

/// One bone: where its joint sits in the parent, how it may move, and its rest coordinates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bone {
    /// Unique name (`hip`, `knee_l`, or `node<INDEX>` for unnamed glTF nodes). Empty when a file
    /// leaves it out (a glTF node's description: the node has the name), which
    /// [`Skeleton::new`] refuses.
    #[serde(default)]
    pub name: String,
    /// Index of the parent bone (always smaller than this bone's index), `None` for a root.
    pub parent: Option<usize>,
    /// Joint center `c` in parent coordinates (free joints replace it by their coordinates).
    pub offset: Vec3,
    /// Orientation of the joint frame in the parent frame (`R_pre`), identity for most rigs.
    #[serde(
        with = "quat_wxyz",
        default = "identity_quat",
        skip_serializing_if = "is_identity"
    )]
    pub pre_rotation: Quat,
    /// Scale applied after the joint rotation (glTF node scale); 1 for most rigs.
    #[serde(default = "unit_scale", skip_serializing_if = "is_unit")]
    pub scale: Vec3,
    /// How the bone moves relative to its parent.
    pub joint: Joint,
    /// The joint's coordinates at rest (`joint.dof_count()` values).
    pub rest: Vec<f64>,
    /// The bone's end point in its own frame (drawing, dragging); zero for a point-like bone.
    #[serde(default)]
    pub tail: Vec3,
}

/// The f64 nearest to the shortest decimal that round-trips `x` (0.95f32 → 0.95, not 0.949999988).
fn f32_to_decimal_f64(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(x as f64)
}

fn identity_quat() -> Quat {
    Quat::IDENTITY
}

fn unit_scale() -> Vec3 {
    Vec3::ONE
}

// Defaults are left out of files (a large rig's file was mostly them).
fn is_identity(q: &Quat) -> bool {
    *q == Quat::IDENTITY
}

fn is_unit(s: &Vec3) -> bool {
    *s == Vec3::ONE
}

/// Serializes a quaternion as `[w, x, y, z]` (the project's convention, not glam's).
mod quat_wxyz {
    use glam::Quat;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(q: &Quat, s: S) -> Result<S::Ok, S::Error> {
        [q.w, q.x, q.y, q.z].serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Quat, D::Error> {
        let [w, x, y, z] = <[f32; 4]>::deserialize(d)?;
        Ok(Quat::from_xyzw(x, y, z, w))
    }
}

impl Bone {
    /// A bone with a joint, at `offset` in its parent, with identity pre-rotation and unit scale;
    /// its rest coordinates are the joint's zero (identity rotation, or `offset` for free joints).
    pub fn new(name: &str, parent: Option<usize>, offset: Vec3, joint: Joint) -> Bone {
        let rest = match &joint {
            Joint::Free { chart } => {
                let mut r = offset.to_array().map(f32_to_decimal_f64).to_vec();
                r.extend_from_slice(chart.identity_coords());
                r
            }
            Joint::Ball { chart, .. } => chart.identity_coords().to_vec(),
            j => vec![0.0; j.dof_count()],
        };
        Bone {
            name: name.into(),
            parent,
            offset,
            pre_rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
            joint,
            rest,
            tail: Vec3::ZERO,
        }
    }

    /// The same bone with its tail (end point in its own frame) set.
    pub fn with_tail(mut self, tail: Vec3) -> Bone {
        self.tail = tail;
        self
    }

    /// `parent_from_bone` for the joint coordinates `coords` (`joint.dof_count()` values).
    #[inline]
    pub fn parent_from_bone(&self, coords: &[f64]) -> Affine3A {
        let (r, t) = self.parent_rotation_translation(coords);
        Affine3A::from_scale_rotation_translation(self.scale, r, t)
    }

    /// The rotation (pre-rotation × joint) and translation of `parent_from_bone`, before scale.
    #[inline]
    pub fn parent_rotation_translation(&self, coords: &[f64]) -> (Quat, Vec3) {
        let r = self.pre_rotation * self.joint.rotation_f32(coords);
        (r, self.joint.translation(self.offset, coords))
    }

    /// The joint frame `parent_from_joint = T(translation) · R_pre` in which rotation axes live.
    #[inline]
    pub fn parent_from_joint(&self, coords: &[f64]) -> Affine3A {
        Affine3A::from_rotation_translation(
            self.pre_rotation,
            self.joint.translation(self.offset, coords),
        )
    }

    /// Whether the pre-rotation is the identity and the scale is one.
    pub(crate) fn is_plain(&self) -> bool {
        self.pre_rotation == Quat::IDENTITY && self.scale == Vec3::ONE
    }
}

/// Why a list of bones is not a valid skeleton.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkeletonError {
    /// The skeleton has no bones.
    #[error("the skeleton has no bones")]
    Empty,
    /// More bones than [`MAX_BONES`].
    #[error("{0} bones is more than the limit of {MAX_BONES}")]
    TooManyBones(usize),
    /// Two bones share a name.
    #[error("bone {index}: name '{name}' is used twice")]
    DuplicateName {
        /// Index of the second bone with the name.
        index: usize,
        /// The repeated name.
        name: String,
    },
    /// A bone has an empty name.
    #[error("bone {index}: empty name")]
    EmptyName {
        /// Index of the bone.
        index: usize,
    },
    /// A parent index is not smaller than the bone's own (a cycle or a forward reference).
    #[error(
        "bone {index} '{name}': parent {parent} does not come before it (cycle or forward parent)"
    )]
    ForwardParent {
        /// Index of the bone.
        index: usize,
        /// Its name.
        name: String,
        /// The offending parent index.
        parent: usize,
    },
    /// Bones are not in depth-first order, so subtrees would not be contiguous.
    #[error(
        "bone {index} '{name}': not in depth-first order (its parent's subtree was already closed)"
    )]
    NotDepthFirst {
        /// Index of the bone.
        index: usize,
        /// Its name.
        name: String,
    },
    /// A hinge or slider axis has (nearly) zero length.
    #[error("bone '{name}': {joint} axis has zero length")]
    ZeroAxis {
        /// The bone.
        name: String,
        /// Joint kind.
        joint: &'static str,
    },
    /// A number is NaN or infinite.
    #[error("bone '{name}': {field} is not finite")]
    NotFinite {
        /// The bone.
        name: String,
        /// Which field.
        field: &'static str,
    },
    /// The rest coordinates do not match the joint.
    #[error("bone '{name}': joint has {expected} coordinates but rest has {found}")]
    RestLength {
        /// The bone.
        name: String,
        /// Coordinates the joint has.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A limit has min above max.
    #[error("bone '{name}': limit min {min} is above max {max}")]
    BadLimit {
        /// The bone.
        name: String,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A named end effector is not a bone.
    #[error("end effector '{0}' is not a bone")]
    UnknownEffector(String),
}

/// A validated skeleton with its generalized-coordinate layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    bones: Vec<Bone>,
    runtime: Vec<BoneRuntime>,
    unscaled: bool,
    layout: DofLayout,
    subtree_end: Vec<usize>,
    effectors: Vec<usize>,
}

/// The bone index of each named effector; the error names one that is not a bone.
fn effector_indices(
    bone_index: impl Fn(&str) -> Option<usize>,
    effectors: &[String],
) -> Result<Vec<usize>, SkeletonError> {
    effectors
        .iter()
        .map(|e| bone_index(e).ok_or_else(|| SkeletonError::UnknownEffector(e.clone())))
        .collect()
}

impl Skeleton {
    /// Validates `bones` (unique names, parents before children in depth-first order, unit axes,
    /// finite numbers, consistent rest coordinates) and builds the skeleton.
    pub fn new(bones: Vec<Bone>) -> Result<Skeleton, SkeletonError> {
        Self::with_effectors(bones, &[])
    }

    /// Like [`Skeleton::new`], also naming the bones meant to be dragged (hands, feet, head).
    pub fn with_effectors(
        mut bones: Vec<Bone>,
        effectors: &[String],
    ) -> Result<Skeleton, SkeletonError> {
        if bones.is_empty() {
            return Err(SkeletonError::Empty);
        }
        if bones.len() > MAX_BONES {
            return Err(SkeletonError::TooManyBones(bones.len()));
        }
        let mut by_name = HashMap::with_capacity(bones.len());
        for (index, bone) in bones.iter_mut().enumerate() {
            validate_bone(index, bone)?;
            if by_name.insert(bone.name.clone(), index).is_some() {
                return Err(SkeletonError::DuplicateName {
                    index,
                    name: bone.name.clone(),
                });
            }
        }
        let subtree_end = subtree_ends(&bones)?;
        let effectors = effector_indices(|n| by_name.get(n).copied(), effectors)?;
        let layout = DofLayout::new(&bones, by_name);
        let runtime = bones
            .iter()
            .enumerate()
            .map(|(i, b)| BoneRuntime::new(b, layout.bone_dofs(i)))
            .collect();
        let unscaled = bones.iter().all(|b| b.scale == Vec3::ONE);
        Ok(Skeleton {
            bones,
            runtime,
            unscaled,
            layout,
            subtree_end,
            effectors,
        })
    }

    /// Reorders bones given in any parent-consistent order (parents may follow children, no
    /// cycles) into depth-first order and builds the skeleton. Returns the skeleton and, for each
    /// input index, its new index.
    pub fn from_unordered(bones: Vec<Bone>) -> Result<(Skeleton, Vec<usize>), SkeletonError> {
        let n = bones.len();
        let mut children = vec![Vec::new(); n];
        let mut roots = Vec::new();
        for (i, b) in bones.iter().enumerate() {
            match b.parent {
                Some(p) if p < n && p != i => children[p].push(i),
                Some(p) => {
                    return Err(SkeletonError::ForwardParent {
                        index: i,
                        name: b.name.clone(),
                        parent: p,
                    });
                }
                None => roots.push(i),
            }
        }
        let mut order = Vec::with_capacity(n);
        let mut stack: Vec<usize> = roots.into_iter().rev().collect();
        while let Some(i) = stack.pop() {
            order.push(i);
            stack.extend(children[i].iter().rev());
        }
        if order.len() != n {
            let mut reached = vec![false; n];
            for &i in &order {
                reached[i] = true;
            }
            let stuck = reached.iter().position(|r| !r).unwrap_or(0);
            let parent = bones[stuck].parent.unwrap_or(stuck);
            return Err(SkeletonError::ForwardParent {
                index: stuck,
                name: bones[stuck].name.clone(),
                parent,
            });
        }
        let mut new_index = vec![0; n];
        for (new, &old) in order.iter().enumerate() {
            new_index[old] = new;
        }
        let mut slots: Vec<Option<Bone>> = bones.into_iter().map(Some).collect();
        let reordered = order
            .iter()
            .map(|&old| {
                let mut b = slots[old]
                    .take()
                    .unwrap_or_else(|| unreachable!("each index appears once in a DFS order"));
                b.parent = b.parent.map(|p| new_index[p]);
                b
            })
            .collect();
        Ok((Skeleton::new(reordered)?, new_index))
    }

    /// The bones, parents before children.
    pub fn bones(&self) -> &[Bone] {
        &self.bones
    }

    /// Number of bones.
    pub fn len(&self) -> usize {
        self.bones.len()
    }

    /// Always false: a skeleton has at least one bone.
    pub fn is_empty(&self) -> bool {
        self.bones.is_empty()
    }

    /// Whether no bone has a scale other than one (every joint frame is then rigid).
    pub fn is_unscaled(&self) -> bool {
        self.unscaled
    }

    /// The packed per-bone records of the FK loop.
    pub(crate) fn runtime(&self) -> &[BoneRuntime] {
        &self.runtime
    }

    /// The layout of the generalized coordinates q.
    pub fn layout(&self) -> &DofLayout {
        &self.layout
    }

    /// Index of the bone called `name`.
    pub fn bone_index(&self, name: &str) -> Option<usize> {
        self.layout.bone_index(name)
    }

    /// Bone indices of `bone`'s subtree (itself first), a contiguous range.
    pub fn subtree(&self, bone: usize) -> Range<usize> {
        bone..self.subtree_end[bone]
    }

    /// The named end effectors (bones meant to be dragged), by index.
    pub fn effectors(&self) -> &[usize] {
        &self.effectors
    }

    /// Names the end effectors anew, leaving everything else as it is (no rebuild: a large rig's
    /// file names them after its bones). On error nothing changed.
    pub fn set_effectors(&mut self, effectors: &[String]) -> Result<(), SkeletonError> {
        self.effectors = effector_indices(|n| self.layout.bone_index(n), effectors)?;
        Ok(())
    }

    /// The rest pose: every joint at its rest coordinates.
    pub fn rest_pose(&self) -> Vec<f64> {
        self.layout.dofs().iter().map(|d| d.rest).collect()
    }

    /// The same skeleton with bone `b`'s scale set to `scales[b]` (an animated scale); the error
    /// names a bone whose scale is not finite. `scales` shorter than the skeleton leaves the
    /// remaining bones as they are.
    pub fn with_scales(&self, scales: &[Vec3]) -> Result<Skeleton, SkeletonError> {
        let mut out = self.clone();
        out.set_scales(scales)?;
        Ok(out)
    }

    /// [`Skeleton::with_scales`] in place, without allocation (the editor shows an animated
    /// scale this way every frame). On error nothing changed.
    pub fn set_scales(&mut self, scales: &[Vec3]) -> Result<(), SkeletonError> {
        if let Some((bone, _)) = self.bones.iter().zip(scales).find(|(_, s)| !s.is_finite()) {
            return Err(SkeletonError::NotFinite {
                name: bone.name.clone(),
                field: "scale",
            });
        }
        for (i, s) in scales.iter().enumerate().take(self.bones.len()) {
            if self.bones[i].scale != *s {
                self.bones[i].scale = *s;
                self.runtime[i] = BoneRuntime::new(&self.bones[i], self.layout.bone_dofs(i));
            }
        }
        self.unscaled = self.bones.iter().all(|b| b.scale == Vec3::ONE);
        Ok(())
    }

    /// Indices from `bone` up to its root, `bone` first.
    pub fn ancestors(&self, bone: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(Some(bone), move |&b| self.bones[b].parent)
    }

    /// The skeleton with `bone`'s joint switched to `chart`, and `pose` converted so that every
    /// world transform is unchanged (the nearest equivalent coordinates are picked). Returns
    /// `None` when the bone has no rotational chart.
    pub fn with_chart(
        &self,
        bone: usize,
        chart: Chart,
        pose: &[f64],
    ) -> Option<(Skeleton, Vec<f64>)> {
        let old = &self.bones[bone];
        let (old_chart, lead) = match &old.joint {
            Joint::Ball { chart, .. } => (*chart, 0),
            Joint::Free { chart } => (*chart, 3),
            _ => return None,
        };
        let range = self.layout.bone_dofs(bone);
        let convert = |coords: &[f64]| -> Vec<f64> {
            let q = old_chart.to_quat(&coords[lead..]);
            let mut out = coords[..lead].to_vec();
            let mut reference = [0.0; 4];
            let same_kind = std::mem::discriminant(&old_chart) == std::mem::discriminant(&chart);
            if same_kind {
                reference[..old_chart.len()].copy_from_slice(&coords[lead..]);
            } else {
                reference[..chart.len()].copy_from_slice(chart.identity_coords());
            }
            let mut converted = [0.0; 4];
            chart.from_quat_nearest(q, &reference, &mut converted);
            out.extend_from_slice(&converted[..chart.len()]);
            out
        };
        let mut bones = self.bones.clone();
        let b = &mut bones[bone];
        b.rest = convert(&old.rest);
        b.joint = match &old.joint {
            Joint::Ball { limits, .. } => {
                let limits = match (limits, chart) {
                    (super::joint::BallLimits::Euler { .. }, c)
                        if !matches!(c, Chart::Euler { .. }) =>
                    {
                        Default::default()
                    }
                    (l, _) => *l,
                };
                Joint::Ball { chart, limits }
            }
            _ => Joint::Free { chart },
        };
        let names: Vec<String> = self
            .effectors
            .iter()
            .map(|&e| self.bones[e].name.clone())
            .collect();
        let skeleton = Skeleton::with_effectors(bones, &names).ok()?;
        let new_range = skeleton.layout.bone_dofs(bone);
        let mut new_pose = Vec::with_capacity(skeleton.layout.len());
        new_pose.extend_from_slice(&pose[..range.start]);
        new_pose.extend(convert(&pose[range.clone()]));
        new_pose.extend_from_slice(&pose[range.end..]);
        debug_assert_eq!(new_pose.len(), skeleton.layout.len());
        debug_assert_eq!(new_range.start, range.start);
        Some((skeleton, new_pose))
    }
}

fn validate_bone(index: usize, bone: &mut Bone) -> Result<(), SkeletonError> {
    if bone.name.is_empty() {
        return Err(SkeletonError::EmptyName { index });
    }
    if let Some(parent) = bone.parent
        && parent >= index
    {
        return Err(SkeletonError::ForwardParent {
            index,
            name: bone.name.clone(),
            parent,
        });
    }
    validate_numbers(bone)?;
    let expected = bone.joint.dof_count();
    if bone.rest.len() != expected {
        return Err(SkeletonError::RestLength {
            name: bone.name.clone(),
            expected,
            found: bone.rest.len(),
        });
    }
    validate_joint(bone)
}

/// Checks that the bone's offset, pre-rotation, scale, tail and rest values are finite;
/// normalizes the pre-rotation.
fn validate_numbers(bone: &mut Bone) -> Result<(), SkeletonError> {
    let not_finite = |field| SkeletonError::NotFinite {
        name: bone.name.clone(),
        field,
    };
    if !bone.offset.is_finite() {
        return Err(not_finite("offset"));
    }
    if !bone.pre_rotation.is_finite() || bone.pre_rotation.length() < 1e-6 {
        return Err(not_finite("pre_rotation"));
    }
    bone.pre_rotation = bone.pre_rotation.normalize();
    if !bone.scale.is_finite() {
        return Err(not_finite("scale"));
    }
    if !bone.tail.is_finite() {
        return Err(not_finite("tail"));
    }
    if bone.rest.iter().any(|v| !v.is_finite()) {
        return Err(not_finite("rest"));
    }
    Ok(())
}

/// Checks the joint's axis (normalized) and its limits.
fn validate_joint(bone: &mut Bone) -> Result<(), SkeletonError> {
    // Borrowed, not cloned: only an error needs its own copy.
    let name: &str = &bone.name;
    let not_finite = |field| SkeletonError::NotFinite {
        name: name.to_string(),
        field,
    };
    let kind = bone.joint.kind_name();
    match &mut bone.joint {
        Joint::Slider { axis, .. } | Joint::Hinge { axis, .. } => {
            let a = glam::DVec3::from(*axis);
            if !a.is_finite() {
                return Err(not_finite("axis"));
            }
            if a.length() < 1e-9 {
                return Err(SkeletonError::ZeroAxis {
                    name: name.to_string(),
                    joint: kind,
                });
            }
            *axis = a.normalize().to_array();
        }
        _ => {}
    }
    for (_, _, limit) in bone.joint.describe_dofs() {
        if let Some(l) = limit {
            if !l.min.is_finite() || !l.max.is_finite() {
                return Err(not_finite("limit"));
            }
            if l.min > l.max {
                return Err(SkeletonError::BadLimit {
                    name: name.to_string(),
                    min: l.min,
                    max: l.max,
                });
            }
        }
    }
    if let Joint::Ball {
        limits:
            super::joint::BallLimits::Cone {
                twist_axis,
                max_swing,
                twist,
            },
        ..
    } = &bone.joint
    {
        let ok = twist_axis.iter().all(|v| v.is_finite())
            && max_swing.is_finite()
            && twist.min.is_finite()
            && twist.max.is_finite();
        if !ok {
            return Err(not_finite("limits"));
        }
        if glam::DVec3::from(*twist_axis).length() < 1e-9 {
            return Err(SkeletonError::ZeroAxis {
                name: name.to_string(),
                joint: "cone twist",
            });
        }
    }
    Ok(())
}

/// For each bone, one past the last index of its subtree; checks depth-first order.
fn subtree_ends(bones: &[Bone]) -> Result<Vec<usize>, SkeletonError> {
    let n = bones.len();
    let mut end = vec![0; n];
    // Walk backwards: a bone's subtree ends where the subtree of its last child ends.
    for i in (0..n).rev() {
        end[i] = end[i].max(i + 1);
        if let Some(p) = bones[i].parent {
            end[p] = end[p].max(end[i]);
        }
    }
    // Depth-first order: every bone inside (p, end[p]) must descend from p.
    let mut open: Vec<usize> = Vec::new();
    for (i, bone) in bones.iter().enumerate() {
        while let Some(&top) = open.last() {
            if end[top] <= i {
                open.pop();
            } else {
                break;
            }
        }
        match bone.parent {
            None if !open.is_empty() => {
                return Err(SkeletonError::NotDepthFirst {
                    index: i,
                    name: bone.name.clone(),
                });
            }
            Some(p) if open.last() != Some(&p) => {
                return Err(SkeletonError::NotDepthFirst {
                    index: i,
                    name: bone.name.clone(),
                });
            }
            _ => {}
        }
        open.push(i);
    }
    Ok(end)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hinge(name: &str, parent: Option<usize>) -> Bone {
        Bone::new(
            name,
            parent,
            Vec3::X,
            Joint::Hinge {
                axis: [0.0, 0.0, 1.0],
                limit: None,
            },
        )
    }

    #[test]
    fn subtrees_are_contiguous() {
        let s = Skeleton::new(vec![
            hinge("a", None),
            hinge("b", Some(0)),
            hinge("c", Some(1)),
            hinge("d", Some(0)),
        ])
        .unwrap();
        assert_eq!(s.subtree(0), 0..4);
        assert_eq!(s.subtree(1), 1..3);
        assert_eq!(s.subtree(3), 3..4);
        assert_eq!(s.ancestors(2).collect::<Vec<_>>(), vec![2, 1, 0]);
    }

    #[test]
    fn scales_set_in_place_give_the_skeleton_built_with_them_and_a_bad_one_changes_nothing() {
        let bones = vec![hinge("a", None), hinge("b", Some(0)), hinge("c", Some(1))];
        let original = Skeleton::new(bones.clone()).unwrap();
        let scales = [Vec3::ONE, Vec3::new(1.5, 0.5, 2.0), Vec3::splat(0.8)];
        let mut scaled_bones = bones;
        for (b, s) in scaled_bones.iter_mut().zip(scales) {
            b.scale = s;
        }
        let built = Skeleton::new(scaled_bones).unwrap();
        let mut s = original.clone();
        s.set_scales(&scales).unwrap();
        assert_eq!(s, built, "bones, FK records and the unscaled flag");
        assert!(!s.is_unscaled());
        assert_eq!(original.with_scales(&scales).unwrap(), built);
        let bad = [Vec3::ONE, Vec3::new(f32::NAN, 1.0, 1.0)];
        assert_eq!(
            s.set_scales(&bad),
            Err(SkeletonError::NotFinite {
                name: "b".into(),
                field: "scale"
            })
        );
        assert_eq!(s, built, "nothing changed");
        s.set_scales(&[Vec3::ONE; 3]).unwrap();
        assert_eq!(s, original);
    }

    #[test]
    fn validation_names_the_problem() {
        let dup = Skeleton::new(vec![hinge("a", None), hinge("a", Some(0))]);
        assert_eq!(
            dup.unwrap_err(),
            SkeletonError::DuplicateName {
                index: 1,
                name: "a".into()
            }
        );
        let fwd = Skeleton::new(vec![hinge("a", Some(1)), hinge("b", None)]);
        assert!(matches!(
            fwd,
            Err(SkeletonError::ForwardParent { index: 0, .. })
        ));
        let cyc = Skeleton::new(vec![hinge("a", Some(0))]);
        assert!(matches!(cyc, Err(SkeletonError::ForwardParent { .. })));
        let mut zero = hinge("a", None);
        zero.joint = Joint::Hinge {
            axis: [0.0; 3],
            limit: None,
        };
        assert!(matches!(
            Skeleton::new(vec![zero]),
            Err(SkeletonError::ZeroAxis { .. })
        ));
        let mut nan = hinge("a", None);
        nan.offset.x = f32::NAN;
        assert!(matches!(
            Skeleton::new(vec![nan]),
            Err(SkeletonError::NotFinite {
                field: "offset",
                ..
            })
        ));
        let not_dfs = Skeleton::new(vec![
            hinge("a", None),
            hinge("b", Some(0)),
            hinge("c", Some(0)),
            hinge("d", Some(1)),
        ]);
        assert!(
            matches!(not_dfs, Err(SkeletonError::NotDepthFirst { index: 2, .. })),
            "{not_dfs:?}"
        );
        assert!(matches!(Skeleton::new(vec![]), Err(SkeletonError::Empty)));
    }

    #[test]
    fn unordered_bones_are_sorted_depth_first() {
        // c's parent (a) comes after it; d is a child of b.
        let bones = vec![
            hinge("c", Some(2)),
            hinge("b", Some(2)),
            hinge("a", None),
            hinge("d", Some(1)),
        ];
        let (s, new_index) = Skeleton::from_unordered(bones).unwrap();
        let names: Vec<&str> = s.bones().iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, vec!["a", "c", "b", "d"]);
        assert_eq!(new_index, vec![1, 2, 0, 3]);
        let cycle = vec![hinge("x", Some(1)), hinge("y", Some(0))];
        assert!(Skeleton::from_unordered(cycle).is_err());
    }
}
