//! Editing: the one command type that changes a [`Document`], the function that applies it, and
//! the undo history.
//!
//! Every change the editor makes — a slider, a gizmo drag, IK, paste, a chart switch, a pin,
//! opening a file — is an [`EditCommand`] handed to [`Editor::apply`]. The editor owns the
//! document and hands out only `&Document`, so `apply` is the one path that mutates it, and undo,
//! autosave and tests all hook in there.
//!
//! Undo stores snapshots of the parts of the document a step touched (the pose for coordinate
//! edits, skeleton and pose for chart switches, the pins, or the whole document), taken before and
//! after the step. A *gesture* (a slider or gizmo drag from press to release) collects all its
//! commands into one undo step: its "before" snapshot is taken once, at the first command, so a
//! drag costs one pose copy, not one per frame. The history is bounded by a step count and by an
//! estimate of its size in bytes.

use std::collections::VecDeque;
use std::path::PathBuf;

use super::animation::{self, AnimationEdit, Clip};
use super::document::Document;
use super::dofs;
use super::joint::{Chart, MAX_JOINT_DOFS};
use super::skeleton::Skeleton;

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
    /// ([`Skeleton::with_chart`]).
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
    Animation(String),
}

/// Which parts of the document a command may change (what undo must snapshot).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Scope {
    /// The pose q only.
    Pose,
    /// The pinned bones only.
    Pins,
    /// The skeleton and the pose (the layout of q may change).
    Rig,
    /// Everything, including the file the document belongs to.
    Document,
    /// The animation clip, the current time and the pose.
    Animation,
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
            EditCommand::TogglePin { .. } => Scope::Pins,
            EditCommand::ReplaceDocument { .. } => Scope::Document,
            EditCommand::Animation(edit) if edit.is_transient() => Scope::Transient,
            EditCommand::Animation(_) => Scope::Animation,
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
pub fn apply(
    doc: &mut Document,
    file: &mut Option<PathBuf>,
    command: EditCommand,
) -> Result<bool, EditError> {
    let n_bones = doc.skeleton.len();
    let check_bone = |bone: usize| {
        if bone < n_bones {
            Ok(())
        } else {
            Err(EditError::NoSuchBone(bone))
        }
    };
    match command {
        EditCommand::SetCoordinate { dof, value, clamp } => {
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
        EditCommand::SetPose { pose, .. } => {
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
        EditCommand::ResetPose => {
            let rest = doc.skeleton.rest_pose();
            let changed = doc.pose != rest;
            doc.pose = rest;
            Ok(changed)
        }
        EditCommand::ResetBone { bone } => {
            check_bone(bone)?;
            let range = doc.skeleton.layout().bone_dofs(bone);
            let rest = &doc.skeleton.bones()[bone].rest;
            let changed = doc.pose[range.clone()] != rest[..];
            doc.pose[range].copy_from_slice(rest);
            Ok(changed)
        }
        EditCommand::SetChart { bone, chart } => {
            check_bone(bone)?;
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
        EditCommand::TogglePin { bone } => {
            check_bone(bone)?;
            match doc.pins.iter().position(|&p| p == bone) {
                Some(i) => {
                    doc.pins.remove(i);
                }
                None => doc.pins.push(bone),
            }
            Ok(true)
        }
        EditCommand::ReplaceDocument {
            document,
            file: new_file,
        } => {
            *doc = *document;
            *file = new_file;
            Ok(true)
        }
        EditCommand::Animation(edit) => animation::apply(doc, edit).map_err(EditError::Animation),
    }
}

/// The parts of an editor state one undo step needs to restore.
#[derive(Clone, Debug, Default)]
struct Snapshot {
    pose: Option<Vec<f64>>,
    skeleton: Option<Skeleton>,
    pins: Option<Vec<usize>>,
    /// The clip and the current time.
    animation: Option<(Option<Clip>, f64)>,
    document: Option<Box<(Document, Option<PathBuf>)>>,
}

impl Snapshot {
    /// Records the parts `scope` touches that are not recorded yet. A part is recorded the first
    /// time a command of a step touches it, so it holds its value from before the step.
    fn capture(&mut self, doc: &Document, file: &Option<PathBuf>, scope: Scope) {
        if self.document.is_some() {
            return;
        }
        match scope {
            Scope::Pose => {
                if self.pose.is_none() {
                    self.pose = Some(doc.pose.clone());
                }
            }
            Scope::Pins => {
                if self.pins.is_none() {
                    self.pins = Some(doc.pins.clone());
                }
            }
            Scope::Rig | Scope::Animation => {
                if scope == Scope::Rig && self.skeleton.is_none() {
                    self.skeleton = Some(doc.skeleton.clone());
                }
                if self.pose.is_none() {
                    self.pose = Some(doc.pose.clone());
                }
                if self.animation.is_none() && (scope == Scope::Animation || doc.clip.is_some()) {
                    self.animation = Some((doc.clip.clone(), doc.time));
                }
            }
            Scope::Transient => {}
            Scope::Document => {
                // The parts recorded earlier in this step hold older values than `doc`: fold them
                // in so that the whole-document snapshot is the state from before the step.
                let mut whole = Box::new((doc.clone(), file.clone()));
                self.restore_parts(&mut whole.0);
                *self = Snapshot {
                    document: Some(whole),
                    ..Snapshot::default()
                };
            }
        }
    }

    /// The same parts as `self`, with their current values in `doc` (the "after" of a step).
    fn current_parts(&self, doc: &Document, file: &Option<PathBuf>) -> Snapshot {
        if self.document.is_some() {
            return Snapshot {
                document: Some(Box::new((doc.clone(), file.clone()))),
                ..Snapshot::default()
            };
        }
        Snapshot {
            pose: self.pose.as_ref().map(|_| doc.pose.clone()),
            skeleton: self.skeleton.as_ref().map(|_| doc.skeleton.clone()),
            pins: self.pins.as_ref().map(|_| doc.pins.clone()),
            animation: self
                .animation
                .as_ref()
                .map(|_| (doc.clip.clone(), doc.time)),
            document: None,
        }
    }

    fn restore_parts(&self, doc: &mut Document) {
        if let Some(skeleton) = &self.skeleton {
            doc.skeleton = skeleton.clone();
        }
        if let Some(pose) = &self.pose {
            doc.pose.clone_from(pose);
        }
        if let Some(pins) = &self.pins {
            doc.pins.clone_from(pins);
        }
        if let Some((clip, time)) = &self.animation {
            doc.clip.clone_from(clip);
            doc.time = *time;
        }
    }

    /// Writes the recorded parts back.
    fn restore(&self, doc: &mut Document, file: &mut Option<PathBuf>) {
        match &self.document {
            Some(whole) => {
                *doc = whole.0.clone();
                *file = whole.1.clone();
            }
            None => self.restore_parts(doc),
        }
    }

    /// An estimate of the heap memory the snapshot holds.
    fn bytes(&self) -> usize {
        let f64s = |v: &Option<Vec<f64>>| v.as_ref().map_or(0, |v| v.len() * 8);
        f64s(&self.pose)
            + self.skeleton.as_ref().map_or(0, skeleton_bytes)
            + self.pins.as_ref().map_or(0, |p| p.len() * 8)
            + self
                .animation
                .as_ref()
                .and_then(|a| a.0.as_ref())
                .map_or(0, Clip::heap_bytes)
            + self.document.as_ref().map_or(0, |d| document_bytes(&d.0))
    }
}

/// An estimate of the heap memory of a skeleton (bones, names, rest values, layout, name index).
pub fn skeleton_bytes(skeleton: &Skeleton) -> usize {
    let per_bone: usize = skeleton
        .bones()
        .iter()
        .map(|b| std::mem::size_of_val(b) + 2 * b.name.len() + b.rest.len() * 8 + 64)
        .sum();
    let per_dof = skeleton
        .layout()
        .dofs()
        .iter()
        .map(|d| std::mem::size_of_val(d) + d.name.len())
        .sum::<usize>();
    per_bone + per_dof
}

/// An estimate of the heap memory of a document. Whoever adds a large field to [`Document`]
/// (meshes, animations) adds its size here, so that the undo history stays within its budget.
pub fn document_bytes(doc: &Document) -> usize {
    std::mem::size_of::<Document>()
        + doc.name.len()
        + skeleton_bytes(&doc.skeleton)
        + doc.pose.len() * 8
        + doc.pins.len() * 8
        + doc.clip.as_ref().map_or(0, Clip::heap_bytes)
}

/// One undo step: what its parts were before and after, and the id of the state it leads to.
#[derive(Clone, Debug)]
struct Step {
    label: String,
    before: Snapshot,
    after: Snapshot,
    state_after: u64,
    state_before: u64,
    bytes: usize,
}

/// A gesture in progress: its label and the parts recorded before its first command.
#[derive(Clone, Debug)]
struct Gesture {
    label: String,
    before: Snapshot,
    changed: bool,
}

/// Bounds of the undo history.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct HistoryLimits {
    /// Most undo steps kept.
    pub max_steps: usize,
    /// Most bytes (estimated) the undo and redo snapshots may hold; the newest step is always kept.
    pub max_bytes: usize,
}

impl Default for HistoryLimits {
    fn default() -> Self {
        HistoryLimits {
            max_steps: 256,
            max_bytes: 64 << 20,
        }
    }
}

/// The document being edited, its file, and its undo/redo history. The only way to change the
/// document is [`Editor::apply`] (and undo/redo, which replay snapshots `apply` recorded).
#[derive(Clone, Debug)]
pub struct Editor {
    document: Document,
    file: Option<PathBuf>,
    undo: VecDeque<Step>,
    redo: Vec<Step>,
    gesture: Option<Gesture>,
    limits: HistoryLimits,
    /// Id of the current state (a fresh id after every change; undo and redo restore old ids).
    state: u64,
    next_state: u64,
    saved_state: Option<u64>,
    revision: u64,
    bytes: usize,
}

impl Editor {
    /// An editor on `document` (saved in `file`, if any), with an empty history and default limits.
    pub fn new(document: Document, file: Option<PathBuf>) -> Editor {
        Editor::with_limits(document, file, HistoryLimits::default())
    }

    /// An editor with explicit history bounds.
    pub fn with_limits(document: Document, file: Option<PathBuf>, limits: HistoryLimits) -> Editor {
        Editor {
            document,
            file,
            undo: VecDeque::new(),
            redo: Vec::new(),
            gesture: None,
            limits,
            state: 0,
            next_state: 1,
            saved_state: Some(0),
            revision: 0,
            bytes: 0,
        }
    }

    /// The document (read-only: change it with [`Editor::apply`]).
    pub fn document(&self) -> &Document {
        &self.document
    }

    /// The file the document is saved in, if any.
    pub fn file(&self) -> Option<&PathBuf> {
        self.file.as_ref()
    }

    /// A counter that grows with every change of the document (apply, undo, redo), for caches.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Applies `command`. Outside a gesture a change becomes one undo step; inside one it joins
    /// the gesture's step. Returns whether anything changed; on error nothing changed.
    pub fn apply(&mut self, command: EditCommand) -> Result<bool, EditError> {
        let scope = command.scope();
        if scope == Scope::Transient {
            let changed = apply(&mut self.document, &mut self.file, command)?;
            self.revision += u64::from(changed);
            return Ok(changed);
        }
        if let Some(gesture) = &mut self.gesture {
            gesture.before.capture(&self.document, &self.file, scope);
            let changed = apply(&mut self.document, &mut self.file, command)?;
            if changed {
                gesture.changed = true;
                self.revision += 1;
            }
            return Ok(changed);
        }
        let label = command.label(&self.document);
        let mut before = Snapshot::default();
        before.capture(&self.document, &self.file, scope);
        let changed = apply(&mut self.document, &mut self.file, command)?;
        if changed {
            self.revision += 1;
            self.push_step(label, before);
        }
        Ok(changed)
    }

    /// Starts a gesture: the commands until [`Editor::end_gesture`] form one undo step called
    /// `label`. A gesture already in progress continues.
    pub fn begin_gesture(&mut self, label: &str) {
        if self.gesture.is_none() {
            self.gesture = Some(Gesture {
                label: label.to_string(),
                before: Snapshot::default(),
                changed: false,
            });
        }
    }

    /// Ends the gesture in progress; if it changed anything, that is now one undo step.
    pub fn end_gesture(&mut self) {
        if let Some(gesture) = self.gesture.take()
            && gesture.changed
        {
            self.push_step(gesture.label, gesture.before);
        }
    }

    /// Whether a gesture is in progress.
    pub fn in_gesture(&self) -> bool {
        self.gesture.is_some()
    }

    fn push_step(&mut self, label: String, before: Snapshot) {
        let after = before.current_parts(&self.document, &self.file);
        let bytes = before.bytes() + after.bytes();
        let state_before = self.state;
        self.state = self.next_state;
        self.next_state += 1;
        self.bytes += bytes;
        self.undo.push_back(Step {
            label,
            before,
            after,
            state_after: self.state,
            state_before,
            bytes,
        });
        for step in self.redo.drain(..) {
            self.bytes -= step.bytes;
        }
        while self.undo.len() > 1
            && (self.undo.len() > self.limits.max_steps || self.bytes > self.limits.max_bytes)
        {
            if let Some(oldest) = self.undo.pop_front() {
                self.bytes -= oldest.bytes;
            }
        }
    }

    /// Undoes the last step (ending a gesture in progress first). Returns whether there was one.
    pub fn undo(&mut self) -> bool {
        self.end_gesture();
        let Some(step) = self.undo.pop_back() else {
            return false;
        };
        step.before.restore(&mut self.document, &mut self.file);
        self.state = step.state_before;
        self.revision += 1;
        self.redo.push(step);
        true
    }

    /// Redoes the last undone step. Returns whether there was one.
    pub fn redo(&mut self) -> bool {
        self.end_gesture();
        let Some(step) = self.redo.pop() else {
            return false;
        };
        step.after.restore(&mut self.document, &mut self.file);
        self.state = step.state_after;
        self.revision += 1;
        self.undo.push_back(step);
        true
    }

    /// Label of the step [`Editor::undo`] would undo.
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.back().map(|s| s.label.as_str())
    }

    /// Label of the step [`Editor::redo`] would redo.
    pub fn redo_label(&self) -> Option<&str> {
        self.redo.last().map(|s| s.label.as_str())
    }

    /// Number of steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Number of steps that can be redone.
    pub fn redo_len(&self) -> usize {
        self.redo.len()
    }

    /// Estimated bytes held by the undo and redo snapshots.
    pub fn history_bytes(&self) -> usize {
        self.bytes
    }

    /// Whether the document differs from what was last saved (or opened) as `file()`.
    pub fn is_modified(&self) -> bool {
        self.saved_state != Some(self.state)
    }

    /// Records that the current document is saved in `file` (Save, Save As, Open).
    pub fn mark_saved(&mut self, file: Option<PathBuf>) {
        self.file = file;
        self.saved_state = Some(self.state);
    }

    /// Records that the current document is not saved anywhere it came from (e.g. recovered work).
    pub fn mark_unsaved(&mut self) {
        self.saved_state = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fk::world_transforms;
    use crate::rigs;
    use crate::rotation::EulerOrder;

    fn humanoid() -> Editor {
        Editor::new(Document::new("humanoid", rigs::humanoid()), None)
    }

    fn dof(editor: &Editor, name: &str) -> usize {
        editor
            .document()
            .skeleton
            .layout()
            .index(name)
            .unwrap_or_else(|| panic!("no dof {name}"))
    }

    #[test]
    fn set_coordinate_then_undo_and_redo_are_exact() {
        let mut e = humanoid();
        let rest = e.document().pose.clone();
        let knee = dof(&e, "knee_l.angle");
        assert_eq!(
            e.apply(EditCommand::SetCoordinate {
                dof: knee,
                value: 0.7,
                clamp: true
            }),
            Ok(true)
        );
        assert_eq!(e.document().pose[knee], 0.7);
        assert!(e.is_modified());
        let posed = e.document().pose.clone();
        assert!(e.undo());
        assert_eq!(e.document().pose, rest);
        assert!(!e.is_modified());
        assert!(e.redo());
        assert_eq!(e.document().pose, posed);
        assert!(!e.redo());
    }

    #[test]
    fn clamping_respects_limits_and_nan_is_refused() {
        let mut e = humanoid();
        let knee = dof(&e, "knee_l.angle");
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: -1.0,
            clamp: true,
        })
        .ok();
        assert_eq!(e.document().pose[knee], 0.0, "knee limit starts at 0");
        assert_eq!(
            e.undo_len(),
            0,
            "clamped to the value it had: no change, no step"
        );
        let err = e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: f64::NAN,
            clamp: true,
        });
        assert!(matches!(err, Err(EditError::NotFinite { .. })), "{err:?}");
        assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
        let bad_pose = vec![f64::INFINITY; e.document().pose.len()];
        assert!(
            e.apply(EditCommand::SetPose {
                pose: bad_pose,
                label: "x".into()
            })
            .is_err()
        );
        assert!(
            e.apply(EditCommand::SetPose {
                pose: vec![0.0; 3],
                label: "x".into()
            })
            .is_err()
        );
        assert_eq!(e.undo_len(), 0);
    }

    #[test]
    fn a_gesture_is_one_undo_step() {
        let mut e = humanoid();
        let rest = e.document().pose.clone();
        let knee = dof(&e, "knee_l.angle");
        e.begin_gesture("Drag knee");
        for i in 1..=60 {
            e.apply(EditCommand::SetCoordinate {
                dof: knee,
                value: i as f64 * 0.02,
                clamp: true,
            })
            .ok();
        }
        assert_eq!(e.undo_len(), 0, "no step while the gesture is open");
        e.end_gesture();
        assert_eq!(e.undo_len(), 1);
        assert_eq!(e.undo_label(), Some("Drag knee"));
        assert!((e.document().pose[knee] - 1.2).abs() < 1e-12);
        e.undo();
        assert_eq!(e.document().pose, rest);
        // A gesture that changes nothing leaves no step.
        e.begin_gesture("Nothing");
        e.end_gesture();
        assert_eq!(e.undo_len(), 0);
        assert_eq!(e.redo_len(), 1);
    }

    #[test]
    fn chart_switch_keeps_world_transforms_and_undoes_exactly() {
        let mut e = humanoid();
        let shoulder = e.document().skeleton.bone_index("shoulder_l").unwrap_or(0);
        for (name, v) in [
            ("shoulder_l.x", 0.3),
            ("shoulder_l.y", -0.5),
            ("shoulder_l.z", 0.9),
        ] {
            let d = dof(&e, name);
            e.apply(EditCommand::SetCoordinate {
                dof: d,
                value: v,
                clamp: true,
            })
            .ok();
        }
        let before_doc = e.document().clone();
        let world_before = world_transforms(&before_doc.skeleton, &before_doc.pose);
        for chart in [
            Chart::Quaternion,
            Chart::RotationVector,
            Chart::Euler {
                order: EulerOrder::ALL[17],
            },
        ] {
            assert_eq!(
                e.apply(EditCommand::SetChart {
                    bone: shoulder,
                    chart
                }),
                Ok(true)
            );
            let doc = e.document();
            assert_eq!(doc.skeleton.bones()[shoulder].joint.chart(), Some(chart));
            let world_after = world_transforms(&doc.skeleton, &doc.pose);
            for (a, b) in world_before.iter().zip(&world_after) {
                assert!(a.abs_diff_eq(*b, 1e-5), "{chart:?}: {a:?} vs {b:?}");
            }
        }
        for _ in 0..3 {
            e.undo();
        }
        assert_eq!(e.document(), &before_doc);
        let elbow = e.document().skeleton.bone_index("elbow_l").unwrap_or(0);
        assert!(matches!(
            e.apply(EditCommand::SetChart {
                bone: elbow,
                chart: Chart::Quaternion
            }),
            Err(EditError::NoChart(_))
        ));
    }

    #[test]
    fn gesture_mixing_scopes_restores_the_start_state() {
        let mut e = humanoid();
        let start = e.document().clone();
        let knee = dof(&e, "knee_l.angle");
        e.begin_gesture("mixed");
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.5,
            clamp: true,
        })
        .ok();
        e.apply(EditCommand::TogglePin { bone: 3 }).ok();
        let other = Document::new("arm", rigs::arm());
        e.apply(EditCommand::ReplaceDocument {
            document: Box::new(other.clone()),
            file: Some("a.ossa".into()),
        })
        .ok();
        e.apply(EditCommand::ResetPose).ok();
        e.end_gesture();
        assert_eq!(e.document().name, "arm");
        assert_eq!(e.file(), Some(&PathBuf::from("a.ossa")));
        e.undo();
        assert_eq!(e.document(), &start);
        assert_eq!(e.file(), None);
        e.redo();
        assert_eq!(e.document(), &other);
    }

    #[test]
    fn history_is_bounded_by_steps_and_bytes() {
        let limits = HistoryLimits {
            max_steps: 10,
            max_bytes: usize::MAX,
        };
        let mut e = Editor::with_limits(Document::new("humanoid", rigs::humanoid()), None, limits);
        let knee = dof(&e, "knee_l.angle");
        for i in 0..50 {
            e.apply(EditCommand::SetCoordinate {
                dof: knee,
                value: 0.01 * (i + 1) as f64,
                clamp: true,
            })
            .ok();
        }
        assert_eq!(e.undo_len(), 10);
        while e.undo() {}
        assert!(
            (e.document().pose[knee] - 0.40).abs() < 1e-12,
            "oldest kept step starts at 0.40"
        );
        assert!(e.is_modified(), "the saved state fell off the history");

        let pose_bytes = e.document().pose.len() * 8;
        let limits = HistoryLimits {
            max_steps: 1000,
            max_bytes: 5 * 2 * pose_bytes,
        };
        let mut e = Editor::with_limits(Document::new("humanoid", rigs::humanoid()), None, limits);
        for i in 0..50 {
            e.apply(EditCommand::SetCoordinate {
                dof: knee,
                value: 0.01 * (i + 1) as f64,
                clamp: true,
            })
            .ok();
        }
        assert_eq!(e.undo_len(), 5);
        assert!(e.history_bytes() <= limits.max_bytes);
    }

    #[test]
    fn a_new_change_clears_redo_and_saved_state_tracks_undo() {
        let mut e = humanoid();
        let knee = dof(&e, "knee_l.angle");
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.3,
            clamp: true,
        })
        .ok();
        e.mark_saved(Some("x.ossa".into()));
        assert!(!e.is_modified());
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.4,
            clamp: true,
        })
        .ok();
        assert!(e.is_modified());
        e.undo();
        assert!(!e.is_modified(), "back at the saved state");
        e.undo();
        assert!(e.is_modified());
        e.redo();
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.9,
            clamp: true,
        })
        .ok();
        assert_eq!(e.redo_len(), 0);
        assert!(e.is_modified());
    }

    #[test]
    fn quaternion_components_stay_unit_and_pins_toggle() {
        let mut e = Editor::new(Document::new("tentacle", rigs::tentacle()), None);
        let qx = dof(&e, "seg03.qx");
        e.apply(EditCommand::SetCoordinate {
            dof: qx,
            value: 0.3,
            clamp: false,
        })
        .ok();
        let r = e.document().skeleton.layout().bone_dofs(3);
        let n: f64 = e.document().pose[r].iter().map(|c| c * c).sum();
        assert!((n - 1.0).abs() < 1e-12);
        e.apply(EditCommand::TogglePin { bone: 12 }).ok();
        assert_eq!(e.document().pins, vec![12]);
        e.apply(EditCommand::TogglePin { bone: 12 }).ok();
        assert!(e.document().pins.is_empty());
        e.undo();
        assert_eq!(e.document().pins, vec![12]);
        assert_eq!(
            e.apply(EditCommand::TogglePin { bone: 99 }),
            Err(EditError::NoSuchBone(99))
        );
        assert_eq!(e.apply(EditCommand::ResetBone { bone: 3 }), Ok(true));
        assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
    }
}
