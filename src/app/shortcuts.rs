//! Every keyboard shortcut of the editor, in one table: the single source of truth for the
//! menus, the Help → Keyboard shortcuts window (F1) and the clash test.
//!
//! **Other engineers:** the viewport's keys (standard views, framing, pinning, keyframes) live in
//! this table too. Read them with [`take_pressed`]`(ctx, Handler::Viewport)` inside the viewport
//! (it consumes the key events of the shortcuts it returns) and add new keys *here*, never as raw
//! `Key` checks elsewhere; `tests/ui_shortcuts.rs` fails if two entries clash.
//!
//! egui reports numpad digits as the plain digit keys, so "Numpad 1" and the row key `1` are the
//! same shortcut here (the table lists the numpad as the intended key).

use eframe::egui;

use eframe::egui::{Key, KeyboardShortcut, Modifiers};

/// What a shortcut does.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Command {
    /// File → New (built-in humanoid).
    New,
    /// File → Open.
    Open,
    /// File → Save.
    Save,
    /// File → Save As.
    SaveAs,
    /// Quit the editor (asks about unsaved changes).
    Quit,
    /// Edit → Undo.
    Undo,
    /// Edit → Redo.
    Redo,
    /// Copy the pose q as pose JSON.
    CopyPose,
    /// Paste a pose JSON.
    PastePose,
    /// Reset the whole pose to rest.
    ResetPose,
    /// Reset the selected bone's coordinates to rest.
    ResetBone,
    /// Deselect / close the topmost dialog.
    Deselect,
    /// Select the parent of the selected bone.
    SelectParent,
    /// Select the first child of the selected bone.
    SelectChild,
    /// Show or hide the bone tree.
    ToggleBoneTree,
    /// Show or hide the coordinates panel.
    ToggleCoordinates,
    /// Put the keyboard focus into the coordinates filter.
    FocusFilter,
    /// Help → Keyboard shortcuts.
    ShowShortcuts,
    /// Viewport: look from the front (−Z towards +Z… the model's front).
    ViewFront,
    /// Viewport: look from the back.
    ViewBack,
    /// Viewport: look from the right side.
    ViewRight,
    /// Viewport: look from the left side.
    ViewLeft,
    /// Viewport: look from the top.
    ViewTop,
    /// Viewport: look from the bottom.
    ViewBottom,
    /// Viewport: toggle perspective / orthographic.
    ToggleProjection,
    /// Viewport: frame the selected bone.
    FrameSelected,
    /// Viewport: frame the whole rig.
    FrameAll,
    /// Viewport: pin or unpin the selected bone (IK holds it).
    TogglePin,
    /// Viewport / timeline: insert a key for the hovered coordinate, else the selected bone.
    InsertKey,
    /// Viewport / timeline: delete the key at the current time (hovered coordinate, else bone).
    DeleteKey,
    /// Timeline: play or pause.
    PlayPause,
    /// Timeline: one frame forward.
    NextFrame,
    /// Timeline: one frame back.
    PreviousFrame,
    /// Timeline: jump to the next key.
    NextKey,
    /// Timeline: jump to the previous key.
    PreviousKey,
}

/// Which part of the editor reacts to a shortcut.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Handler {
    /// The application shell (menus, files, undo, panels).
    App,
    /// The 3D viewport (camera, picking, pins, keys).
    Viewport,
    /// The timeline and curve editor (playback, keys).
    Timeline,
}

/// One key binding.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Shortcut {
    /// What it does.
    pub command: Command,
    /// The keys.
    pub keys: KeyboardShortcut,
    /// Which part of the editor handles it.
    pub handler: Handler,
    /// One line for the help window.
    pub description: &'static str,
    /// The key as the help window names it when egui's name is not the physical key
    /// (`"Numpad 1"`); `None` uses egui's formatting.
    pub key_name: Option<&'static str>,
    /// Whether the shortcut also fires while a text field has the keyboard focus.
    pub while_typing: bool,
}

const fn sc(
    command: Command,
    modifiers: Modifiers,
    key: Key,
    handler: Handler,
    description: &'static str,
) -> Shortcut {
    Shortcut {
        command,
        keys: KeyboardShortcut::new(modifiers, key),
        handler,
        description,
        key_name: None,
        while_typing: false,
    }
}

const fn numpad(
    command: Command,
    modifiers: Modifiers,
    key: Key,
    name: &'static str,
    description: &'static str,
) -> Shortcut {
    Shortcut {
        command,
        keys: KeyboardShortcut::new(modifiers, key),
        handler: Handler::Viewport,
        description,
        key_name: Some(name),
        while_typing: false,
    }
}

const fn typing(mut s: Shortcut) -> Shortcut {
    s.while_typing = true;
    s
}

const CMD: Modifiers = Modifiers::COMMAND;
const CMD_SHIFT: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);
const NONE: Modifiers = Modifiers::NONE;

/// The table: every shortcut of the editor. More specific modifier sets come first only for
/// readability; matching is exact (Ctrl+Z never fires for Ctrl+Shift+Z).
pub const SHORTCUTS: &[Shortcut] = &[
    typing(sc(
        Command::New,
        CMD,
        Key::N,
        Handler::App,
        "New document from a built-in rig",
    )),
    typing(sc(Command::Open, CMD, Key::O, Handler::App, "Open a file")),
    typing(sc(Command::Save, CMD, Key::S, Handler::App, "Save")),
    typing(sc(
        Command::SaveAs,
        CMD_SHIFT,
        Key::S,
        Handler::App,
        "Save as a new file",
    )),
    typing(sc(Command::Quit, CMD, Key::Q, Handler::App, "Quit")),
    sc(Command::Undo, CMD, Key::Z, Handler::App, "Undo"),
    sc(Command::Redo, CMD_SHIFT, Key::Z, Handler::App, "Redo"),
    sc(Command::Redo, CMD, Key::Y, Handler::App, "Redo"),
    sc(
        Command::CopyPose,
        CMD_SHIFT,
        Key::C,
        Handler::App,
        "Copy the pose q as JSON",
    ),
    sc(
        Command::PastePose,
        CMD_SHIFT,
        Key::V,
        Handler::App,
        "Paste a pose (JSON)",
    ),
    sc(
        Command::ResetBone,
        Modifiers::ALT,
        Key::R,
        Handler::App,
        "Reset the selected bone to rest",
    ),
    sc(
        Command::ResetPose,
        Modifiers::ALT.plus(Modifiers::SHIFT),
        Key::R,
        Handler::App,
        "Reset the whole pose to rest",
    ),
    typing(sc(
        Command::Deselect,
        NONE,
        Key::Escape,
        Handler::App,
        "Deselect / close the dialog",
    )),
    sc(
        Command::SelectParent,
        NONE,
        Key::PageUp,
        Handler::App,
        "Select the parent bone",
    ),
    sc(
        Command::SelectChild,
        NONE,
        Key::PageDown,
        Handler::App,
        "Select the first child bone",
    ),
    sc(
        Command::ToggleBoneTree,
        NONE,
        Key::T,
        Handler::App,
        "Show or hide the bone tree",
    ),
    sc(
        Command::ToggleCoordinates,
        NONE,
        Key::N,
        Handler::App,
        "Show or hide the coordinates panel",
    ),
    typing(sc(
        Command::FocusFilter,
        CMD,
        Key::F,
        Handler::App,
        "Find a bone or coordinate",
    )),
    typing(sc(
        Command::ShowShortcuts,
        NONE,
        Key::F1,
        Handler::App,
        "Show the keyboard shortcuts",
    )),
    numpad(
        Command::ViewFront,
        NONE,
        Key::Num1,
        "Numpad 1",
        "Front view",
    ),
    numpad(
        Command::ViewBack,
        CMD,
        Key::Num1,
        "Ctrl+Numpad 1",
        "Back view",
    ),
    numpad(
        Command::ViewRight,
        NONE,
        Key::Num3,
        "Numpad 3",
        "Right view",
    ),
    numpad(
        Command::ViewLeft,
        CMD,
        Key::Num3,
        "Ctrl+Numpad 3",
        "Left view",
    ),
    numpad(Command::ViewTop, NONE, Key::Num7, "Numpad 7", "Top view"),
    numpad(
        Command::ViewBottom,
        CMD,
        Key::Num7,
        "Ctrl+Numpad 7",
        "Bottom view",
    ),
    numpad(
        Command::ToggleProjection,
        NONE,
        Key::Num5,
        "Numpad 5",
        "Toggle perspective / orthographic",
    ),
    numpad(
        Command::FrameSelected,
        NONE,
        Key::Period,
        "Numpad .",
        "Frame the selected bone",
    ),
    sc(
        Command::FrameSelected,
        NONE,
        Key::F,
        Handler::Viewport,
        "Frame the selected bone",
    ),
    sc(
        Command::FrameAll,
        NONE,
        Key::Home,
        Handler::Viewport,
        "Frame the whole rig",
    ),
    sc(
        Command::TogglePin,
        NONE,
        Key::P,
        Handler::Viewport,
        "Pin or unpin the selected bone",
    ),
    sc(
        Command::InsertKey,
        NONE,
        Key::I,
        Handler::Timeline,
        "Insert a key: the slider under the pointer, else the selected bone (all bones when none)",
    ),
    sc(
        Command::DeleteKey,
        Modifiers::ALT,
        Key::I,
        Handler::Timeline,
        "Delete the key at the current time: the slider under the pointer, else the selected bone",
    ),
    sc(
        Command::PlayPause,
        NONE,
        Key::Space,
        Handler::Timeline,
        "Play / pause the animation",
    ),
    sc(
        Command::NextFrame,
        NONE,
        Key::ArrowRight,
        Handler::Timeline,
        "Next frame",
    ),
    sc(
        Command::PreviousFrame,
        NONE,
        Key::ArrowLeft,
        Handler::Timeline,
        "Previous frame",
    ),
    sc(
        Command::NextKey,
        NONE,
        Key::ArrowUp,
        Handler::Timeline,
        "Jump to the next key",
    ),
    sc(
        Command::PreviousKey,
        NONE,
        Key::ArrowDown,
        Handler::Timeline,
        "Jump to the previous key",
    ),
];

/// The first shortcut bound to `command`.
pub fn shortcut_for(command: Command) -> Option<&'static Shortcut> {
    SHORTCUTS.iter().find(|s| s.command == command)
}

/// The keys of `command` as menus show them (`"Ctrl+Z"`), or an empty string.
pub fn keys_text(ctx: &egui::Context, command: Command) -> String {
    shortcut_for(command)
        .map(|s| s.text(ctx))
        .unwrap_or_default()
}

impl Shortcut {
    /// The keys as the help window shows them.
    pub fn text(&self, ctx: &egui::Context) -> String {
        match self.key_name {
            Some(name) => name.to_string(),
            None => ctx.format_shortcut(&self.keys),
        }
    }

    /// Whether a key press with `modifiers` and `key` triggers this shortcut. Modifiers must match
    /// exactly (with Ctrl and ⌘ treated alike), so that Ctrl+Z is not also Ctrl+Shift+Z.
    pub fn matches(&self, modifiers: Modifiers, key: Key) -> bool {
        key == self.keys.logical_key && modifiers.matches_exact(self.keys.modifiers)
    }
}

/// Whether two shortcuts would fire on the same key press.
pub fn clash(a: &Shortcut, b: &Shortcut) -> bool {
    a.keys.logical_key == b.keys.logical_key && a.keys.modifiers.matches_exact(b.keys.modifiers)
}

/// Takes the key presses of this frame that trigger shortcuts of `handler` out of the input
/// (so that no widget sees them) and returns their commands in order. While a text field has the
/// keyboard focus only shortcuts marked `while_typing` fire.
pub fn take_pressed(ctx: &egui::Context, handler: Handler) -> Vec<Command> {
    let typing = ctx.egui_wants_keyboard_input();
    let mut commands = Vec::new();
    ctx.input_mut(|input| {
        input.events.retain(|event| {
            let egui::Event::Key {
                key,
                pressed: true,
                modifiers,
                ..
            } = event
            else {
                return true;
            };
            let hit = SHORTCUTS.iter().find(|s| {
                s.handler == handler && (s.while_typing || !typing) && s.matches(*modifiers, *key)
            });
            match hit {
                Some(s) => {
                    commands.push(s.command);
                    false
                }
                None => true,
            }
        });
    });
    commands
}
