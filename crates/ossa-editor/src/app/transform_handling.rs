//! The G / R modal transforms' commands (part of [`OssaApp::handle`]): start one on the
//! selected bones with the pointer over the viewport, feed it the modal's keys, and make its
//! pose one gesture: confirmed it is one undo step (the pins held after each change like after
//! any pose edit), cancelled the pose is back exactly as before.

use eframe::egui;
use glam::Vec2;

use super::app::OssaApp;
use super::command::Command;
use super::layout::view_context;
use super::viewport::transform_modal::{ModalKey, Outcome, TransformMode};
use crate::model::edit::EditCommand;

/// What S says: there is nothing to scale.
pub const NO_SCALE: &str =
    "S: ossa's bones are rigid (no scale): R rotates a bone, G moves a root or slider";

impl OssaApp {
    /// The transform commands; hands any other back.
    pub(super) fn handle_transform(
        &mut self,
        ctx: &egui::Context,
        command: Command,
    ) -> Result<(), Command> {
        match command {
            Command::StartTransform(mode) => self.start_transform(ctx, mode),
            Command::TransformKey(key) => self.transform_key(key),
            Command::TransformFollow => self.update_transform(),
            Command::ScaleBones => self.session.status = Some(NO_SCALE.into()),
            other => return Err(other),
        }
        Ok(())
    }

    /// R / G: starts the modal on the selected bone when the pointer is over the viewport.
    fn start_transform(&mut self, ctx: &egui::Context, mode: TransformMode) {
        let Some(viewport) = self.panels.viewport.viewport() else {
            return;
        };
        let inside = ctx
            .input(|i| i.pointer.latest_pos())
            .map(|p| Vec2::new(p.x, p.y))
            .filter(|p| {
                let (lo, hi) = (viewport.min, viewport.min + viewport.size);
                p.cmpge(lo).all() && p.cmple(hi).all()
            });
        let key = match mode {
            TransformMode::Rotate => "R",
            TransformMode::Grab => "G",
        };
        let Some(cursor) = inside else {
            self.session.status = Some(format!(
                "{key} acts in the viewport: move the pointer over it and press {key} again"
            ));
            return;
        };
        // The active bone first (the pivot), then the others selected.
        let active = self.session.selection;
        let others = self.session.selected.iter().copied();
        let bones: Vec<usize> = active
            .into_iter()
            .chain(others.filter(|&b| Some(b) != active))
            .collect();
        let view = view_context(&self.workspace, &self.prefs, &self.session, None);
        match self
            .panels
            .viewport
            .start_transform(mode, &view, &bones, cursor)
        {
            Ok(label) => {
                self.workspace.begin_gesture(&label);
                self.update_transform();
            }
            Err(reason) => self.session.status = Some(reason),
        }
    }

    /// One key of the running modal.
    fn transform_key(&mut self, key: ModalKey) {
        let summary = self.panels.viewport.transform_summary().unwrap_or_default();
        let doc = self.workspace.document();
        match self.panels.viewport.transform_key(doc, key) {
            Outcome::Running => self.update_transform(),
            Outcome::Confirmed => {
                self.workspace.end_gesture();
                self.session.status = Some(format!("{summary} (Ctrl+Z undoes it)"));
                self.report_stuck_pins();
            }
            Outcome::Cancelled => {
                self.workspace.cancel_gesture();
                let verb = summary.split(' ').next().unwrap_or("Transform");
                self.session.status = Some(format!("{verb} cancelled: the pose is as before"));
            }
        }
    }

    /// Applies the running modal's pose (inside its gesture) and shows its state.
    fn update_transform(&mut self) {
        let doc = self.workspace.document();
        let Some((pose, status)) = self
            .panels
            .viewport
            .transform_pose(doc, self.prefs.enforce_limits)
        else {
            return;
        };
        if pose != doc.pose {
            self.apply(EditCommand::SetPose {
                pose,
                label: "Transform".into(),
            });
        }
        self.session.status = Some(status);
    }
}
