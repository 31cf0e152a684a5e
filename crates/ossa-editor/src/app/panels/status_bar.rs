//! The status bar: bone and coordinate counts, the selection, the file and its state, the undo
//! steps and the CPU time per frame.

use eframe::egui;
use eframe::egui::{RichText, Ui};

use super::{Panel, ViewContext};
use crate::app::command::Command;

/// The width kept for the frame time ("123.45 ms/frame CPU"), points.
const FRAME_TIME_WIDTH: f32 = 130.0;

/// The status bar (no state of its own; it asks for nothing).
#[derive(Copy, Clone, Debug, Default)]
pub struct StatusBar;

impl Panel for StatusBar {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, _out: &mut Vec<Command>) {
        let doc = view.document;
        let editor = view.editor;
        ui.horizontal(|ui| {
            ui.label(format!("{} bones", doc.skeleton.len()));
            ui.separator();
            ui.label(format!("{} coordinates", doc.skeleton.layout().len()));
            ui.separator();
            match view.selection.and_then(|b| doc.skeleton.bones().get(b)) {
                Some(bone) => ui.label(format!("selected: {}", bone.name)),
                None => ui.label(RichText::new("nothing selected").weak()),
            };
            ui.separator();
            let file = editor.file().map_or_else(
                || format!("{} (not saved)", doc.name),
                |p| p.display().to_string(),
            );
            ui.label(RichText::new(file).weak());
            if editor.is_modified() {
                ui.label(RichText::new("modified").italics());
            }
            if let Some(status) = view.status {
                ui.separator();
                let r = ui.add(egui::Label::new(status).truncate());
                ui.ctx()
                    .accesskit_node_builder(r.id, |node| node.set_description(status));
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if let Some(ms) = view.frame_ms {
                    // A fixed width: the figure's digits must not move what is left of it.
                    let size = egui::vec2(FRAME_TIME_WIDTH, ui.available_height());
                    let layout = egui::Layout::right_to_left(egui::Align::Center);
                    ui.allocate_ui_with_layout(size, layout, |ui| {
                        ui.set_min_width(FRAME_TIME_WIDTH);
                        ui.label(format!("{ms:.2} ms/frame CPU"))
                            .on_hover_text("Smoothed CPU time of the editor's frames");
                    });
                }
                ui.separator();
                ui.label(RichText::new(format!("{} undo steps", editor.undo_len())).weak());
            });
        });
    }
}
