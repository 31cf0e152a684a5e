//! The editor's panels, one per file. Each draws from read-only state and pushes
//! [`Action`](super::action::Action)s; none of them changes the document.

pub mod bone_group;
pub mod bone_tree;
pub mod chart_select;
pub mod coordinates;
pub mod dialogs;
pub mod dof_slider;
pub mod gimbal;
pub mod ik_panel;
pub mod menu_bar;
pub mod notifications;
pub mod paste_pose;
pub mod path_prompt;
pub mod shortcuts_help;
pub mod status_bar;

use crate::model::document::Document;

/// What every panel may read this frame.
#[derive(Copy, Clone, Debug)]
pub struct View<'a> {
    /// The document (read-only; changes go through actions).
    pub doc: &'a Document,
    /// The selected bone.
    pub selection: Option<usize>,
    /// Whether edits clamp to joint limits.
    pub enforce_limits: bool,
    /// A length that sets the span of unlimited translation sliders (the rig's extent).
    pub rig_size: f64,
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
