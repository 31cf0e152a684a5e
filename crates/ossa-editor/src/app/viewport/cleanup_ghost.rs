//! The ghost of the original motion after a mocap cleanup: the source clip's pose at the current
//! time as a dimmed second skeleton, so the cleaned motion can be compared with the capture.
//! Recomputed only when the document changes; its buffers are reused.

use glam::Affine3A;

use super::draw_bones::draw_ghost;
use crate::app::render::LineList;
use crate::model::document::Document;
use crate::model::fk;

/// Dimmed grey of the original's ghost.
const GHOST_COLOR: [f32; 4] = [0.75, 0.75, 0.75, 0.35];

/// The original's pose at the current time, as world transforms.
#[derive(Clone, Debug, Default)]
pub struct CleanupGhost {
    revision: Option<u64>,
    shown: bool,
    pose: Vec<f64>,
    world: Vec<Affine3A>,
}

impl CleanupGhost {
    /// Recomputes the ghost when `revision` (the document's) changed.
    pub fn update(&mut self, doc: &Document, revision: u64) {
        if self.revision == Some(revision) {
            return;
        }
        self.revision = Some(revision);
        self.shown = false;
        let Some(original) = &doc.plant_track.original else {
            return;
        };
        self.pose.clone_from(&doc.pose);
        original.sample_into(doc.time, &mut self.pose);
        fk::forward_into(&doc.skeleton, &self.pose, &mut self.world);
        self.shown = true;
    }

    /// The ghost's world transforms, when there is one.
    pub fn world(&self) -> Option<&[Affine3A]> {
        self.shown.then_some(self.world.as_slice())
    }

    /// Appends the ghost as outlines.
    pub fn draw(&self, lines: &mut LineList, doc: &Document) {
        if let Some(world) = self.world() {
            draw_ghost(lines, doc, world, GHOST_COLOR);
        }
    }
}
