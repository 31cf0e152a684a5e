//! The paste-pose window: a text box for pose JSON (`{"dofs": {"knee_l.angle": 0.5, ...}}`) that
//! is applied to the current pose (coordinates it does not name keep their value).

use eframe::egui;

use crate::app::action::Action;

/// Shows the window while `text` is `Some`; returns the paste action when the user applies it.
pub fn paste_pose_window(ctx: &egui::Context, text: &mut Option<String>) -> Option<Action> {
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
            ui.horizontal(|ui| {
                if ui
                    .add_enabled(!buffer.trim().is_empty(), egui::Button::new("Apply"))
                    .clicked()
                {
                    action = Some(Action::PastePose(buffer.clone()));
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
