//! The bone tree: the skeleton's hierarchy, click to select, right-click for pin and reset.

use eframe::egui;

use eframe::egui::{Color32, RichText, Ui};

use super::{Panel, ViewContext, children};
use crate::app::command::Command;
use crate::model::edit::EditCommand;

/// The bone tree (its open/closed nodes live in egui's memory). It scrolls the selected bone
/// into view once when [`ViewContext::scroll_to_selection`] is set.
#[derive(Copy, Clone, Debug, Default)]
pub struct BoneTree;

impl Panel for BoneTree {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let doc = view.document;
        ui.heading("Bones");
        ui.label(RichText::new(format!("{} bones", doc.skeleton.len())).weak());
        ui.separator();
        egui::ScrollArea::both()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for root in 0..doc.skeleton.len() {
                    if doc.skeleton.bones()[root].parent.is_none() {
                        node(ui, view, root, out);
                    }
                }
            });
    }
}

fn node(ui: &mut Ui, view: &ViewContext, bone: usize, out: &mut Vec<Command>) {
    let doc = view.document;
    let has_children = children(doc, bone).next().is_some();
    let id = ui.make_persistent_id(("ossa.bone_tree", &doc.skeleton.bones()[bone].name));
    let mut state =
        egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, true);
    if view.scroll_to_selection
        && view
            .selection
            .is_some_and(|s| s != bone && doc.skeleton.subtree(bone).contains(&s))
    {
        state.set_open(true);
    }
    if has_children {
        state
            .show_header(ui, |ui| label(ui, view, bone, out))
            .body(|ui| {
                for child in children(doc, bone) {
                    node(ui, view, child, out);
                }
            });
    } else {
        ui.horizontal(|ui| {
            ui.add_space(ui.spacing().indent);
            label(ui, view, bone, out);
        });
    }
}

fn label(ui: &mut Ui, view: &ViewContext, bone: usize, out: &mut Vec<Command>) {
    let doc = view.document;
    let b = &doc.skeleton.bones()[bone];
    let selected = view.selection == Some(bone);
    let response = ui
        .selectable_label(selected, &b.name)
        .on_hover_text(super::bone_group::joint_summary(&b.joint));
    if response.clicked() {
        out.push(Command::Select(if selected { None } else { Some(bone) }));
    }
    if selected && view.scroll_to_selection {
        response.scroll_to_me(None);
    }
    let pinned = doc.pins.contains(&bone);
    if pinned {
        ui.label(
            RichText::new("◆")
                .monospace()
                .color(Color32::from_rgb(240, 160, 60)),
        )
        .on_hover_text("Pinned: IK holds it");
    }
    response.context_menu(|ui| {
        if ui.button(if pinned { "Unpin" } else { "Pin" }).clicked() {
            out.push(Command::Edit(EditCommand::TogglePin { bone }));
            ui.close();
        }
        if ui.button("Reset to rest").clicked() {
            out.push(Command::Edit(EditCommand::ResetBone { bone }));
            ui.close();
        }
    });
}
