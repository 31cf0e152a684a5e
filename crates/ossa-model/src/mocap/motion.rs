//! A clip as frames: the pose q at every frame (what cleanup edits), and the world position of
//! every bone at every frame (what detection and the metrics read).

use glam::{Affine3A, Vec3};

use crate::animation::{
    Clip, Curve, Interpolation, Key, RotationKey, RotationTrack, quat_from_wxyz,
};
use crate::fk;
use crate::joint::Joint;
use crate::skeleton::Skeleton;

/// The poses of a motion, one per frame, at a fixed frame time.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionFrames {
    /// Seconds between frames.
    pub frame_time: f64,
    /// Coordinates per pose (the skeleton's layout length).
    pub dofs: usize,
    /// Frame after frame, `dofs` coordinates each.
    pub poses: Vec<f64>,
}

/// The most coordinates a clip sampled frame by frame may hold (2^26 of them, 512 MiB).
pub const MAX_MOTION_VALUES: usize = 1 << 26;

/// Why a clip cannot be sampled frame by frame.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MotionTooLarge {
    /// Too many frames.
    #[error("{0}")]
    Frames(#[from] crate::animation::TooManyFrames),
    /// Too many coordinates over all frames.
    #[error(
        "{frames} frames of the skeleton are {values} coordinates, more than the limit of {MAX_MOTION_VALUES}"
    )]
    Values {
        /// Frames.
        frames: usize,
        /// Coordinates over all of them.
        values: usize,
    },
}

impl MotionFrames {
    /// `clip` sampled at every frame from 0 to its duration at its frame rate (as BVH export
    /// does), on top of `base` (the coordinates the clip does not animate).
    /// Refused when the frames are more than [`MAX_FRAMES`](crate::animation::MAX_FRAMES) or
    /// would hold more than [`MAX_MOTION_VALUES`] coordinates.
    pub fn from_clip(clip: &Clip, base: &[f64]) -> Result<MotionFrames, MotionTooLarge> {
        let frame_time = 1.0 / clip.frame_rate.max(1e-9);
        let frames = clip.frame_count()?;
        let values = frames.saturating_mul(base.len());
        if values > MAX_MOTION_VALUES {
            return Err(MotionTooLarge::Values { frames, values });
        }
        let mut poses = Vec::with_capacity(frames * base.len());
        let mut q = base.to_vec();
        for f in 0..frames {
            q.copy_from_slice(base);
            clip.sample_into(clip.time_of_frame(f as i64), &mut q);
            poses.extend_from_slice(&q);
        }
        Ok(MotionFrames {
            frame_time,
            dofs: base.len(),
            poses,
        })
    }

    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.poses.len().checked_div(self.dofs).unwrap_or(0)
    }

    /// The pose at frame `f`.
    pub fn pose(&self, f: usize) -> &[f64] {
        &self.poses[f * self.dofs..(f + 1) * self.dofs]
    }

    /// The pose at frame `f`, to edit.
    pub fn pose_mut(&mut self, f: usize) -> &mut [f64] {
        &mut self.poses[f * self.dofs..(f + 1) * self.dofs]
    }

    /// A clip named `name` playing these frames: a linear key per frame on every coordinate
    /// `like` animates or these frames change (quaternion charts as rotation tracks), at
    /// `like`'s frame rate and looping.
    pub fn to_clip(&self, skeleton: &Skeleton, like: &Clip, name: &str) -> Clip {
        let mut clip = Clip::new(name, skeleton);
        clip.frame_rate = 1.0 / self.frame_time;
        clip.duration = self.frames().saturating_sub(1) as f64 * self.frame_time;
        clip.looping = like.looping;
        let frames = self.frames();
        let varies = |dof: usize| {
            let first = self.poses.get(dof).copied();
            (1..frames).any(|f| Some(self.poses[f * self.dofs + dof]) != first)
        };
        for dof in 0..self.dofs {
            if clip.track_of_dof(dof).is_some() || !(like.is_animated(dof) || varies(dof)) {
                continue;
            }
            let keys = (0..frames)
                .map(|f| {
                    Key::new(
                        clip.time_of_frame(f as i64),
                        self.poses[f * self.dofs + dof],
                    )
                    .with_interpolation(Interpolation::Linear)
                })
                .collect();
            if let (Some(curve), Ok(c)) = (clip.curve_mut(dof), Curve::from_keys(keys)) {
                *curve = c;
            }
        }
        for t in 0..clip.tracks().len() {
            let first = clip.tracks()[t].first_dof;
            let keys = (0..frames)
                .map(|f| {
                    let c = &self.poses[f * self.dofs + first..f * self.dofs + first + 4];
                    RotationKey::new(
                        clip.time_of_frame(f as i64),
                        quat_from_wxyz([c[0], c[1], c[2], c[3]]),
                    )
                })
                .collect();
            if let (Some(track), Ok(k)) = (clip.track_mut(t), RotationTrack::from_keys(keys)) {
                *track = k;
            }
        }
        clip
    }
}

/// The world position of every bone's origin at every frame.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldPositions {
    /// Bones per frame.
    pub bones: usize,
    /// Frame after frame, one position per bone.
    pub positions: Vec<Vec3>,
}

impl WorldPositions {
    /// FK of every frame of `motion` (one buffer, reused).
    pub fn of(skeleton: &Skeleton, motion: &MotionFrames) -> WorldPositions {
        let mut world = vec![Affine3A::IDENTITY; skeleton.len()];
        let mut positions = Vec::with_capacity(motion.frames() * skeleton.len());
        for f in 0..motion.frames() {
            fk::forward(skeleton, motion.pose(f), Affine3A::IDENTITY, &mut world);
            positions.extend(world.iter().map(|w| Vec3::from(w.translation)));
        }
        WorldPositions {
            bones: skeleton.len(),
            positions,
        }
    }

    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.positions.len().checked_div(self.bones).unwrap_or(0)
    }

    /// Where `bone` is at frame `f`.
    pub fn at(&self, f: usize, bone: usize) -> Vec3 {
        self.positions[f * self.bones + bone]
    }
}

/// The skeleton's height: the vertical extent of its bones' origins and tails in the rest pose
/// (at least a tiny positive number, so that fractions of it are defined).
pub fn skeleton_height(skeleton: &Skeleton) -> f64 {
    let world = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let (mut low, mut high) = (f32::INFINITY, f32::NEG_INFINITY);
    for (w, b) in world.iter().zip(skeleton.bones()) {
        for p in [w.translation.y, w.transform_point3(b.tail).y] {
            low = low.min(p);
            high = high.max(p);
        }
    }
    f64::from(high - low).max(1e-9)
}

/// The joint that carries the motion's travel: of the ancestors of `bone` (itself included) that
/// translate, the highest whose translation changes over `motion` (a static root above a moving
/// hips joint is skipped), else the highest that translates.
pub fn travel_joint(skeleton: &Skeleton, motion: &MotionFrames, bone: usize) -> Option<usize> {
    let bones = skeleton.bones();
    let translating: Vec<usize> = skeleton
        .ancestors(bone)
        .filter(|&b| matches!(bones[b].joint, Joint::Free { .. }))
        .collect();
    let moves = |b: usize| {
        let r = skeleton.layout().bone_dofs(b);
        let first = &motion.poses[r.start..r.start + 3];
        (1..motion.frames()).any(|f| {
            let at = f * motion.dofs + r.start;
            motion.poses[at..at + 3]
                .iter()
                .zip(first)
                .any(|(a, b)| (a - b).abs() > 1e-9)
        })
    };
    translating
        .iter()
        .rev()
        .copied()
        .find(|&b| moves(b))
        .or(translating.last().copied())
}
