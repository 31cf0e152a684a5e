//! Help → Keyboard shortcuts (F1): the table in [`crate::app::shortcuts`], as a window.

use eframe::egui;

use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::app::shortcuts::{MODAL, MOUSE, SHORTCUTS, Section};

/// The keyboard shortcuts window's state.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct ShortcutsHelp {
    /// Whether the window is open (its close button clears it).
    pub open: bool,
}

impl Panel for ShortcutsHelp {
    fn ui(&mut self, ui: &mut egui::Ui, _view: &ViewContext, _out: &mut Vec<Command>) {
        let ctx = ui.ctx().clone();
        // The list is longer than a small window is high: it scrolls inside the window.
        let max_height = (ctx.content_rect().height() - 80.0).max(160.0);
        egui::Window::new("Keyboard shortcuts")
            .open(&mut self.open)
            .resizable(false)
            .collapsible(false)
            .max_height(max_height)
            .show(&ctx, |ui| {
                egui::ScrollArea::vertical()
                    .max_height(max_height)
                    .show(ui, |ui| shortcut_tables(ui, &ctx));
            });
    }
}

/// The key tables by section, then the mouse navigation.
fn shortcut_tables(ui: &mut egui::Ui, ctx: &egui::Context) {
    for (section, title) in [
        (Section::Editor, "Editor"),
        (Section::Viewport, "Viewport"),
        (Section::Timeline, "Timeline"),
    ] {
        ui.strong(title);
        egui::Grid::new(("ossa.shortcuts", title))
            .num_columns(2)
            .striped(true)
            .spacing([24.0, 4.0])
            .show(ui, |ui| {
                for s in SHORTCUTS.iter().filter(|s| s.section == section) {
                    ui.label(egui::RichText::new(s.text(ctx)).monospace());
                    ui.label(s.description());
                    ui.end_row();
                }
            });
        ui.add_space(8.0);
    }
    pair_table(ui, "Mouse (viewport)", MOUSE);
    ui.add_space(8.0);
    pair_table(ui, "During R / G (modal transform)", MODAL);
}

/// A titled two-column table of (keys or gesture, what it does).
fn pair_table(ui: &mut egui::Ui, title: &str, rows: &[(&str, &str)]) {
    ui.strong(title);
    egui::Grid::new(("ossa.shortcuts.pairs", title))
        .num_columns(2)
        .striped(true)
        .spacing([24.0, 4.0])
        .show(ui, |ui| {
            for (keys, what) in rows {
                ui.label(egui::RichText::new(*keys).monospace());
                ui.label(*what);
                ui.end_row();
            }
        });
}
