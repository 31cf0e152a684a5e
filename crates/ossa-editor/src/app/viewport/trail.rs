//! The motion trail of the selected bone: the path of its tip over the clip's range (from
//! [`crate::model::animation::MotionTrail`]), a tick per frame, larger ticks at keys and a dot
//! at the current frame; recomputed only when the document or the selection changes.

use crate::app::camera::{Camera, ViewportRect};
use crate::app::render::LineList;
use crate::app::render::vertex::Rgba;
use crate::model::animation::{MotionTrail, TrailSample};
use crate::model::document::Document;

/// The path.
const PATH: Rgba = [1.0, 0.62, 0.2, 0.95];
/// A frame tick.
const TICK: Rgba = [1.0, 1.0, 1.0, 0.8];
/// A tick at a key.
const KEY_TICK: Rgba = [1.0, 0.9, 0.25, 1.0];

/// The trail of one bone, cached by document revision.
#[derive(Clone, Debug, Default)]
pub struct TrailView {
    key: Option<(u64, usize)>,
    trail: MotionTrail,
}

impl TrailView {
    /// Recomputes the trail of `bone`'s tip (its head for a point bone) when `revision` (the
    /// document's) or `bone` changed; no trail without a bone or a clip.
    pub fn update(&mut self, doc: &Document, revision: u64, bone: Option<usize>) {
        let Some(bone) = bone.filter(|&b| b < doc.skeleton.len()) else {
            self.key = None;
            self.trail.samples.clear();
            return;
        };
        if self.key == Some((revision, bone)) {
            return;
        }
        self.key = Some((revision, bone));
        let Some(clip) = &doc.clip else {
            self.trail.samples.clear();
            return;
        };
        let point = doc.skeleton.bones()[bone].tail;
        self.trail
            .compute(&doc.skeleton, clip, &doc.pose, bone, point);
    }

    /// Forgets the trail (drawn again on the next update).
    pub fn clear(&mut self) {
        self.key = None;
        self.trail.samples.clear();
    }

    /// The samples shown, one per frame.
    pub fn samples(&self) -> &[TrailSample] {
        &self.trail.samples
    }

    /// Appends the path, its ticks (perpendicular to the path on screen, larger at keys) and a
    /// ring at the sample nearest to `time`.
    pub fn draw(&self, lines: &mut LineList, camera: &Camera, viewport: ViewportRect, time: f64) {
        let samples = &self.trail.samples;
        let back = camera.back();
        for (i, s) in samples.iter().enumerate() {
            let previous = samples
                .get(i.saturating_sub(1))
                .map_or(s.position, |p| p.position);
            let next = samples.get(i + 1).map_or(s.position, |n| n.position);
            if i > 0 {
                lines.wide_line(previous, s.position, PATH, 2.0);
            }
            let px = camera.world_per_pixel(s.position, viewport.size.y);
            let along = (next - previous).normalize_or(camera.right());
            let across = back.cross(along).normalize_or(camera.up());
            let (size, color, width) = if s.key {
                (6.0, KEY_TICK, 2.5)
            } else {
                (3.0, TICK, 1.2)
            };
            let d = across * px * size;
            lines.wide_line(s.position - d, s.position + d, color, width);
        }
        if let Some(now) = samples
            .iter()
            .min_by(|a, b| (a.time - time).abs().total_cmp(&(b.time - time).abs()))
        {
            let px = camera.world_per_pixel(now.position, viewport.size.y);
            lines.circle(now.position, back, px * 5.0, [1.0, 1.0, 1.0, 1.0], 2.0);
        }
    }
}
