//! The desktop's side of [`super`]: files on disk, rfd's dialogs on a worker thread
//! ([`super::dialogs`]), dropped files by their paths.

use eframe::egui;

use std::path::{Path, PathBuf};

use super::Recovery;
use super::autosave::source_path;
use crate::io::{self, IoError};
use crate::model::document::Document;

pub use super::dialogs::{FileDialogs, native_dialogs_available};

/// The note above the path field when no dialog can be shown.
pub const PATH_PROMPT_NOTE: &str = "No file dialog is available here; type the path.";

/// The default autosave file: `autosave.ossa` in eframe's storage directory for ossa
/// (`$XDG_DATA_HOME/ossa/` on Linux).
pub fn default_autosave_path() -> Option<PathBuf> {
    eframe::storage_dir("ossa").map(|dir| dir.join("autosave.ossa"))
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

/// Saves `doc` as a project file at `path` (atomically).
pub fn save_project(doc: &Document, path: &Path) -> Result<(), IoError> {
    io::project::save(doc, path)
}

/// Exports `doc` to `path` as glTF or BVH by its extension.
pub fn export(doc: &Document, path: &Path) -> Result<(), IoError> {
    io::export(doc, path)
}

/// Writes the autosave `doc` at `path`, and the path of its own file (`source`) beside it.
pub(super) fn write_autosave(path: &Path, doc: &Document, source: &str) -> Result<(), IoError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| IoError::new(dir.display().to_string(), format!("cannot create: {e}")))?;
    }
    io::project::write_atomic(&source_path(path), source.as_bytes())?;
    io::project::save(doc, path)
}

/// Removes the autosave at `path` and its source file.
pub(super) fn remove_autosave(path: &Path) {
    let _ = std::fs::remove_file(path);
    let _ = std::fs::remove_file(source_path(path));
}

/// The autosave at `path`, if there is one.
pub(super) fn find_autosave(path: &Path) -> Option<Result<Recovery, IoError>> {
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
