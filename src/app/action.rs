//! What panels and the viewport ask the editor to do. They draw from read-only state and return
//! [`Action`]s; the app applies them after the panels ran, in one place
//! ([`crate::app::OssaApp::handle`]), so that document changes all go through
//! [`crate::model::edit::Editor::apply`].

use std::path::PathBuf;

use crate::model::edit::EditCommand;
use crate::model::rigs::Rig;

/// One request from the UI.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Change the document (undoable).
    Edit(EditCommand),
    /// A drag begins: the edits until [`Action::EndGesture`] form one undo step with this label.
    BeginGesture(String),
    /// The drag ended (the app also ends a gesture when no pointer button is down any more).
    EndGesture,
    /// Select a bone (`None`: deselect). Scrolls the coordinates panel to it.
    Select(Option<usize>),
    /// Select a bone from inside the coordinates panel: highlights it without scrolling (the
    /// user is already looking at it, maybe dragging one of its sliders).
    SelectInPlace(Option<usize>),
    /// The pointer is over this coordinate's row this frame: I / Alt+I key only it.
    HoverCoordinate(usize),
    /// Undo the last step.
    Undo,
    /// Redo the last undone step.
    Redo,
    /// Replace the document by a built-in rig (asks first if there are unsaved changes).
    NewDocument(Rig),
    /// Show the open dialog (or the path field when no dialog can be shown).
    ShowOpenDialog,
    /// Open this file (`.ossa`, or any spec [`crate::io::load_document`] takes).
    Open(String),
    /// Save to the document's file (Save As when it has none).
    Save,
    /// Show the save dialog (or the path field).
    ShowSaveDialog,
    /// Save to this path and make it the document's file.
    SaveAs(PathBuf),
    /// Show the export dialog (or the path field).
    ShowExportDialog,
    /// Export the skeleton, meshes and clip to this `.glb`/`.gltf`/`.bvh` path.
    Export(PathBuf),
    /// Copy the pose q to the clipboard as pose JSON.
    CopyPose,
    /// Show the paste-pose window.
    ShowPastePose,
    /// Apply a pose JSON text (`{"dofs": {...}}`) to the current pose.
    PastePose(String),
    /// Reset the selected bone to its rest coordinates.
    ResetSelectedBone,
    /// Show a message to the user.
    Notify(super::panels::notifications::Level, String),
    /// Show or hide the keyboard shortcuts window.
    ToggleShortcutsHelp,
    /// Quit (asks about unsaved changes first).
    Quit,
    /// Load the autosaved work found at start-up.
    Recover,
    /// Delete the autosaved work found at start-up.
    DiscardRecovery,
}
