//! The editor's panels, one per file, all with one contract: [`Panel::ui`] draws from a read-only
//! [`ViewContext`] and pushes `Command`s into one sink; a panel's own state (scroll positions,
//! filters, open windows) lives in its struct. None of them changes the document: the app handles
//! the commands after every panel has drawn.
//!
//! The viewport (`viewport::ViewportState`) and the animation editors
//! (`animation::AnimationPanels`: timeline, curve editor, dope sheet) follow the same contract.

pub(crate) mod animation;
pub(crate) mod bone_group;
pub(crate) mod bone_tree;
pub(crate) mod chart_select;
pub(crate) mod coordinates;
pub mod curve_editor;
pub(crate) mod dialogs;
pub(crate) mod dof_slider;
pub(crate) mod dope_sheet;
pub(crate) mod gimbal;
pub(crate) mod ik_layer_rows;
pub(crate) mod ik_panel;
pub(crate) mod menu_bar;
pub(crate) mod mocap;
pub(crate) mod mocap_plots;
pub(crate) mod notifications;
pub(crate) mod paste_pose;
pub(crate) mod path_prompt;
pub(crate) mod plant_bars;
pub(crate) mod plant_settings;
pub(crate) mod pose_library;
pub(crate) mod shortcuts_help;
pub(crate) mod status_bar;
pub(crate) mod timeline;
pub(crate) mod viewport_hint;

use eframe::egui;
use glam::Affine3A;

use super::command::{Command, CommandContext};
use super::state::Preferences;
use crate::model::document::Document;
use crate::model::edit::Editor;
use crate::model::skeleton::Skeleton;

/// The one contract of the editor's panels.
pub trait Panel {
    /// Draws the panel into `ui` from `view`; what the user asks for goes into `out`.
    fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>);
}

/// What every panel reads each frame (everything read-only; changes go back as commands).
#[derive(Copy, Clone)]
pub struct ViewContext<'a> {
    /// The document, its file and its history.
    pub editor: &'a Editor,
    /// The document (`editor.document()`).
    pub document: &'a Document,
    /// World transforms of the bones for the current pose (FK, computed by the app).
    pub world_from_bone: &'a [Affine3A],
    /// The skeleton `world_from_bone` was computed on: the document's, with the scales the shown
    /// imported animation drives (IK drags solve on it, so they follow what is drawn).
    pub shown_skeleton: &'a Skeleton,
    /// The selected (active) bone.
    pub selection: Option<usize>,
    /// Every selected bone, the active one included.
    pub selected: &'a [usize],
    /// Grows whenever the document changes (for caches).
    pub revision: u64,
    /// Grows whenever the skeleton or the meshes may have changed (for caches of those).
    pub rig_revision: u64,
    /// A length that sets the span of unlimited translation sliders (the rig's extent).
    pub rig_size: f64,
    /// The preferences (panel visibility, joint limits, recent files).
    pub prefs: &'a Preferences,
    /// Smoothed CPU milliseconds per frame, once measured.
    pub frame_ms: Option<f64>,
    /// The selection changed: the bone tree and the coordinates panel scroll to it.
    pub scroll_to_selection: bool,
    /// The GPU for the viewport (`None`: headless or another backend; a fallback is drawn).
    pub render_state: Option<&'a eframe::egui_wgpu::RenderState>,
    /// The status line's message (what the last key or drag did), if any.
    pub status: Option<&'a str>,
    /// Whether the rotation lab workspace is shown.
    pub lab_open: bool,
}

impl<'a> ViewContext<'a> {
    /// The view of `editor`'s document at the bone transforms `world_from_bone`, nothing
    /// selected, no GPU.
    pub fn new(
        editor: &'a Editor,
        prefs: &'a Preferences,
        world_from_bone: &'a [Affine3A],
    ) -> ViewContext<'a> {
        ViewContext {
            editor,
            document: editor.document(),
            world_from_bone,
            shown_skeleton: &editor.document().skeleton,
            selection: None,
            selected: &[],
            revision: editor.revision(),
            rig_revision: 0,
            rig_size: 1.0,
            prefs,
            frame_ms: None,
            scroll_to_selection: false,
            render_state: None,
            status: None,
            lab_open: false,
        }
    }

    /// Whether edits clamp to joint limits.
    pub fn enforce_limits(&self) -> bool {
        self.prefs.enforce_limits
    }

    /// What decides which commands are enabled.
    pub fn commands(&self) -> CommandContext {
        CommandContext {
            can_undo: self.editor.undo_len() > 0,
            can_redo: self.editor.redo_len() > 0,
            has_selection: self.selection.is_some(),
        }
    }
}

/// Whether `haystack` contains `needle`, ignoring ASCII case (no allocation).
pub fn contains_ignore_case(haystack: &str, needle: &str) -> bool {
    let (h, n) = (haystack.as_bytes(), needle.as_bytes());
    n.is_empty() || h.windows(n.len()).any(|w| w.eq_ignore_ascii_case(n))
}

/// The children of `bone`, in order (the skeleton is depth-first, so each child's subtree is a
/// contiguous range and the next child starts where it ends).
pub fn children(doc: &Document, bone: usize) -> impl Iterator<Item = usize> + '_ {
    let end = doc.skeleton.subtree(bone).end;
    std::iter::successors(Some(bone + 1).filter(|&c| c < end), move |&c| {
        let next = doc.skeleton.subtree(c).end;
        (next < end).then_some(next)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rigs;

    #[test]
    fn children_follow_the_depth_first_layout() {
        let doc = Document::new("h", rigs::humanoid());
        let s = &doc.skeleton;
        for b in 0..s.len() {
            let expected: Vec<usize> = (0..s.len())
                .filter(|&c| s.bones()[c].parent == Some(b))
                .collect();
            assert_eq!(
                children(&doc, b).collect::<Vec<_>>(),
                expected,
                "{}",
                s.bones()[b].name
            );
        }
    }

    #[test]
    fn filter_ignores_case() {
        assert!(contains_ignore_case("Knee_L.angle", "knee_l"));
        assert!(contains_ignore_case("hip", ""));
        assert!(!contains_ignore_case("hip", "hips"));
    }
}
