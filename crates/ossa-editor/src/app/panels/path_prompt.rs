//! The fallback for file dialogs: a window with a path field, used when no native dialog can be
//! shown (no desktop portal, headless) or when the user prefers typing a path.

use eframe::egui;

use std::path::PathBuf;

use egui::RichText;

use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::io::Source;
use crate::model::rigs::Rig;

/// What the path is for.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PathPurpose {
    /// Open a file.
    Open,
    /// Save the document to a new file.
    SaveAs,
    /// Export the skeleton and clip to glTF or BVH (by extension).
    Export,
}

/// The window's state while it is open.
#[derive(Clone, Debug, PartialEq)]
pub struct PathPrompt {
    /// Open or save.
    pub purpose: PathPurpose,
    /// The typed path.
    pub text: String,
    /// Why the window is shown (e.g. "no file dialog is available").
    pub note: Option<String>,
}

impl PathPrompt {
    /// A prompt for `purpose`, starting with `text`.
    pub fn new(purpose: PathPurpose, text: String, note: Option<String>) -> PathPrompt {
        PathPrompt {
            purpose,
            text,
            note,
        }
    }
}

/// The path field window's state: the prompt while it is open.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathPromptWindow {
    /// The open prompt, if any.
    pub prompt: Option<PathPrompt>,
}

impl Panel for PathPromptWindow {
    fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>) {
        out.extend(path_prompt_window(
            ui.ctx(),
            &mut self.prompt,
            &view.prefs.recent_files,
        ));
    }
}

/// Shows the prompt; returns the command to run once the user confirms, and clears `prompt`
/// when the window is done.
fn path_prompt_window(
    ctx: &egui::Context,
    prompt: &mut Option<PathPrompt>,
    recent: &[String],
) -> Option<Command> {
    let p = prompt.as_mut()?;
    let (title, verb) = match p.purpose {
        PathPurpose::Open => ("Open file", "Open"),
        PathPurpose::SaveAs => ("Save as", "Save"),
        PathPurpose::Export => ("Export (.glb, .gltf or .bvh)", "Export"),
    };
    let mut action = None;
    let mut close = false;
    let mut open = true;
    egui::Window::new(title)
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .default_width(460.0)
        .show(ctx, |ui| {
            if let Some(note) = &p.note {
                ui.label(RichText::new(note).weak());
            }
            let field = ui.add(
                egui::TextEdit::singleline(&mut p.text)
                    .hint_text("/path/to/file.ossa")
                    .desired_width(440.0),
            );
            ui.ctx()
                .accesskit_node_builder(field.id, |node| node.set_label("file path"));
            let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            // Escape in the field cancels the prompt (the key reader leaves it to the field).
            close |= field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Escape));
            ui.horizontal(|ui| {
                let valid = !p.text.trim().is_empty();
                if ui.add_enabled(valid, egui::Button::new(verb)).clicked() || (entered && valid) {
                    let path = p.text.trim().to_string();
                    action = Some(match p.purpose {
                        PathPurpose::Open => Command::Open(path),
                        PathPurpose::SaveAs => Command::SaveAs(PathBuf::from(path)),
                        PathPurpose::Export => Command::Export(PathBuf::from(path)),
                    });
                    close = true;
                }
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
            if p.purpose == PathPurpose::Open {
                if !recent.is_empty() {
                    ui.separator();
                    ui.label("Recent files");
                    for file in recent {
                        if ui.selectable_label(false, file).clicked() {
                            action = Some(Command::Open(file.clone()));
                            close = true;
                        }
                    }
                }
                ui.separator();
                ui.horizontal_wrapped(|ui| {
                    ui.label("Built-in rigs:");
                    for rig in Rig::ALL {
                        if ui.small_button(rig.name()).clicked() {
                            action = Some(Command::Open(Source::Builtin(rig).to_string()));
                            close = true;
                        }
                    }
                });
            }
        });
    if close || !open {
        *prompt = None;
    }
    action
}
