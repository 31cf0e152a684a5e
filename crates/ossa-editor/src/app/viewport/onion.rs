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
    revision: Option<(u64, usize, OnionSpacing)>,
    ghosts: Vec<(i32, Vec<Affine3A>)>,
}

impl OnionCache {
    /// Recomputes the ghosts (`count` per side, at keys or frames) when `revision` (the
    /// document's), `count` or `spacing` changed.
    pub fn update(&mut self, doc: &Document, revision: u64, count: usize, spacing: OnionSpacing) {
        if self.revision == Some((revision, count, spacing)) {
            return;
        }
        self.revision = Some((revision, count, spacing));
        self.ghosts.clear();
        let Some(clip) = &doc.clip else { return };
        for ghost in onion_poses(clip, &doc.pose, doc.time, count, spacing) {
            if ghost.pose.len() != doc.skeleton.layout().len() {
                continue;
            }
            let mut world = vec![Affine3A::IDENTITY; doc.skeleton.len()];
            fk::forward(&doc.skeleton, &ghost.pose, Affine3A::IDENTITY, &mut world);
            self.ghosts.push((ghost.offset, world));
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::animation::{AnimationEdit, KeyMode, apply};
    use crate::model::rigs;

    /// The humanoid keyed at 0, 1 and 2 s with the left knee at 0.2, 0.9 and 1.4 rad; at 1 s.
    fn keyed_humanoid() -> (Document, usize, usize) {
        let skeleton = rigs::humanoid();
        let knee = skeleton
            .layout()
            .index("knee_l.angle")
            .expect("the rig has knee_l.angle");
        let foot = skeleton.bone_index("foot_l").expect("the rig has foot_l");
        let mut doc = Document::new("h", skeleton);
        for (time, angle) in [(0.0, 0.2), (1.0, 0.9), (2.0, 1.4)] {
            // (Setting the time samples the clip into the pose: pose after it.)
            apply(&mut doc, AnimationEdit::SetTime { time }).unwrap_or_else(|e| panic!("{e}"));
            doc.pose[knee] = angle;
            let key = AnimationEdit::InsertKeys {
                time,
                dofs: vec![knee],
                mode: KeyMode::Exact,
            };
            apply(&mut doc, key).unwrap_or_else(|e| panic!("{e}"));
        }
        apply(&mut doc, AnimationEdit::SetTime { time: 1.0 }).unwrap_or_else(|e| panic!("{e}"));
        (doc, knee, foot)
    }

    fn foot_at(doc: &Document, knee: usize, angle: f64, foot: usize) -> glam::Vec3 {
        let mut q = doc.pose.clone();
        q[knee] = angle;
        fk::world_transforms(&doc.skeleton, &q)[foot]
            .translation
            .into()
    }

    #[test]
    fn ghosts_are_the_poses_at_the_neighbouring_keys_and_are_drawn() {
        let (doc, knee, foot) = keyed_humanoid();
        let mut cache = OnionCache::default();
        cache.update(&doc, 1, 1, OnionSpacing::Keys);
        assert_eq!(cache.ghosts.len(), 2);
        let offsets: Vec<i32> = cache.ghosts.iter().map(|(o, _)| *o).collect();
        assert_eq!(offsets, [-1, 1]);
        for ((_, world), angle) in cache.ghosts.iter().zip([0.2, 1.4]) {
            let expected = foot_at(&doc, knee, angle, foot);
            assert!((glam::Vec3::from(world[foot].translation) - expected).length() < 1e-5);
        }
        let mut lines = LineList::default();
        cache.draw(&mut lines, &doc);
        assert!(
            lines.segment_count() > 2 * doc.skeleton.len(),
            "outlines of two ghosts"
        );
        // Two per side: only one key lies on each side.
        cache.update(&doc, 1, 2, OnionSpacing::Keys);
        assert_eq!(cache.ghosts.len(), 2);
    }

    #[test]
    fn frame_spacing_takes_the_next_frames_and_the_cache_follows_the_revision() {
        let (mut doc, knee, foot) = keyed_humanoid();
        let mut cache = OnionCache::default();
        cache.update(&doc, 1, 2, OnionSpacing::Frames);
        assert_eq!(cache.ghosts.len(), 4);
        let clip = doc.clip.clone().unwrap_or_else(|| panic!("a clip"));
        let one_frame_later = 1.0 + 1.0 / clip.frame_rate;
        let mut q = doc.pose.clone();
        clip.sample_into(one_frame_later, &mut q);
        let (_, world) = &cache.ghosts[2];
        let expected = foot_at(&doc, knee, q[knee], foot);
        assert!((glam::Vec3::from(world[foot].translation) - expected).length() < 1e-5);
        // Same revision: kept as is; a new revision recomputes.
        doc.clip = None;
        cache.update(&doc, 1, 2, OnionSpacing::Frames);
        assert_eq!(cache.ghosts.len(), 4);
        cache.update(&doc, 2, 2, OnionSpacing::Frames);
        assert!(cache.ghosts.is_empty(), "no clip, no ghosts");
    }
}
