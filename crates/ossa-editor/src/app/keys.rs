//! The one place that reads the frame's key presses (and pasted pose text) and turns them into
//! [`Command`]s, from the table in [`crate::app::shortcuts`].
//!
//! At the start of a frame, [`KeyReader::take`] removes the key events of every shortcut it
//! recognises from the input (so that no widget sees them) and returns their commands. While a
//! text field has the keyboard focus only shortcuts marked `while_typing` fire; while a modal
//! question is open the editor's own shortcuts are swallowed (F1 still works).
//!
//! Keys go to the focused field only. egui hands a frame its events as one batch, so a click on
//! a numeric field and the digits typed right after it can arrive together, before the click has
//! given the field the focus: the reader would take `3` for Numpad 3 (Right view) and the field
//! would never see it. So keyboard events that follow a pointer button event in the same frame
//! are postponed to the next frame, when the click's focus change has taken effect. A field that
//! had the focus when the last frame ended still counts as typing (egui drops the focus on
//! Escape before the frame starts), and Escape is then left to the field, which cancels its edit
//! instead of the editor deselecting; with a menu open, Escape closes the menu only.
//!
//! One exception keeps a panel-local meaning: **Home** over the curve editor's plot frames the
//! curves, not the viewport. The curve editor reads that key itself (inside
//! `src/app/panels/curve_editor/`), so the reader leaves a recognised Home press in the input while the
//! panels draw and turns it into [`Command::FrameAll`] only if no panel took it
//! ([`KeyReader::take_unclaimed`]).

use eframe::egui;

use super::command::Command;
use super::shortcuts::{SHORTCUTS, Section, Shortcut};
use super::viewport::transform_modal::{Axis, ModalKey, TransformMode};

/// Reads the shortcuts of each frame (owned by the app).
#[derive(Clone, Debug, Default)]
pub struct KeyReader {
    /// Shortcuts left in the input for a hovered panel to take, from the start of the frame.
    deferred: Vec<&'static Shortcut>,
    /// Keyboard events that came after a click last frame, replayed at the start of this one.
    postponed: Vec<egui::Event>,
    /// Whether a widget had the keyboard focus when the last frame ended.
    focused_last_frame: bool,
    /// Whether a G / R modal transform runs (set by the app before [`KeyReader::take`]): its
    /// keys become [`Command::TransformKey`]s and every other shortcut but F1 is swallowed.
    pub transforming: bool,
}

/// The modal transform's meaning of a key press (no Ctrl, Alt or ⌘), if any.
fn modal_key(modifiers: egui::Modifiers, key: egui::Key) -> Option<ModalKey> {
    use egui::Key;
    if modifiers.command || modifiers.ctrl || modifiers.alt || modifiers.mac_cmd {
        return None;
    }
    const DIGITS: [Key; 10] = [
        Key::Num0,
        Key::Num1,
        Key::Num2,
        Key::Num3,
        Key::Num4,
        Key::Num5,
        Key::Num6,
        Key::Num7,
        Key::Num8,
        Key::Num9,
    ];
    if let Some(d) = DIGITS.iter().position(|&k| k == key) {
        return u8::try_from(d).ok().map(ModalKey::Digit);
    }
    Some(match key {
        Key::X => ModalKey::Axis(Axis::X),
        Key::Y => ModalKey::Axis(Axis::Y),
        Key::Z => ModalKey::Axis(Axis::Z),
        Key::Minus => ModalKey::Minus,
        Key::Period => ModalKey::Point,
        Key::Backspace => ModalKey::Backspace,
        Key::Enter => ModalKey::Confirm,
        Key::Escape => ModalKey::Cancel,
        Key::R => ModalKey::Mode(TransformMode::Rotate),
        Key::G => ModalKey::Mode(TransformMode::Grab),
        _ => return None,
    })
}

/// Whether `event` is a pointer button press or release (a click that may move the focus).
fn is_pointer_button(event: &egui::Event) -> bool {
    matches!(event, egui::Event::PointerButton { .. })
}

/// Whether `event` is keyboard input (keys, text, IME, clipboard).
fn is_keyboard(event: &egui::Event) -> bool {
    matches!(
        event,
        egui::Event::Key { .. }
            | egui::Event::Text(_)
            | egui::Event::Ime(_)
            | egui::Event::Paste(_)
            | egui::Event::Copy
            | egui::Event::Cut
    )
}

/// Whether a hovered panel may take `command`'s key before the viewport gets it.
fn panel_may_claim(command: &Command) -> bool {
    matches!(command, Command::FrameAll)
}

/// The modifiers and key of a key press (`None` for any other event, releases included).
pub fn key_press(event: &egui::Event) -> Option<(egui::Modifiers, egui::Key)> {
    match event {
        egui::Event::Key {
            key,
            pressed: true,
            modifiers,
            ..
        } => Some((*modifiers, *key)),
        _ => None,
    }
}

/// The shortcut a key press triggers, if any (`typing`: a text field has the keyboard focus).
fn shortcut_of(event: &egui::Event, typing: bool) -> Option<&'static Shortcut> {
    let (modifiers, key) = key_press(event)?;
    SHORTCUTS
        .iter()
        .find(|s| (s.while_typing || !typing) && s.matches(modifiers, key))
}

impl KeyReader {
    /// Takes this frame's shortcut key presses out of the input and returns their commands in
    /// order. With `modal_open`, the editor's own shortcuts except F1 are dropped.
    pub fn take(&mut self, ctx: &egui::Context, modal_open: bool) -> Vec<Command> {
        self.postpone_keys_after_clicks(ctx);
        let typing = ctx.egui_wants_keyboard_input() || self.focused_last_frame;
        let menu_open = egui::Popup::is_any_open(ctx);
        let mut commands = Vec::new();
        self.deferred.clear();
        if self.transforming && !typing {
            take_modal_keys(ctx, &mut commands);
            return commands;
        }
        ctx.input_mut(|input| {
            input.events.retain(|event| {
                let Some(shortcut) = shortcut_of(event, typing) else {
                    return true;
                };
                if shortcut.command == Command::Deselect && (typing || menu_open) {
                    // The focused field cancels its edit, the open menu closes.
                    return true;
                }
                if panel_may_claim(&shortcut.command) {
                    self.deferred.push(shortcut);
                    return true;
                }
                let blocked = modal_open
                    && shortcut.section == Section::Editor
                    && shortcut.command != Command::ShowShortcuts;
                if !blocked {
                    commands.push(shortcut.command.clone());
                }
                false
            });
        });
        commands
    }

    /// Replays last frame's postponed keyboard events before this frame's, and postpones this
    /// frame's keyboard events that follow a pointer button event.
    fn postpone_keys_after_clicks(&mut self, ctx: &egui::Context) {
        let postponed = &mut self.postponed;
        ctx.input_mut(|input| {
            if !postponed.is_empty() {
                input.events.splice(0..0, postponed.drain(..));
            }
            let Some(click) = input.events.iter().position(is_pointer_button) else {
                return;
            };
            let mut index = 0;
            input.events.retain(|event| {
                index += 1;
                if index > click + 1 && is_keyboard(event) {
                    postponed.push(event.clone());
                    return false;
                }
                true
            });
        });
        if !self.postponed.is_empty() {
            ctx.request_repaint();
        }
    }

    /// After the panels drew: the commands of deferred key presses that no panel took (and
    /// removes those presses from the input). Also notes whether a widget has the keyboard
    /// focus as the frame ends.
    pub fn take_unclaimed(&mut self, ctx: &egui::Context) -> Vec<Command> {
        self.focused_last_frame = ctx.egui_wants_keyboard_input();
        let mut commands = Vec::new();
        if self.deferred.is_empty() {
            return commands;
        }
        let deferred = std::mem::take(&mut self.deferred);
        ctx.input_mut(|input| {
            input.events.retain(|event| {
                let Some((modifiers, key)) = key_press(event) else {
                    return true;
                };
                match deferred.iter().find(|s| s.matches(modifiers, key)) {
                    Some(s) => {
                        commands.push(s.command.clone());
                        false
                    }
                    None => true,
                }
            });
        });
        commands
    }
}

/// While a modal transform runs: its keys become commands, every other shortcut but F1 is
/// swallowed (no view switch on a typed digit), other keys stay for the widgets.
fn take_modal_keys(ctx: &egui::Context, commands: &mut Vec<Command>) {
    ctx.input_mut(|input| {
        input.events.retain(|event| {
            let Some((modifiers, key)) = key_press(event) else {
                return true;
            };
            if let Some(k) = modal_key(modifiers, key) {
                commands.push(Command::TransformKey(k));
                return false;
            }
            match shortcut_of(event, false) {
                Some(s) if s.command == Command::ShowShortcuts => {
                    commands.push(Command::ShowShortcuts);
                    false
                }
                Some(_) => false,
                None => true,
            }
        });
    });
}

/// The text put on the system clipboard when keys are copied: a later Ctrl+V arrives as a
/// paste of it (egui turns Ctrl+C / Ctrl+V into clipboard events, not key presses).
pub const COPIED_KEYS_TEXT: &str = "ossa: keys copied in the editor";

/// Copy events and pastes of [`COPIED_KEYS_TEXT`] outside text fields, as the key clipboard's
/// commands (the events are taken out of the input).
pub fn clipboard_keys(ctx: &egui::Context) -> Vec<Command> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    let mut commands = Vec::new();
    ctx.input_mut(|i| {
        i.events.retain(|e| {
            let command = match e {
                egui::Event::Copy => Command::CopyKeys,
                egui::Event::Paste(text) if text.starts_with(COPIED_KEYS_TEXT) => {
                    Command::PasteKeys
                }
                _ => return true,
            };
            commands.push(command);
            false
        });
    });
    commands
}

/// Pose JSON texts pasted this frame outside text fields (`{"dofs": …}`), as commands.
pub fn pasted_poses(ctx: &egui::Context) -> Vec<Command> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    ctx.input(|i| {
        i.events
            .iter()
            .filter_map(|e| match e {
                egui::Event::Paste(text) if text.contains("\"dofs\"") => {
                    Some(Command::PastePose(text.clone()))
                }
                _ => None,
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use eframe::egui::{Event, Key, Modifiers, RawInput};

    fn press(modifiers: Modifiers, key: Key) -> Event {
        Event::Key {
            key,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers,
        }
    }

    /// Runs one frame with `events`: what `take` returns, what `take_unclaimed` returns after
    /// it, and how many events were left for the widgets.
    fn frame(events: Vec<Event>, modal_open: bool) -> (Vec<Command>, Vec<Command>, usize) {
        let ctx = egui::Context::default();
        let mut reader = KeyReader::default();
        let mut result = (Vec::new(), Vec::new(), 0);
        let input = RawInput {
            events,
            ..RawInput::default()
        };
        let output = ctx.run_pass(input, |ctx| {
            result.0 = reader.take(ctx, modal_open);
            result.2 = ctx.input(|i| i.events.len());
            result.1 = reader.take_unclaimed(ctx);
        });
        output.drop_without_applying_deltas();
        result
    }

    #[test]
    fn shortcuts_become_commands_and_leave_other_keys_to_the_widgets() {
        let (commands, unclaimed, left) = frame(
            vec![
                press(Modifiers::COMMAND, Key::Z),
                press(Modifiers::NONE, Key::Q),
                press(Modifiers::NONE, Key::Space),
            ],
            false,
        );
        assert_eq!(commands, [Command::Undo, Command::PlayPause]);
        assert!(unclaimed.is_empty());
        assert_eq!(left, 1, "Q is no shortcut: a widget may want it");
    }

    #[test]
    fn a_running_transform_takes_its_keys_and_blocks_the_view_shortcuts() {
        let ctx = egui::Context::default();
        let mut reader = KeyReader {
            transforming: true,
            ..KeyReader::default()
        };
        let mut commands = Vec::new();
        let mut left = 0;
        let keys = [
            Key::X,
            Key::Num4,
            Key::Num5,
            Key::Period,
            Key::Minus,
            Key::Enter,
        ];
        let mut events: Vec<Event> = keys.iter().map(|&k| press(Modifiers::NONE, k)).collect();
        events.push(press(Modifiers::NONE, Key::Num1)); // Front view outside the modal
        events.push(press(Modifiers::NONE, Key::Home));
        events.push(press(Modifiers::COMMAND, Key::Z));
        events.push(press(Modifiers::NONE, Key::Q));
        let input = RawInput {
            events,
            ..RawInput::default()
        };
        let output = ctx.run_pass(input, |ctx| {
            commands = reader.take(ctx, false);
            left = ctx.input(|i| i.events.len());
        });
        output.drop_without_applying_deltas();
        use crate::app::viewport::transform_modal::{Axis, ModalKey};
        assert_eq!(
            commands,
            [
                ModalKey::Axis(Axis::X),
                ModalKey::Digit(4),
                ModalKey::Digit(5),
                ModalKey::Point,
                ModalKey::Minus,
                ModalKey::Confirm,
                ModalKey::Digit(1),
            ]
            .map(Command::TransformKey)
        );
        assert_eq!(
            left, 1,
            "Home and Ctrl+Z are swallowed, Q (no shortcut) stays"
        );
    }

    #[test]
    fn home_waits_for_the_panels_then_frames_the_viewport() {
        let (commands, unclaimed, left) = frame(vec![press(Modifiers::NONE, Key::Home)], false);
        assert!(commands.is_empty());
        assert_eq!(left, 1, "left in the input for the curve editor");
        assert_eq!(unclaimed, [Command::FrameAll]);
    }

    #[test]
    fn a_modal_question_blocks_the_editor_keys_but_not_f1() {
        let (commands, _, left) = frame(
            vec![
                press(Modifiers::COMMAND, Key::Z),
                press(Modifiers::NONE, Key::F1),
                press(Modifiers::NONE, Key::Num1),
            ],
            true,
        );
        assert_eq!(
            commands,
            [
                Command::ShowShortcuts,
                Command::SetView(crate::app::camera::StandardView::Front)
            ]
        );
        assert_eq!(left, 0, "the blocked key is swallowed, not passed on");
    }
}
