//! The coordinates panel: every generalized coordinate of q in the layout's order, grouped by bone,
//! with a filter box, pose buttons (reset, copy, paste) and the limit switch.

use eframe::egui;

use eframe::egui::{RichText, Ui};

use super::View;
use super::bone_group::{Rows, bone_group};
use super::contains_ignore_case;
use crate::app::action::Action;
use crate::app::shortcuts::{Command, keys_text};
use crate::app::state::{Preferences, Session};
use crate::model::edit::EditCommand;

/// Draws the panel's contents.
pub fn coordinates_panel(
    ui: &mut Ui,
    view: &View,
    session: &mut Session,
    prefs: &mut Preferences,
    actions: &mut Vec<Action>,
) {
    let doc = view.doc;
    let layout = doc.skeleton.layout();
    ui.horizontal(|ui| {
        ui.heading("Coordinates");
        ui.label(RichText::new(format!("q has {} values", layout.len())).weak());
    });
    // Right to left: the clear button first, then the field takes exactly the width left (a
    // guessed width would overflow and widen the panel a little more every frame).
    let row = egui::vec2(ui.available_width(), ui.spacing().interact_size.y);
    ui.allocate_ui_with_layout(
        row,
        egui::Layout::right_to_left(egui::Align::Center),
        |ui| {
            let clear = ui
                .add_enabled(!session.filter.is_empty(), egui::Button::new("×"))
                .on_hover_text("Clear the filter");
            if clear.clicked() {
                session.filter.clear();
            }
            let filter = ui.add(
                egui::TextEdit::singleline(&mut session.filter)
                    .hint_text("Filter bones or coordinates")
                    .desired_width(ui.available_width()),
            );
            ui.ctx()
                .accesskit_node_builder(filter.id, |node| node.set_label("filter"));
            if std::mem::take(&mut session.focus_filter) {
                filter.request_focus();
            }
        },
    );
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Reset pose")
            .on_hover_text(format!(
                "All coordinates to rest ({})",
                keys_text(ui.ctx(), Command::ResetPose)
            ))
            .clicked()
        {
            actions.push(Action::Edit(EditCommand::ResetPose));
        }
        if ui
            .button("Copy q")
            .on_hover_text("Copy the pose as JSON {\"dofs\": {...}}")
            .clicked()
        {
            actions.push(Action::CopyPose);
        }
        if ui
            .button("Paste q")
            .on_hover_text("Paste a pose JSON")
            .clicked()
        {
            actions.push(Action::ShowPastePose);
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut prefs.enforce_limits, "Enforce limits")
            .on_hover_text(
                "Clamp edits to the joint limits (the red part of a slider is outside them)",
            );
        ui.checkbox(&mut prefs.only_selected, "Selected only");
    });
    ui.separator();

    let scroll_target = if std::mem::take(&mut session.scroll_to_selection) {
        view.selection
    } else {
        None
    };
    let filter = session.filter.trim();
    let heights = &mut session.group_heights;
    heights.resize(doc.skeleton.len(), f32::NAN);
    let typing = ui.memory(|m| m.focused().is_some());
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show_viewport(ui, |ui, visible| {
            // Groups scrolled out of view are replaced by empty space of their last measured height:
            // the panel costs what is on screen, not what the rig has. A group is always drawn the
            // first time (to measure it), while something is being typed, and when scrolled to.
            let origin = ui.max_rect().top();
            let mut shown = 0;
            for (bone, height) in heights.iter_mut().enumerate() {
                let range = layout.bone_dofs(bone);
                if range.is_empty() || (prefs.only_selected && view.selection != Some(bone)) {
                    continue;
                }
                let name = &doc.skeleton.bones()[bone].name;
                let rows = if filter.is_empty() || contains_ignore_case(name, filter) {
                    Rows::All
                } else if range
                    .clone()
                    .any(|d| contains_ignore_case(&layout.dofs()[d].name, filter))
                {
                    Rows::Matching(filter)
                } else {
                    continue;
                };
                shown += 1;
                let top = ui.cursor().top() - origin;
                let known = *height;
                let on_screen =
                    known.is_nan() || (top < visible.max.y && top + known > visible.min.y);
                if on_screen || typing || scroll_target == Some(bone) {
                    let scope = egui::UiBuilder::new()
                        .scope_id(ui.make_persistent_id(("ossa.coordinates.group", name)));
                    let group = ui.scope_builder(scope, |ui| {
                        bone_group(ui, view, bone, rows, scroll_target == Some(bone), actions)
                    });
                    *height = group.response.rect.height();
                } else {
                    ui.allocate_space(egui::vec2(ui.available_width(), known));
                }
            }
            if shown == 0 {
                let message = if prefs.only_selected && view.selection.is_none() {
                    "Select a bone to see its coordinates.".to_string()
                } else if layout.is_empty() {
                    "This rig has no coordinates (every joint is fixed).".to_string()
                } else {
                    format!("No bone or coordinate matches \"{filter}\".")
                };
                ui.label(RichText::new(message).weak());
            }
        });
}
