//! Where the panels go: menu bar, status bar, the animation editors at the bottom, the IK panel
//! and bone tree on the left, the coordinates on the right, the viewport in the middle, then the
//! windows and modal questions. Every panel draws from one [`ViewContext`] and pushes commands
//! into the app's queue.

use eframe::egui;

use super::app::{OssaApp, Panels};
use super::command::Command;
use super::files;
use super::panels::bone_tree::BoneTree;
use super::panels::dialogs::{RecoverModal, UnsavedChangesModal};
use super::panels::menu_bar::MenuBar;
use super::panels::status_bar::StatusBar;
use super::panels::viewport_hint::ViewportHint;
use super::panels::{Panel, ViewContext};
use super::state::{Preferences, Session};
use super::workspace::Workspace;

/// The view every panel reads this frame.
pub(super) fn view_context<'a>(
    workspace: &'a Workspace,
    prefs: &'a Preferences,
    session: &'a Session,
    render_state: Option<&'a eframe::egui_wgpu::RenderState>,
) -> ViewContext<'a> {
    ViewContext {
        selection: session.selection,
        selected: &session.selected,
        rig_revision: workspace.rig_revision(),
        rig_size: workspace.rig_size(),
        frame_ms: session.frame_timer.ms(),
        scroll_to_selection: session.scroll_to_selection,
        status: session.status.as_deref(),
        render_state,
        shown_skeleton: workspace.shown_skeleton(),
        ..ViewContext::new(workspace.editor(), prefs, workspace.world_from_bone())
    }
}

/// The coordinates panel and the viewport; returns whether the coordinates panel drew.
fn draw_center(
    ui: &mut egui::Ui,
    panels: &mut Panels,
    view: &ViewContext,
    shown: &mut Shown,
    out: &mut Vec<Command>,
) -> bool {
    let coordinates_drawn = egui::Panel::right("ossa.coordinates")
        .default_size(380.0)
        .min_size(280.0)
        .show_collapsible(ui, &mut shown.coordinates, |ui| {
            panels.coordinates.ui(ui, view, out);
        })
        .is_some();
    egui::CentralPanel::no_frame().show(ui, |ui| {
        panels.viewport.ui(ui, view, out);
        if files::files_hovering(ui.ctx()) {
            files::paint_drop_hint(ui);
        }
    });
    coordinates_drawn
}

/// Which side panels are open (egui's panels may change this: drag to open or close).
#[derive(Copy, Clone, Debug)]
struct Shown {
    bone_tree: bool,
    coordinates: bool,
    timeline: bool,
}

impl OssaApp {
    /// Draws every panel, window and question of the frame.
    pub(super) fn draw(&mut self, ui: &mut egui::Ui, frame: Option<&eframe::Frame>) {
        let mut shown = Shown {
            bone_tree: self.prefs.show_bone_tree,
            coordinates: self.prefs.show_coordinates,
            timeline: self.prefs.show_timeline,
        };
        // Last frame's hovered coordinate row (rows report it while drawn, below).
        let hovered_dof = self.session.hovered_dof.take();
        self.panels.animation.timeline.hovered_dof = hovered_dof;
        self.panels.viewport.hovered_dof = hovered_dof;
        let render_state = frame.and_then(eframe::Frame::wgpu_render_state);
        let coordinates_drawn = self.draw_panels(ui, render_state, &mut shown);
        self.prefs.show_bone_tree = shown.bone_tree;
        self.prefs.show_coordinates = shown.coordinates;
        self.prefs.show_timeline = shown.timeline;
        if coordinates_drawn {
            self.session.scroll_to_selection = false;
        }
        self.draw_windows(ui);
    }

    /// The docked panels and the viewport; returns whether the coordinates panel drew.
    fn draw_panels(
        &mut self,
        ui: &mut egui::Ui,
        render_state: Option<&eframe::egui_wgpu::RenderState>,
        shown: &mut Shown,
    ) -> bool {
        let view = ViewContext {
            lab_open: self.panels.lab.open,
            ..view_context(&self.workspace, &self.prefs, &self.session, render_state)
        };
        let (panels, out) = (&mut self.panels, &mut self.commands);
        egui::Panel::top("ossa.menu").show(ui, |ui| MenuBar.ui(ui, &view, out));
        if view.prefs.show_status_bar {
            egui::Panel::bottom("ossa.status").show(ui, |ui| StatusBar.ui(ui, &view, out));
        }
        if panels.lab.open {
            // The lab workspace: the lab where the bone tree and the timeline were.
            panels.timeline_drawn = false;
            egui::Panel::left("ossa.lab")
                .resizable(true)
                .default_size(560.0)
                .min_size(360.0)
                .show(ui, |ui| panels.lab.ui(ui, &view, out));
            let camera = *panels.viewport.camera();
            panels
                .lab
                .fill_scene(&view, &camera, &mut panels.viewport.lab);
            return draw_center(ui, panels, &view, shown, out);
        }
        panels.viewport.lab.clear();
        // A third of the window by default (the curve editor needs the room); drag to resize.
        let third = ui.ctx().content_rect().height() / 3.0;
        let drawn = egui::Panel::bottom("ossa.animation")
            .resizable(true)
            .default_size(third.max(280.0))
            .min_size(120.0)
            .show_collapsible(ui, &mut shown.timeline, |ui| {
                panels.animation.ui(ui, &view, out);
                // Keep the panel's size while its content is short (no clip yet): a panel
                // shrinks to its content, and the first key then found the plot ~80 px high.
                // Not when the curve plot already fills it: an empty allocation still adds the
                // item spacing, which grew the panel 3 px a frame, so keys moved under the
                // pointer between press and release and a click near the plot's top missed.
                if ui.available_height() > 0.0 {
                    ui.allocate_space(ui.available_size());
                }
            });
        panels.timeline_drawn = drawn.is_some();
        egui::Panel::left("ossa.bone_tree")
            .default_size(210.0)
            .min_size(140.0)
            .show_collapsible(ui, &mut shown.bone_tree, |ui| {
                panels.viewport.ik_panel().ui(ui, &view, out);
                BoneTree.ui(ui, &view, out);
            });
        draw_center(ui, panels, &view, shown, out)
    }

    /// The windows (shortcuts, path field, paste pose), the notifications and the modal questions.
    fn draw_windows(&mut self, ui: &mut egui::Ui) {
        let view = view_context(&self.workspace, &self.prefs, &self.session, None);
        let (panels, out) = (&mut self.panels, &mut self.commands);
        panels.shortcuts.ui(ui, &view, out);
        panels.path_prompt.ui(ui, &view, out);
        panels.paste_pose.ui(ui, &view, out);
        panels.pose_library.ui(ui, &view, out);
        self.notifications.ui(ui, &view, out);
        if view.prefs.show_viewport_hint
            && let Some(rect) = panels.viewport.viewport()
        {
            let mut hint = ViewportHint {
                viewport: egui::Rect::from_min_size(
                    egui::pos2(rect.min.x, rect.min.y),
                    egui::vec2(rect.size.x, rect.size.y),
                ),
            };
            hint.ui(ui, &view, out);
        }
        if self.closing.asking {
            let mut modal = UnsavedChangesModal {
                new_document: self.closing.new_document.is_some(),
            };
            modal.ui(ui, &view, out);
        } else if let Some(r) = &self.recovery {
            let mut modal = RecoverModal {
                name: r.document.name.clone(),
                file: r.file.clone(),
                age: r.written.map(files::age_text),
            };
            modal.ui(ui, &view, out);
        }
    }
}
