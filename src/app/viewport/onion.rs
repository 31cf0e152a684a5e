//! Onion skinning: light ghosts of the animation's neighbouring poses (from
//! [`crate::model::animation::onion_poses`]), recomputed only when the document changes.

use glam::Affine3A;

use super::draw_bones::draw_ghost;
use crate::app::render::LineList;
use crate::model::animation::{OnionSpacing, onion_poses};
use crate::model::document::Document;
use crate::model::fk;

/// The ghosts of the current time: per ghost its step offset and world transforms.
#[derive(Clone, Debug, Default)]
pub struct OnionCache {
    revision: Option<(u64, usize)>,
    ghosts: Vec<(i32, Vec<Affine3A>)>,
}

impl OnionCache {
    /// Recomputes the ghosts when `revision` or `count` changed.
    pub fn update(&mut self, doc: &Document, revision: u64, count: usize) {
        if self.revision == Some((revision, count)) {
            return;
        }
        self.revision = Some((revision, count));
        self.ghosts.clear();
        let Some(clip) = &doc.clip else { return };
        for ghost in onion_poses(clip, &doc.pose, doc.time, count, OnionSpacing::Keys) {
            if ghost.pose.len() != doc.skeleton.layout().len() {
                continue;
            }
            let mut world = vec![Affine3A::IDENTITY; doc.skeleton.len()];
            fk::forward(&doc.skeleton, &ghost.pose, Affine3A::IDENTITY, &mut world);
            self.ghosts.push((ghost.offset, world));
        }
    }

    /// Number of ghosts.
    pub fn len(&self) -> usize {
        self.ghosts.len()
    }

    /// Whether there are no ghosts.
    pub fn is_empty(&self) -> bool {
        self.ghosts.is_empty()
    }

    /// Appends the ghosts as outlines: earlier poses warm, later ones cool, fainter further out.
    pub fn draw(&self, lines: &mut LineList, doc: &Document) {
        for (offset, world) in &self.ghosts {
            let alpha = 0.45 / offset.unsigned_abs().max(1) as f32;
            let color = if *offset < 0 {
                [1.0, 0.55, 0.45, alpha]
            } else {
                [0.45, 0.75, 1.0, alpha]
            };
            draw_ghost(lines, doc, world, color);
        }
    }
}
