//! The coordinates panel: every generalized coordinate of q in the layout's order, grouped by bone,
//! with a filter box, pose buttons (reset, copy, paste) and the limit switch.

use eframe::egui;

use eframe::egui::{RichText, Ui};

use super::bone_group::{Rows, bone_group};
use super::contains_ignore_case;
use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::model::animation::shown_scaled_bones_into;

/// The coordinates panel's state (owned by the app, `Default`).
#[derive(Clone, Debug, Default)]
pub struct CoordinatesPanel {
    /// Text that filters the panel by bone or coordinate name.
    pub filter: String,
    /// Set to put the keyboard focus into the filter box on the next frame.
    pub focus_filter: bool,
    /// Last measured height of each bone's group (NaN: not measured), so that groups out of view
    /// can be skipped.
    group_heights: Vec<f32>,
    /// The rig revision the heights were measured on.
    heights_revision: Option<u64>,
    /// Set to scroll the coordinates back to the top on the next frame (a new document).
    scroll_to_top: bool,
    /// Whether the shown imported animation scales each bone: a bone without coordinates (a
    /// fixed joint) gets a group for its read-only scale row.
    scaled_bones: Vec<bool>,
    /// The document revision `scaled_bones` was found at.
    scaled_revision: Option<u64>,
}

impl Panel for CoordinatesPanel {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let layout = view.document.skeleton.layout();
        ui.horizontal(|ui| {
            ui.heading("Coordinates");
            ui.label(RichText::new(format!("q has {} values", layout.len())).weak());
        });
        self.filter_row(ui);
        pose_buttons(ui, out);
        ui.horizontal_wrapped(|ui| {
            let mut limits = view.prefs.enforce_limits;
            if ui
                .checkbox(&mut limits, "Enforce limits")
                .on_hover_text(Command::ToggleEnforceLimits.tooltip())
                .changed()
            {
                out.push(Command::ToggleEnforceLimits);
            }
            let mut only = view.prefs.only_selected;
            if ui.checkbox(&mut only, "Selected only").changed() {
                out.push(Command::ToggleOnlySelected);
            }
        });
        ui.separator();
        if self.heights_revision != Some(view.rig_revision) {
            self.heights_revision = Some(view.rig_revision);
            self.group_heights.clear();
        }
        if self.scaled_revision != Some(view.revision) {
            self.scaled_revision = Some(view.revision);
            shown_scaled_bones_into(view.document, &mut self.scaled_bones);
        }
        self.groups(ui, view, out);
    }
}

/// Reset, copy and paste of the whole pose.
fn pose_buttons(ui: &mut Ui, out: &mut Vec<Command>) {
    ui.horizontal_wrapped(|ui| {
        let keys = Command::ResetPose.keys_text(ui.ctx());
        if ui
            .button("Reset pose")
            .on_hover_text(format!("All coordinates to rest ({keys})"))
            .clicked()
        {
            out.push(Command::ResetPose);
        }
        if ui
            .button("Copy q")
            .on_hover_text("Copy the pose as JSON {\"dofs\": {...}}")
            .clicked()
        {
            out.push(Command::CopyPose);
        }
        if ui
            .button("Paste q")
            .on_hover_text("Paste a pose JSON")
            .clicked()
        {
            out.push(Command::ShowPastePose);
        }
    });
}

impl CoordinatesPanel {
    /// A fresh view for a new document: no filter, scrolled to the top.
    pub fn reset_view(&mut self) {
        self.filter.clear();
        self.scroll_to_top = true;
    }

    /// The filter box and its clear button.
    fn filter_row(&mut self, ui: &mut Ui) {
        // Right to left: the clear button first, then the field takes exactly the width left (a
        // guessed width would overflow and widen the panel a little more every frame).
        let row = egui::vec2(ui.available_width(), ui.spacing().interact_size.y);
        ui.allocate_ui_with_layout(
            row,
            egui::Layout::right_to_left(egui::Align::Center),
            |ui| {
                let clear = ui
                    .add_enabled(!self.filter.is_empty(), egui::Button::new("×"))
                    .on_hover_text("Clear the filter");
                if clear.clicked() {
                    self.filter.clear();
                }
                let filter = ui.add(
                    egui::TextEdit::singleline(&mut self.filter)
                        .hint_text("Filter bones or coordinates")
                        .desired_width(ui.available_width()),
                );
                ui.ctx()
                    .accesskit_node_builder(filter.id, |node| node.set_label("filter"));
                if std::mem::take(&mut self.focus_filter) {
                    filter.request_focus();
                }
            },
        );
    }

    /// The bones' groups in a scroll area.
    fn groups(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let doc = view.document;
        let layout = doc.skeleton.layout();
        let scroll_target = view.selection.filter(|_| view.scroll_to_selection);
        let filter = self.filter.trim();
        let only_selected = view.prefs.only_selected;
        let heights = &mut self.group_heights;
        heights.resize(doc.skeleton.len(), f32::NAN);
        let scaled = &self.scaled_bones;
        let typing = ui.memory(|m| m.focused().is_some());
        let mut scroll = egui::ScrollArea::vertical().auto_shrink([false, false]);
        if std::mem::take(&mut self.scroll_to_top) {
            scroll = scroll.vertical_scroll_offset(0.0);
        }
        scroll.show_viewport(ui, |ui, visible| {
            // Groups scrolled out of view are replaced by empty space of their last measured
            // height: the panel costs what is on screen, not what the rig has. A group is
            // always drawn the first time (to measure it), while something is being typed,
            // and when scrolled to.
            let origin = ui.max_rect().top();
            let mut shown = 0;
            for (bone, height) in heights.iter_mut().enumerate() {
                let range = layout.bone_dofs(bone);
                let has_rows = !range.is_empty() || scaled.get(bone).copied().unwrap_or(false);
                if !has_rows || (only_selected && view.selection != Some(bone)) {
                    continue;
                }
                let name = &doc.skeleton.bones()[bone].name;
                let Some(rows) = rows_of(view, bone, filter) else {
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
                    let here = scroll_target == Some(bone);
                    let group =
                        ui.scope_builder(scope, |ui| bone_group(ui, view, bone, rows, here, out));
                    *height = group.response.rect.height();
                } else {
                    ui.allocate_space(egui::vec2(ui.available_width(), known));
                }
            }
            if shown == 0 {
                ui.label(RichText::new(empty_message(view, filter)).weak());
            }
        });
    }
}

/// Which rows of `bone` the filter lets through (`None`: none, skip the bone).
fn rows_of<'f>(view: &ViewContext, bone: usize, filter: &'f str) -> Option<Rows<'f>> {
    let skeleton = &view.document.skeleton;
    let layout = skeleton.layout();
    let name = &skeleton.bones()[bone].name;
    if filter.is_empty() || contains_ignore_case(name, filter) {
        Some(Rows::All)
    } else if layout
        .bone_dofs(bone)
        .any(|d| contains_ignore_case(&layout.dofs()[d].name, filter))
    {
        Some(Rows::Matching(filter))
    } else {
        None
    }
}

/// Why no group is shown.
fn empty_message(view: &ViewContext, filter: &str) -> String {
    if view.prefs.only_selected && view.selection.is_none() {
        "Select a bone to see its coordinates.".to_string()
    } else if view.document.skeleton.layout().is_empty() {
        "This rig has no coordinates (every joint is fixed).".to_string()
    } else {
        format!("No bone or coordinate matches \"{filter}\".")
    }
}
