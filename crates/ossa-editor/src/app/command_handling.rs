//! The one place where the editor acts on [`Command`]s: [`OssaApp::handle`]. Document changes
//! all go through the workspace's editor (one undo step each, or one per gesture); viewport and
//! timeline commands go to their states' methods.

use eframe::egui::{self, ViewportCommand};

use super::app::{Closing, OssaApp};
use super::command::Command;
use super::layout::view_context;
use super::panels::children;
use super::panels::notifications::Level;
use super::panels::path_prompt::PathPurpose;
use super::panels::timeline::keyed_summary;
use crate::io;
use crate::model::animation::{AnimationEdit, bone_dofs};
use crate::model::edit::{EditCommand, Scope};

impl OssaApp {
    /// Handles one command (the only place where the UI changes the document).
    pub fn handle(&mut self, ctx: &egui::Context, command: Command) {
        if command.is_timeline() {
            self.handle_timeline(&command);
            return;
        }
        match command {
            Command::Edit(edit) => self.apply(edit),
            Command::DeleteSelectedPlant => {
                if let Some(i) = self.panels.animation.mocap.bars.selected.take() {
                    self.apply(crate::model::edit::EditCommand::Plants(
                        crate::model::plant_track::PlantEdit::Delete(i),
                    ));
                }
            }
            Command::BeginGesture(label) => self.workspace.begin_gesture(&label),
            Command::EndGesture => {
                let drag = self.workspace.editor().in_gesture();
                self.workspace.end_gesture();
                if drag {
                    self.report_stuck_pins();
                }
            }
            Command::Status(text) => self.session.status = Some(text),
            Command::Undo => {
                if !self.workspace.undo() {
                    self.notify(Level::Info, "Nothing to undo");
                }
            }
            Command::Redo => {
                if !self.workspace.redo() {
                    self.notify(Level::Info, "Nothing to redo");
                }
            }
            Command::CopyPose => self.copy_pose(ctx),
            Command::ShowPastePose => self.panels.paste_pose.text = Some(String::new()),
            Command::PastePose(text) => self.paste_pose(&text),
            Command::ResetPose => self.apply(EditCommand::ResetPose),
            Command::ResetSelectedBone => {
                if let Some(bone) = self.session.selection {
                    self.apply(EditCommand::ResetBone { bone });
                }
            }
            Command::Notify(level, text) => self.notify(level, text),
            other => self.handle_other(ctx, other),
        }
    }

    /// Selection, panels and preferences, the viewport, and files.
    fn handle_other(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Select(bone) => {
                self.select_in_place(bone);
                self.session.scroll_to_selection = self.session.selection.is_some();
            }
            Command::SelectInPlace(bone) => self.select_in_place(bone),
            Command::ToggleSelect(bone) => self.toggle_select(bone),
            Command::SelectBones { bones, add } => self.select_bones(bones, add),
            Command::SelectParent => {
                let doc = self.workspace.document();
                let parent = self
                    .session
                    .selection
                    .and_then(|b| doc.skeleton.bones()[b].parent);
                if parent.is_some() {
                    self.handle_other(ctx, Command::Select(parent));
                }
            }
            Command::SelectChild => self.select_child(ctx),
            Command::Deselect => self.deselect(ctx),
            Command::HoverCoordinate(dof) => self.session.hovered_dof = Some(dof),
            Command::ToggleBoneTree => self.prefs.show_bone_tree ^= true,
            Command::ToggleCoordinates => self.prefs.show_coordinates ^= true,
            Command::ToggleTimeline => self.prefs.show_timeline ^= true,
            Command::ToggleStatusBar => self.prefs.show_status_bar ^= true,
            Command::ToggleViewportHint => self.prefs.show_viewport_hint ^= true,
            Command::ToggleOnlySelected => self.prefs.only_selected ^= true,
            Command::ToggleEnforceLimits => self.prefs.enforce_limits ^= true,
            Command::FocusFilter => {
                self.prefs.show_coordinates = true;
                self.panels.coordinates.focus_filter = true;
            }
            Command::ShowShortcuts => self.panels.shortcuts.open ^= true,
            lab @ (Command::ToggleLab
            | Command::OpenLesson(_)
            | Command::LessonNext
            | Command::LessonPrevious
            | Command::LessonReset
            | Command::LessonSetUp
            | Command::LessonDone
            | Command::CloseLesson
            | Command::SetUiScale(_)
            | Command::ToggleHighContrast) => self.handle_lab(ctx, lab),
            other => {
                if let Err(other) = self
                    .handle_transform(ctx, other)
                    .or_else(|other| self.handle_clipboard(ctx, other))
                    .or_else(|other| self.handle_viewport(other))
                {
                    self.handle_file(ctx, other);
                }
            }
        }
    }

    /// The viewport's commands; hands any other back.
    fn handle_viewport(&mut self, command: Command) -> Result<(), Command> {
        let view = view_context(&self.workspace, &self.prefs, &self.session, None);
        let viewport = &mut self.panels.viewport;
        match command {
            Command::SetView(standard) => viewport.set_view(standard),
            Command::ToggleProjection => viewport.toggle_projection(),
            Command::FrameSelected => viewport.frame_selected(&view),
            Command::FrameAll => viewport.frame_all(&view),
            Command::TogglePin => {
                if let Some(bone) = self.session.selection {
                    self.apply(EditCommand::TogglePin { bone });
                }
            }
            other => return self.handle_posing(other),
        }
        Ok(())
    }

    /// Files, closing and recovery.
    fn handle_file(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::NewDocument(rig) => {
                if self.editor().is_modified() {
                    self.closing.asking = true;
                    self.closing.new_document = Some(rig);
                } else {
                    self.new_document(rig);
                }
            }
            Command::ShowOpenDialog => self.request_dialog(ctx, PathPurpose::Open),
            Command::Open(spec) => self.open(&spec),
            Command::OpenBytes { name, bytes } => self.open_bytes(&name, &bytes),
            Command::Save => self.save(ctx),
            Command::ShowSaveDialog => self.request_dialog(ctx, PathPurpose::SaveAs),
            Command::SaveAs(path) => self.save_as(ctx, &path),
            Command::ShowExportDialog => self.request_dialog(ctx, PathPurpose::Export),
            Command::Export(path) => self.export_to(&path),
            Command::Quit => {
                if self.editor().is_modified() {
                    self.closing.asking = true;
                } else {
                    self.closing.allowed = true;
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
            }
            Command::SaveAndClose => {
                self.closing.asking = false;
                self.closing.after_save = true;
                self.commands.push(Command::Save);
            }
            Command::CloseWithoutSaving => {
                if let Some(rig) = self.closing.new_document.take() {
                    self.closing.asking = false;
                    self.new_document(rig);
                    return;
                }
                self.closing = Closing::ALLOWED;
                self.autosave.clear();
                ctx.send_viewport_cmd(ViewportCommand::Close);
            }
            Command::CancelClose => {
                self.closing.asking = false;
                self.closing.new_document = None;
            }
            Command::Recover => self.recover(),
            Command::DiscardRecovery => {
                self.recovery = None;
                self.autosave.clear();
            }
            Command::RecoverLater => self.recovery = None,
            // Every other command was handled above.
            _ => {}
        }
    }

    /// The timeline's commands, while the timeline is shown (like its playback).
    fn handle_timeline(&mut self, command: &Command) {
        if !self.panels.timeline_drawn {
            return;
        }
        let changed: Vec<usize> = if *command == Command::InsertKey {
            let doc = self.workspace.document();
            let mut changed: Vec<usize> = self.workspace.editor().changed_since_key().collect();
            changed.extend(bone_dofs(&doc.skeleton, &self.session.selected));
            changed
        } else {
            Vec::new()
        };
        let edits = self.panels.animation.timeline.run(
            command,
            self.workspace.document(),
            self.session.selection,
            &changed,
            self.now,
        );
        for edit in edits {
            let keyed = match &edit {
                EditCommand::Animation(AnimationEdit::InsertKeys { dofs, .. })
                    if *command == Command::InsertKey =>
                {
                    Some(keyed_summary(self.workspace.document(), dofs))
                }
                _ => None,
            };
            if self.try_apply(edit) {
                self.session.status = keyed.or(self.session.status.take());
            }
        }
    }

    /// Applies `edit`, saying why when it is refused.
    pub(super) fn apply(&mut self, edit: EditCommand) {
        self.try_apply(edit);
    }

    /// Applies `edit`, saying why when it is refused; returns whether it was accepted. After a
    /// pose edit outside a drag, says when a pin could not hold.
    pub(super) fn try_apply(&mut self, edit: EditCommand) -> bool {
        let pose = edit.scope() == Scope::Pose;
        match self.workspace.apply(edit) {
            Ok(_) => {
                if pose && !self.workspace.editor().in_gesture() {
                    self.report_stuck_pins();
                }
                true
            }
            Err(e) => {
                self.notify(Level::Warning, e.to_string());
                false
            }
        }
    }

    /// Says in the status line which pins the last pose edit could not hold (their joints were
    /// set directly).
    pub(super) fn report_stuck_pins(&mut self) {
        let doc = self.workspace.document();
        let Some(report) = self.workspace.editor().pin_hold_report() else {
            return;
        };
        if report.stuck.is_empty() {
            return;
        }
        let names: Vec<&str> = report
            .stuck
            .iter()
            .filter_map(|&b| doc.skeleton.bones().get(b).map(|b| b.name.as_str()))
            .collect();
        self.session.status = Some(format!(
            "Pin {} cannot hold: the joints above it were set directly",
            names.join(", ")
        ));
    }

    /// Selects `bone` (if the document has it) without scrolling the panels to it.
    fn select_in_place(&mut self, bone: Option<usize>) {
        let bones = self.workspace.document().skeleton.len();
        self.session.selection = bone.filter(|&b| b < bones);
        self.session.selected.clear();
        self.session.selected.extend(self.session.selection);
    }

    /// Shift-click: adds `bone` to the selection as the active bone, or removes it (the last
    /// one selected before becomes active).
    fn toggle_select(&mut self, bone: usize) {
        if bone >= self.workspace.document().skeleton.len() {
            return;
        }
        let selected = &mut self.session.selected;
        if let Some(i) = selected.iter().position(|&b| b == bone) {
            selected.remove(i);
            if self.session.selection == Some(bone) {
                self.session.selection = selected.last().copied();
            }
        } else {
            selected.push(bone);
            self.session.selection = Some(bone);
            self.session.scroll_to_selection = true;
        }
    }

    /// Box select: `bones` become the selection (`add`: join it); the active bone stays when
    /// still selected, else the first of the box.
    fn select_bones(&mut self, bones: Vec<usize>, add: bool) {
        let n = self.workspace.document().skeleton.len();
        if !add {
            self.session.selected.clear();
        }
        for b in bones.into_iter().filter(|&b| b < n) {
            if !self.session.selected.contains(&b) {
                self.session.selected.push(b);
            }
        }
        let selected = &self.session.selected;
        if !self
            .session
            .selection
            .is_some_and(|a| selected.contains(&a))
        {
            self.session.selection = selected.first().copied();
            self.session.scroll_to_selection = self.session.selection.is_some();
        }
        let count = selected.len();
        self.session.status = Some(format!(
            "{count} bone{} selected (Shift+click adds or removes one)",
            if count == 1 { "" } else { "s" }
        ));
    }

    /// Selects the first child of the selected bone, or the first bone when none is selected.
    fn select_child(&mut self, ctx: &egui::Context) {
        let doc = self.workspace.document();
        let selection = self.session.selection;
        let child = match selection.and_then(|b| children(doc, b).next()) {
            Some(c) => Some(c),
            None if selection.is_none() && !doc.skeleton.is_empty() => Some(0),
            None => None,
        };
        if child.is_some() {
            self.handle_other(ctx, Command::Select(child));
        }
    }

    /// Escape: closes the path field or the paste window, else the shortcuts window, else
    /// deselects.
    fn deselect(&mut self, ctx: &egui::Context) {
        if self.panels.path_prompt.prompt.take().is_some()
            || self.panels.paste_pose.text.take().is_some()
        {
            return;
        }
        if std::mem::take(&mut self.panels.shortcuts.open) {
            return;
        }
        self.handle_other(ctx, Command::Select(None));
    }

    /// Copies the pose as pose JSON to the clipboard.
    fn copy_pose(&mut self, ctx: &egui::Context) {
        let doc = self.workspace.document();
        let json = io::pose::to_json(doc.skeleton.layout(), &doc.pose);
        let text = serde_json::to_string_pretty(&json).unwrap_or_default();
        ctx.copy_text(text);
        let n = doc.pose.len();
        self.notify(
            Level::Info,
            format!("Copied the pose ({n} coordinates) as JSON"),
        );
    }

    /// Applies a pose JSON text to the current pose.
    fn paste_pose(&mut self, text: &str) {
        let doc = self.workspace.document();
        let mut pose = doc.pose.clone();
        match io::pose::apply_text(&doc.skeleton, text, &mut pose) {
            Ok(()) => self.apply(EditCommand::SetPose {
                pose,
                label: "Paste pose".into(),
            }),
            Err(m) => self.notify(Level::Error, format!("pasted pose: {m}")),
        }
    }
}
