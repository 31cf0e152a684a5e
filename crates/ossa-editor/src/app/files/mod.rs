//! Files for the editor, one job per file: open/save dialogs ([`dialogs`] natively, with the
//! path field as fallback), autosave for crash recovery ([`autosave`]), dropped files
//! ([`mod@drop`]); and which paths are project files.
//!
//! What differs between the desktop and the browser is in one module per platform, `native`
//! (the file system, rfd's dialogs on a thread) and `web` (the browser's file picker, downloads
//! and local storage), with the same functions; the rest of the editor calls them through here.

pub mod autosave;
#[cfg(not(target_arch = "wasm32"))]
pub mod dialogs;
pub mod drop;
#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(target_arch = "wasm32")]
pub mod web;

#[cfg(not(target_arch = "wasm32"))]
use native as platform;
#[cfg(target_arch = "wasm32")]
use web as platform;

use std::path::{Path, PathBuf};

use crate::app::panels::path_prompt::PathPurpose;
use crate::io;

pub use autosave::{AUTOSAVE_INTERVAL_SECONDS, Autosave, Recovery, age_text};
pub use drop::{files_hovering, paint_drop_hint};
pub use platform::{
    FileDialogs, PATH_PROMPT_NOTE, default_autosave_path, dropped_paths, export,
    native_dialogs_available, save_project,
};

/// What came back from a file dialog (or, in the browser, from a file read in the background).
#[derive(Clone, Debug, PartialEq)]
pub enum DialogOutcome {
    /// The user picked this path.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))] // made by the native dialogs
    Picked(PathPurpose, PathBuf),
    /// The user cancelled.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))] // made by the native dialogs
    Cancelled,
    /// No dialog could be shown: ask for a path in the editor instead.
    Unavailable(PathPurpose),
    /// A file's name and contents arrived (browser: picked, dropped, or fetched from the URL).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))] // made by the browser's dialogs
    Loaded(String, std::sync::Arc<[u8]>),
    /// A file could not be read (browser: the message says which and why).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))] // made by the browser's dialogs
    Failed(String),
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

#[cfg(test)]
mod tests {
    use super::*;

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
