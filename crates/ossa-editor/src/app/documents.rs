//! What the file commands do: open, save, export and recover documents, and ask for paths (a
//! native dialog, or the path field when none can be shown).

use eframe::egui::{self, ViewportCommand};

use std::path::{Path, PathBuf};

use super::app::{Closing, OssaApp, project_path};
use super::command::Command;
use super::files::{self, DialogOutcome};
use super::panels::notifications::Level;
use super::panels::path_prompt::{PathPrompt, PathPurpose};
use crate::io;
use crate::model::document::Document;
use crate::model::edit::EditCommand;
use crate::model::rigs::Rig;

impl OssaApp {
    /// Makes `doc` the document, saved in `file` (New, Open): a fresh view of it (no selection,
    /// no coordinate filter, the coordinates scrolled to the top, the camera framing its meshes
    /// and bones).
    pub(super) fn replace_document(&mut self, mut doc: Document, file: Option<PathBuf>) {
        // The shown pose is q(t) at the shown time (a BVH opens at frame 0's pose, not its rest).
        crate::model::animation::show_time(&mut doc);
        self.apply(EditCommand::ReplaceDocument {
            document: Box::new(doc),
            file: file.clone(),
        });
        self.workspace.mark_saved(file);
        self.session.selection = None;
        self.panels.coordinates.reset_view();
        self.frame_new_document = true;
    }

    /// File → New with `rig` (after the unsaved-changes question, if any).
    pub(super) fn new_document(&mut self, rig: Rig) {
        match io::Source::Builtin(rig).load() {
            Ok(doc) => self.replace_document(doc, None),
            Err(e) => self.notify(Level::Error, e.to_string()),
        }
    }

    /// Opens `spec` (a file or `builtin:NAME`) and says how it went.
    pub(super) fn open(&mut self, spec: &str) {
        let source = io::Source::parse(spec);
        match source
            .as_ref()
            .map_err(Clone::clone)
            .and_then(io::Source::load)
        {
            Ok(doc) => {
                let file = project_path(spec);
                if matches!(source, Ok(io::Source::File(_))) {
                    self.prefs.add_recent(spec);
                    self.prefs.note_folder_of(Path::new(spec));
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

    /// Opens a file from its name and contents (the browser's picked, dropped or fetched files);
    /// a project keeps its name as the file that Save writes (downloads) again.
    pub(super) fn open_bytes(&mut self, name: &str, bytes: &[u8]) {
        match io::load_bytes(name, bytes) {
            Ok(doc) => {
                for warning in &doc.warnings {
                    self.notify(Level::Warning, format!("{name}: {warning}"));
                }
                let file = files::is_project_file(Path::new(name)).then(|| PathBuf::from(name));
                self.replace_document(doc, file);
                self.notify(Level::Info, format!("Opened {name}"));
            }
            Err(e) => self.notify(Level::Error, format!("Could not open the file. {e}")),
        }
    }

    /// Saves to the document's project file, or asks for a path when it has none.
    pub(super) fn save(&mut self, ctx: &egui::Context) {
        match self
            .editor()
            .file()
            .filter(|f| files::is_project_file(f))
            .cloned()
        {
            Some(path) => self.save_to(ctx, path),
            None => self.request_dialog(ctx, PathPurpose::SaveAs),
        }
    }

    /// Saves to `path` (`.ossa` added when it has no extension) and makes it the document's file.
    pub(super) fn save_as(&mut self, ctx: &egui::Context, path: &Path) {
        self.save_to(ctx, files::with_project_extension(path));
    }

    fn save_to(&mut self, ctx: &egui::Context, path: PathBuf) {
        match files::save_project(self.workspace.document(), &path) {
            Ok(()) => {
                self.workspace.mark_saved(Some(path.clone()));
                self.prefs.add_recent(&path.display().to_string());
                self.prefs.note_folder_of(&path);
                self.autosave.clear();
                self.notify(Level::Info, format!("Saved {}", path.display()));
                if let Some(rig) = self.closing.new_document.take() {
                    self.closing.after_save = false;
                    self.new_document(rig);
                } else if self.closing.after_save {
                    self.closing = Closing::ALLOWED;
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
    pub(super) fn export_to(&mut self, path: &Path) {
        let doc = self.workspace.document();
        match files::export(doc, path) {
            Ok(()) => {
                self.prefs.note_folder_of(path);
                let doc = self.workspace.document();
                let what = export_summary(doc, path);
                let message = format!("Exported the skeleton and {what} to {}", path.display());
                self.notify(Level::Info, message);
            }
            Err(e) => self.notify(Level::Error, format!("Could not export. {e}")),
        }
    }

    /// Loads the autosaved work found at start-up (unsaved, so that the user saves it).
    pub(super) fn recover(&mut self) {
        let Some(r) = self.recovery.take() else {
            return;
        };
        let name = r.document.name.clone();
        self.apply(EditCommand::ReplaceDocument {
            document: Box::new(r.document),
            file: r.file,
        });
        self.workspace.mark_unsaved();
        self.session.selection = None;
        self.notify(
            Level::Info,
            format!("Recovered \"{name}\" from the autosave; save it to keep it"),
        );
    }

    /// Asks for a path for `purpose`: a native dialog, or the path field.
    pub(super) fn request_dialog(&mut self, ctx: &egui::Context, purpose: PathPurpose) {
        let directory = self
            .editor()
            .file()
            .and_then(|f| f.parent())
            .map(Path::to_path_buf)
            .or_else(|| self.prefs.last_folder.as_ref().map(PathBuf::from));
        let extension = if purpose == PathPurpose::Export {
            "glb"
        } else {
            "ossa"
        };
        let file_name = format!("{}.{extension}", self.document_stem());
        if let Some(outcome) = self.dialogs.request(purpose, directory, &file_name, ctx) {
            self.dialog_outcome(outcome);
        }
    }

    /// The document's name for a new file (`untitled` when it has none).
    fn document_stem(&self) -> &str {
        let name = &self.workspace.document().name;
        if name.is_empty() { "untitled" } else { name }
    }

    /// Acts on a dialog's answer: the picked path becomes a command for the next frame.
    pub(super) fn dialog_outcome(&mut self, outcome: DialogOutcome) {
        match outcome {
            DialogOutcome::Picked(PathPurpose::Open, path) => {
                self.commands
                    .push(Command::Open(path.display().to_string()));
            }
            DialogOutcome::Picked(PathPurpose::SaveAs, path) => {
                self.commands.push(Command::SaveAs(path));
            }
            DialogOutcome::Picked(PathPurpose::Export, path) => {
                self.commands.push(Command::Export(path));
            }
            DialogOutcome::Loaded(name, bytes) => {
                self.commands.push(Command::OpenBytes { name, bytes });
            }
            DialogOutcome::Failed(message) => {
                self.notify(Level::Error, format!("Could not open the file. {message}"));
            }
            DialogOutcome::Cancelled => {
                self.closing.after_save = false;
                self.closing.new_document = None;
            }
            DialogOutcome::Unavailable(purpose) => {
                let start = self.suggested_path(purpose);
                let note = files::PATH_PROMPT_NOTE.to_string();
                self.panels.path_prompt.prompt = Some(PathPrompt::new(purpose, start, Some(note)));
            }
        }
    }

    /// What the path field starts with for `purpose`.
    fn suggested_path(&self, purpose: PathPurpose) -> String {
        let name = &self.workspace.document().name;
        // The last folder used, else the working directory.
        let folder = self
            .prefs
            .last_folder
            .as_ref()
            .map(PathBuf::from)
            .unwrap_or_else(|| std::env::current_dir().unwrap_or_default());
        let in_current_dir = |extension: &str| {
            folder
                .join(format!("{name}.{extension}"))
                .display()
                .to_string()
        };
        match purpose {
            PathPurpose::Open => match &self.prefs.last_folder {
                Some(_) => format!("{}{}", folder.display(), std::path::MAIN_SEPARATOR),
                None => String::new(),
            },
            PathPurpose::Export => in_current_dir("glb"),
            PathPurpose::SaveAs => self
                .editor()
                .file()
                .map(|f| f.display().to_string())
                .unwrap_or_else(|| in_current_dir("ossa")),
        }
    }
}

/// The box around `doc`'s bone origins and its meshes in their bind pose (rigid meshes placed by
/// their bone in `world_from_bone`), as `(lo, hi)`; `None` for an empty document.
pub(super) fn scene_bounds(
    doc: &Document,
    world_from_bone: &[glam::Affine3A],
) -> Option<(glam::Vec3, glam::Vec3)> {
    let bones = world_from_bone
        .iter()
        .map(|w| glam::Vec3::from(w.translation));
    let meshes = doc.meshes.iter().flat_map(|m| {
        let place = if m.is_skinned() {
            glam::Affine3A::IDENTITY
        } else {
            world_from_bone
                .get(m.node)
                .copied()
                .unwrap_or(glam::Affine3A::IDENTITY)
        };
        m.positions()
            .iter()
            .map(move |p| place.transform_point3(*p))
    });
    let (lo, hi) = bones.chain(meshes).fold(
        (glam::Vec3::INFINITY, glam::Vec3::NEG_INFINITY),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    );
    (lo.is_finite() && hi.is_finite() && lo.cmple(hi).all()).then_some((lo, hi))
}

/// What an export of `doc` to `path` holds: every animation for glTF, the one clip for BVH.
fn export_summary(doc: &Document, path: &Path) -> String {
    let is_gltf = matches!(io::extension_of(path).as_str(), "glb" | "gltf");
    let names = if is_gltf {
        io::gltf::Animations::all_of(doc).names()
    } else {
        doc.clip.iter().map(|c| c.name.as_str()).collect()
    };
    match names.as_slice() {
        [] => "the pose".to_string(),
        [one] => format!("animation '{one}'"),
        many => format!("{} animations ({})", many.len(), many.join(", ")),
    }
}
