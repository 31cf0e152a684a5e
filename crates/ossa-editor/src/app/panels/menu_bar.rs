//! The menu bar: File, Edit, View, Rig, Help. Every entry is a [`Command`] and shows its keys
//! (from the shortcut table); entries whose command is not enabled are greyed out.

use eframe::egui;

use eframe::egui::{Button, Ui};

use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::model::rigs::Rig;

/// The menu bar (no state of its own).
#[derive(Copy, Clone, Debug, Default)]
pub struct MenuBar;

impl Panel for MenuBar {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| file_menu(ui, view, out));
            ui.menu_button("Edit", |ui| edit_menu(ui, view, out));
            ui.menu_button("View", |ui| view_menu(ui, view, out));
            ui.menu_button("Rig", |ui| rig_menu(ui, view, out));
            ui.menu_button("Help", |ui| help_menu(ui, view, out));
        });
    }
}

/// A menu entry for `command` with the text `text`; pushes the command when clicked.
fn item(ui: &mut Ui, text: &str, command: Command, view: &ViewContext, out: &mut Vec<Command>) {
    let keys = command.keys_text(ui.ctx());
    let button = if keys.is_empty() {
        // (An empty shortcut text would still add a space to the accessible label.)
        Button::new(text)
    } else {
        Button::new(text).shortcut_text(keys)
    };
    if ui
        .add_enabled(command.is_enabled(&view.commands()), button)
        .clicked()
    {
        out.push(command);
    }
}

/// A menu entry under the command's own label.
fn command_item(ui: &mut Ui, command: Command, view: &ViewContext, out: &mut Vec<Command>) {
    item(ui, command.label(), command, view, out);
}

/// A check box showing `on`; a click pushes `command` (which toggles it).
fn toggle(
    ui: &mut Ui,
    on: bool,
    text: impl Into<egui::WidgetText>,
    command: Command,
    out: &mut Vec<Command>,
) {
    let mut shown = on;
    if ui.checkbox(&mut shown, text).changed() {
        out.push(command);
    }
}

fn file_menu(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    ui.menu_button("New", |ui| {
        for rig in Rig::ALL {
            if ui.button(rig.name()).clicked() {
                out.push(Command::NewDocument(rig));
            }
        }
    });
    command_item(ui, Command::ShowOpenDialog, view, out);
    let recent = &view.prefs.recent_files;
    ui.add_enabled_ui(!recent.is_empty(), |ui| {
        ui.menu_button("Open recent", |ui| {
            for file in recent {
                if ui.button(file).clicked() {
                    out.push(Command::Open(file.clone()));
                }
            }
        });
    });
    ui.separator();
    command_item(ui, Command::Save, view, out);
    command_item(ui, Command::ShowSaveDialog, view, out);
    command_item(ui, Command::ShowExportDialog, view, out);
    ui.separator();
    command_item(ui, Command::Quit, view, out);
}

fn edit_menu(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    let editor = view.editor;
    let undo = editor
        .undo_label()
        .map_or_else(|| "Undo".to_string(), |l| format!("Undo {l}"));
    item(ui, &undo, Command::Undo, view, out);
    let redo = editor
        .redo_label()
        .map_or_else(|| "Redo".to_string(), |l| format!("Redo {l}"));
    item(ui, &redo, Command::Redo, view, out);
    ui.separator();
    command_item(ui, Command::CopyPose, view, out);
    command_item(ui, Command::ShowPastePose, view, out);
    command_item(ui, Command::TogglePoseLibrary, view, out);
    ui.separator();
    command_item(ui, Command::ResetSelectedBone, view, out);
    command_item(ui, Command::ResetPose, view, out);
}

fn view_menu(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    let prefs = view.prefs;
    for (on, command) in [
        (prefs.show_bone_tree, Command::ToggleBoneTree),
        (prefs.show_coordinates, Command::ToggleCoordinates),
    ] {
        let text = format!("{} ({})", command.label(), command.keys_text(ui.ctx()));
        toggle(ui, on, text, command, out);
    }
    for (on, command) in [
        (prefs.show_timeline, Command::ToggleTimeline),
        (prefs.show_status_bar, Command::ToggleStatusBar),
        (prefs.show_viewport_hint, Command::ToggleViewportHint),
        (prefs.only_selected, Command::ToggleOnlySelected),
    ] {
        toggle(ui, on, command.label(), command, out);
    }
    ui.separator();
    let lab = format!(
        "{} ({})",
        Command::ToggleLab.label(),
        Command::ToggleLab.keys_text(ui.ctx())
    );
    toggle(ui, view.lab_open, lab, Command::ToggleLab, out);
    ui.menu_button("Projector", |ui| {
        for scale in crate::app::lab::UI_SCALES {
            let text = format!("Interface scale {:.0}%", scale * 100.0);
            if ui
                .radio((prefs.ui_scale - scale).abs() < 1e-3, text)
                .clicked()
            {
                out.push(Command::SetUiScale(scale));
            }
        }
        toggle(
            ui,
            prefs.high_contrast,
            Command::ToggleHighContrast.label(),
            Command::ToggleHighContrast,
            out,
        );
    });
}

fn rig_menu(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    toggle(
        ui,
        view.prefs.enforce_limits,
        Command::ToggleEnforceLimits.label(),
        Command::ToggleEnforceLimits,
        out,
    );
    ui.separator();
    let doc = view.document;
    let pinned = view.selection.is_some_and(|b| doc.pins.contains(&b));
    let pin_text = if pinned {
        "Unpin selected bone"
    } else {
        "Pin selected bone"
    };
    item(ui, pin_text, Command::TogglePin, view, out);
    ui.separator();
    ui.menu_button("Select bone", |ui| {
        egui::ScrollArea::vertical()
            .max_height(400.0)
            .show(ui, |ui| {
                for (i, bone) in doc.skeleton.bones().iter().enumerate() {
                    if ui
                        .selectable_label(view.selection == Some(i), &bone.name)
                        .clicked()
                    {
                        out.push(Command::Select(Some(i)));
                    }
                }
            });
    });
}

fn help_menu(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    command_item(ui, Command::ShowShortcuts, view, out);
    ui.separator();
    ui.label(format!(
        "ossa {} — skeletal rig editor",
        env!("CARGO_PKG_VERSION")
    ));
}
