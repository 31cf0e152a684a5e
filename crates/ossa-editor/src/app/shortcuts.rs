//! Every keyboard shortcut of the editor, in one table: the single source of truth for the
//! menus, the Help → Keyboard shortcuts window (F1), the clash test and the key reader
//! ([`crate::app::keys`], the only code that turns key presses into [`Command`]s).
//!
//! **Other engineers:** add new keys *here*, never as raw `Key` checks elsewhere;
//! `tests/ui_shortcuts.rs` fails if two entries clash.
//!
//! egui reports numpad digits as the plain digit keys, so "Numpad 1" and the row key `1` are the
//! same shortcut here (the table lists the numpad as the intended key).

use eframe::egui;

use eframe::egui::{Key, KeyboardShortcut, Modifiers};

use super::camera::StandardView;
pub use super::command::Command;
use super::viewport::transform_modal::TransformMode;
use crate::model::rigs::Rig;

/// Where the help window lists a shortcut (and, for [`Section::Editor`], which keys a modal
/// question blocks).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Section {
    /// The application shell (menus, files, undo, panels).
    Editor,
    /// The 3D viewport (camera, pins).
    Viewport,
    /// The timeline and curve editor (playback, keys).
    Timeline,
}

/// One key binding.
#[derive(Clone, Debug, PartialEq)]
pub struct Shortcut {
    /// What it does.
    pub command: Command,
    /// The keys.
    pub keys: KeyboardShortcut,
    /// Where the help window lists it.
    pub section: Section,
    /// The key as the help window names it when egui's name is not the physical key
    /// (`"Numpad 1"`); `None` uses egui's formatting.
    pub key_name: Option<&'static str>,
    /// Whether the shortcut also fires while a text field has the keyboard focus.
    pub while_typing: bool,
}

const fn sc(command: Command, modifiers: Modifiers, key: Key, section: Section) -> Shortcut {
    Shortcut {
        command,
        keys: KeyboardShortcut::new(modifiers, key),
        section,
        key_name: None,
        while_typing: false,
    }
}

const fn editor(command: Command, modifiers: Modifiers, key: Key) -> Shortcut {
    sc(command, modifiers, key, Section::Editor)
}

const fn timeline(command: Command, modifiers: Modifiers, key: Key) -> Shortcut {
    sc(command, modifiers, key, Section::Timeline)
}

const fn numpad(command: Command, modifiers: Modifiers, key: Key, name: &'static str) -> Shortcut {
    let mut s = sc(command, modifiers, key, Section::Viewport);
    s.key_name = Some(name);
    s
}

const fn typing(mut s: Shortcut) -> Shortcut {
    s.while_typing = true;
    s
}

const CMD: Modifiers = Modifiers::COMMAND;
const CMD_SHIFT: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);
const NONE: Modifiers = Modifiers::NONE;
const ALT: Modifiers = Modifiers::ALT;

/// The table: every shortcut of the editor. More specific modifier sets come first only for
/// readability; matching is exact (Ctrl+Z never fires for Ctrl+Shift+Z).
pub static SHORTCUTS: &[Shortcut] = &[
    typing(editor(Command::NewDocument(Rig::Humanoid), CMD, Key::N)),
    typing(editor(Command::ShowOpenDialog, CMD, Key::O)),
    typing(editor(Command::Save, CMD, Key::S)),
    typing(editor(Command::ShowSaveDialog, CMD_SHIFT, Key::S)),
    typing(editor(Command::Quit, CMD, Key::Q)),
    editor(Command::Undo, CMD, Key::Z),
    editor(Command::Redo, CMD_SHIFT, Key::Z),
    editor(Command::Redo, CMD, Key::Y),
    editor(Command::CopyPose, CMD_SHIFT, Key::C),
    editor(Command::ShowPastePose, CMD_SHIFT, Key::V),
    editor(Command::ResetSelectedBone, ALT, Key::R),
    editor(Command::ResetPose, ALT.plus(Modifiers::SHIFT), Key::R),
    typing(editor(Command::Deselect, NONE, Key::Escape)),
    editor(Command::SelectParent, NONE, Key::PageUp),
    editor(Command::SelectChild, NONE, Key::PageDown),
    editor(Command::ToggleBoneTree, NONE, Key::T),
    editor(Command::ToggleCoordinates, NONE, Key::N),
    typing(editor(Command::FocusFilter, CMD, Key::F)),
    typing(editor(Command::ShowShortcuts, NONE, Key::F1)),
    editor(Command::ToggleLab, CMD, Key::L),
    editor(Command::LessonNext, ALT, Key::ArrowRight),
    editor(Command::LessonPrevious, ALT, Key::ArrowLeft),
    editor(Command::LessonSetUp, ALT, Key::Enter),
    editor(Command::LessonReset, ALT, Key::Backspace),
    numpad(
        Command::SetView(StandardView::Front),
        NONE,
        Key::Num1,
        "Numpad 1",
    ),
    numpad(
        Command::SetView(StandardView::Back),
        CMD,
        Key::Num1,
        "Ctrl+Numpad 1",
    ),
    numpad(
        Command::SetView(StandardView::Right),
        NONE,
        Key::Num3,
        "Numpad 3",
    ),
    numpad(
        Command::SetView(StandardView::Left),
        CMD,
        Key::Num3,
        "Ctrl+Numpad 3",
    ),
    numpad(
        Command::SetView(StandardView::Top),
        NONE,
        Key::Num7,
        "Numpad 7",
    ),
    numpad(
        Command::SetView(StandardView::Bottom),
        CMD,
        Key::Num7,
        "Ctrl+Numpad 7",
    ),
    numpad(Command::ToggleProjection, NONE, Key::Num5, "Numpad 5"),
    numpad(Command::FrameSelected, NONE, Key::Period, "Numpad ."),
    sc(Command::FrameSelected, NONE, Key::F, Section::Viewport),
    sc(Command::FrameAll, NONE, Key::Home, Section::Viewport),
    sc(Command::TogglePin, NONE, Key::P, Section::Viewport),
    sc(
        Command::StartTransform(TransformMode::Rotate),
        NONE,
        Key::R,
        Section::Viewport,
    ),
    sc(
        Command::StartTransform(TransformMode::Grab),
        NONE,
        Key::G,
        Section::Viewport,
    ),
    sc(Command::ScaleBones, NONE, Key::S, Section::Viewport),
    timeline(Command::InsertKey, NONE, Key::I),
    timeline(Command::DeleteKey, ALT, Key::I),
    timeline(Command::CopyKeys, CMD, Key::C),
    timeline(Command::PasteKeys, CMD, Key::V),
    timeline(Command::DeleteSelectedPlant, NONE, Key::Delete),
    timeline(Command::PlayPause, NONE, Key::Space),
    timeline(Command::NextFrame, NONE, Key::ArrowRight),
    timeline(Command::PreviousFrame, NONE, Key::ArrowLeft),
    timeline(Command::NextKey, NONE, Key::ArrowUp),
    timeline(Command::PreviousKey, NONE, Key::ArrowDown),
];

/// The viewport's mouse navigation, as the help window lists it: (gesture, what it does).
/// The camera code is in `render/controls.rs` and `viewport/input.rs`.
pub static MOUSE: &[(&str, &str)] = &[
    ("Click", "Select a bone (click empty space: deselect)"),
    ("Shift+click", "Add a bone to the selection, or remove it"),
    (
        "Drag on empty space",
        "Box select: every bone whose head or tip is inside (Shift adds)",
    ),
    (
        "Drag a bone's tip",
        "Pose with IK (the wheel while dragging: chain length)",
    ),
    (
        "Drag a gizmo ring or arrow",
        "Rotate or move the selected bone",
    ),
    ("Middle drag · Right drag · Alt+drag", "Orbit"),
    ("Shift + middle / right / Alt+drag", "Pan"),
    ("Wheel · pinch", "Zoom towards the pointer"),
];

/// The keys of a running G / R modal transform, as the help window lists them: (keys, what
/// they do). The key reader turns them into [`Command::TransformKey`] while the modal runs.
pub static MODAL: &[(&str, &str)] = &[
    (
        "Mouse",
        "Rotate about the joint (R) or move in the view plane (G)",
    ),
    (
        "X · Y · Z",
        "Hold to that world axis; again: the bone's own axis; again: free",
    ),
    (
        "0–9 · - · . · Backspace",
        "Type the exact value (degrees, meters): R X 45 Enter",
    ),
    ("Enter · left click", "Confirm (one undo step)"),
    ("Esc · right click", "Cancel (the pose as before)"),
    ("R · G", "Switch between rotate and grab"),
];

/// The first shortcut bound to `command`.
pub fn shortcut_for(command: Command) -> Option<&'static Shortcut> {
    SHORTCUTS.iter().find(|s| s.command == command)
}

impl Shortcut {
    /// The keys as the help window shows them.
    pub fn text(&self, ctx: &egui::Context) -> String {
        match self.key_name {
            Some(name) => name.to_string(),
            None => ctx.format_shortcut(&self.keys),
        }
    }

    /// The help window's line for the shortcut: its command's tooltip.
    pub fn description(&self) -> &'static str {
        self.command.tooltip()
    }

    /// Whether a key press with `modifiers` and `key` triggers this shortcut. Modifiers must match
    /// exactly (with Ctrl and ⌘ treated alike), so that Ctrl+Z is not also Ctrl+Shift+Z.
    pub fn matches(&self, modifiers: Modifiers, key: Key) -> bool {
        key == self.keys.logical_key && modifiers.matches_exact(self.keys.modifiers)
    }
}

/// Whether two shortcuts would fire on the same key press (the clash test's rule).
#[cfg(test)]
pub fn clash(a: &Shortcut, b: &Shortcut) -> bool {
    a.keys.logical_key == b.keys.logical_key && a.keys.modifiers.matches_exact(b.keys.modifiers)
}
