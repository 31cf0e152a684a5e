//! What the timeline shows: the document's editable clip, or one of its imported animations
//! played as it is ([`Document::shown_animation`]). The shown pose is always q(t) at the
//! document's time on the animated coordinates; the others keep their values.

use crate::document::Document;

use super::clip::{Clip, DEFAULT_FRAME_RATE};
use super::imported::{ChannelTarget, ImportedAnimation, guess_frame_rate};

/// The time line of what is shown: its length, frame rate and whether playback loops.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TimeSpan {
    /// Length, seconds.
    pub duration: f64,
    /// Frames per second.
    pub frame_rate: f64,
    /// Whether playback wraps around.
    pub looping: bool,
}

impl TimeSpan {
    /// Clip time for a playback time: wrapped into `[0, duration)` when looping, else clamped.
    pub fn wrap_time(self, time: f64) -> f64 {
        if self.duration.is_nan() || self.duration <= 0.0 {
            0.0
        } else if self.looping {
            time.rem_euclid(self.duration)
        } else {
            time.clamp(0.0, self.duration)
        }
    }
}

/// The imported animation the timeline plays, if one is chosen (and still exists).
pub fn shown_imported(doc: &Document) -> Option<&ImportedAnimation> {
    doc.shown_animation.and_then(|i| doc.animations.get(i))
}

/// Each bone's scale as the shown imported animation drives it at `doc.time`, into `out`
/// (see [`ImportedAnimation::sample_scales_into`]; no allocation once `out` has room). Returns
/// false, leaving `out` empty, when no animation is shown or it has no scale channel.
pub fn shown_scales_into(doc: &Document, out: &mut Vec<glam::Vec3>) -> bool {
    match shown_imported(doc) {
        Some(a) => a.sample_scales_into(&doc.skeleton, doc.time, out),
        None => {
            out.clear();
            false
        }
    }
}

/// Bone `bone`'s scale at `doc.time`, when the shown imported animation drives it (scale is not
/// a generalized coordinate: the coordinates panel shows it read-only).
pub fn shown_scale(doc: &Document, bone: usize) -> Option<glam::Vec3> {
    shown_imported(doc).and_then(|a| a.scale_at(bone, doc.time))
}

/// Whether the shown imported animation drives each bone's scale, into `out` (one entry per
/// bone; all false when none is shown): one pass over its channels, for a panel that lists the
/// scaled bones every frame.
pub fn shown_scaled_bones_into(doc: &Document, out: &mut Vec<bool>) {
    out.clear();
    out.resize(doc.skeleton.len(), false);
    for channel in shown_imported(doc).into_iter().flat_map(|a| &a.channels) {
        if channel.target == ChannelTarget::Scale
            && let Some(scaled) = out.get_mut(channel.bone)
        {
            *scaled = true;
        }
    }
}

/// The time span of what the timeline shows: the shown imported animation (looping, its key
/// rate), else the clip, else `None`.
pub fn time_span(doc: &Document) -> Option<TimeSpan> {
    if let Some(a) = shown_imported(doc) {
        return Some(TimeSpan {
            duration: a.duration(),
            frame_rate: guess_frame_rate(a),
            looping: true,
        });
    }
    doc.clip.as_ref().map(Clip::time_span)
}

impl Clip {
    /// The clip's time span (duration, frame rate, looping).
    pub fn time_span(&self) -> TimeSpan {
        TimeSpan {
            duration: self.duration,
            frame_rate: self.frame_rate,
            looping: self.looping,
        }
    }
}

/// The frame rate of what is shown (the default without a clip).
pub fn shown_frame_rate(doc: &Document) -> f64 {
    time_span(doc).map_or(DEFAULT_FRAME_RATE, |s| s.frame_rate)
}

/// Makes the pose show what the timeline shows at `doc.time`: the shown imported animation's
/// coordinates, else the clip's animated coordinates. Coordinates neither animates keep their
/// values (an unkeyed tweak of a non-animated joint survives). No allocation.
pub fn show_time(doc: &mut Document) {
    if let Some(i) = doc.shown_animation.filter(|&i| i < doc.animations.len()) {
        doc.animations[i].sample_into(&doc.skeleton, doc.time, &mut doc.pose);
    } else if let Some(clip) = &doc.clip
        && clip.curves().len() == doc.pose.len()
    {
        clip.sample_into(doc.time, &mut doc.pose);
    }
}
