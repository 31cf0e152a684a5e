//! Every user intent of the editor as one value of one enum, [`Command`] (rerun's `UICommand`):
//! menu items, shortcuts, toolbar buttons, panel clicks, timeline and viewport actions,
//! preference toggles, dialog answers and document edits. Menus, keys and buttons all create the
//! same values; the app handles them in one place, `OssaApp::handle`
//! (`src/app/command_handling.rs`), after the panels have drawn.
//!
//! A command knows its [`label`](Command::label) (menu or button text), its
//! [`tooltip`](Command::tooltip) (the line the keyboard-shortcuts window shows), its
//! [`shortcuts`](Command::shortcuts) (from the one table, [`crate::app::shortcuts::SHORTCUTS`]) and
//! whether it [`is_enabled`](Command::is_enabled) in a [`CommandContext`].

use std::path::PathBuf;

use eframe::egui;

use super::camera::StandardView;
use super::panels::notifications::Level;
use super::shortcuts::{SHORTCUTS, Shortcut};
use super::viewport::transform_modal::{ModalKey, TransformMode};
use crate::model::edit::EditCommand;
use crate::model::rigs::Rig;

/// One request from the user (or from a panel on the user's behalf).
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    // ---- Files -------------------------------------------------------------------------------
    /// File → New: a new document from the built-in rig of this name (Ctrl+N: the humanoid).
    NewDocument(Rig),
    /// File → Open…: the open dialog (or the path field when no dialog can be shown).
    ShowOpenDialog,
    /// Open this file (`.ossa`, or any spec [`crate::io::load_document`] takes).
    Open(String),
    /// Open a file from its name and contents (the browser: picked, dropped or fetched files).
    OpenBytes {
        /// The file's name; its extension says the format.
        name: String,
        /// The file's contents.
        bytes: std::sync::Arc<[u8]>,
    },
    /// File → Save: to the document's project file (the save dialog when it has none).
    Save,
    /// File → Save as…: the save dialog (or the path field).
    ShowSaveDialog,
    /// Save to this path and make it the document's file.
    SaveAs(PathBuf),
    /// File → Export glTF / BVH…: the export dialog (or the path field).
    ShowExportDialog,
    /// Export the skeleton, meshes and clip to this `.glb`/`.gltf`/`.bvh` path.
    Export(PathBuf),
    /// File → Quit (asks about unsaved changes first).
    Quit,
    /// "Save changes before closing?" answered Save: save, then close.
    SaveAndClose,
    /// "Save changes before closing?" answered Don't save: close without saving.
    CloseWithoutSaving,
    /// "Save changes before closing?" answered Cancel: keep editing.
    CancelClose,
    /// Load the autosaved work found at start-up.
    Recover,
    /// Delete the autosaved work found at start-up.
    DiscardRecovery,
    /// Decide about the autosaved work at the next start (the file stays).
    RecoverLater,

    // ---- Edits -------------------------------------------------------------------------------
    /// Edit → Undo.
    Undo,
    /// Edit → Redo.
    Redo,
    /// Edit → Copy pose: the pose q to the clipboard as pose JSON.
    CopyPose,
    /// Edit → Paste pose…: the paste-pose window.
    ShowPastePose,
    /// Apply a pose JSON text (`{"dofs": {...}}`) to the current pose.
    PastePose(String),
    /// Edit → Reset pose: every coordinate to rest.
    ResetPose,
    /// Edit → Reset selected bone: the selected bone's coordinates to rest.
    ResetSelectedBone,
    /// Change the document (undoable).
    Edit(EditCommand),
    /// A drag begins: the edits until [`Command::EndGesture`] form one undo step with this label.
    BeginGesture(String),
    /// The drag ended (the app also ends a gesture when no pointer button is down any more).
    EndGesture,

    // ---- Selection ---------------------------------------------------------------------------
    /// Select a bone (`None`: deselect). Scrolls the coordinates panel to it.
    Select(Option<usize>),
    /// Select a bone from inside the coordinates panel: highlights it without scrolling (the
    /// user is already looking at it, maybe dragging one of its sliders).
    SelectInPlace(Option<usize>),
    /// Shift-click: add the bone to the selection (making it active), or remove it.
    ToggleSelect(usize),
    /// Box select: these bones (`add`: besides those already selected).
    SelectBones {
        /// The bones in the box.
        bones: Vec<usize>,
        /// Keep the bones already selected (Shift).
        add: bool,
    },
    /// Select the parent of the selected bone.
    SelectParent,
    /// Select the first child of the selected bone (the first bone when none is selected).
    SelectChild,
    /// Escape: close the topmost window (path field, paste pose, shortcuts), else deselect.
    Deselect,
    /// The pointer is over this coordinate's row this frame: I / Alt+I key only it.
    HoverCoordinate(usize),

    // ---- Panels and preferences --------------------------------------------------------------
    /// Show or hide the bone tree.
    ToggleBoneTree,
    /// Show or hide the coordinates panel.
    ToggleCoordinates,
    /// Show or hide the timeline and curves.
    ToggleTimeline,
    /// Show or hide the status bar.
    ToggleStatusBar,
    /// Show or hide the hint line in the viewport (how to pose, select, find the keys).
    ToggleViewportHint,
    /// Show only the selected bone's coordinates, or all.
    ToggleOnlySelected,
    /// Clamp edits to the joint limits, or not.
    ToggleEnforceLimits,
    /// Put the keyboard focus into the coordinates filter (showing the panel).
    FocusFilter,
    /// Help → Keyboard shortcuts: show or hide the window.
    ShowShortcuts,

    // ---- Viewport ----------------------------------------------------------------------------
    /// Look along one of the six axes (Blender's numpad).
    SetView(StandardView),
    /// Toggle perspective / orthographic.
    ToggleProjection,
    /// Frame the selected bone (the whole rig when none is selected).
    FrameSelected,
    /// Frame the whole rig and the shown meshes.
    FrameAll,
    /// Pin or unpin the selected bone (IK holds it).
    TogglePin,
    /// R / G over the viewport: start a modal rotate or grab of the selected bones.
    StartTransform(TransformMode),
    /// A key of the running modal transform (axis, typed value, confirm, cancel).
    TransformKey(ModalKey),
    /// The cursor moved during a modal transform: apply the pose it asks for.
    TransformFollow,
    /// S: says that bones have no scale.
    ScaleBones,

    // ---- IK layer and pose library -------------------------------------------------------------
    /// Hold the end of the selected bone's limb where it is (two-bone IK with its pole) while
    /// the clip plays.
    HoldSelectedLimb,
    /// Write the IK layer's result into keys over frames `first..=last` (`None`: the clip's ends).
    BakeIk {
        /// First frame (`None`: 0).
        first: Option<i64>,
        /// Last frame (`None`: the clip's last).
        last: Option<i64>,
    },
    /// Show or hide the pose library window.
    TogglePoseLibrary,
    /// Save the current pose (or the selected bone's limb and below, `selected_only`) as `name`.
    SavePose {
        /// The library name.
        name: String,
        /// Save only the selected bone and the bones below it.
        selected_only: bool,
    },
    /// Blend the library pose `name` in by `factor` (0–1), mirrored or not, on every bone it
    /// holds or only on the selected bone and the bones below it.
    ApplyPose {
        /// The library name.
        name: String,
        /// Blend factor, 0–1.
        factor: f64,
        /// Apply left ↔ right mirrored.
        mirrored: bool,
        /// Only the selected bone and the bones below it.
        selected_only: bool,
    },
    /// Remove the library pose `name`.
    DeletePose(String),

    // ---- Timeline ----------------------------------------------------------------------------
    /// Play or pause the animation.
    PlayPause,
    /// One frame forward.
    NextFrame,
    /// One frame back.
    PreviousFrame,
    /// Jump to the next key (of the selected bone, else of any coordinate).
    NextKey,
    /// Jump to the previous key.
    PreviousKey,
    /// Go to the start of the clip.
    GoToStart,
    /// Go to the end of the clip.
    GoToEnd,
    /// Move the current time here (asks first when the pose has unkeyed changes).
    SetTime(f64),
    /// Insert a key: the hovered coordinate, else the selected bone, else every bone.
    InsertKey,
    /// Delete the keys at the current time (hovered coordinate, else selected bone, else all).
    DeleteKey,
    /// Ctrl+C: copy the keys selected in the dope sheet or the curve editor (whichever shows).
    CopyKeys,
    /// Ctrl+V: paste the copied keys at the current frame, keeping their relative timing.
    PasteKeys,
    /// Delete: delete the foot plant selected on the timeline, dope sheet or Mocap tab.
    DeleteSelectedPlant,

    // ---- Rotation lab ------------------------------------------------------------------------
    /// View → Rotation lab: show or hide the lab workspace.
    ToggleLab,
    /// Start this lesson (a built-in id or a lesson file) at step 1, opening the lab.
    OpenLesson(String),
    /// The lesson's next step.
    LessonNext,
    /// The lesson's previous step.
    LessonPrevious,
    /// Back to the lesson's first step, nothing done, step 1 set up.
    LessonReset,
    /// Put the lab in the state the lesson's step starts from.
    LessonSetUp,
    /// "Done": the shown step asks only to look or discuss.
    LessonDone,
    /// Stop the lesson.
    CloseLesson,
    /// Projector mode: scale the whole interface by this factor (1 = normal).
    SetUiScale(f32),
    /// Projector mode: high-contrast colors, or the normal dark theme.
    ToggleHighContrast,

    // ---- Messages ----------------------------------------------------------------------------
    /// Show a message to the user.
    Notify(Level, String),
    /// Show a message in the status line (what the last key or drag did, or why it could not).
    Status(String),
}

/// What decides whether a command can run now (see [`Command::is_enabled`]).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct CommandContext {
    /// There is a step to undo.
    pub can_undo: bool,
    /// There is a step to redo.
    pub can_redo: bool,
    /// A bone is selected.
    pub has_selection: bool,
}

impl Command {
    /// The label and tooltip of a rotation-lab command (`None` for the others).
    fn lab_texts(&self) -> Option<(&'static str, &'static str)> {
        Some(match self {
            Command::ToggleLab => (
                "Rotation lab",
                "Show or hide the rotation lab (gimbal rings, representations, interpolation, algebra, lessons)",
            ),
            Command::OpenLesson(_) => ("Start lesson", "Start lesson"),
            Command::LessonNext => ("Next step", "Go to the lesson's next step"),
            Command::LessonPrevious => ("Previous step", "Go to the lesson's previous step"),
            Command::LessonReset => ("Restart lesson", "Restart the lesson from step 1"),
            Command::LessonSetUp => ("Set up", "Set the lab up for this step"),
            Command::LessonDone => ("Done", "Mark this step done"),
            Command::CloseLesson => ("Close lesson", "Close lesson"),
            Command::SetUiScale(_) => ("Interface scale", "Interface scale"),
            Command::ToggleHighContrast => ("High contrast", "High-contrast colors for projectors"),
            _ => return None,
        })
    }

    /// The text of the command's menu entry or button.
    pub fn label(&self) -> &'static str {
        match self {
            Command::NewDocument(rig) => rig.name(),
            Command::ShowOpenDialog => "Open…",
            Command::Open(_) | Command::OpenBytes { .. } => "Open",
            Command::Save | Command::SaveAndClose => "Save",
            Command::ShowSaveDialog => "Save as…",
            Command::SaveAs(_) => "Save as",
            Command::ShowExportDialog => "Export glTF / BVH…",
            Command::Export(_) => "Export",
            Command::Quit => "Quit",
            Command::CloseWithoutSaving => "Don't save",
            Command::CancelClose => "Cancel",
            Command::Recover => "Recover",
            Command::DiscardRecovery => "Discard",
            Command::RecoverLater => "Later",
            Command::Undo => "Undo",
            Command::Redo => "Redo",
            Command::CopyPose => "Copy pose",
            Command::ShowPastePose => "Paste pose…",
            Command::PastePose(_) => "Apply",
            Command::ResetPose => "Reset pose",
            Command::ResetSelectedBone => "Reset selected bone",
            Command::Edit(_) => "Edit",
            Command::BeginGesture(_) | Command::EndGesture => "Drag",
            Command::Select(_) | Command::SelectInPlace(_) => "Select",
            Command::ToggleSelect(_) | Command::SelectBones { .. } => "Select",
            Command::SelectParent => "Select parent",
            Command::SelectChild => "Select child",
            Command::Deselect => "Deselect",
            Command::HoverCoordinate(_) => "Hover",
            Command::ToggleBoneTree => "Bone tree",
            Command::ToggleCoordinates => "Coordinates",
            Command::ToggleTimeline => "Timeline and curves",
            Command::ToggleStatusBar => "Status bar",
            Command::ToggleViewportHint => "Viewport hint",
            Command::ToggleOnlySelected => "Coordinates of the selected bone only",
            Command::ToggleEnforceLimits => "Enforce joint limits",
            Command::FocusFilter => "Find",
            Command::ShowShortcuts => "Keyboard shortcuts",
            Command::SetView(view) => view_label(*view),
            Command::ToggleProjection => "Orthographic",
            Command::FrameSelected => "Frame selected",
            Command::FrameAll => "Frame all",
            Command::TogglePin => "Pin selected bone",
            Command::HoldSelectedLimb => "Hold limb",
            Command::BakeIk { .. } => "Bake IK",
            Command::TogglePoseLibrary => "Pose library",
            Command::SavePose { .. } => "Save pose",
            Command::ApplyPose { .. } => "Apply",
            Command::DeletePose(_) => "Delete",

            Command::StartTransform(TransformMode::Rotate) => "Rotate",
            Command::StartTransform(TransformMode::Grab) => "Grab",
            Command::TransformKey(_) | Command::TransformFollow => "Transform",
            Command::ScaleBones => "Scale",
            Command::PlayPause => "Play",
            Command::NextFrame => ">",
            Command::PreviousFrame => "<",
            Command::NextKey => "key>",
            Command::PreviousKey => "<key",
            Command::GoToStart => "|<",
            Command::GoToEnd => ">|",
            Command::SetTime(_) => "Set time",
            Command::InsertKey => "Key",
            Command::DeleteKey => "Unkey",
            Command::DeleteSelectedPlant => "Delete plant",

            Command::CopyKeys => "Copy keys",
            Command::PasteKeys => "Paste keys",
            Command::Notify(..) => "Notify",
            Command::Status(_) => "Status",
            // The rotation lab's commands (their texts are kept together).
            lab => lab.lab_texts().map_or("", |(label, _)| label),
        }
    }

    /// One line saying what the command does (hover text; the keyboard-shortcuts window lists
    /// it beside the keys).
    pub fn tooltip(&self) -> &'static str {
        if let Some((_, tooltip)) = self.lab_texts() {
            return tooltip;
        }
        match self {
            Command::NewDocument(_) => "New document from a built-in rig",
            Command::ShowOpenDialog => "Open a file",
            Command::Save => "Save",
            Command::ShowSaveDialog => "Save as a new file",
            Command::ShowExportDialog => "Export the skeleton, meshes and clip to glTF or BVH",
            Command::Quit => "Quit",
            Command::Undo => "Undo",
            Command::Redo => "Redo",
            Command::CopyPose => "Copy the pose q as JSON",
            Command::ShowPastePose => "Paste a pose (JSON)",
            Command::ResetPose => "Reset the whole pose to rest",
            Command::ResetSelectedBone => "Reset the selected bone to rest",
            Command::SelectParent => "Select the parent bone",
            Command::SelectChild => "Select the first child bone",
            Command::Deselect => "Deselect / close the dialog",
            Command::ToggleBoneTree => "Show or hide the bone tree",
            Command::ToggleCoordinates => "Show or hide the coordinates panel",
            Command::ToggleTimeline => "Show or hide the timeline and curves",
            Command::ToggleStatusBar => "Show or hide the status bar",
            Command::ToggleViewportHint => "Show or hide the hint line at the foot of the viewport",
            Command::ToggleOnlySelected => "Show only the selected bone's coordinates",
            Command::ToggleEnforceLimits => {
                "Clamp edits to the joint limits (the red part of a slider is outside them)"
            }
            Command::FocusFilter => "Find a bone or coordinate",
            Command::ShowShortcuts => "Show the keyboard shortcuts",
            Command::SetView(view) => view_tooltip(*view),
            Command::ToggleProjection => "Toggle perspective / orthographic",
            Command::FrameSelected => "Frame the selected bone",
            Command::FrameAll => "Frame the whole rig",
            Command::TogglePin => "Pin or unpin the selected bone",
            Command::HoldSelectedLimb => {
                "Hold the selected limb's hand or foot where it is while the clip plays (two-bone IK, its pole)"
            }
            Command::BakeIk { .. } => "Write what the IK layer shows into keys, one per frame",
            Command::TogglePoseLibrary => "Show or hide the pose library",

            Command::StartTransform(TransformMode::Rotate) => {
                "Rotate the selected bones about their joints with the mouse (X Y Z: axis, type \
                 degrees, Enter confirms, Esc cancels)"
            }
            Command::StartTransform(TransformMode::Grab) => {
                "Move the selected root or slider bones with the mouse (X Y Z: axis, type meters, \
                 Enter confirms, Esc cancels)"
            }
            Command::ScaleBones => "Scale: ossa's bones are rigid, so S only says so",
            Command::PlayPause => "Play / pause the animation",
            Command::NextFrame => "Next frame",
            Command::PreviousFrame => "Previous frame",
            Command::NextKey => "Jump to the next key",
            Command::PreviousKey => "Jump to the previous key",
            Command::GoToStart => "Go to the start",
            Command::GoToEnd => "Go to the end",
            Command::InsertKey => {
                "Insert a key: the slider under the pointer, else the selected bone and every coordinate \
                 changed since its last key (all bones when none is selected)"
            }
            Command::DeleteKey => {
                "Delete the key at the current time: the slider under the pointer, else the selected bone"
            }

            Command::CopyKeys => {
                "Copy the keys selected in the dope sheet or curve editor (click, Shift-click, drag a box)"
            }
            Command::PasteKeys => {
                "Paste the copied keys at the current frame (relative timing kept)"
            }
            Command::DeleteSelectedPlant => {
                "Delete the selected foot plant (timeline, dope sheet or Mocap tab)"
            }
            other => other.label(),
        }
    }

    /// The key bindings of this command, from the one table.
    pub fn shortcuts(&self) -> impl Iterator<Item = &'static Shortcut> + '_ {
        SHORTCUTS.iter().filter(move |s| s.command == *self)
    }

    /// The first key binding as menus show it (`"Ctrl+Z"`), or an empty string.
    pub fn keys_text(&self, ctx: &egui::Context) -> String {
        self.shortcuts()
            .next()
            .map(|s| s.text(ctx))
            .unwrap_or_default()
    }

    /// Whether the command can run in `ctx` (menu entries and buttons are greyed out otherwise).
    /// Keys are not filtered by it: Ctrl+Z with nothing to undo says so.
    pub fn is_enabled(&self, ctx: &CommandContext) -> bool {
        match self {
            Command::Undo => ctx.can_undo,
            Command::Redo => ctx.can_redo,
            Command::ResetSelectedBone | Command::TogglePin | Command::HoldSelectedLimb => {
                ctx.has_selection
            }
            _ => true,
        }
    }

    /// Whether handling the command may change what is drawn (hover reports, which come every
    /// frame the pointer rests on a row, do not).
    pub fn changes_something(&self) -> bool {
        !matches!(self, Command::HoverCoordinate(_))
    }

    /// Whether the timeline handles the command (it acts only while the timeline is shown).
    pub fn is_timeline(&self) -> bool {
        matches!(
            self,
            Command::PlayPause
                | Command::NextFrame
                | Command::PreviousFrame
                | Command::NextKey
                | Command::PreviousKey
                | Command::GoToStart
                | Command::GoToEnd
                | Command::SetTime(_)
                | Command::InsertKey
                | Command::DeleteKey
        )
    }
}

/// The menu text of a standard view.
fn view_label(view: StandardView) -> &'static str {
    match view {
        StandardView::Front => "Front",
        StandardView::Back => "Back",
        StandardView::Right => "Right",
        StandardView::Left => "Left",
        StandardView::Top => "Top",
        StandardView::Bottom => "Bottom",
    }
}

/// The help line of a standard view.
fn view_tooltip(view: StandardView) -> &'static str {
    match view {
        StandardView::Front => "Front view",
        StandardView::Back => "Back view",
        StandardView::Right => "Right view",
        StandardView::Left => "Left view",
        StandardView::Top => "Top view",
        StandardView::Bottom => "Bottom view",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undo_redo_and_bone_commands_follow_the_context() {
        let none = CommandContext::default();
        assert!(!Command::Undo.is_enabled(&none));
        assert!(!Command::Redo.is_enabled(&none));
        assert!(!Command::TogglePin.is_enabled(&none));
        assert!(Command::ResetPose.is_enabled(&none));
        let all = CommandContext {
            can_undo: true,
            can_redo: true,
            has_selection: true,
        };
        assert!(Command::Undo.is_enabled(&all) && Command::ResetSelectedBone.is_enabled(&all));
    }

    #[test]
    fn every_command_with_a_key_has_its_own_help_line() {
        for s in SHORTCUTS {
            assert!(!s.command.tooltip().is_empty(), "{:?}", s.command);
            assert_eq!(
                s.command.shortcuts().next().map(|f| f.command.clone()),
                Some(s.command.clone())
            );
        }
        assert!(Command::FrameAll.shortcuts().count() == 1);
        assert!(
            Command::FrameSelected.shortcuts().count() == 2,
            "Numpad . and F"
        );
    }
}
