//! The bone tree: the skeleton's hierarchy, click to select, right-click for pin and reset.

use eframe::egui;

use eframe::egui::{Color32, RichText, Ui};

use super::{View, children};
use crate::app::action::Action;
use crate::model::edit::EditCommand;

/// Draws the tree; `scroll_to` scrolls the selected bone into view once.
pub fn bone_tree(ui: &mut Ui, view: &View, scroll_to: bool, actions: &mut Vec<Action>) {
    ui.heading("Bones");
    ui.label(RichText::new(format!("{} bones", view.doc.skeleton.len())).weak());
    ui.separator();
    egui::ScrollArea::both()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            for root in 0..view.doc.skeleton.len() {
                if view.doc.skeleton.bones()[root].parent.is_none() {
                    node(ui, view, root, scroll_to, actions);
                }
            }
        });
}

fn node(ui: &mut Ui, view: &View, bone: usize, scroll_to: bool, actions: &mut Vec<Action>) {
    let doc = view.doc;
    let has_children = children(doc, bone).next().is_some();
    let id = ui.make_persistent_id(("ossa.bone_tree", &doc.skeleton.bones()[bone].name));
    let mut state =
        egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, true);
    if scroll_to
        && view
            .selection
            .is_some_and(|s| s != bone && doc.skeleton.subtree(bone).contains(&s))
    {
        state.set_open(true);
    }
    if has_children {
        state
            .show_header(ui, |ui| label(ui, view, bone, scroll_to, actions))
            .body(|ui| {
                for child in children(doc, bone) {
                    node(ui, view, child, scroll_to, actions);
                }
            });
    } else {
        ui.horizontal(|ui| {
            ui.add_space(ui.spacing().indent);
            label(ui, view, bone, scroll_to, actions);
        });
    }
}

fn label(ui: &mut Ui, view: &View, bone: usize, scroll_to: bool, actions: &mut Vec<Action>) {
    let doc = view.doc;
    let b = &doc.skeleton.bones()[bone];
    let selected = view.selection == Some(bone);
    let response = ui
        .selectable_label(selected, &b.name)
        .on_hover_text(super::bone_group::joint_summary(&b.joint));
    if response.clicked() {
        actions.push(Action::Select(if selected { None } else { Some(bone) }));
    }
    if selected && scroll_to {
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
            actions.push(Action::Edit(EditCommand::TogglePin { bone }));
            ui.close();
        }
        if ui.button("Reset to rest").clicked() {
            actions.push(Action::Edit(EditCommand::ResetBone { bone }));
            ui.close();
        }
    });
}
