//! The undo history: [`Editor`] owns the document, applies commands, groups a gesture's commands
//! into one step, and keeps the steps within a count and a byte budget.

use std::collections::VecDeque;
use std::path::PathBuf;

use super::command::{EditCommand, EditError, Scope, apply};
use super::snapshot::Snapshot;
use crate::document::Document;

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
