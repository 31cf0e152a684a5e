//! Files for the editor: native open/save dialogs (rfd, on a worker thread so the window keeps
//! drawing) with a path field as fallback, autosave for crash recovery, and dropped files.

use eframe::egui;

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::{Duration, Instant, SystemTime};

use crate::io::{self, IoError};
use crate::model::document::Document;

use super::panels::path_prompt::PathPurpose;

/// A dialog that answers "no file" faster than this most likely could not be shown at all
/// (no portal, no zenity): a person cannot cancel a dialog that fast.
const DIALOG_FAILED_WITHIN: Duration = Duration::from_millis(250);

/// What came back from a file dialog.
#[derive(Clone, Debug, PartialEq)]
pub enum DialogOutcome {
    /// The user picked this path.
    Picked(PathPurpose, PathBuf),
    /// The user cancelled.
    Cancelled,
    /// No dialog could be shown: ask for a path in the editor instead.
    Unavailable(PathPurpose),
}

/// What the dialog thread sends back: the picked path (if any) and how long the dialog was open.
type DialogAnswer = (Option<PathBuf>, Duration);

/// Native file dialogs run on a worker thread, one at a time.
#[derive(Debug)]
pub struct FileDialogs {
    native: bool,
    pending: Option<(PathPurpose, Receiver<DialogAnswer>)>,
}

/// Whether native dialogs can plausibly be shown: a display server is there, a desktop portal
/// (a D-Bus session) or zenity can draw the dialog, and `OSSA_NO_NATIVE_DIALOGS` is not set.
pub fn native_dialogs_available() -> bool {
    let env = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    let has_display = env("WAYLAND_DISPLAY") || env("DISPLAY");
    let has_backend = env("DBUS_SESSION_BUS_ADDRESS") || on_path("zenity");
    has_display && has_backend && !env("OSSA_NO_NATIVE_DIALOGS")
}

/// Whether an executable called `program` is on `PATH`.
fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
}

impl FileDialogs {
    /// Dialogs; with `native` false every request falls back to the path field at once.
    pub fn new(native: bool) -> FileDialogs {
        FileDialogs {
            native,
            pending: None,
        }
    }

    /// Whether a dialog is open.
    pub fn is_pending(&self) -> bool {
        self.pending.is_some()
    }

    /// Opens a dialog for `purpose` starting in `directory`; returns `Unavailable` at once when
    /// native dialogs are off. `ctx` is repainted when the dialog answers.
    pub fn request(
        &mut self,
        purpose: PathPurpose,
        directory: Option<PathBuf>,
        file_name: &str,
        ctx: &egui::Context,
    ) -> Option<DialogOutcome> {
        if !self.native {
            return Some(DialogOutcome::Unavailable(purpose));
        }
        if self.pending.is_some() {
            return None;
        }
        let (tx, rx) = channel();
        let ctx = ctx.clone();
        let file_name = file_name.to_string();
        let spawned = std::thread::Builder::new()
            .name("ossa-file-dialog".into())
            .spawn(move || {
                let started = Instant::now();
                let mut dialog = match purpose {
                    PathPurpose::Export => rfd::FileDialog::new()
                        .add_filter("glTF binary", &["glb"])
                        .add_filter("glTF", &["gltf"])
                        .add_filter("BVH motion", &["bvh"]),
                    _ => rfd::FileDialog::new().add_filter("ossa project", &["ossa", "json"]),
                };
                if let Some(dir) = directory {
                    dialog = dialog.set_directory(dir);
                }
                let picked = match purpose {
                    PathPurpose::Open => dialog.add_filter("all files", &["*"]).pick_file(),
                    PathPurpose::SaveAs | PathPurpose::Export => {
                        dialog.set_file_name(file_name).save_file()
                    }
                };
                let _ = tx.send((picked, started.elapsed()));
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => {
                self.pending = Some((purpose, rx));
                None
            }
            Err(_) => Some(DialogOutcome::Unavailable(purpose)),
        }
    }

    /// The dialog's answer, once it has one.
    pub fn poll(&mut self) -> Option<DialogOutcome> {
        let (purpose, rx) = self.pending.as_ref()?;
        let purpose = *purpose;
        let outcome = match rx.try_recv() {
            Ok((Some(path), _)) => DialogOutcome::Picked(purpose, path),
            Ok((None, elapsed)) if elapsed < DIALOG_FAILED_WITHIN => {
                self.native = false;
                DialogOutcome::Unavailable(purpose)
            }
            Ok((None, _)) => DialogOutcome::Cancelled,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => DialogOutcome::Unavailable(purpose),
        };
        self.pending = None;
        Some(outcome)
    }
}

/// `path` with the `.ossa` extension when it has none (Save As).
pub fn with_project_extension(path: &Path) -> PathBuf {
    if path.extension().is_some() {
        path.to_path_buf()
    } else {
        path.with_extension("ossa")
    }
}

/// Whether `path` is a project file the editor saves back to (`.ossa`, `.json`).
pub fn is_project_file(path: &Path) -> bool {
    matches!(io::extension_of(path).as_str(), "ossa" | "json")
}

/// Seconds between autosaves.
pub const AUTOSAVE_INTERVAL_SECONDS: f64 = 60.0;

/// The default autosave file: `autosave.ossa` in eframe's storage directory for ossa
/// (`$XDG_DATA_HOME/ossa/` on Linux).
pub fn default_autosave_path() -> Option<PathBuf> {
    eframe::storage_dir("ossa").map(|dir| dir.join("autosave.ossa"))
}

/// Work found in the autosave file at start-up.
#[derive(Clone, Debug, PartialEq)]
pub struct Recovery {
    /// The autosaved document.
    pub document: Document,
    /// The file it was being edited from, if any.
    pub file: Option<PathBuf>,
    /// When it was written.
    pub written: Option<SystemTime>,
}

/// Autosave: every [`AUTOSAVE_INTERVAL_SECONDS`] the document, if it has unsaved changes, is
/// written (atomically) to the autosave file, with the document's own file path beside it.
#[derive(Debug)]
pub struct Autosave {
    path: Option<PathBuf>,
    last_tick: Option<f64>,
    written_revision: Option<u64>,
}

fn source_path(autosave: &Path) -> PathBuf {
    let mut name = autosave
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".source");
    autosave.with_file_name(name)
}

impl Autosave {
    /// Autosave to `path` (`None`: off).
    pub fn new(path: Option<PathBuf>) -> Autosave {
        Autosave {
            path,
            last_tick: None,
            written_revision: None,
        }
    }

    /// The autosave file.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Called every frame with egui time `now`: once per interval, writes the document when it
    /// has unsaved changes not yet autosaved, and removes the autosave when there are none.
    pub fn tick(
        &mut self,
        now: f64,
        doc: &Document,
        file: Option<&Path>,
        modified: bool,
        revision: u64,
    ) -> Result<(), IoError> {
        let Some(last) = self.last_tick else {
            self.last_tick = Some(now);
            return Ok(());
        };
        if now - last < AUTOSAVE_INTERVAL_SECONDS {
            return Ok(());
        }
        self.last_tick = Some(now);
        if !modified {
            self.clear();
            return Ok(());
        }
        if self.written_revision == Some(revision) {
            return Ok(());
        }
        self.write(doc, file)?;
        self.written_revision = Some(revision);
        Ok(())
    }

    /// Writes the autosave now.
    pub fn write(&mut self, doc: &Document, file: Option<&Path>) -> Result<(), IoError> {
        let Some(path) = &self.path else {
            return Ok(());
        };
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| {
                IoError::new(dir.display().to_string(), format!("cannot create: {e}"))
            })?;
        }
        let source = file.map(|f| f.display().to_string()).unwrap_or_default();
        io::project::write_atomic(&source_path(path), source.as_bytes())?;
        io::project::save(doc, path)
    }

    /// Removes the autosave (after a save, a clean exit, or when the user discards it).
    pub fn clear(&mut self) {
        self.written_revision = None;
        if let Some(path) = &self.path {
            let _ = std::fs::remove_file(path);
            let _ = std::fs::remove_file(source_path(path));
        }
    }

    /// The work left in the autosave file by a session that did not end cleanly, if any.
    pub fn find(&self) -> Option<Result<Recovery, IoError>> {
        let path = self.path.as_ref()?;
        if !path.exists() {
            return None;
        }
        let written = std::fs::metadata(path).and_then(|m| m.modified()).ok();
        let file = std::fs::read_to_string(source_path(path))
            .ok()
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .map(PathBuf::from);
        Some(io::project::load(path).map(|document| Recovery {
            document,
            file,
            written,
        }))
    }
}

/// How long ago `time` was, in words (`"3 minutes ago"`).
pub fn age_text(time: SystemTime) -> String {
    let seconds = SystemTime::now()
        .duration_since(time)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    match seconds {
        0..=59 => "less than a minute ago".into(),
        60..=3599 => format!("{} minutes ago", seconds / 60),
        3600..=86_399 => format!("{} hours ago", seconds / 3600),
        _ => format!("{} days ago", seconds / 86_400),
    }
}

/// The paths of files dropped onto the window this frame.
pub fn dropped_paths(ctx: &egui::Context) -> Vec<PathBuf> {
    ctx.input(|i| {
        i.raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_path_buf())
            .filter(|p| !p.as_os_str().is_empty())
            .collect()
    })
}

/// Whether files are being dragged over the window.
pub fn files_hovering(ctx: &egui::Context) -> bool {
    ctx.input(|i| !i.raw.hovered_files.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rigs;

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ossa-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn autosave_writes_once_per_interval_and_only_when_modified() {
        let dir = temp_dir("tick");
        let path = dir.join("autosave.ossa");
        let mut autosave = Autosave::new(Some(path.clone()));
        let mut doc = Document::new("humanoid", rigs::humanoid());
        doc.pose[10] = 0.25;
        assert!(autosave.tick(0.0, &doc, None, true, 1).is_ok());
        assert!(!path.exists(), "the first tick only starts the clock");
        assert!(autosave.tick(30.0, &doc, None, true, 1).is_ok());
        assert!(!path.exists());
        assert!(
            autosave
                .tick(61.0, &doc, Some(Path::new("/x/rig.ossa")), true, 1)
                .is_ok()
        );
        let found = autosave
            .find()
            .and_then(Result::ok)
            .unwrap_or_else(|| panic!("autosave missing"));
        assert_eq!(found.document.pose, doc.pose);
        assert_eq!(found.file, Some(PathBuf::from("/x/rig.ossa")));
        assert!(autosave.tick(122.0, &doc, None, false, 2).is_ok());
        assert!(autosave.find().is_none(), "nothing unsaved: no autosave");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn broken_autosave_is_reported() {
        let dir = temp_dir("broken");
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join("autosave.ossa");
        let _ = std::fs::write(&path, "{ not json");
        let autosave = Autosave::new(Some(path));
        assert!(matches!(autosave.find(), Some(Err(_))));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn extensions() {
        assert_eq!(
            with_project_extension(Path::new("/a/rig")),
            PathBuf::from("/a/rig.ossa")
        );
        assert_eq!(
            with_project_extension(Path::new("/a/rig.json")),
            PathBuf::from("/a/rig.json")
        );
        assert!(is_project_file(Path::new("x.OSSA")));
        assert!(!is_project_file(Path::new("x.glb")));
    }
}
