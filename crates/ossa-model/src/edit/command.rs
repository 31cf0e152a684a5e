//! [`EditCommand`], the one type of change to a [`Document`], and how each command changes it.

use std::path::PathBuf;

use super::layer::{LayerEdit, LayerEditError};
use crate::animation::pose_library::{PoseLibraryEdit, PoseLibraryError};
use crate::animation::{self, AnimationEdit, AnimationEditError};
use crate::document::Document;
use crate::dofs;
use crate::joint::{Chart, MAX_JOINT_DOFS};
use crate::plant_track::{PlantEdit, PlantEditError};

/// One change to a document.
#[derive(Clone, Debug, PartialEq)]
pub enum EditCommand {
    /// Sets coordinate `dof` of the pose to `value` (radians or length units). Quaternion
    /// components keep their quaternion unit length; with `clamp` the value is moved into the
    /// coordinate's limits. A non-finite value is refused.
    SetCoordinate {
        /// Index of the coordinate in q.
        dof: usize,
        /// The new value.
        value: f64,
        /// Whether to clamp to the coordinate's limits.
        clamp: bool,
    },
    /// Replaces the whole pose (IK results, pasted poses, keyframes); the caller hands in a valid
    /// pose (quaternions unit length), which is checked for length and finiteness.
    SetPose {
        /// The new q, `layout().len()` values.
        pose: Vec<f64>,
        /// What produced it, for the undo menu (`"IK"`, `"Paste pose"`).
        label: String,
    },
    /// Puts every coordinate back to its rest value.
    ResetPose,
    /// Puts the coordinates of one bone back to their rest values.
    ResetBone {
        /// The bone.
        bone: usize,
    },
    /// Switches a ball or free joint to another chart without changing any world transform
    /// ([`Skeleton::with_chart`](crate::skeleton::Skeleton::with_chart)).
    SetChart {
        /// The bone whose joint changes chart.
        bone: usize,
        /// The new chart.
        chart: Chart,
    },
    /// Pins a bone (IK holds its world position) or unpins it.
    TogglePin {
        /// The bone.
        bone: usize,
    },
    /// Replaces the document (New, Open, Recover) and the file it belongs to.
    ReplaceDocument {
        /// The new document.
        document: Box<Document>,
        /// Where it is saved, if anywhere.
        file: Option<PathBuf>,
    },
    /// Changes the animation clip or the current time ([`AnimationEdit`]).
    Animation(AnimationEdit),
    /// Changes the IK layer's targets ([`LayerEdit`]).
    IkLayer(LayerEdit),
    /// Saves or deletes a library pose, or applies one to the pose ([`PoseLibraryEdit`]).
    PoseLibrary(PoseLibraryEdit),
    /// Changes the foot-plant track, or cleans the clip with it ([`PlantEdit`]).
    Plants(PlantEdit),
}

/// Why a command was refused; the document is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// A value is NaN or infinite.
    #[error("{name}: {value} is not a finite number")]
    NotFinite {
        /// The coordinate.
        name: String,
        /// The refused value.
        value: f64,
    },
    /// A coordinate index is out of range.
    #[error("there is no coordinate {0}")]
    NoSuchCoordinate(usize),
    /// A bone index is out of range.
    #[error("there is no bone {0}")]
    NoSuchBone(usize),
    /// A pose has the wrong number of coordinates.
    #[error("a pose needs {expected} coordinates, got {found}")]
    PoseLength {
        /// Coordinates of the skeleton.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// The bone's joint has no rotational chart.
    #[error("bone '{0}' has no ball or free joint, so it has no chart")]
    NoChart(String),
    /// An animation edit was refused.
    #[error("animation: {0}")]
    Animation(#[from] AnimationEditError),
    /// An IK layer edit was refused.
    #[error("IK layer: {0}")]
    Layer(#[from] LayerEditError),
    /// A pose library edit was refused.
    #[error("pose library: {0}")]
    Library(#[from] PoseLibraryError),
    /// A plant edit was refused.
    #[error("plants: {0}")]
    Plants(#[from] PlantEditError),
}

/// Which parts of the document a command may change (what undo must snapshot).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Scope {
    /// The pose q only.
    Pose,
    /// The pinned bones and the IK layer's targets.
    Pins,
    /// The pose library.
    Library,
    /// The skeleton and the pose (the layout of q may change).
    Rig,
    /// Everything, including the file the document belongs to.
    Document,
    /// The animation clip, the current time and the pose.
    Animation,
    /// The foot-plant track only.
    Plants,
    /// Nothing the history keeps (the current time): applied without an undo step.
    Transient,
}

impl EditCommand {
    /// The parts of the document this command may change.
    pub fn scope(&self) -> Scope {
        match self {
            EditCommand::SetCoordinate { .. }
            | EditCommand::SetPose { .. }
            | EditCommand::ResetPose
            | EditCommand::ResetBone { .. } => Scope::Pose,
            EditCommand::SetChart { .. } => Scope::Rig,
            EditCommand::TogglePin { .. } | EditCommand::IkLayer(_) => Scope::Pins,
            EditCommand::PoseLibrary(edit) if edit.changes_pose() => Scope::Pose,
            EditCommand::PoseLibrary(_) => Scope::Library,
            EditCommand::ReplaceDocument { .. } => Scope::Document,
            EditCommand::Animation(edit) if edit.is_transient() => Scope::Transient,
            EditCommand::Animation(_) => Scope::Animation,
            EditCommand::Plants(edit) if edit.changes_clip() => Scope::Document,
            EditCommand::Plants(_) => Scope::Plants,
        }
    }

    /// A short description for the undo menu (`"Set knee_l.angle"`).
    pub fn label(&self, doc: &Document) -> String {
        let bone_name = |b: usize| {
            doc.skeleton
                .bones()
                .get(b)
                .map_or("?", |bone| bone.name.as_str())
                .to_string()
        };
        match self {
            EditCommand::SetCoordinate { dof, .. } => {
                let name = doc
                    .skeleton
                    .layout()
                    .dofs()
                    .get(*dof)
                    .map_or("?", |d| d.name.as_str());
                format!("Set {name}")
            }
            EditCommand::SetPose { label, .. } => label.clone(),
            EditCommand::ResetPose => "Reset pose".into(),
            EditCommand::ResetBone { bone } => format!("Reset {}", bone_name(*bone)),
            EditCommand::SetChart { bone, chart } => {
                format!("{} chart: {}", bone_name(*bone), chart_name(*chart))
            }
            EditCommand::TogglePin { bone } => format!("Pin {}", bone_name(*bone)),
            EditCommand::ReplaceDocument { document, .. } => format!("Open {}", document.name),
            EditCommand::Animation(edit) => edit.label(),
            EditCommand::IkLayer(edit) => edit.label(doc),
            EditCommand::PoseLibrary(edit) => edit.label(),
            EditCommand::Plants(edit) => edit.label(),
        }
    }
}

/// A chart's display name: `"Euler XYZ"`, `"Euler zyx"`, `"Quaternion"`, `"Rotation vector"`.
pub fn chart_name(chart: Chart) -> String {
    match chart {
        Chart::Euler { order } => format!("Euler {order}"),
        Chart::Quaternion => "Quaternion".into(),
        Chart::RotationVector => "Rotation vector".into(),
    }
}

/// Applies `command` to `doc` (and `file`, the path the document belongs to). Returns whether
/// anything changed; on error nothing changed.
pub(super) fn apply(
    doc: &mut Document,
    file: &mut Option<PathBuf>,
    command: EditCommand,
) -> Result<bool, EditError> {
    match command {
        EditCommand::SetCoordinate { dof, value, clamp } => set_coordinate(doc, dof, value, clamp),
        EditCommand::SetPose { pose, .. } => set_pose(doc, pose),
        EditCommand::ResetPose => {
            let rest = doc.skeleton.rest_pose();
            let changed = doc.pose != rest;
            doc.pose = rest;
            Ok(changed)
        }
        EditCommand::ResetBone { bone } => reset_bone(doc, bone),
        EditCommand::SetChart { bone, chart } => set_chart(doc, bone, chart),
        EditCommand::TogglePin { bone } => toggle_pin(doc, bone),
        EditCommand::ReplaceDocument {
            document,
            file: new_file,
        } => {
            *doc = *document;
            *file = new_file;
            Ok(true)
        }
        EditCommand::Animation(edit) => Ok(animation::apply(doc, edit)?),
        EditCommand::IkLayer(edit) => Ok(super::layer::apply(doc, edit)?),
        EditCommand::PoseLibrary(edit) => Ok(animation::pose_library::apply(doc, edit)?),
        EditCommand::Plants(edit) => Ok(crate::plant_track::apply(doc, edit)?),
    }
}

/// Refuses a bone index the skeleton does not have.
fn check_bone(doc: &Document, bone: usize) -> Result<(), EditError> {
    if bone < doc.skeleton.len() {
        Ok(())
    } else {
        Err(EditError::NoSuchBone(bone))
    }
}

/// [`EditCommand::SetCoordinate`].
fn set_coordinate(
    doc: &mut Document,
    dof: usize,
    value: f64,
    clamp: bool,
) -> Result<bool, EditError> {
    let layout = doc.skeleton.layout();
    let info = layout
        .dofs()
        .get(dof)
        .ok_or(EditError::NoSuchCoordinate(dof))?;
    if !value.is_finite() {
        return Err(EditError::NotFinite {
            name: info.name.clone(),
            value,
        });
    }
    let range = layout.bone_dofs(info.bone);
    let mut before = [0.0; MAX_JOINT_DOFS];
    before[..range.len()].copy_from_slice(&doc.pose[range.clone()]);
    dofs::set_coordinate(
        layout,
        doc.skeleton.bones(),
        &mut doc.pose,
        dof,
        value,
        clamp,
    );
    Ok(doc.pose[range.clone()] != before[..range.len()])
}

/// [`EditCommand::SetPose`].
fn set_pose(doc: &mut Document, pose: Vec<f64>) -> Result<bool, EditError> {
    let expected = doc.skeleton.layout().len();
    if pose.len() != expected {
        return Err(EditError::PoseLength {
            expected,
            found: pose.len(),
        });
    }
    if let Some(i) = pose.iter().position(|v| !v.is_finite()) {
        let name = doc.skeleton.layout().dofs()[i].name.clone();
        return Err(EditError::NotFinite {
            name,
            value: pose[i],
        });
    }
    let changed = doc.pose != pose;
    doc.pose = pose;
    Ok(changed)
}

/// [`EditCommand::ResetBone`].
fn reset_bone(doc: &mut Document, bone: usize) -> Result<bool, EditError> {
    check_bone(doc, bone)?;
    let range = doc.skeleton.layout().bone_dofs(bone);
    let rest = &doc.skeleton.bones()[bone].rest;
    let changed = doc.pose[range.clone()] != rest[..];
    doc.pose[range].copy_from_slice(rest);
    Ok(changed)
}

/// [`EditCommand::SetChart`]: the skeleton, the pose and the clip move to the new chart.
fn set_chart(doc: &mut Document, bone: usize, chart: Chart) -> Result<bool, EditError> {
    check_bone(doc, bone)?;
    let current = doc.skeleton.bones()[bone].joint.chart();
    if current == Some(chart) {
        return Ok(false);
    }
    let (skeleton, pose) = doc
        .skeleton
        .with_chart(bone, chart, &doc.pose)
        .ok_or_else(|| EditError::NoChart(doc.skeleton.bones()[bone].name.clone()))?;
    if let Some(clip) = &doc.clip {
        doc.clip = Some(clip.remap(&doc.skeleton, &skeleton));
    }
    doc.skeleton = skeleton;
    doc.pose = pose;
    Ok(true)
}

/// [`EditCommand::TogglePin`].
fn toggle_pin(doc: &mut Document, bone: usize) -> Result<bool, EditError> {
    check_bone(doc, bone)?;
    match doc.pins.iter().position(|&p| p == bone) {
        Some(i) => {
            doc.pins.remove(i);
        }
        None => doc.pins.push(bone),
    }
    let pinned = doc.pins.contains(&bone);
    super::layer::sync_pin(doc, bone, pinned);
    Ok(true)
}
