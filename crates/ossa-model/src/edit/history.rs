//! The undo history: [`Editor`] owns the document, applies commands, groups a gesture's commands
//! into one step, and keeps the steps within a count and a byte budget.

use std::collections::VecDeque;
use std::path::PathBuf;

use super::changes::Changes;
use super::command::{EditCommand, EditError, Scope, apply};
use super::layer::LayerRun;
use super::pins::{PinHold, PinHoldReport};
use super::snapshot::Snapshot;
use crate::animation::AnimationEdit;
use crate::document::Document;
use crate::ik::{LayerError, LayerReport};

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
    /// Coordinates changed since their last key or the last change of time.
    changes: Changes,
    /// The pose before the command being applied (scratch).
    pose_before: Vec<f64>,
    /// Holds the pins through pose edits, when on.
    hold: Option<Box<PinHold>>,
    /// Shows the IK layer on top of the animation after a change of time.
    layer: Box<LayerRun>,
}

impl Editor {
    /// An editor on `document` (saved in `file`, if any), with an empty history and default limits.
    pub fn new(document: Document, file: Option<PathBuf>) -> Editor {
        Editor::with_limits(document, file, HistoryLimits::default())
    }

    /// An editor with explicit history bounds.
    pub fn with_limits(document: Document, file: Option<PathBuf>, limits: HistoryLimits) -> Editor {
        let mut changes = Changes::default();
        changes.reset(document.pose.len());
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
            changes,
            pose_before: Vec::new(),
            hold: None,
            layer: Box::default(),
        }
    }

    /// The pose under the IK layer: what the document would show without it (q(t) on the
    /// animated coordinates), or the document's pose when the layer is not showing.
    pub fn pose_under_layer(&self) -> &[f64] {
        self.layer
            .base()
            .filter(|b| b.len() == self.document.pose.len())
            .unwrap_or(&self.document.pose)
    }

    /// What the IK layer did at the last change of time (`None` when it has no active target).
    pub fn layer_report(&self) -> Option<&Result<LayerReport, LayerError>> {
        self.layer.report()
    }

    /// Turns holding the pins on or off: when on, every pose edit is followed by a solve that
    /// keeps the pinned bones where they were when the step (or gesture) began, moving only
    /// joints whose coordinates the step did not set ([`PinHold`]).
    pub fn set_hold_pins(&mut self, on: bool) {
        if on != self.hold.is_some() {
            self.hold = on.then(Box::default);
        }
    }

    /// Whether pose edits hold the pins ([`Editor::set_hold_pins`]).
    pub fn holds_pins(&self) -> bool {
        self.hold.is_some()
    }

    /// What holding the pins did in the last pose edit (`None` when holding is off).
    pub fn pin_hold_report(&self) -> Option<&PinHoldReport> {
        self.hold.as_deref().map(PinHold::report)
    }

    /// The coordinates pose edits changed since they were last keyed or the time last changed
    /// (every coordinate an IK drag, a gizmo, a slider, a paste or a pin hold moved), ascending:
    /// what keying must include besides the selection.
    pub fn changed_since_key(&self) -> impl Iterator<Item = usize> + '_ {
        self.changes.dofs()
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
            return self.apply_transient(command);
        }
        if !matches!(
            scope,
            Scope::Pose | Scope::Pins | Scope::Library | Scope::Animation
        ) {
            self.layer.invalidate();
        }
        let mut before = Snapshot::default();
        let label = match &mut self.gesture {
            Some(gesture) => {
                gesture.before.capture(&self.document, &self.file, scope);
                None
            }
            None => {
                before.capture(&self.document, &self.file, scope);
                Some(command.label(&self.document))
            }
        };
        let changed = self.apply_tracked(command, scope)?;
        if changed {
            self.revision += 1;
            match (&mut self.gesture, label) {
                (Some(gesture), _) => gesture.changed = true,
                (None, Some(label)) => self.push_step(label, before),
                (None, None) => {}
            }
        }
        Ok(changed)
    }

    /// Applies a change of time (or of what the timeline shows), then the IK layer on top of the
    /// shown q(t).
    fn apply_transient(&mut self, command: EditCommand) -> Result<bool, EditError> {
        let time = self.document.time;
        self.pose_before.clear();
        self.pose_before.extend_from_slice(&self.document.pose);
        self.layer.before_show(&mut self.document);
        let result = apply(&mut self.document, &mut self.file, command);
        self.layer.after_show(&mut self.document);
        let changed = result? || self.document.pose != self.pose_before;
        if self.document.time != time {
            self.changes.reset(self.document.pose.len());
        }
        self.revision += u64::from(changed);
        Ok(changed)
    }

    /// Applies `command`, then holds the pins (pose edits, when on) and records which
    /// coordinates changed or were keyed.
    fn apply_tracked(&mut self, command: EditCommand, scope: Scope) -> Result<bool, EditError> {
        let keyed = match &command {
            EditCommand::Animation(AnimationEdit::InsertKeys { dofs, .. }) => Some(dofs.clone()),
            _ => None,
        };
        if scope == Scope::Pose {
            self.pose_before.clear();
            self.pose_before.extend_from_slice(&self.document.pose);
            if let Some(hold) = &mut self.hold {
                hold.anchor(&self.document);
            }
            self.layer.note_places(&self.document);
        }
        if scope == Scope::Animation && keyed.is_none() {
            // A key edit resamples q(t) under the layer; it runs again after it.
            self.layer.before_show(&mut self.document);
        }
        let result = apply(&mut self.document, &mut self.file, command);
        let mut changed = false;
        match scope {
            Scope::Pose => {
                if let Some(hold) = &mut self.hold {
                    if result.is_ok() {
                        hold.mark_set(&self.document, &self.pose_before);
                        changed = hold.hold(&mut self.document);
                    }
                    if self.gesture.is_none() {
                        hold.release();
                    }
                }
                self.layer.follow_moved(&mut self.document);
                // The coordinates the edit set go into the layer's base; it shows over it again.
                self.layer.after_edit(&mut self.document, &self.pose_before);
                self.changes.mark(&self.pose_before, &self.document.pose);
            }
            Scope::Rig | Scope::Document => self.changes.reset(self.document.pose.len()),
            Scope::Pins => {
                if result.is_ok() {
                    self.layer.reshow(&mut self.document);
                }
            }
            Scope::Animation => match &keyed {
                Some(dofs) => self.layer.keyed(&mut self.document, dofs),
                None => self.layer.after_show(&mut self.document),
            },
            Scope::Library | Scope::Plants | Scope::Transient => {}
        }
        let changed = result? || changed;
        if let Some(dofs) = keyed {
            self.changes.keyed(&dofs);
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
        if let Some(hold) = &mut self.hold {
            hold.release();
        }
        if let Some(gesture) = self.gesture.take()
            && gesture.changed
        {
            self.push_step(gesture.label, gesture.before);
        }
    }

    /// Cancels the gesture in progress: the document goes back to how it was when the gesture
    /// began, and no undo step is made (Esc in a modal transform). Returns whether there was one.
    pub fn cancel_gesture(&mut self) -> bool {
        if let Some(hold) = &mut self.hold {
            hold.release();
        }
        let Some(gesture) = self.gesture.take() else {
            return false;
        };
        self.layer.invalidate();
        if gesture.changed {
            self.pose_before.clear();
            self.pose_before.extend_from_slice(&self.document.pose);
            gesture.before.restore(&mut self.document, &mut self.file);
            self.changes.mark(&self.pose_before, &self.document.pose);
            self.revision += 1;
        }
        true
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
        self.pose_before.clear();
        self.pose_before.extend_from_slice(&self.document.pose);
        self.layer.invalidate();
        self.layer.note_places(&self.document);
        step.before.restore(&mut self.document, &mut self.file);
        self.layer.follow_moved(&mut self.document);
        self.changes.mark(&self.pose_before, &self.document.pose);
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
        self.pose_before.clear();
        self.pose_before.extend_from_slice(&self.document.pose);
        self.layer.invalidate();
        self.layer.note_places(&self.document);
        step.after.restore(&mut self.document, &mut self.file);
        self.layer.follow_moved(&mut self.document);
        self.changes.mark(&self.pose_before, &self.document.pose);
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
