//! Help → Keyboard shortcuts (F1): the table in [`crate::app::shortcuts`], as a window.

use eframe::egui;

use crate::app::shortcuts::{Handler, SHORTCUTS};

/// Shows the window while `open` is true (its close button clears it).
pub fn shortcuts_window(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Keyboard shortcuts")
        .open(open)
        .resizable(false)
        .collapsible(false)
        .show(ctx, |ui| {
            for (handler, title) in [
                (Handler::App, "Editor"),
                (Handler::Viewport, "Viewport"),
                (Handler::Timeline, "Timeline"),
            ] {
                ui.strong(title);
                egui::Grid::new(("ossa.shortcuts", title))
                    .num_columns(2)
                    .striped(true)
                    .spacing([24.0, 4.0])
                    .show(ui, |ui| {
                        for s in SHORTCUTS.iter().filter(|s| s.handler == handler) {
                            ui.label(egui::RichText::new(s.text(ctx)).monospace());
                            ui.label(s.description);
                            ui.end_row();
                        }
                    });
                ui.add_space(8.0);
            }
        });
}
