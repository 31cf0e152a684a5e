//! The paste-pose window: a text box for pose JSON (`{"dofs": {"knee_l.angle": 0.5, ...}}`) that
//! is applied to the current pose (coordinates it does not name keep their value).

use eframe::egui;

use super::{Panel, ViewContext};
use crate::app::command::Command;

/// The paste-pose window's state: its text while it is open.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PastePoseWindow {
    /// The text box's contents; `None` while the window is closed.
    pub text: Option<String>,
}

impl Panel for PastePoseWindow {
    fn ui(&mut self, ui: &mut egui::Ui, _view: &ViewContext, out: &mut Vec<Command>) {
        out.extend(paste_pose_window(ui.ctx(), &mut self.text));
    }
}

/// Shows the window while `text` is `Some`; returns the paste command when the user applies it.
fn paste_pose_window(ctx: &egui::Context, text: &mut Option<String>) -> Option<Command> {
    let buffer = text.as_mut()?;
    let mut action = None;
    let mut close = false;
    let mut open = true;
    egui::Window::new("Paste pose")
        .open(&mut open)
        .collapsible(false)
        .default_width(420.0)
        .show(ctx, |ui| {
            ui.label("Paste pose JSON (Ctrl+V) and apply it. Angles in radians.");
            let field = ui.add(
                egui::TextEdit::multiline(buffer)
                    .code_editor()
                    .desired_rows(8)
                    .desired_width(400.0)
                    .hint_text("{\"dofs\": {\"knee_l.angle\": 0.5}}"),
            );
            ui.ctx()
                .accesskit_node_builder(field.id, |node| node.set_label("pose json"));
            // Escape in the text box cancels (the key reader leaves it to the box).
            close |= field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Escape));
            ui.horizontal(|ui| {
                if ui
                    .add_enabled(!buffer.trim().is_empty(), egui::Button::new("Apply"))
                    .clicked()
                {
                    action = Some(Command::PastePose(buffer.clone()));
                    close = true;
                }
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        });
    if close || !open {
        *text = None;
    }
    action
}
