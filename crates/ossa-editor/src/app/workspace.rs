//! The document being edited and what the app derives from it: the [`Editor`] (document and undo
//! history), the bones' world transforms, the rig's size, and a rig revision that grows whenever
//! the skeleton or the meshes may have changed (caches of those key on it instead of on the
//! address of the data, which a new allocation may reuse).

use std::path::PathBuf;

use glam::{Affine3A, Vec3};

use crate::model::animation::shown_scales_into;
use crate::model::document::Document;
use crate::model::edit::{EditCommand, EditError, Editor, Scope};
use crate::model::fk;
use crate::model::skeleton::Skeleton;

/// The document, its history and what is computed from it.
#[derive(Debug)]
pub struct Workspace {
    editor: Editor,
    world_from_bone: Vec<Affine3A>,
    /// The document revision the world transforms were computed for.
    fk_revision: Option<u64>,
    /// Grows whenever the skeleton or the meshes may have changed.
    rig_revision: u64,
    /// The rig revision `rig_size` was measured on.
    sized_revision: Option<u64>,
    rig_size: f64,
    /// The scale the shown imported animation drives on each bone (empty: none).
    scales: Vec<Vec3>,
    /// The document's skeleton with `scales` set (what `ossa fk --anim` uses), copied when the
    /// rig changes and updated in place every frame.
    scaled: Option<Skeleton>,
    /// The rig revision `scaled` was copied at.
    scaled_revision: Option<u64>,
    /// Whether `scaled` is what the last update posed (a scale animation is shown).
    scaled_shown: bool,
}

impl Workspace {
    /// A workspace on `document`, saved in `file` (if any), with an empty history.
    pub fn new(document: Document, file: Option<PathBuf>) -> Workspace {
        let mut editor = Editor::new(document, file);
        // Pins are constraints of every pose edit (a slider, a gizmo, a paste, an IK drag).
        editor.set_hold_pins(true);
        Workspace {
            editor,
            world_from_bone: Vec::new(),
            fk_revision: None,
            rig_revision: 0,
            sized_revision: None,
            rig_size: 1.0,
            scales: Vec::new(),
            scaled: None,
            scaled_revision: None,
            scaled_shown: false,
        }
    }

    /// The document, its file and its history.
    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    /// The document.
    pub fn document(&self) -> &Document {
        self.editor.document()
    }

    /// The skeleton the world transforms were computed on: the document's, or its copy with the
    /// scales the shown imported animation drives (as of the last [`Workspace::update`]).
    pub fn shown_skeleton(&self) -> &Skeleton {
        match &self.scaled {
            Some(s) if self.scaled_shown => s,
            _ => &self.editor.document().skeleton,
        }
    }

    /// World transforms of the bones for the current pose (as of the last [`Workspace::update`]).
    pub fn world_from_bone(&self) -> &[Affine3A] {
        &self.world_from_bone
    }

    /// Grows whenever the skeleton or the meshes may have changed: a new document, a chart
    /// switch, and (conservatively) every undo and redo.
    pub fn rig_revision(&self) -> u64 {
        self.rig_revision
    }

    /// The rig's extent: the largest distance of a joint from the first root (at least 0.1),
    /// measured when the rig changed.
    pub fn rig_size(&self) -> f64 {
        self.rig_size
    }

    /// Applies `command` through the editor (one undo step, or part of the gesture in progress).
    pub fn apply(&mut self, command: EditCommand) -> Result<bool, EditError> {
        let rig = matches!(command.scope(), Scope::Rig | Scope::Document);
        let changed = self.editor.apply(command)?;
        if changed && rig {
            self.rig_revision += 1;
        }
        Ok(changed)
    }

    /// Undoes the last step; returns whether there was one.
    pub fn undo(&mut self) -> bool {
        let done = self.editor.undo();
        self.rig_revision += u64::from(done);
        done
    }

    /// Redoes the last undone step; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        let done = self.editor.redo();
        self.rig_revision += u64::from(done);
        done
    }

    /// Starts a gesture (see [`Editor::begin_gesture`]).
    pub fn begin_gesture(&mut self, label: &str) {
        self.editor.begin_gesture(label);
    }

    /// Ends the gesture in progress (see [`Editor::end_gesture`]).
    pub fn end_gesture(&mut self) {
        self.editor.end_gesture();
    }

    /// Cancels the gesture in progress, restoring the document (see [`Editor::cancel_gesture`]).
    pub fn cancel_gesture(&mut self) -> bool {
        self.editor.cancel_gesture()
    }

    /// Records that the document is saved in `file` (see [`Editor::mark_saved`]).
    pub fn mark_saved(&mut self, file: Option<PathBuf>) {
        self.editor.mark_saved(file);
    }

    /// Records that the document is not saved anywhere (see [`Editor::mark_unsaved`]).
    pub fn mark_unsaved(&mut self) {
        self.editor.mark_unsaved();
    }

    /// Recomputes the world transforms when the document changed (no allocation unless the
    /// number of bones changed), and the rig's size when the rig changed.
    pub fn update(&mut self) {
        if self.fk_revision == Some(self.editor.revision()) {
            return;
        }
        let doc = self.editor.document();
        let skeleton = if shown_scales_into(doc, &mut self.scales) {
            let stale = self.scaled_revision != Some(self.rig_revision)
                || self
                    .scaled
                    .as_ref()
                    .is_none_or(|s| s.layout().len() != doc.skeleton.layout().len());
            if stale {
                self.scaled = Some(doc.skeleton.clone());
                self.scaled_revision = Some(self.rig_revision);
            }
            let scales = &self.scales;
            let set = self
                .scaled
                .as_mut()
                .is_some_and(|s| s.set_scales(scales).is_ok());
            self.scaled_shown = set;
            match &self.scaled {
                Some(s) if set => s,
                _ => &doc.skeleton,
            }
        } else {
            self.scaled_shown = false;
            &doc.skeleton
        };
        fk::forward_into(skeleton, &doc.pose, &mut self.world_from_bone);
        self.fk_revision = Some(self.editor.revision());
        if self.sized_revision != Some(self.rig_revision) {
            self.sized_revision = Some(self.rig_revision);
            self.rig_size = rig_size(&self.world_from_bone);
        }
    }
}

/// The rig's extent: the largest distance of a joint from the first root (at least 0.1).
fn rig_size(world_from_bone: &[Affine3A]) -> f64 {
    let Some(root) = world_from_bone.first() else {
        return 1.0;
    };
    let extent = world_from_bone
        .iter()
        .map(|w| (w.translation - root.translation).length())
        .fold(0.0f32, f32::max);
    f64::from(extent).max(0.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::joint::Chart;
    use crate::model::rigs;

    fn humanoid() -> Workspace {
        let mut w = Workspace::new(Document::new("humanoid", rigs::humanoid()), None);
        w.update();
        w
    }

    /// The humanoid with every bone offset scaled by `k` (same bones, same sizes of the data).
    fn scaled_humanoid(k: f32) -> Document {
        let rig = rigs::humanoid();
        let bones = rig
            .bones()
            .iter()
            .map(|b| {
                let mut b = b.clone();
                b.offset *= k;
                b.tail *= k;
                b
            })
            .collect();
        let skeleton = crate::model::skeleton::Skeleton::new(bones).expect("a valid rig");
        Document::new("big", skeleton)
    }

    #[test]
    fn the_rig_size_follows_a_replaced_rig_but_not_the_pose() {
        let mut w = humanoid();
        let (revision, size) = (w.rig_revision(), w.rig_size());
        let knee = w
            .document()
            .skeleton
            .layout()
            .index("knee_l.angle")
            .expect("knee");
        let bent = EditCommand::SetCoordinate {
            dof: knee,
            value: 1.2,
            clamp: true,
        };
        assert_eq!(w.apply(bent), Ok(true));
        w.update();
        assert_eq!(w.rig_revision(), revision, "a pose edit keeps the rig");
        assert_eq!(w.rig_size(), size);
        // The same bones at twice the size: the cached size must refresh, whatever the address
        // the new skeleton's data got.
        let replace = EditCommand::ReplaceDocument {
            document: Box::new(scaled_humanoid(2.0)),
            file: None,
        };
        assert_eq!(w.apply(replace), Ok(true));
        w.update();
        assert!(w.rig_revision() > revision);
        assert!(
            (w.rig_size() - 2.0 * size).abs() < 1e-3 * size,
            "{} vs {size}",
            w.rig_size()
        );
        assert!(w.undo());
        w.update();
        assert!(
            (w.rig_size() - size).abs() < 0.05 * size,
            "undo brings the rig back"
        );
    }

    #[test]
    fn a_chart_switch_changes_the_rig_revision() {
        let mut w = humanoid();
        let before = w.rig_revision();
        let thigh = w.document().skeleton.bone_index("thigh_l").expect("thigh");
        let chart = EditCommand::SetChart {
            bone: thigh,
            chart: Chart::Quaternion,
        };
        assert_eq!(w.apply(chart), Ok(true));
        assert_eq!(w.rig_revision(), before + 1);
    }
}
