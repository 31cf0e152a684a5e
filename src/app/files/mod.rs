//! Files for the editor, one job per file: native dialogs with the path field as fallback
//! ([`dialogs`]), autosave for crash recovery ([`autosave`]), dropped files ([`mod@drop`]); and
//! which paths are project files.

pub mod autosave;
pub mod dialogs;
pub mod drop;

use std::path::{Path, PathBuf};

use crate::io;

pub use autosave::{
    AUTOSAVE_INTERVAL_SECONDS, Autosave, Recovery, age_text, default_autosave_path,
};
pub use dialogs::{DialogOutcome, FileDialogs, native_dialogs_available};
pub use drop::{dropped_paths, files_hovering, paint_drop_hint};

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
