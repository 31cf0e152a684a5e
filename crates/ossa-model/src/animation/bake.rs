//! Bake IK: the IK layer's result written into keys, one key per frame on every joint the layer
//! moves (the held targets' limbs), over a range of frames. After baking, the clip alone
//! reproduces what the layer showed, so the targets can go.
//!
//! Each frame's solve continues from the previous frame's solution
//! ([`LayerScratch::warm_start`]), and the baked channels are filtered
//! ([`Clip::euler_filter`]: one quaternion hemisphere, Euler triples nearest the frame before), so
//! the curves are as continuous as the motion. The frames are the clip's own, its last one at the
//! clip's end: baking never changes the clip's length.

use crate::document::Document;
use crate::ik::{IkLayerJob, LayerError, LayerScratch, held_joints};

use super::clip::Clip;
use super::keying::{KeyMode, bone_dofs};

/// What a bake wrote.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct BakeReport {
    /// Keys written (a quaternion key counts once, an Euler triple three times).
    pub keys: usize,
    /// Bones keyed.
    pub bones: usize,
    /// First frame baked.
    pub first: i64,
    /// Last frame baked.
    pub last: i64,
}

impl BakeReport {
    /// The status line: "Baked IK into N keys on M bones, frames A–B".
    pub fn status(&self) -> String {
        format!(
            "Baked IK into {} keys on {} bones, frames {}–{}",
            self.keys, self.bones, self.first, self.last
        )
    }
}

/// Why nothing was baked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BakeError {
    /// The document has no clip (or one made for another skeleton).
    #[error("Bake IK needs an animation clip")]
    NoClip,
    /// No target of the IK layer has a weight above 0.
    #[error("Bake IK: the IK layer has no target (pin a bone or hold a limb first)")]
    NoTargets,
    /// The range is empty or reversed.
    #[error("Bake IK: frames {first}–{last} are not a range of the clip (0–{end})")]
    Range {
        /// First frame asked for.
        first: i64,
        /// Last frame asked for.
        last: i64,
        /// The clip's last frame.
        end: i64,
    },
    /// The layer refused its input.
    #[error("{0}")]
    Layer(#[from] LayerError),
    /// The clip is too long to bake frame by frame.
    #[error("Bake IK: {0}")]
    TooManyFrames(#[from] super::clip::TooManyFrames),
}

/// The clip's last frame.
pub fn last_frame(clip: &Clip) -> i64 {
    clip.frame_at(clip.duration)
}

/// `doc`'s clip with the IK layer baked into keys at every frame of `first..=last` (default: the
/// whole clip). `base` gives the coordinates the clip does not animate (the pose under the layer;
/// `doc.pose` when the caller has no other).
pub fn bake_ik(
    doc: &Document,
    base: &[f64],
    first: Option<i64>,
    last: Option<i64>,
) -> Result<(Clip, BakeReport), BakeError> {
    let clip = doc
        .clip
        .as_ref()
        .filter(|c| c.fits(&doc.skeleton))
        .ok_or(BakeError::NoClip)?;
    if !doc.ik_layer.is_active() {
        return Err(BakeError::NoTargets);
    }
    clip.frame_count()?;
    let end = last_frame(clip);
    let (first, last) = (first.unwrap_or(0), last.unwrap_or(end));
    if first < 0 || last > end || first > last {
        return Err(BakeError::Range { first, last, end });
    }
    let mut bones = Vec::new();
    held_joints(&doc.skeleton, &doc.ik_layer.targets, &mut bones);
    let dofs = bone_dofs(&doc.skeleton, &bones);
    let mut baked = clip.clone();
    let mut scratch = LayerScratch::default();
    let mut animated = base.to_vec();
    let mut shown = base.to_vec();
    let mut keys = 0;
    for frame in first..=last {
        // The clip's own range: a last frame rounded up past the end is baked at the end, so the
        // clip keeps its length (1.1583 s stayed 1.1583 s, not 1.1667).
        let time = clip.time_of_frame(frame).min(clip.duration);
        clip.sample_into(time, &mut animated);
        IkLayerJob {
            skeleton: &doc.skeleton,
            animated: &animated,
            targets: &doc.ik_layer.targets,
            out: &mut shown,
            scratch: &mut scratch,
        }
        .run()?;
        // The next frame's solve continues from this one (no settling anew, no branch jumps).
        scratch.warm_start(Some(&shown));
        keys += baked.key_pose(&doc.skeleton, &shown, time, &dofs, KeyMode::Nearest);
    }
    // One hemisphere per quaternion track, each Euler triple nearest the one before: the baked
    // curves are continuous (the solver's q and −q, and Euler branches, are the same rotation).
    baked.euler_filter(&doc.skeleton, &bones);
    let report = BakeReport {
        keys,
        bones: bones.len(),
        first,
        last,
    };
    Ok((baked, report))
}
