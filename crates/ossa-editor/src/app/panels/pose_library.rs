//! The pose library window (Edit → Pose library): save the current pose (or the selected bone
//! and the bones below it) under a name, and apply a saved pose whole or to the selected bones,
//! blended in by a factor, optionally mirrored left ↔ right. Each save, apply and delete is one
//! undoable edit.

use eframe::egui;

use super::{Panel, ViewContext};
use crate::app::command::Command;

/// The window's state.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseLibraryWindow {
    /// Whether the window is shown.
    pub open: bool,
    /// The name field.
    pub name: String,
    /// The blend factor, 0–1.
    pub factor: f64,
    /// Apply mirrored.
    pub mirrored: bool,
    /// Save and apply only the selected bone and the bones below it.
    pub selected_only: bool,
}

impl Default for PoseLibraryWindow {
    fn default() -> Self {
        PoseLibraryWindow {
            open: false,
            name: String::new(),
            factor: 1.0,
            mirrored: false,
            selected_only: false,
        }
    }
}

impl Panel for PoseLibraryWindow {
    fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>) {
        if !self.open {
            return;
        }
        let mut open = true;
        egui::Window::new("Pose library")
            .open(&mut open)
            .default_width(320.0)
            .show(ui.ctx(), |ui| self.contents(ui, view, out));
        self.open &= open;
    }
}

impl PoseLibraryWindow {
    fn contents(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let selected = view.selection.is_some();
        ui.horizontal(|ui| {
            let field = ui.add(
                egui::TextEdit::singleline(&mut self.name)
                    .desired_width(160.0)
                    .hint_text("pose name"),
            );
            ui.ctx()
                .accesskit_node_builder(field.id, |node| node.set_label("pose name"));
            let name = self.name.trim();
            if ui
                .add_enabled(!name.is_empty(), egui::Button::new("Save pose"))
                .on_hover_text("Save the current pose under this name (replaces one of that name)")
                .clicked()
            {
                out.push(Command::SavePose {
                    name: name.to_string(),
                    selected_only: self.selected_only && selected,
                });
            }
        });
        ui.add_enabled(
            selected,
            egui::Checkbox::new(&mut self.selected_only, "Selected bone and below only"),
        );
        ui.horizontal(|ui| {
            let label = ui.label("Blend");
            ui.add(egui::Slider::new(&mut self.factor, 0.0..=1.0).fixed_decimals(2))
                .labelled_by(label.id)
                .on_hover_text("0 = no change, 1 = the saved pose (rotations by slerp)");
            ui.checkbox(&mut self.mirrored, "Mirrored");
        });
        ui.separator();
        let poses = &view.document.poses;
        if poses.is_empty() {
            ui.label(egui::RichText::new("No saved poses yet").weak());
        }
        for pose in poses {
            ui.horizontal(|ui| {
                ui.label(format!("{} ({} bones)", pose.name, pose.bones.len()));
                if ui
                    .button(format!("Apply {}", pose.name))
                    .on_hover_text("Blend this pose in (one undoable edit)")
                    .clicked()
                {
                    out.push(Command::ApplyPose {
                        name: pose.name.clone(),
                        factor: self.factor,
                        mirrored: self.mirrored,
                        selected_only: self.selected_only && selected,
                    });
                }
                if ui.button(format!("Delete {}", pose.name)).clicked() {
                    out.push(Command::DeletePose(pose.name.clone()));
                }
            });
        }
    }
}
