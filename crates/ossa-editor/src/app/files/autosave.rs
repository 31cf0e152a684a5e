//! Autosave for crash recovery: the document, when it has unsaved changes, is written to a file in
//! the storage directory once a minute (in the browser: to its local storage), and found again at
//! the next start.

use std::path::{Path, PathBuf};

use super::platform;
use crate::io::IoError;
use crate::model::clock::SystemTime;
use crate::model::document::Document;

/// Seconds between autosaves.
pub const AUTOSAVE_INTERVAL_SECONDS: f64 = 60.0;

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

/// Where the path of the document's own file is kept beside the autosave at `autosave`.
pub(super) fn source_path(autosave: &Path) -> PathBuf {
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
        let source = file.map(|f| f.display().to_string()).unwrap_or_default();
        platform::write_autosave(path, doc, &source)
    }

    /// Removes the autosave (after a save, a clean exit, or when the user discards it).
    pub fn clear(&mut self) {
        self.written_revision = None;
        if let Some(path) = &self.path {
            platform::remove_autosave(path);
        }
    }

    /// The work left in the autosave file by a session that did not end cleanly, if any.
    pub fn find(&self) -> Option<Result<Recovery, IoError>> {
        platform::find_autosave(self.path.as_ref()?)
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
}
