//! The status bar: bone and coordinate counts, the selection, the file and its state, and the
//! CPU time per frame.

use eframe::egui;

use eframe::egui::{RichText, Ui};

use super::View;

/// What the status bar shows besides the document.
#[derive(Clone, Debug, Default)]
pub struct StatusInfo<'a> {
    /// The document's file, if it has one.
    pub file: Option<&'a std::path::Path>,
    /// Unsaved changes?
    pub modified: bool,
    /// Smoothed CPU milliseconds per frame.
    pub frame_ms: Option<f64>,
    /// Undo steps available.
    pub undo_steps: usize,
}

/// Draws the status bar's contents.
pub fn status_bar(ui: &mut Ui, view: &View, info: &StatusInfo) {
    let doc = view.doc;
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
        let file = info.file.map_or_else(
            || format!("{} (not saved)", doc.name),
            |p| p.display().to_string(),
        );
        ui.label(RichText::new(file).weak());
        if info.modified {
            ui.label(RichText::new("modified").italics());
        }
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if let Some(ms) = info.frame_ms {
                ui.label(format!("{ms:.2} ms/frame CPU"))
                    .on_hover_text("Smoothed CPU time of the editor's frames");
            }
            ui.separator();
            ui.label(RichText::new(format!("{} undo steps", info.undo_steps)).weak());
        });
    });
}
