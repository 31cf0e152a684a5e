//! Modal questions: unsaved changes when closing, and recovering autosaved work at start-up. The
//! answers are commands ([`Command::SaveAndClose`], [`Command::Recover`], …).

use eframe::egui;

use egui::{RichText, Ui};

use super::{Panel, ViewContext};
use crate::app::command::Command;

/// A modal question `id` of `width` points: `body`, then one button per answer (its command's
/// label); closing it otherwise (Escape, a click outside) answers `dismissed`.
fn question(
    ctx: &egui::Context,
    (id, width): (&str, f32),
    body: impl FnOnce(&mut Ui),
    answers: [Command; 3],
    dismissed: Command,
) -> Option<Command> {
    let mut answer = None;
    let modal = egui::Modal::new(egui::Id::unique(id)).show(ctx, |ui| {
        ui.set_width(width);
        body(ui);
        ui.add_space(8.0);
        ui.horizontal(|ui| {
            for command in answers {
                if ui.button(command.label()).clicked() {
                    answer = Some(command);
                }
            }
        });
    });
    if modal.should_close() && answer.is_none() {
        answer = Some(dismissed);
    }
    answer
}

/// Asks whether to save the document's changes before closing or starting a new document
/// (shown while the app asks).
#[derive(Copy, Clone, Debug, Default)]
pub struct UnsavedChangesModal {
    /// The question is about File → New (otherwise about closing the window).
    pub new_document: bool,
}

impl Panel for UnsavedChangesModal {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let name = &view.document.name;
        let before = if self.new_document {
            "starting a new document"
        } else {
            "closing"
        };
        let body = |ui: &mut Ui| {
            ui.heading("Unsaved changes");
            ui.label(format!("Save the changes to \"{name}\" before {before}?"));
        };
        let answers = [
            Command::SaveAndClose,
            Command::CloseWithoutSaving,
            Command::CancelClose,
        ];
        out.extend(question(
            ui.ctx(),
            ("ossa.unsaved_changes", 360.0),
            body,
            answers,
            Command::CancelClose,
        ));
    }
}

/// Offers to recover the autosaved document `name` (saved from `file`, written `age` ago).
#[derive(Clone, Debug, Default)]
pub struct RecoverModal {
    /// The autosaved document's name.
    pub name: String,
    /// The file it was being edited from, if any.
    pub file: Option<std::path::PathBuf>,
    /// How long ago it was written (`"3 minutes ago"`), if known.
    pub age: Option<String>,
}

impl Panel for RecoverModal {
    fn ui(&mut self, ui: &mut Ui, _view: &ViewContext, out: &mut Vec<Command>) {
        let body = |ui: &mut Ui| {
            ui.heading("Recover unsaved work?");
            ui.label(
                "The last session ended without saving. An autosave of its document was found:",
            );
            ui.label(RichText::new(&self.name).strong());
            if let Some(file) = &self.file {
                ui.label(RichText::new(format!("from {}", file.display())).weak());
            }
            if let Some(age) = &self.age {
                ui.label(RichText::new(format!("autosaved {age}")).weak());
            }
        };
        let answers = [
            Command::Recover,
            Command::DiscardRecovery,
            Command::RecoverLater,
        ];
        out.extend(question(
            ui.ctx(),
            ("ossa.recover", 400.0),
            body,
            answers,
            Command::RecoverLater,
        ));
    }
}
