//! The editor's state outside the document: preferences that persist across runs (eframe
//! storage, every field `#[serde(default)]` so that old saves still load) and runtime-only state
//! that starts fresh every run.

use serde::{Deserialize, Serialize};

/// How many recent files the File menu remembers.
pub const MAX_RECENT_FILES: usize = 10;

/// The key under which [`Preferences`] live in eframe's storage.
pub const PREFERENCES_KEY: &str = "ossa.preferences";

/// Layout and preferences, saved by eframe between runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Preferences {
    /// Whether the bone tree (left panel) is shown.
    pub show_bone_tree: bool,
    /// Whether the coordinates panel (right panel) is shown.
    pub show_coordinates: bool,
    /// Whether the status bar is shown.
    pub show_status_bar: bool,
    /// Whether the first-run hint line shows in the viewport (until dismissed).
    pub show_viewport_hint: bool,
    /// Whether the timeline / curve editor (bottom panel) is shown.
    pub show_timeline: bool,
    /// Whether sliders and fields clamp coordinates to the joint limits.
    pub enforce_limits: bool,
    /// Whether the coordinates panel shows only the selected bone.
    pub only_selected: bool,
    /// Whether autosave (every minute, for crash recovery) is on.
    pub autosave: bool,
    /// Recently opened or saved files, newest first.
    pub recent_files: Vec<String>,
    /// The folder of the last file opened, saved or exported (where the path field and the
    /// file dialogs start).
    pub last_folder: Option<String>,
    /// Projector mode: the whole interface scaled by this factor (1 = normal).
    pub ui_scale: f32,
    /// Projector mode: high-contrast colors.
    pub high_contrast: bool,
}

impl Default for Preferences {
    fn default() -> Self {
        Preferences {
            show_bone_tree: true,
            show_coordinates: true,
            show_status_bar: true,
            show_viewport_hint: true,
            show_timeline: true,
            enforce_limits: true,
            only_selected: false,
            autosave: true,
            recent_files: Vec::new(),
            last_folder: None,
            ui_scale: 1.0,
            high_contrast: false,
        }
    }
}

impl Preferences {
    /// Remembers the folder of `file` (a path) as the last folder used.
    pub fn note_folder_of(&mut self, file: &std::path::Path) {
        if let Some(folder) = file.parent().filter(|p| !p.as_os_str().is_empty()) {
            self.last_folder = Some(folder.display().to_string());
        }
    }

    /// Puts `file` at the top of the recent files (once), keeping at most [`MAX_RECENT_FILES`].
    pub fn add_recent(&mut self, file: &str) {
        self.recent_files.retain(|f| f != file);
        self.recent_files.insert(0, file.to_string());
        self.recent_files.truncate(MAX_RECENT_FILES);
    }
}

/// Smoothed CPU time per frame.
#[derive(Clone, Debug, Default)]
pub struct FrameTimer {
    smoothed_ms: Option<f64>,
}

impl FrameTimer {
    /// Adds one frame's CPU time in milliseconds (exponential moving average, ~20 frames).
    pub fn add(&mut self, ms: f64) {
        if !ms.is_finite() || ms < 0.0 {
            return;
        }
        self.smoothed_ms = Some(match self.smoothed_ms {
            Some(s) => s + (ms - s) * 0.05,
            None => ms,
        });
    }

    /// The smoothed CPU time per frame in milliseconds, once a frame was measured.
    pub fn ms(&self) -> Option<f64> {
        self.smoothed_ms
    }
}

/// Runtime-only editor state (not persisted).
#[derive(Debug, Default)]
pub struct Session {
    /// The active bone (the panels show it; it is in `selected`).
    pub selection: Option<usize>,
    /// Every selected bone (Shift-click, box select), the active one included.
    pub selected: Vec<usize>,
    /// Set when the selection changed: the bone tree and the coordinates panel scroll to it
    /// (cleared once the coordinates panel has drawn).
    pub scroll_to_selection: bool,
    /// CPU time per frame.
    pub frame_timer: FrameTimer,
    /// The window title last sent to the window.
    pub window_title: String,
    /// The coordinate whose row the pointer was over in the last frame.
    pub hovered_dof: Option<usize>,
    /// The status line's message: what the last key or drag did, or why it could not.
    pub status: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recent_files_are_unique_newest_first_and_bounded() {
        let mut p = Preferences::default();
        for i in 0..15 {
            p.add_recent(&format!("f{i}.ossa"));
        }
        p.add_recent("f10.ossa");
        assert_eq!(p.recent_files.len(), MAX_RECENT_FILES);
        assert_eq!(p.recent_files[0], "f10.ossa");
        assert_eq!(p.recent_files[1], "f14.ossa");
        assert_eq!(
            p.recent_files.iter().filter(|f| *f == "f10.ossa").count(),
            1
        );
    }

    #[test]
    fn old_preferences_load_with_defaults() {
        let p: Preferences =
            serde_json::from_str(r#"{"show_bone_tree": false, "unknown": 3}"#).unwrap_or_default();
        assert!(!p.show_bone_tree);
        assert!(p.show_coordinates && p.enforce_limits);
    }

    #[test]
    fn frame_timer_smooths() {
        let mut t = FrameTimer::default();
        assert_eq!(t.ms(), None);
        t.add(2.0);
        assert_eq!(t.ms(), Some(2.0));
        for _ in 0..500 {
            t.add(1.0);
        }
        assert!((t.ms().unwrap_or(0.0) - 1.0).abs() < 1e-6);
        t.add(f64::NAN);
        assert!(t.ms().is_some_and(f64::is_finite));
    }
}
