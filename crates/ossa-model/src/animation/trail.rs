//! Motion trails: where a point of one bone goes over the clip's time range, one sample per frame
//! (FK of the clip sampled at every frame), with the frames that hold a key of the bone or of an
//! ancestor marked. The editor draws it as a path with frame ticks.

use glam::{Affine3A, Vec3};

use super::clip::Clip;
use crate::fk;
use crate::skeleton::Skeleton;

/// Most samples a trail takes (a longer clip is sampled every few frames).
pub const MAX_TRAIL_SAMPLES: usize = 2000;

/// One sample of a motion trail.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TrailSample {
    /// The frame sampled.
    pub frame: i64,
    /// Its time, seconds.
    pub time: f64,
    /// Where the bone's point is then, world meters.
    pub position: Vec3,
    /// Whether a key of the bone or of one of its ancestors lies on this frame.
    pub key: bool,
}

/// Reusable buffers and the result of [`MotionTrail::compute`].
#[derive(Clone, Debug, Default)]
pub struct MotionTrail {
    /// The samples, earliest first.
    pub samples: Vec<TrailSample>,
    q: Vec<f64>,
    world: Vec<Affine3A>,
    keys: Vec<f64>,
    dofs: Vec<usize>,
}

impl MotionTrail {
    /// Samples the path of `point` (in `bone`'s frame, e.g. its tail) over `clip`'s range
    /// `[0, duration]`, one sample per frame: the pose is `base` with the clip sampled at the
    /// frame, the position FK of that pose. Empty when the clip does not fit `skeleton` or
    /// `bone` does not exist. Reuses its buffers.
    pub fn compute(
        &mut self,
        skeleton: &Skeleton,
        clip: &Clip,
        base: &[f64],
        bone: usize,
        point: Vec3,
    ) {
        self.samples.clear();
        let layout = skeleton.layout();
        if bone >= skeleton.len() || base.len() != layout.len() || !clip.fits(skeleton) {
            return;
        }
        let rate = clip.frame_rate;
        if !(rate.is_finite() && rate > 0.0 && clip.duration.is_finite() && clip.duration >= 0.0) {
            return;
        }
        self.dofs.clear();
        for b in skeleton.ancestors(bone) {
            self.dofs.extend(layout.bone_dofs(b));
        }
        self.keys = clip.key_times(Some(&self.dofs));
        let last = (clip.duration * rate).round().max(0.0) as i64;
        let step = (last as usize / MAX_TRAIL_SAMPLES + 1) as i64;
        self.q.clear();
        self.q.extend_from_slice(base);
        self.world.resize(skeleton.len(), Affine3A::IDENTITY);
        let mut frame = 0;
        while frame <= last {
            let time = clip.time_of_frame(frame);
            clip.sample_into(time, &mut self.q);
            fk::forward(skeleton, &self.q, Affine3A::IDENTITY, &mut self.world);
            let half_frame = 0.5 / rate;
            let key = self.keys.iter().any(|&k| (k - time).abs() < half_frame);
            self.samples.push(TrailSample {
                frame,
                time,
                position: self.world[bone].transform_point3(point),
                key,
            });
            frame += step;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animation::{AnimationEdit, KeyMode, apply};
    use crate::document::Document;
    use crate::rigs;

    /// The humanoid with the left shoulder keyed at frames 0, 15 and 30.
    fn keyed() -> (Document, usize) {
        let skeleton = rigs::humanoid();
        let shoulder = skeleton.bone_index("shoulder_l").unwrap_or(0);
        let dofs: Vec<usize> = skeleton.layout().bone_dofs(shoulder).collect();
        let mut doc = Document::new("h", skeleton);
        for (time, angle) in [(0.0, 0.0), (0.5, 0.9), (1.0, -0.4)] {
            apply(&mut doc, AnimationEdit::SetTime { time }).unwrap_or_else(|e| panic!("{e}"));
            for &d in &dofs {
                doc.pose[d] = angle;
            }
            let key = AnimationEdit::InsertKeys {
                time,
                dofs: dofs.clone(),
                mode: KeyMode::Exact,
            };
            apply(&mut doc, key).unwrap_or_else(|e| panic!("{e}"));
        }
        let hand = doc.skeleton.bone_index("hand_l").unwrap_or(0);
        (doc, hand)
    }

    #[test]
    fn the_trail_is_fk_of_the_clip_sampled_at_every_frame() {
        let (doc, hand) = keyed();
        let clip = doc.clip.as_ref().unwrap_or_else(|| panic!("a clip"));
        let tail = doc.skeleton.bones()[hand].tail;
        let mut trail = MotionTrail::default();
        trail.compute(&doc.skeleton, clip, &doc.pose, hand, tail);
        assert_eq!(
            trail.samples.len(),
            31,
            "frames 0..=30 of a 1 s clip at 30 fps"
        );
        for s in &trail.samples {
            let q = clip.sample(&doc.pose, s.time);
            let expected = fk::world_transforms(&doc.skeleton, &q)[hand].transform_point3(tail);
            assert!((s.position - expected).length() < 1e-6, "frame {}", s.frame);
        }
        let keyed: Vec<i64> = trail
            .samples
            .iter()
            .filter(|s| s.key)
            .map(|s| s.frame)
            .collect();
        assert_eq!(keyed, [0, 15, 30]);
        let moved = trail.samples[0]
            .position
            .distance(trail.samples[15].position);
        assert!(moved > 0.1, "the hand moves along the trail: {moved}");
        // Keys of other bones are not the hand's keys; the buffers are reused.
        let capacity = trail.samples.capacity();
        let foot = doc.skeleton.bone_index("foot_l").unwrap_or(0);
        trail.compute(&doc.skeleton, clip, &doc.pose, foot, Vec3::ZERO);
        assert!(trail.samples.iter().all(|s| !s.key));
        assert_eq!(trail.samples.capacity(), capacity);
    }

    #[test]
    fn no_trail_for_a_missing_bone_or_a_foreign_clip() {
        let (doc, _) = keyed();
        let clip = doc.clip.as_ref().unwrap_or_else(|| panic!("a clip"));
        let mut trail = MotionTrail::default();
        trail.compute(&doc.skeleton, clip, &doc.pose, 999, Vec3::ZERO);
        assert!(trail.samples.is_empty());
        let arm = rigs::arm();
        trail.compute(&arm, clip, &arm.rest_pose(), 0, Vec3::ZERO);
        assert!(trail.samples.is_empty());
    }
}
