//! How much a motion skates, and what cleanup changed: per plant the drift, per clip the mean
//! speed of planted joints, the skating ratio, the largest bone-length change, the largest root
//! correction and the largest per-frame joint jump.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::feet::Foot;
use super::motion::{WorldPositions, skeleton_height};
use super::plants::{FootSignals, Plant, PlantSettings};
use crate::skeleton::Skeleton;

/// A joint near the floor faster than this (H/s, ≈ 5 cm/s for a person) skates.
pub const SKATE_SPEED: f64 = 0.03;

/// The numbers of one motion; lengths in the file's units, speeds per second.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClipMetrics {
    /// Per plant: the largest horizontal distance of its joint from the joint's mean position
    /// over the plant.
    pub drift: Vec<f64>,
    /// The largest of `drift`.
    pub drift_max: f64,
    /// Mean horizontal speed of the planted joints over their plants.
    pub contact_speed_mean: f64,
    /// Of the frames where a contact joint is near its floor (below the detection's
    /// `height_on`), the share where it moves faster than [`SKATE_SPEED`].
    pub skating_ratio: f64,
    /// The largest change of a bone's length (parent origin to origin) from the reference's
    /// first frame, as a fraction of that length (joints that travel in the reference skipped).
    pub bone_length_change_max: f64,
    /// The largest per-frame shift of the travel joint by cleanup (0 before cleanup).
    pub root_correction_max: f64,
    /// The largest distance any joint moves from one frame to the next.
    pub joint_jump_max: f64,
}

impl ClipMetrics {
    /// The metrics of `positions` (every bone, every frame) with `plants` of `feet`; bone
    /// lengths compare with `reference`'s first frame (the input, for a cleaned motion), root
    /// correction from cleanup's per-frame shifts (empty before cleanup).
    pub fn measure(
        skeleton: &Skeleton,
        positions: &WorldPositions,
        frame_time: f64,
        plants: &[Plant],
        feet: &[Foot],
        reference: &WorldPositions,
        root_correction: &[Vec3],
    ) -> ClipMetrics {
        let height = skeleton_height(skeleton);
        let detection = PlantSettings::default();
        let window = detection.window_frames(frame_time);
        let signals: Vec<(usize, FootSignals)> = feet
            .iter()
            .map(|f| {
                let s = FootSignals::of(positions, f.bone, frame_time, height, window, None);
                (f.bone, s)
            })
            .collect();
        let drift: Vec<f64> = plants.iter().map(|p| drift(positions, p)).collect();
        let (mut speed_sum, mut speed_count) = (0.0, 0usize);
        for p in plants {
            if let Some((_, s)) = signals.iter().find(|(b, _)| *b == p.foot) {
                for f in p.frames().filter(|&f| f < s.speed.len()) {
                    speed_sum += s.speed[f] * height;
                    speed_count += 1;
                }
            }
        }
        let (mut near, mut skating) = (0usize, 0usize);
        for (_, s) in &signals {
            for (h, v) in s.height.iter().zip(&s.speed) {
                if *h < detection.height_on {
                    near += 1;
                    skating += usize::from(*v > SKATE_SPEED);
                }
            }
        }
        ClipMetrics {
            drift_max: drift.iter().copied().fold(0.0, f64::max),
            drift,
            contact_speed_mean: speed_sum / speed_count.max(1) as f64,
            skating_ratio: skating as f64 / near.max(1) as f64,
            bone_length_change_max: bone_length_change(skeleton, positions, reference, height),
            root_correction_max: root_correction
                .iter()
                .map(|d| f64::from(d.length()))
                .fold(0.0, f64::max),
            joint_jump_max: joint_jump_max(positions),
        }
    }
}

/// The largest horizontal distance of plant `p`'s joint from its mean over the plant.
pub fn drift(positions: &WorldPositions, p: &Plant) -> f64 {
    let frames = p.frames().filter(|&f| f < positions.frames());
    let flat = |f: usize| {
        let v = positions.at(f, p.foot).as_dvec3();
        glam::DVec2::new(v.x, v.z)
    };
    let count = frames.clone().count().max(1) as f64;
    let mean = frames.clone().map(flat).sum::<glam::DVec2>() / count;
    frames
        .map(|f| (flat(f) - mean).length())
        .fold(0.0, f64::max)
}

/// The largest relative change of a bone's length (parent origin to origin) from `reference`'s
/// first frame; bones shorter than 1e-6 of the skeleton's height, and joints whose distance to
/// their parent the reference itself changes by more than 0.1% (travel, not a bone), are skipped.
fn bone_length_change(
    skeleton: &Skeleton,
    positions: &WorldPositions,
    reference: &WorldPositions,
    height: f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    for (b, bone) in skeleton.bones().iter().enumerate() {
        let Some(parent) = bone.parent else { continue };
        let length =
            |w: &WorldPositions, f: usize| f64::from((w.at(f, b) - w.at(f, parent)).length());
        let rest = length(reference, 0);
        // Not a bone but travel: a joint whose translation the reference itself animates.
        let travels =
            (0..reference.frames()).any(|f| (length(reference, f) - rest).abs() > 1e-3 * rest);
        if rest < 1e-6 * height || travels {
            continue;
        }
        for f in 0..positions.frames() {
            worst = worst.max((length(positions, f) - rest).abs() / rest);
        }
    }
    worst
}

/// The largest distance any joint moves between consecutive frames.
fn joint_jump_max(positions: &WorldPositions) -> f64 {
    let n = positions.bones;
    (1..positions.frames())
        .flat_map(|f| (0..n).map(move |b| (f, b)))
        .map(|(f, b)| f64::from((positions.at(f, b) - positions.at(f - 1, b)).length()))
        .fold(0.0, f64::max)
}
