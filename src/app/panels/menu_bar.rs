//! The menu bar: File, Edit, View, Rig, Help. Every entry with a shortcut shows it (from the
//! shortcut table).

use eframe::egui;

use eframe::egui::{Button, Ui};

use super::View;
use crate::app::action::Action;
use crate::app::shortcuts::{Command, keys_text};
use crate::app::state::Preferences;
use crate::model::edit::EditCommand;
use crate::model::rigs::Rig;

/// What the menus need besides the document.
#[derive(Clone, Debug, Default)]
pub struct MenuInfo<'a> {
    /// Label of the step Undo would undo.
    pub undo: Option<&'a str>,
    /// Label of the step Redo would redo.
    pub redo: Option<&'a str>,
    /// Whether the document has a file to save to.
    pub has_file: bool,
}

fn item(ui: &mut Ui, text: &str, command: Option<Command>, enabled: bool) -> bool {
    let button = match command.map(|c| keys_text(ui.ctx(), c)) {
        // (An empty shortcut text would still add a space to the accessible label.)
        Some(keys) if !keys.is_empty() => Button::new(text).shortcut_text(keys),
        _ => Button::new(text),
    };
    ui.add_enabled(enabled, button).clicked()
}

/// Draws the menu bar.
pub fn menu_bar(
    ui: &mut Ui,
    view: &View,
    info: &MenuInfo,
    prefs: &mut Preferences,
    actions: &mut Vec<Action>,
) {
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            ui.menu_button("New", |ui| {
                for rig in Rig::ALL {
                    if ui.button(rig.name()).clicked() {
                        actions.push(Action::NewDocument(rig));
                    }
                }
            });
            if item(ui, "Open…", Some(Command::Open), true) {
                actions.push(Action::ShowOpenDialog);
            }
            ui.add_enabled_ui(!prefs.recent_files.is_empty(), |ui| {
                ui.menu_button("Open recent", |ui| {
                    for file in &prefs.recent_files {
                        if ui.button(file).clicked() {
                            actions.push(Action::Open(file.clone()));
                        }
                    }
                });
            });
            ui.separator();
            if item(ui, "Save", Some(Command::Save), true) {
                actions.push(if info.has_file {
                    Action::Save
                } else {
                    Action::ShowSaveDialog
                });
            }
            if item(ui, "Save as…", Some(Command::SaveAs), true) {
                actions.push(Action::ShowSaveDialog);
            }
            if item(ui, "Export glTF / BVH…", None, true) {
                actions.push(Action::ShowExportDialog);
            }
            ui.separator();
            if item(ui, "Quit", Some(Command::Quit), true) {
                actions.push(Action::Quit);
            }
        });
        ui.menu_button("Edit", |ui| {
            let undo = info
                .undo
                .map_or_else(|| "Undo".to_string(), |l| format!("Undo {l}"));
            if item(ui, &undo, Some(Command::Undo), info.undo.is_some()) {
                actions.push(Action::Undo);
            }
            let redo = info
                .redo
                .map_or_else(|| "Redo".to_string(), |l| format!("Redo {l}"));
            if item(ui, &redo, Some(Command::Redo), info.redo.is_some()) {
                actions.push(Action::Redo);
            }
            ui.separator();
            if item(ui, "Copy pose", Some(Command::CopyPose), true) {
                actions.push(Action::CopyPose);
            }
            if item(ui, "Paste pose…", Some(Command::PastePose), true) {
                actions.push(Action::ShowPastePose);
            }
            ui.separator();
            if item(
                ui,
                "Reset selected bone",
                Some(Command::ResetBone),
                view.selection.is_some(),
            ) {
                actions.push(Action::ResetSelectedBone);
            }
            if item(ui, "Reset pose", Some(Command::ResetPose), true) {
                actions.push(Action::Edit(EditCommand::ResetPose));
            }
        });
        ui.menu_button("View", |ui| {
            ui.checkbox(
                &mut prefs.show_bone_tree,
                format!(
                    "Bone tree ({})",
                    keys_text(ui.ctx(), Command::ToggleBoneTree)
                ),
            );
            ui.checkbox(
                &mut prefs.show_coordinates,
                format!(
                    "Coordinates ({})",
                    keys_text(ui.ctx(), Command::ToggleCoordinates)
                ),
            );
            ui.checkbox(&mut prefs.show_timeline, "Timeline and curves");
            ui.checkbox(&mut prefs.show_status_bar, "Status bar");
            ui.checkbox(
                &mut prefs.only_selected,
                "Coordinates of the selected bone only",
            );
        });
        ui.menu_button("Rig", |ui| {
            ui.checkbox(&mut prefs.enforce_limits, "Enforce joint limits");
            ui.separator();
            let pinned = view.selection.is_some_and(|b| view.doc.pins.contains(&b));
            let pin_text = if pinned {
                "Unpin selected bone"
            } else {
                "Pin selected bone"
            };
            if item(
                ui,
                pin_text,
                Some(Command::TogglePin),
                view.selection.is_some(),
            ) && let Some(bone) = view.selection
            {
                actions.push(Action::Edit(EditCommand::TogglePin { bone }));
            }
            ui.separator();
            ui.menu_button("Select bone", |ui| {
                egui::ScrollArea::vertical()
                    .max_height(400.0)
                    .show(ui, |ui| {
                        for (i, bone) in view.doc.skeleton.bones().iter().enumerate() {
                            if ui
                                .selectable_label(view.selection == Some(i), &bone.name)
                                .clicked()
                            {
                                actions.push(Action::Select(Some(i)));
                            }
                        }
                    });
            });
        });
        ui.menu_button("Help", |ui| {
            if item(ui, "Keyboard shortcuts", Some(Command::ShowShortcuts), true) {
                actions.push(Action::ToggleShortcutsHelp);
            }
            ui.separator();
            ui.label(format!(
                "ossa {} — skeletal rig editor",
                env!("CARGO_PKG_VERSION")
            ));
        });
    });
}
