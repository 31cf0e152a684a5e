//! The pose library: named poses (the whole pose or some bones' part of it) saved in the
//! project, applied whole or to selected bones, blended in by a factor (slerp for rotations,
//! lerp for the rest, [`blend_bone`]) and optionally mirrored left ↔ right ([`mirror_pose`]).
//! Saving and deleting are [`PoseLibraryEdit`]s; applying one is a pose edit.

use crate::document::Document;
use crate::skeleton::Skeleton;

use super::mirror::{mirror_map, mirror_pose};
use super::pose_blend::blend_bone;

/// One bone's part of a library pose.
#[derive(Clone, Debug, PartialEq)]
pub struct LibraryBone {
    /// The bone's name (poses are matched to bones by name).
    pub bone: String,
    /// The bone's joint coordinates, in its chart when saved.
    pub values: Vec<f64>,
}

/// A named pose of the library.
#[derive(Clone, Debug, PartialEq)]
pub struct LibraryPose {
    /// The name it is saved under (unique in the document).
    pub name: String,
    /// The bones it holds, in skeleton order.
    pub bones: Vec<LibraryBone>,
}

/// A change to the pose library, or a library pose applied to the current pose.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseLibraryEdit {
    /// Saves the current pose of `bones` (every bone when empty) as `name`, replacing a pose of
    /// that name.
    Save {
        /// The name.
        name: String,
        /// The bones whose part is saved; empty = the whole pose.
        bones: Vec<usize>,
    },
    /// Removes the pose called `name`.
    Delete {
        /// The name.
        name: String,
    },
    /// Blends the pose `name` into the current pose by `factor` (0 = no change, 1 = the stored
    /// values), on the bones it holds (their mirror partners when `mirrored`), only those in
    /// `bones` unless it is empty.
    Apply {
        /// The name.
        name: String,
        /// Restricts the bones changed (the selection); empty = every bone the pose holds.
        bones: Vec<usize>,
        /// Blend factor, 0–1.
        factor: f64,
        /// Applies the pose mirrored left ↔ right.
        mirrored: bool,
    },
}

/// Why a library edit was refused; the document is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PoseLibraryError {
    /// The name is empty or blank.
    #[error("a library pose needs a name")]
    EmptyName,
    /// No pose has that name.
    #[error("the pose library has no pose '{0}'")]
    NoSuchPose(String),
    /// A bone index is out of range.
    #[error("there is no bone {0}")]
    NoSuchBone(usize),
    /// The factor is outside [0, 1].
    #[error("blend factor {0} is not between 0 and 1")]
    Factor(f64),
}

impl PoseLibraryEdit {
    /// A short description for the undo menu.
    pub fn label(&self) -> String {
        match self {
            PoseLibraryEdit::Save { name, .. } => format!("Save pose '{name}'"),
            PoseLibraryEdit::Delete { name } => format!("Delete pose '{name}'"),
            PoseLibraryEdit::Apply {
                name,
                factor,
                mirrored,
                ..
            } => {
                let m = if *mirrored { " mirrored" } else { "" };
                if *factor >= 1.0 {
                    format!("Apply pose '{name}'{m}")
                } else {
                    format!("Blend pose '{name}'{m} {:.0}%", factor * 100.0)
                }
            }
        }
    }

    /// Whether the edit changes the pose (else the library).
    pub fn changes_pose(&self) -> bool {
        matches!(self, PoseLibraryEdit::Apply { .. })
    }
}

/// The current pose of `bones` (every bone when empty) of `doc`, as a library pose `name`.
pub fn capture_pose(doc: &Document, name: &str, bones: &[usize]) -> LibraryPose {
    let s = &doc.skeleton;
    let layout = s.layout();
    let bones = s
        .bones()
        .iter()
        .enumerate()
        .filter(|&(i, _)| bones.is_empty() || bones.contains(&i))
        .filter(|&(i, _)| !layout.bone_dofs(i).is_empty())
        .map(|(i, b)| LibraryBone {
            bone: b.name.clone(),
            values: doc.pose[layout.bone_dofs(i)].to_vec(),
        })
        .collect();
    LibraryPose {
        name: name.to_string(),
        bones,
    }
}

/// `pose`'s values written into a copy of `base` (bones matched by name; a bone whose
/// coordinate count differs is skipped), and the bones written.
fn stored_values(skeleton: &Skeleton, pose: &LibraryPose, base: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let layout = skeleton.layout();
    let mut full = base.to_vec();
    let mut written = Vec::new();
    for b in &pose.bones {
        let Some(i) = skeleton.bone_index(&b.bone) else {
            continue;
        };
        let range = layout.bone_dofs(i);
        if range.len() == b.values.len() && b.values.iter().all(|v| v.is_finite()) {
            full[range].copy_from_slice(&b.values);
            written.push(i);
        }
    }
    (full, written)
}

/// The pose `doc` shows after applying `pose` (see [`PoseLibraryEdit::Apply`]) and the bones
/// it changed.
pub fn applied_pose(
    doc: &Document,
    pose: &LibraryPose,
    bones: &[usize],
    factor: f64,
    mirrored: bool,
) -> (Vec<f64>, Vec<usize>) {
    let s = &doc.skeleton;
    let (mut target, mut dest) = stored_values(s, pose, &doc.pose);
    if mirrored {
        target = mirror_pose(s, &target);
        let partner = mirror_map(s);
        for d in &mut dest {
            *d = partner[*d];
        }
        dest.sort_unstable();
        dest.dedup();
    }
    if !bones.is_empty() {
        dest.retain(|d| bones.contains(d));
    }
    let mut out = doc.pose.clone();
    for &d in &dest {
        blend_bone(s, d, &doc.pose, &target, factor, &mut out);
    }
    (out, dest)
}

/// Applies `edit` to `doc`. Returns whether anything changed; on error nothing changed.
pub fn apply(doc: &mut Document, edit: PoseLibraryEdit) -> Result<bool, PoseLibraryError> {
    let find = |doc: &Document, name: &str| doc.poses.iter().position(|p| p.name == name);
    match edit {
        PoseLibraryEdit::Save { name, bones } => {
            let name = name.trim();
            if name.is_empty() {
                return Err(PoseLibraryError::EmptyName);
            }
            if let Some(&b) = bones.iter().find(|&&b| b >= doc.skeleton.len()) {
                return Err(PoseLibraryError::NoSuchBone(b));
            }
            let pose = capture_pose(doc, name, &bones);
            match find(doc, name) {
                Some(i) if doc.poses[i] == pose => return Ok(false),
                Some(i) => doc.poses[i] = pose,
                None => doc.poses.push(pose),
            }
            Ok(true)
        }
        PoseLibraryEdit::Delete { name } => {
            let i = find(doc, &name).ok_or(PoseLibraryError::NoSuchPose(name))?;
            doc.poses.remove(i);
            Ok(true)
        }
        PoseLibraryEdit::Apply {
            name,
            bones,
            factor,
            mirrored,
        } => {
            if !(0.0..=1.0).contains(&factor) {
                return Err(PoseLibraryError::Factor(factor));
            }
            let i = find(doc, &name).ok_or(PoseLibraryError::NoSuchPose(name))?;
            let (pose, _) = applied_pose(doc, &doc.poses[i], &bones, factor, mirrored);
            let changed = pose != doc.pose;
            doc.pose = pose;
            Ok(changed)
        }
    }
}
