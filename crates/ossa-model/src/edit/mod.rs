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
//!
//! The editor also knows which coordinates the user changed since they were last keyed
//! ([`Editor::changed_since_key`]), and can hold the document's pins through every pose edit
//! ([`Editor::set_hold_pins`], [`PinHold`]).
//!
//! [`Document`]: crate::document::Document

mod bytes;
mod changes;
mod command;
mod history;
mod layer;
#[cfg(test)]
mod layer_tests;
mod pins;
mod snapshot;
#[cfg(test)]
mod tests;

pub use command::{EditCommand, EditError, Scope, chart_name};
pub use history::{Editor, HistoryLimits};
pub use layer::{LayerEdit, LayerEditError};
pub use pins::{PinHold, PinHoldReport};
