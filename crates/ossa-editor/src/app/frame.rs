//! One frame of the editor: read the input into commands, draw the panels (which push theirs),
//! handle every command, then the chores (gestures, autosave, window title, frame time).

use crate::model::clock::Instant;
use std::path::PathBuf;

use eframe::egui::{self, ViewportCommand};

use super::app::{OssaApp, window_title};
use super::command::Command;
use super::documents;
use super::files;
use super::keys;
use super::panels::notifications::Level;

impl OssaApp {
    /// Draws one frame of the editor and applies what the user did.
    pub fn show(&mut self, ui: &mut egui::Ui, frame: Option<&eframe::Frame>) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        self.now = ctx.input(|i| i.time);
        self.apply_projector(&ctx);
        self.collect_input(&ctx);
        self.update_fk();
        self.draw(ui, frame);
        self.frame_loaded_document();
        let unclaimed = self.keys.take_unclaimed(&ctx);
        self.commands.extend(unclaimed);
        let commands = std::mem::take(&mut self.commands);
        let changed = commands.iter().any(Command::changes_something);
        for command in commands {
            self.handle(&ctx, command);
        }
        if self.editor().in_gesture()
            && !ctx.input(|i| i.pointer.any_down())
            && !self.panels.viewport.transforming()
        {
            self.workspace.end_gesture();
        }
        if changed {
            self.update_fk();
            ctx.request_repaint();
        }
        if ctx.input(|i| i.pointer.any_pressed() || i.pointer.any_released()) {
            // The widgets drew before the click changed their state (a tab, a popup whose first
            // pass is an invisible sizing pass): run the frame again before it is painted, so
            // a slow renderer (0.5 s a frame under lavapipe) does not show the old state.
            ctx.request_discard("a click changes what the frame shows");
        }
        self.autosave_tick(&ctx);
        let title = window_title(self.editor());
        if title != self.session.window_title {
            ctx.send_viewport_cmd(ViewportCommand::Title(title.clone()));
            self.session.window_title = title;
        }
        let own_ms = started.elapsed().as_secs_f64() * 1e3;
        let cpu_ms = frame
            .and_then(|f| f.info().cpu_usage)
            .map(|s| f64::from(s) * 1e3);
        self.session.frame_timer.add(cpu_ms.unwrap_or(own_ms));
    }

    /// Dialog answers, dropped files, shortcuts, pasted poses and close requests of this frame.
    fn collect_input(&mut self, ctx: &egui::Context) {
        if let Some(outcome) = self.dialogs.poll() {
            self.dialog_outcome(outcome);
        }
        for path in files::dropped_paths(ctx) {
            self.commands
                .push(Command::Open(path.display().to_string()));
        }
        let modal_open = self.closing.asking || self.recovery.is_some();
        self.keys.transforming = self.panels.viewport.transforming();
        let pressed = self.keys.take(ctx, modal_open);
        self.commands.extend(pressed);
        self.commands.extend(keys::pasted_poses(ctx));
        self.commands.extend(keys::clipboard_keys(ctx));
        if ctx.input(|i| i.viewport().close_requested())
            && self.editor().is_modified()
            && !self.closing.allowed
        {
            ctx.send_viewport_cmd(ViewportCommand::CancelClose);
            self.closing.asking = true;
        }
    }

    /// Recomputes the world transforms when the document changed, and drops a selection the
    /// document no longer has.
    fn update_fk(&mut self) {
        self.workspace.update();
        let bones = self.workspace.document().skeleton.len();
        if self.session.selection.is_some_and(|b| b >= bones) {
            self.session.selection = None;
        }
        self.session.selected.retain(|&b| b < bones);
    }

    /// Once a new document was drawn: fits the camera to its meshes (bind pose) and bones (the
    /// viewport frames the bones only, before it has the meshes).
    fn frame_loaded_document(&mut self) {
        if !self.frame_new_document {
            return;
        }
        let Some(viewport) = self.panels.viewport.viewport() else {
            return;
        };
        let doc = self.workspace.document();
        let world = self.workspace.world_from_bone();
        if world.len() != doc.skeleton.len() {
            return;
        }
        self.frame_new_document = false;
        if let Some((lo, hi)) = documents::scene_bounds(doc, world) {
            let radius = ((hi - lo).length() * 0.5).max(0.05);
            let camera = &mut self.panels.viewport.options.camera;
            camera.frame((lo + hi) * 0.5, radius, viewport.aspect());
        }
    }

    /// Writes the autosave once per interval while there are unsaved changes.
    fn autosave_tick(&mut self, ctx: &egui::Context) {
        if !self.prefs.autosave {
            return;
        }
        let editor = self.workspace.editor();
        let result = self.autosave.tick(
            self.now,
            editor.document(),
            editor.file().map(PathBuf::as_path),
            editor.is_modified(),
            editor.revision(),
        );
        if let Err(e) = result {
            self.notify(Level::Warning, format!("autosave failed: {e}"));
        }
        ctx.request_repaint_after(std::time::Duration::from_secs_f64(
            files::AUTOSAVE_INTERVAL_SECONDS,
        ));
    }
}
