//! The editor application: owns the workspace (document, undo history, FK), the preferences
//! and the panels. Each frame (`frame.rs`) it reads the input into [`Command`]s, lets the panels
//! draw (`layout.rs`) and push theirs, then handles every command in one place
//! ([`OssaApp::handle`], `command_handling.rs`).

use eframe::egui;

use std::path::PathBuf;

use glam::Affine3A;

use super::command::Command;
use super::files::{self, Autosave, FileDialogs, Recovery};
use super::keys::KeyReader;
use super::panels::animation::AnimationPanels;
use super::panels::coordinates::CoordinatesPanel;
use super::panels::notifications::{Level, Notifications};
use super::panels::paste_pose::PastePoseWindow;
use super::panels::path_prompt::PathPromptWindow;
use super::panels::shortcuts_help::ShortcutsHelp;
use super::state::{PREFERENCES_KEY, Preferences, Session};
use super::viewport::ViewportState;
use super::workspace::Workspace;
use crate::io;
use crate::model::document::Document;
use crate::model::edit::Editor;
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
    /// Open the rotation lab (`ossa lab`; also whenever `builtin:gimbal` is opened).
    pub lab: bool,
    /// Start this lesson in the lab (`ossa lab --lesson NAME`).
    pub lesson: Option<String>,
}

impl AppConfig {
    /// The configuration of a real session: autosave in the storage directory, native dialogs
    /// when a display is there.
    pub fn for_desktop(open: Option<String>) -> AppConfig {
        AppConfig {
            open,
            autosave_path: files::default_autosave_path(),
            native_dialogs: files::native_dialogs_available(),
            lab: false,
            lesson: None,
        }
    }
}

/// The state of a close request.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub(super) struct Closing {
    /// The unsaved-changes question is on screen.
    pub(super) asking: bool,
    /// The user agreed to close: let the next close request through.
    pub(super) allowed: bool,
    /// Close once the pending Save As succeeds.
    pub(super) after_save: bool,
    /// The question is about File → New with this rig, not about closing: the answers replace
    /// the document instead of closing the window.
    pub(super) new_document: Option<Rig>,
}

impl Closing {
    /// The user agreed to close (nothing is pending any more).
    pub(super) const ALLOWED: Closing = Closing {
        asking: false,
        allowed: true,
        after_save: false,
        new_document: None,
    };
}

/// The panels' states (owned by the app, drawn by `layout.rs`).
#[derive(Default)]
pub(super) struct Panels {
    /// The 3D viewport (camera, renderer, drags).
    pub(super) viewport: ViewportState,
    /// The timeline, curve editor and dope sheet.
    pub(super) animation: AnimationPanels,
    /// The coordinates panel (filter, measured group heights).
    pub(super) coordinates: CoordinatesPanel,
    /// The path field that stands in for file dialogs.
    pub(super) path_prompt: PathPromptWindow,
    /// The paste-pose window.
    pub(super) paste_pose: PastePoseWindow,
    /// The pose library window.
    pub(super) pose_library: super::panels::pose_library::PoseLibraryWindow,
    /// The keyboard shortcuts window.
    pub(super) shortcuts: ShortcutsHelp,
    /// The rotation lab.
    pub(super) lab: super::lab::LabState,
    /// Whether the timeline drew this frame (its commands act only then, like its playback).
    pub(super) timeline_drawn: bool,
}

/// The editor.
pub struct OssaApp {
    pub(super) workspace: Workspace,
    pub(super) prefs: Preferences,
    pub(super) session: Session,
    pub(super) notifications: Notifications,
    pub(super) dialogs: FileDialogs,
    pub(super) autosave: Autosave,
    pub(super) recovery: Option<Recovery>,
    pub(super) closing: Closing,
    pub(super) panels: Panels,
    pub(super) keys: KeyReader,
    /// Commands waiting to be handled at the end of the frame.
    pub(super) commands: Vec<Command>,
    /// egui time of the current frame, seconds.
    pub(super) now: f64,
    /// A new document was loaded: frame its meshes and bones once the viewport has drawn it.
    pub(super) frame_new_document: bool,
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
        let mut document = document;
        // The shown pose is q(t) at the shown time (a BVH opens at frame 0's pose, not its rest).
        crate::model::animation::show_time(&mut document);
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
        let mut panels = Panels::default();
        panels.lab.open = config.lab || config.open.as_deref() == Some("builtin:gimbal");
        let mut commands = Vec::new();
        if let Some(lesson) = &config.lesson {
            commands.push(Command::OpenLesson(lesson.clone()));
        }
        OssaApp {
            workspace: Workspace::new(document, file),
            prefs,
            session: Session::default(),
            notifications,
            dialogs: FileDialogs::new(config.native_dialogs),
            autosave,
            recovery,
            closing: Closing::default(),
            panels,
            keys: KeyReader::default(),
            commands,
            now: 0.0,
            frame_new_document: config.open.is_some(),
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
        app.panels.viewport = ViewportState::load(cc.storage);
        app
    }

    /// The document, its file and its history.
    pub fn editor(&self) -> &Editor {
        self.workspace.editor()
    }

    /// The preferences (persisted).
    pub fn preferences(&self) -> &Preferences {
        &self.prefs
    }

    /// The selected bone.
    pub fn selection(&self) -> Option<usize> {
        self.session.selection
    }

    /// Every selected bone (the active one included).
    pub fn selected_bones(&self) -> &[usize] {
        &self.session.selected
    }

    /// The status line's message (what the last key or drag did, or why it could not).
    pub fn status(&self) -> Option<&str> {
        self.session.status.as_deref()
    }

    /// The timeline, curve editor and dope sheet states.
    pub fn animation_panels(&self) -> &AnimationPanels {
        &self.panels.animation
    }

    /// The messages on screen.
    pub fn notifications(&self) -> &Notifications {
        &self.notifications
    }

    /// World transforms of the bones for the current pose (as of the last frame).
    pub fn world_from_bone(&self) -> &[Affine3A] {
        self.workspace.world_from_bone()
    }

    /// The skeleton those transforms were computed on: the document's, with the scales a shown
    /// imported animation drives (the workspace keeps it).
    pub fn shown_skeleton(&self) -> &crate::model::skeleton::Skeleton {
        self.workspace.shown_skeleton()
    }

    /// The 3D viewport's state (camera, last viewport rectangle, drags).
    pub fn viewport(&self) -> &ViewportState {
        &self.panels.viewport
    }

    /// The 3D viewport's state, mutable (options; tests switch to a single-sampled target).
    pub fn viewport_mut(&mut self) -> &mut ViewportState {
        &mut self.panels.viewport
    }

    /// Whether the recovery question is pending.
    pub fn recovery_pending(&self) -> bool {
        self.recovery.is_some()
    }

    /// Queues `command` to be handled at the end of the next frame (the path the panels take).
    pub fn queue(&mut self, command: Command) {
        self.commands.push(command);
    }

    /// Posts a message at the current frame's time.
    pub(super) fn notify(&mut self, level: Level, text: impl Into<String>) {
        self.notifications.push(level, text, self.now);
    }
}

/// The document the editor starts on: the built-in humanoid.
pub(super) fn default_document() -> Document {
    // `Source::load` attaches the built-in body, so the humanoid starts skinned.
    io::Source::Builtin(Rig::Humanoid)
        .load()
        .unwrap_or_else(|_| Document::new("humanoid", Rig::Humanoid.skeleton()))
}

/// The path to save back to for an opened `spec`: project files only (other formats are saved
/// as a new project).
pub(super) fn project_path(spec: &str) -> Option<PathBuf> {
    match io::Source::parse(spec) {
        Ok(io::Source::File(path)) => files::is_project_file(&path).then_some(path),
        _ => None,
    }
}

impl eframe::App for OssaApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.show(ui, Some(frame));
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, PREFERENCES_KEY, &self.prefs);
        self.panels.viewport.save(storage);
    }

    fn on_exit(&mut self) {
        if !self.editor().is_modified() {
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
