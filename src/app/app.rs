//! The editor application: owns the [`Editor`] (document + undo), lays out the panels, turns
//! shortcuts, drops and dialog answers into [`Action`]s, and applies every action in one place
//! ([`OssaApp::handle`]) after the panels have drawn.

use eframe::egui;

use std::path::{Path, PathBuf};
use std::time::Instant;

use eframe::egui::{Color32, ViewportCommand};
use glam::Affine3A;

use super::action::Action;
use super::files::{self, Autosave, DialogOutcome, FileDialogs, Recovery};
use super::panels::bone_tree::bone_tree;
use super::panels::coordinates::coordinates_panel;
use super::panels::dialogs::{CloseAnswer, RecoverAnswer, recover_modal, unsaved_changes_modal};
use super::panels::menu_bar::{MenuInfo, menu_bar};
use super::panels::notifications::{Level, Notifications};
use super::panels::paste_pose::paste_pose_window;
use super::panels::path_prompt::{PathPrompt, PathPurpose, path_prompt_window};
use super::panels::shortcuts_help::shortcuts_window;
use super::panels::status_bar::{StatusInfo, status_bar};
use super::panels::{View, children};
use super::shortcuts::{self, Command, Handler};
use super::state::{PREFERENCES_KEY, Preferences, Session};
use crate::io;
use crate::model::document::Document;
use crate::model::edit::{EditCommand, Editor};
use crate::model::fk;
use crate::model::rigs::Rig;

/// How the editor starts.
#[derive(Clone, Debug, Default)]
pub struct AppConfig {
    /// A file (or `builtin:NAME`) to open instead of the built-in humanoid.
    pub open: Option<String>,
    /// Where autosave writes (`None`: autosave off).
    pub autosave_path: Option<PathBuf>,
    /// Whether to try native file dialogs (otherwise the path field is used).
    pub native_dialogs: bool,
}

impl AppConfig {
    /// The configuration of a real session: autosave in the storage directory, native dialogs
    /// when a display is there.
    pub fn for_desktop(open: Option<String>) -> AppConfig {
        AppConfig {
            open,
            autosave_path: files::default_autosave_path(),
            native_dialogs: files::native_dialogs_available(),
        }
    }
}

/// The state of a close request.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
struct Closing {
    /// The unsaved-changes question is on screen.
    asking: bool,
    /// The user agreed to close: let the next close request through.
    allowed: bool,
    /// Close once the pending Save As succeeds.
    after_save: bool,
}

/// The editor.
pub struct OssaApp {
    editor: Editor,
    prefs: Preferences,
    session: Session,
    notifications: Notifications,
    dialogs: FileDialogs,
    path_prompt: Option<PathPrompt>,
    autosave: Autosave,
    recovery: Option<Recovery>,
    closing: Closing,
    world_from_bone: Vec<Affine3A>,
    fk_revision: Option<u64>,
    rig_key: (usize, usize),
    rig_size: f64,
    actions: Vec<Action>,
    now: f64,
    animation: super::timeline::AnimationPanels,
    /// The 3D viewport's state (camera, renderer, drags; owned by `app::viewport`).
    viewport: super::viewport::ViewportState,
}

impl OssaApp {
    /// An editor with default preferences (tests, or before eframe storage is available).
    pub fn new(config: AppConfig) -> OssaApp {
        let mut notifications = Notifications::default();
        let (document, file) = match &config.open {
            Some(spec) => match io::load_document(spec) {
                Ok(doc) => {
                    for warning in &doc.warnings {
                        notifications.push(Level::Warning, format!("{spec}: {warning}"), 0.0);
                    }
                    (doc, project_path(spec))
                }
                Err(e) => {
                    notifications.push(
                        Level::Error,
                        format!("{e} (opened the built-in humanoid instead)"),
                        0.0,
                    );
                    (default_document(), None)
                }
            },
            None => (default_document(), None),
        };
        let autosave = Autosave::new(config.autosave_path.clone());
        let recovery = match autosave.find() {
            Some(Ok(r)) => Some(r),
            Some(Err(e)) => {
                notifications.push(
                    Level::Warning,
                    format!("autosave could not be read: {e}"),
                    0.0,
                );
                None
            }
            None => None,
        };
        let mut prefs = Preferences::default();
        if let Some(file) = &file {
            prefs.add_recent(&file.display().to_string());
        }
        OssaApp {
            editor: Editor::new(document, file),
            prefs,
            session: Session::default(),
            notifications,
            dialogs: FileDialogs::new(config.native_dialogs),
            path_prompt: None,
            autosave,
            recovery,
            closing: Closing::default(),
            world_from_bone: Vec::new(),
            fk_revision: None,
            rig_key: (0, 0),
            rig_size: 1.0,
            actions: Vec::new(),
            now: 0.0,
            animation: Default::default(),
            viewport: Default::default(),
        }
    }

    /// The editor as eframe creates it: preferences from eframe's storage.
    pub fn from_creation_context(cc: &eframe::CreationContext<'_>, config: AppConfig) -> OssaApp {
        let mut app = OssaApp::new(config);
        if let Some(prefs) = cc
            .storage
            .and_then(|s| eframe::get_value::<Preferences>(s, PREFERENCES_KEY))
        {
            let recent = std::mem::take(&mut app.prefs.recent_files);
            app.prefs = prefs;
            for file in recent.iter().rev() {
                app.prefs.add_recent(file);
            }
        }
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        app.viewport = super::viewport::ViewportState::load(cc.storage);
        app
    }

    /// The document, its file and its history.
    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    /// The preferences (persisted).
    pub fn preferences(&self) -> &Preferences {
        &self.prefs
    }

    /// The selected bone.
    pub fn selection(&self) -> Option<usize> {
        self.session.selection
    }

    /// The timeline, curve editor and dope sheet states.
    pub fn animation_panels(&self) -> &super::timeline::AnimationPanels {
        &self.animation
    }

    /// The messages on screen.
    pub fn notifications(&self) -> &Notifications {
        &self.notifications
    }

    /// World transforms of the bones for the current pose (as of the last frame).
    pub fn world_from_bone(&self) -> &[Affine3A] {
        &self.world_from_bone
    }

    /// The 3D viewport's state (camera, last viewport rectangle, drags).
    pub fn viewport(&self) -> &super::viewport::ViewportState {
        &self.viewport
    }

    /// The 3D viewport's state, mutable (options; tests switch to a single-sampled target).
    pub fn viewport_mut(&mut self) -> &mut super::viewport::ViewportState {
        &mut self.viewport
    }

    /// Whether the recovery question is pending.
    pub fn recovery_pending(&self) -> bool {
        self.recovery.is_some()
    }

    /// Queues `action` to be handled at the end of the next frame (the path the panels take).
    pub fn queue(&mut self, action: Action) {
        self.actions.push(action);
    }

    /// Writes the autosave file now (normally done once a minute when there are unsaved changes).
    pub fn autosave_now(&mut self) {
        let result = self.autosave.write(
            self.editor.document(),
            self.editor.file().map(PathBuf::as_path),
        );
        if let Err(e) = result {
            self.notifications
                .push(Level::Warning, format!("autosave failed: {e}"), self.now);
        }
    }

    /// Draws one frame of the editor and applies what the user did.
    pub fn show(&mut self, ui: &mut egui::Ui, frame: Option<&eframe::Frame>) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        self.now = ctx.input(|i| i.time);
        self.collect_input(&ctx);
        self.update_fk();
        self.draw(ui, &ctx, frame);
        let actions = std::mem::take(&mut self.actions);
        // (Hover reports come every frame the pointer rests on a row: they change nothing.)
        let changed = actions
            .iter()
            .any(|a| !matches!(a, Action::HoverCoordinate(_)));
        for action in actions {
            self.handle(&ctx, action);
        }
        if self.editor.in_gesture() && !ctx.input(|i| i.pointer.any_down()) {
            self.editor.end_gesture();
        }
        if changed {
            self.update_fk();
            ctx.request_repaint();
        }
        if self.prefs.autosave {
            let doc = self.editor.document();
            let result = self.autosave.tick(
                self.now,
                doc,
                self.editor.file().map(PathBuf::as_path),
                self.editor.is_modified(),
                self.editor.revision(),
            );
            if let Err(e) = result {
                self.notifications
                    .push(Level::Warning, format!("autosave failed: {e}"), self.now);
            }
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(
                files::AUTOSAVE_INTERVAL_SECONDS,
            ));
        }
        let title = window_title(&self.editor);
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

    /// Shortcuts, dropped files, pasted poses, dialog answers and close requests of this frame.
    fn collect_input(&mut self, ctx: &egui::Context) {
        if let Some(outcome) = self.dialogs.poll() {
            self.dialog_outcome(outcome);
        }
        for path in files::dropped_paths(ctx) {
            self.actions.push(Action::Open(path.display().to_string()));
        }
        let modal_open = self.closing.asking || self.recovery.is_some();
        for command in shortcuts::take_pressed(ctx, Handler::App) {
            if modal_open && command != Command::ShowShortcuts {
                continue;
            }
            self.shortcut(command);
        }
        if !ctx.egui_wants_keyboard_input() {
            let pasted: Vec<String> = ctx.input(|i| {
                i.events
                    .iter()
                    .filter_map(|e| match e {
                        egui::Event::Paste(text) if text.contains("\"dofs\"") => Some(text.clone()),
                        _ => None,
                    })
                    .collect()
            });
            self.actions
                .extend(pasted.into_iter().map(Action::PastePose));
        }
        if ctx.input(|i| i.viewport().close_requested())
            && self.editor.is_modified()
            && !self.closing.allowed
        {
            ctx.send_viewport_cmd(ViewportCommand::CancelClose);
            self.closing.asking = true;
        }
    }

    fn shortcut(&mut self, command: Command) {
        let selection = self.session.selection;
        let doc = self.editor.document();
        let action = match command {
            Command::New => Action::NewDocument(Rig::Humanoid),
            Command::Open => Action::ShowOpenDialog,
            Command::Save => Action::Save,
            Command::SaveAs => Action::ShowSaveDialog,
            Command::Quit => Action::Quit,
            Command::Undo => Action::Undo,
            Command::Redo => Action::Redo,
            Command::CopyPose => Action::CopyPose,
            Command::PastePose => Action::ShowPastePose,
            Command::ResetPose => Action::Edit(EditCommand::ResetPose),
            Command::ResetBone => Action::ResetSelectedBone,
            Command::Deselect => {
                if self.path_prompt.take().is_some() || self.session.paste_text.take().is_some() {
                    return;
                }
                if std::mem::take(&mut self.session.show_shortcuts) {
                    return;
                }
                Action::Select(None)
            }
            Command::SelectParent => match selection.and_then(|b| doc.skeleton.bones()[b].parent) {
                Some(p) => Action::Select(Some(p)),
                None => return,
            },
            Command::SelectChild => match selection.and_then(|b| children(doc, b).next()) {
                Some(c) => Action::Select(Some(c)),
                None if selection.is_none() && !doc.skeleton.is_empty() => Action::Select(Some(0)),
                None => return,
            },
            Command::ToggleBoneTree => {
                self.prefs.show_bone_tree ^= true;
                return;
            }
            Command::ToggleCoordinates => {
                self.prefs.show_coordinates ^= true;
                return;
            }
            Command::FocusFilter => {
                self.prefs.show_coordinates = true;
                self.session.focus_filter = true;
                return;
            }
            Command::ShowShortcuts => Action::ToggleShortcutsHelp,
            _ => return,
        };
        self.actions.push(action);
    }

    /// Recomputes the world transforms when the document changed (no allocation unless the
    /// number of bones changed).
    fn update_fk(&mut self) {
        if self.fk_revision == Some(self.editor.revision()) {
            return;
        }
        let doc = self.editor.document();
        self.world_from_bone
            .resize(doc.skeleton.len(), Affine3A::IDENTITY);
        fk::forward(
            &doc.skeleton,
            &doc.pose,
            Affine3A::IDENTITY,
            &mut self.world_from_bone,
        );
        self.fk_revision = Some(self.editor.revision());
        let key = (doc.skeleton.bones().as_ptr() as usize, doc.skeleton.len());
        if key != self.rig_key {
            self.rig_key = key;
            self.rig_size = rig_size(&self.world_from_bone);
            self.session.group_heights.clear();
        }
        if self
            .session
            .selection
            .is_some_and(|b| b >= doc.skeleton.len())
        {
            self.session.selection = None;
        }
    }

    fn draw(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, frame: Option<&eframe::Frame>) {
        let view = View {
            doc: self.editor.document(),
            selection: self.session.selection,
            enforce_limits: self.prefs.enforce_limits,
            rig_size: self.rig_size,
        };
        let menu_info = MenuInfo {
            undo: self.editor.undo_label(),
            redo: self.editor.redo_label(),
            has_file: self.editor.file().is_some(),
        };
        egui::Panel::top("ossa.menu").show(ui, |ui| {
            menu_bar(ui, &view, &menu_info, &mut self.prefs, &mut self.actions)
        });
        if self.prefs.show_status_bar {
            let info = StatusInfo {
                file: self.editor.file().map(PathBuf::as_path),
                modified: self.editor.is_modified(),
                frame_ms: self.session.frame_timer.ms(),
                undo_steps: self.editor.undo_len(),
            };
            egui::Panel::bottom("ossa.status").show(ui, |ui| status_bar(ui, &view, &info));
        }
        // Last frame's hovered coordinate row (rows report it while drawn, below).
        self.animation.timeline.hovered_dof = self.session.hovered_dof.take();
        egui::Panel::bottom("ossa.animation")
            .resizable(true)
            .default_size(280.0)
            .min_size(120.0)
            .show_collapsible(ui, &mut self.prefs.show_timeline, |ui| {
                super::timeline::bottom_panel(
                    ui,
                    &mut self.animation,
                    view.doc,
                    view.selection,
                    &mut self.actions,
                )
            });
        let scroll = self.session.scroll_to_selection;
        egui::Panel::left("ossa.bone_tree")
            .default_size(210.0)
            .min_size(140.0)
            .show_collapsible(ui, &mut self.prefs.show_bone_tree, |ui| {
                self.viewport.ik_panel(ui, &view, &mut self.actions);
                bone_tree(ui, &view, scroll, &mut self.actions);
            });
        let mut show_coordinates = self.prefs.show_coordinates;
        egui::Panel::right("ossa.coordinates")
            .default_size(380.0)
            .min_size(280.0)
            .show_collapsible(ui, &mut show_coordinates, |ui| {
                coordinates_panel(
                    ui,
                    &view,
                    &mut self.session,
                    &mut self.prefs,
                    &mut self.actions,
                );
            });
        self.prefs.show_coordinates = show_coordinates;
        egui::CentralPanel::no_frame().show(ui, |ui| {
            // The viewport contract (see `crate::app` docs); `app::viewport` owns the drawing.
            let view_context = super::ViewContext {
                document: view.doc,
                world_from_bone: &self.world_from_bone,
                selection: view.selection,
                revision: self.editor.revision(),
                enforce_limits: view.enforce_limits,
            };
            self.actions.extend(super::viewport::show(
                ui,
                frame,
                &mut self.viewport,
                &view_context,
            ));
            if files::files_hovering(ctx) {
                let rect = ui.max_rect();
                ui.painter()
                    .rect_filled(rect, 0.0, Color32::from_black_alpha(160));
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "Drop to open",
                    egui::FontId::proportional(28.0),
                    Color32::WHITE,
                );
            }
        });
        shortcuts_window(ctx, &mut self.session.show_shortcuts);
        if let Some(action) =
            path_prompt_window(ctx, &mut self.path_prompt, &self.prefs.recent_files)
        {
            self.actions.push(action);
        }
        if let Some(action) = paste_pose_window(ctx, &mut self.session.paste_text) {
            self.actions.push(action);
        }
        self.notifications.show(ctx);
        if self.closing.asking {
            match unsaved_changes_modal(ctx, &self.editor.document().name) {
                Some(CloseAnswer::Save) => {
                    self.closing.asking = false;
                    self.closing.after_save = true;
                    self.actions.push(Action::Save);
                }
                Some(CloseAnswer::Discard) => {
                    self.closing = Closing {
                        asking: false,
                        allowed: true,
                        after_save: false,
                    };
                    self.autosave.clear();
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
                Some(CloseAnswer::Cancel) => self.closing.asking = false,
                None => {}
            }
        } else if let Some(r) = &self.recovery {
            let age = r.written.map(files::age_text);
            match recover_modal(ctx, &r.document.name, r.file.as_deref(), age.as_deref()) {
                Some(RecoverAnswer::Recover) => self.actions.push(Action::Recover),
                Some(RecoverAnswer::Discard) => self.actions.push(Action::DiscardRecovery),
                Some(RecoverAnswer::Later) => self.recovery = None,
                None => {}
            }
        }
    }

    fn notify(&mut self, level: Level, text: impl Into<String>) {
        self.notifications.push(level, text, self.now);
    }

    fn apply(&mut self, command: EditCommand) {
        if let Err(e) = self.editor.apply(command) {
            self.notify(Level::Warning, e.to_string());
        }
    }

    /// Applies one action (the only place where the UI changes the document).
    pub fn handle(&mut self, ctx: &egui::Context, action: Action) {
        match action {
            Action::Edit(command) => self.apply(command),
            Action::BeginGesture(label) => self.editor.begin_gesture(&label),
            Action::EndGesture => self.editor.end_gesture(),
            Action::Select(bone) => {
                self.session.selection =
                    bone.filter(|&b| b < self.editor.document().skeleton.len());
                self.session.scroll_to_selection = self.session.selection.is_some();
            }
            Action::SelectInPlace(bone) => {
                self.session.selection =
                    bone.filter(|&b| b < self.editor.document().skeleton.len());
            }
            Action::HoverCoordinate(dof) => self.session.hovered_dof = Some(dof),
            Action::Undo => {
                if !self.editor.undo() {
                    self.notify(Level::Info, "Nothing to undo");
                }
            }
            Action::Redo => {
                if !self.editor.redo() {
                    self.notify(Level::Info, "Nothing to redo");
                }
            }
            Action::NewDocument(rig) => match io::Source::Builtin(rig).load() {
                Ok(doc) => self.replace_document(doc, None),
                Err(e) => self.notify(Level::Error, e.to_string()),
            },
            Action::ShowOpenDialog => self.request_dialog(ctx, PathPurpose::Open),
            Action::Open(spec) => self.open(&spec),
            Action::Save => match self
                .editor
                .file()
                .filter(|f| files::is_project_file(f))
                .cloned()
            {
                Some(path) => self.save_to(ctx, path),
                None => self.request_dialog(ctx, PathPurpose::SaveAs),
            },
            Action::ShowSaveDialog => self.request_dialog(ctx, PathPurpose::SaveAs),
            Action::SaveAs(path) => self.save_to(ctx, files::with_project_extension(&path)),
            Action::ShowExportDialog => self.request_dialog(ctx, PathPurpose::Export),
            Action::Export(path) => self.export_to(&path),
            Action::CopyPose => {
                let doc = self.editor.document();
                let json = io::pose::to_json(doc.skeleton.layout(), &doc.pose);
                let text = serde_json::to_string_pretty(&json).unwrap_or_default();
                ctx.copy_text(text);
                let n = doc.pose.len();
                self.notify(
                    Level::Info,
                    format!("Copied the pose ({n} coordinates) as JSON"),
                );
            }
            Action::ShowPastePose => self.session.paste_text = Some(String::new()),
            Action::PastePose(text) => {
                let doc = self.editor.document();
                let mut pose = doc.pose.clone();
                match io::pose::apply_text(&doc.skeleton, &text, &mut pose) {
                    Ok(()) => self.apply(EditCommand::SetPose {
                        pose,
                        label: "Paste pose".into(),
                    }),
                    Err(m) => self.notify(Level::Error, format!("pasted pose: {m}")),
                }
            }
            Action::ResetSelectedBone => {
                if let Some(bone) = self.session.selection {
                    self.apply(EditCommand::ResetBone { bone });
                }
            }
            Action::Notify(level, text) => self.notify(level, text),
            Action::ToggleShortcutsHelp => self.session.show_shortcuts ^= true,
            Action::Quit => {
                if self.editor.is_modified() {
                    self.closing.asking = true;
                } else {
                    self.closing.allowed = true;
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
            }
            Action::Recover => {
                if let Some(r) = self.recovery.take() {
                    let name = r.document.name.clone();
                    self.apply(EditCommand::ReplaceDocument {
                        document: Box::new(r.document),
                        file: r.file,
                    });
                    self.editor.mark_unsaved();
                    self.session.selection = None;
                    self.notify(
                        Level::Info,
                        format!("Recovered \"{name}\" from the autosave; save it to keep it"),
                    );
                }
            }
            Action::DiscardRecovery => {
                self.recovery = None;
                self.autosave.clear();
            }
        }
    }

    fn replace_document(&mut self, doc: Document, file: Option<PathBuf>) {
        self.apply(EditCommand::ReplaceDocument {
            document: Box::new(doc),
            file: file.clone(),
        });
        self.editor.mark_saved(file);
        self.session.selection = None;
    }

    fn open(&mut self, spec: &str) {
        match io::load_document(spec) {
            Ok(doc) => {
                let file = project_path(spec);
                if matches!(io::Source::parse(spec), Ok(io::Source::File(_))) {
                    self.prefs.add_recent(spec);
                }
                // What the loader skipped or repaired (unsupported glTF features, meshes that
                // could not be found) goes beside the message that the file opened.
                for warning in &doc.warnings {
                    self.notify(Level::Warning, format!("{spec}: {warning}"));
                }
                self.replace_document(doc, file);
                self.notify(Level::Info, format!("Opened {spec}"));
            }
            Err(e) => self.notify(Level::Error, format!("Could not open the file. {e}")),
        }
    }

    fn save_to(&mut self, ctx: &egui::Context, path: PathBuf) {
        match io::project::save(self.editor.document(), &path) {
            Ok(()) => {
                self.editor.mark_saved(Some(path.clone()));
                self.prefs.add_recent(&path.display().to_string());
                self.autosave.clear();
                self.notify(Level::Info, format!("Saved {}", path.display()));
                if self.closing.after_save {
                    self.closing = Closing {
                        asking: false,
                        allowed: true,
                        after_save: false,
                    };
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
            }
            Err(e) => {
                self.closing.after_save = false;
                self.notify(Level::Error, format!("Could not save. {e}"));
            }
        }
    }

    /// Writes the document to `path` as glTF or BVH by its extension, and says how it went.
    fn export_to(&mut self, path: &Path) {
        let doc = self.editor.document();
        match io::export(doc, path) {
            Ok(()) => {
                let what = doc.clip.as_ref().map_or_else(
                    || "the pose".to_string(),
                    |c| format!("clip '{}' ({:.2} s)", c.name, c.duration),
                );
                let message = format!("Exported the skeleton and {what} to {}", path.display());
                self.notify(Level::Info, message);
            }
            Err(e) => self.notify(Level::Error, format!("Could not export. {e}")),
        }
    }

    fn request_dialog(&mut self, ctx: &egui::Context, purpose: PathPurpose) {
        let current = self.editor.file().cloned();
        let directory = current
            .as_deref()
            .and_then(Path::parent)
            .map(Path::to_path_buf);
        let extension = if purpose == PathPurpose::Export {
            "glb"
        } else {
            "ossa"
        };
        let file_name = format!(
            "{}.{extension}",
            if self.editor.document().name.is_empty() {
                "untitled"
            } else {
                &self.editor.document().name
            }
        );
        if let Some(outcome) = self.dialogs.request(purpose, directory, &file_name, ctx) {
            self.dialog_outcome(outcome);
        }
    }

    fn dialog_outcome(&mut self, outcome: DialogOutcome) {
        match outcome {
            DialogOutcome::Picked(PathPurpose::Open, path) => {
                self.actions.push(Action::Open(path.display().to_string()))
            }
            DialogOutcome::Picked(PathPurpose::SaveAs, path) => {
                self.actions.push(Action::SaveAs(path))
            }
            DialogOutcome::Picked(PathPurpose::Export, path) => {
                self.actions.push(Action::Export(path))
            }
            DialogOutcome::Cancelled => self.closing.after_save = false,
            DialogOutcome::Unavailable(purpose) => {
                let start = match purpose {
                    PathPurpose::Open => String::new(),
                    PathPurpose::Export => std::env::current_dir()
                        .unwrap_or_default()
                        .join(format!("{}.glb", self.editor.document().name))
                        .display()
                        .to_string(),
                    PathPurpose::SaveAs => self
                        .editor
                        .file()
                        .map(|f| f.display().to_string())
                        .unwrap_or_else(|| {
                            let dir = std::env::current_dir().unwrap_or_default();
                            dir.join(format!("{}.ossa", self.editor.document().name))
                                .display()
                                .to_string()
                        }),
                };
                let note = "No file dialog is available here; type the path.".to_string();
                self.path_prompt = Some(PathPrompt::new(purpose, start, Some(note)));
            }
        }
    }
}

/// The document the editor starts on: the built-in humanoid.
fn default_document() -> Document {
    // `Source::load` attaches the built-in body, so the humanoid starts skinned.
    io::Source::Builtin(Rig::Humanoid)
        .load()
        .ok()
        .unwrap_or_else(|| Document::new("humanoid", Rig::Humanoid.skeleton()))
}

/// The path to save back to for an opened `spec`: project files only (other formats are saved
/// as a new project).
fn project_path(spec: &str) -> Option<PathBuf> {
    match io::Source::parse(spec) {
        Ok(io::Source::File(path)) => files::is_project_file(&path).then_some(path),
        _ => None,
    }
}

/// The rig's extent: the largest distance of a joint from the first root (at least 0.1).
fn rig_size(world_from_bone: &[Affine3A]) -> f64 {
    let Some(root) = world_from_bone.first() else {
        return 1.0;
    };
    let extent = world_from_bone
        .iter()
        .map(|w| (w.translation - root.translation).length())
        .fold(0.0f32, f32::max);
    f64::from(extent).max(0.1)
}

impl eframe::App for OssaApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.show(ui, Some(frame));
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, PREFERENCES_KEY, &self.prefs);
        self.viewport.save(storage);
    }

    fn on_exit(&mut self) {
        if !self.editor.is_modified() {
            self.autosave.clear();
        }
    }
}

/// The text of the editor's window title for `editor`'s document.
pub fn window_title(editor: &Editor) -> String {
    let name = &editor.document().name;
    let star = if editor.is_modified() { "*" } else { "" };
    format!("{star}{name} — ossa")
}
