//! Modal questions: unsaved changes when closing, and recovering autosaved work at start-up.

use eframe::egui;

use egui::RichText;

/// The answer to "save changes before closing?".
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum CloseAnswer {
    /// Save, then close.
    Save,
    /// Close without saving.
    Discard,
    /// Keep editing.
    Cancel,
}

/// Asks whether to save `name`'s changes before closing; returns the answer once given.
pub fn unsaved_changes_modal(ctx: &egui::Context, name: &str) -> Option<CloseAnswer> {
    let mut answer = None;
    let modal = egui::Modal::new(egui::Id::unique("ossa.unsaved_changes")).show(ctx, |ui| {
        ui.set_width(360.0);
        ui.heading("Unsaved changes");
        ui.label(format!("Save the changes to \"{name}\" before closing?"));
        ui.add_space(8.0);
        ui.horizontal(|ui| {
            if ui.button("Save").clicked() {
                answer = Some(CloseAnswer::Save);
            }
            if ui.button("Don't save").clicked() {
                answer = Some(CloseAnswer::Discard);
            }
            if ui.button("Cancel").clicked() {
                answer = Some(CloseAnswer::Cancel);
            }
        });
    });
    if modal.should_close() && answer.is_none() {
        answer = Some(CloseAnswer::Cancel);
    }
    answer
}

/// The answer to "recover autosaved work?".
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum RecoverAnswer {
    /// Load the autosaved document.
    Recover,
    /// Delete it.
    Discard,
    /// Decide later (the file stays; asked again next start).
    Later,
}

/// Offers to recover the autosaved document `name` (saved from `file`, written `age` ago).
pub fn recover_modal(
    ctx: &egui::Context,
    name: &str,
    file: Option<&std::path::Path>,
    age: Option<&str>,
) -> Option<RecoverAnswer> {
    let mut answer = None;
    let modal = egui::Modal::new(egui::Id::unique("ossa.recover")).show(ctx, |ui| {
        ui.set_width(400.0);
        ui.heading("Recover unsaved work?");
        ui.label("The last session ended without saving. An autosave of its document was found:");
        ui.label(RichText::new(name).strong());
        if let Some(file) = file {
            ui.label(RichText::new(format!("from {}", file.display())).weak());
        }
        if let Some(age) = age {
            ui.label(RichText::new(format!("autosaved {age}")).weak());
        }
        ui.add_space(8.0);
        ui.horizontal(|ui| {
            if ui.button("Recover").clicked() {
                answer = Some(RecoverAnswer::Recover);
            }
            if ui.button("Discard").clicked() {
                answer = Some(RecoverAnswer::Discard);
            }
            if ui.button("Later").clicked() {
                answer = Some(RecoverAnswer::Later);
            }
        });
    });
    if modal.should_close() && answer.is_none() {
        answer = Some(RecoverAnswer::Later);
    }
    answer
}
