//! The animation edits the editor sends through `EditCommand::Animation`, and how they change a
//! document. Every edit but [`AnimationEdit::SetTime`] is undoable; after an edit, the pose shows
//! the clip at the current time again on the channels it touched.

use super::clip::{Channel, Clip, KeyRef, TooManyFrames, frame_count};
use super::key::{Handle, HandleType, Interpolation, Side};
use super::key_clipboard::KeyClipboard;
use super::keying::KeyMode;
use crate::document::Document;
use crate::skeleton::Skeleton;

/// Why an animation edit was refused; the document is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnimationEditError {
    /// The clip's channels do not match the document's skeleton.
    #[error("the clip was made for another skeleton")]
    OtherSkeleton,
    /// Pasted keys belong to a channel the clip does not have.
    #[error(
        "the copied keys do not fit this clip: it has no {0} (they were copied from another rig)"
    )]
    PasteChannel(String),
    /// The edit needs a clip and the document has none.
    #[error("the document has no animation clip")]
    NoClip,
    /// A time is NaN or infinite.
    #[error("time {0} is not a finite number")]
    TimeNotFinite(f64),
    /// A time scale factor is not a positive number.
    #[error("time factor {0} is not a positive number")]
    TimeFactor(f64),
    /// A frame rate is not a positive number.
    #[error("frame rate {0} is not a positive number")]
    FrameRate(f64),
    /// A duration is negative or not finite.
    #[error("duration {0} is not a non-negative number")]
    Duration(f64),
    /// The settings would make the clip span more frames than ossa handles.
    #[error("{0}")]
    TooManyFrames(#[from] TooManyFrames),
    /// The document has no imported animation with that index.
    #[error("the document has no such imported animation")]
    NoAnimation,
}

/// One change to a document's clip or current time.
#[derive(Clone, Debug, PartialEq)]
pub enum AnimationEdit {
    /// Replaces the clip (a new clip, one made from an imported animation, or none).
    SetClip {
        /// The new clip (made for the document's skeleton).
        clip: Option<Box<Clip>>,
        /// For the undo menu.
        label: String,
    },
    /// Keys the pose's values of `dofs` at `time` (a new empty clip is made if there is none).
    InsertKeys {
        /// Time, seconds.
        time: f64,
        /// The coordinates to key.
        dofs: Vec<usize>,
        /// Nearest-equivalent (continuous) or exact values.
        mode: KeyMode,
    },
    /// Deletes the keys at `time` of the channels of `dofs`.
    DeleteKeysAt {
        /// Time, seconds.
        time: f64,
        /// The coordinates whose keys go.
        dofs: Vec<usize>,
    },
    /// Deletes the given keys.
    DeleteKeys {
        /// The keys.
        keys: Vec<KeyRef>,
    },
    /// Moves keys by `dt` seconds and (scalar keys) `dv`.
    MoveKeys {
        /// The keys.
        keys: Vec<KeyRef>,
        /// Time offset, seconds.
        dt: f64,
        /// Value offset (radians, lengths).
        dv: f64,
    },
    /// Scales the key times in `[start, end]` about `pivot` by `factor` (> 0).
    ScaleTimeRange {
        /// Range start, seconds.
        start: f64,
        /// Range end, seconds.
        end: f64,
        /// Fixed time, seconds.
        pivot: f64,
        /// Time factor.
        factor: f64,
    },
    /// Sets the interpolation after the given keys.
    SetInterpolation {
        /// The keys.
        keys: Vec<KeyRef>,
        /// The interpolation.
        interpolation: Interpolation,
    },
    /// Sets the handle type of the given keys.
    SetHandleType {
        /// The keys.
        keys: Vec<KeyRef>,
        /// The handle type.
        handle_type: HandleType,
    },
    /// Sets one Bézier handle (offset from its key).
    SetHandle {
        /// The key (a scalar curve key).
        key: KeyRef,
        /// Which handle.
        side: Side,
        /// The new offset.
        handle: Handle,
    },
    /// Negates a rotation key (the path to its neighbours turns the other way round).
    FlipRotationKey {
        /// The key (a rotation track key).
        key: KeyRef,
    },
    /// Runs the unwrap / Euler filter on the channels of `bones` (all when empty).
    EulerFilter {
        /// The bones.
        bones: Vec<usize>,
    },
    /// Sets the clip's frame rate, range and looping.
    SetSettings {
        /// Frames per second (> 0).
        frame_rate: f64,
        /// Length, seconds (≥ 0).
        duration: f64,
        /// Whether playback loops.
        looping: bool,
    },
    /// Pastes copied keys with the earliest at `time`, keeping their relative timing.
    PasteKeys {
        /// The copied keys.
        keys: KeyClipboard,
        /// Where the earliest copied key goes, seconds.
        time: f64,
    },
    /// Moves the current time and shows the clip there (not an undo step).
    SetTime {
        /// Time, seconds.
        time: f64,
    },
    /// Chooses what the timeline plays: an imported animation as it is (index into the
    /// document's `animations`), or the editable clip (`None`). Not an undo step and not a
    /// modification: the clip and the keys are untouched.
    ShowAnimation {
        /// The imported animation, or `None` for the clip.
        animation: Option<usize>,
    },
}

impl AnimationEdit {
    /// Whether the edit is left out of the undo history (changing the current time).
    pub fn is_transient(&self) -> bool {
        matches!(
            self,
            AnimationEdit::SetTime { .. } | AnimationEdit::ShowAnimation { .. }
        )
    }

    /// A short description for the undo menu.
    pub fn label(&self) -> String {
        match self {
            AnimationEdit::SetClip { label, .. } => label.clone(),
            AnimationEdit::InsertKeys { dofs, .. } => {
                format!("Insert key{}", if dofs.len() == 1 { "" } else { "s" })
            }
            AnimationEdit::DeleteKeysAt { .. } | AnimationEdit::DeleteKeys { .. } => {
                "Delete keys".into()
            }
            AnimationEdit::MoveKeys { .. } => "Move keys".into(),
            AnimationEdit::ScaleTimeRange { .. } => "Scale time".into(),
            AnimationEdit::SetInterpolation { interpolation, .. } => {
                format!("Interpolation: {}", interpolation.name())
            }
            AnimationEdit::SetHandleType { handle_type, .. } => {
                format!("Handles: {}", handle_type.name())
            }
            AnimationEdit::SetHandle { .. } => "Move handle".into(),
            AnimationEdit::FlipRotationKey { .. } => "Flip rotation key".into(),
            AnimationEdit::EulerFilter { .. } => "Euler filter".into(),
            AnimationEdit::SetSettings { .. } => "Clip settings".into(),
            AnimationEdit::PasteKeys { keys, .. } => format!("Paste {} keys", keys.len()),
            AnimationEdit::SetTime { .. } => "Set time".into(),
            AnimationEdit::ShowAnimation { .. } => "Show animation".into(),
        }
    }
}

/// Which coordinates an edit's channels drive.
fn channel_dofs(clip: &Clip, channels: impl IntoIterator<Item = Channel>) -> Vec<usize> {
    let mut dofs = Vec::new();
    for c in channels {
        match c {
            Channel::Curve(d) => dofs.push(d),
            Channel::Rotation(t) => {
                if let Some(bt) = clip.tracks().get(t) {
                    dofs.extend(bt.first_dof..bt.first_dof + 4);
                }
            }
        }
    }
    dofs
}

/// Shows the clip at the document's time on `dofs` (what the timeline shows on every animated
/// coordinate when `None`).
fn resample(doc: &mut Document, dofs: Option<&[usize]>) {
    if dofs.is_none() || doc.shown_animation.is_some() {
        super::shown::show_time(doc);
        return;
    }
    let Some(clip) = &doc.clip else { return };
    let sampled = clip.sample(&doc.pose, doc.time);
    for &d in dofs.unwrap_or_default() {
        if let (Some(slot), Some(&v)) = (doc.pose.get_mut(d), sampled.get(d)) {
            *slot = v;
        }
    }
}

/// Applies `edit` to `doc`. Returns whether anything changed; on error nothing changed.
pub fn apply(doc: &mut Document, edit: AnimationEdit) -> Result<bool, AnimationEditError> {
    validate(&edit)?;
    match edit {
        AnimationEdit::SetClip { clip, .. } => set_clip(doc, clip.map(|c| *c)),
        AnimationEdit::SetTime { time } => {
            let before = (doc.time, doc.pose.clone());
            doc.time = time;
            resample(doc, None);
            Ok((doc.time, &doc.pose) != (before.0, &before.1))
        }
        AnimationEdit::ShowAnimation { animation } => {
            if animation.is_some_and(|i| i >= doc.animations.len()) {
                return Err(AnimationEditError::NoAnimation);
            }
            if doc.shown_animation == animation {
                return Ok(false);
            }
            doc.shown_animation = animation;
            doc.time = super::shown::time_span(doc).map_or(doc.time, |s| s.wrap_time(doc.time));
            resample(doc, None);
            Ok(true)
        }
        edit => edit_clip(doc, edit),
    }
}

/// Refuses the numbers an edit cannot take (before anything changes).
fn validate(edit: &AnimationEdit) -> Result<(), AnimationEditError> {
    let positive = |x: f64| x > 0.0 && x.is_finite();
    match *edit {
        AnimationEdit::SetTime { time }
        | AnimationEdit::InsertKeys { time, .. }
        | AnimationEdit::PasteKeys { time, .. }
            if !time.is_finite() =>
        {
            Err(AnimationEditError::TimeNotFinite(time))
        }
        AnimationEdit::ScaleTimeRange { factor, .. } if !positive(factor) => {
            Err(AnimationEditError::TimeFactor(factor))
        }
        AnimationEdit::SetSettings { frame_rate, .. } if !positive(frame_rate) => {
            Err(AnimationEditError::FrameRate(frame_rate))
        }
        AnimationEdit::SetSettings { duration, .. }
            if !(duration >= 0.0 && duration.is_finite()) =>
        {
            Err(AnimationEditError::Duration(duration))
        }
        AnimationEdit::SetSettings {
            frame_rate,
            duration,
            ..
        } => {
            frame_count(duration, frame_rate)?;
            Ok(())
        }
        _ => Ok(()),
    }
}

/// [`AnimationEdit::SetClip`].
fn set_clip(doc: &mut Document, clip: Option<Clip>) -> Result<bool, AnimationEditError> {
    if let Some(c) = &clip
        && !c.fits(&doc.skeleton)
    {
        return Err(AnimationEditError::OtherSkeleton);
    }
    if doc.clip == clip {
        return Ok(false);
    }
    doc.clip = clip;
    // Editing a clip shows it (a converted imported animation replaces playing it as is).
    doc.shown_animation = None;
    resample(doc, None);
    Ok(true)
}

/// The edits that change the document's clip (all but `SetClip` and `SetTime`); inserting keys
/// makes a clip when there is none.
fn edit_clip(doc: &mut Document, edit: AnimationEdit) -> Result<bool, AnimationEditError> {
    if matches!(edit, AnimationEdit::InsertKeys { .. }) && doc.clip.is_none() {
        let mut clip = Clip::new("Action", &doc.skeleton);
        clip.duration = clip.duration.max(doc.time);
        doc.clip = Some(clip);
    }
    let Some(clip) = doc.clip.as_mut() else {
        return Err(AnimationEditError::NoClip);
    };
    if !clip.fits(&doc.skeleton) {
        return Err(AnimationEditError::OtherSkeleton);
    }
    if let AnimationEdit::PasteKeys { keys, .. } = &edit
        && let Some(channel) = keys.missing_channel(clip)
    {
        return Err(AnimationEditError::PasteChannel(channel));
    }
    let before = clip.clone();
    let touched = change_clip(clip, &doc.skeleton, &doc.pose, edit);
    let changed = *clip != before;
    if changed {
        resample(doc, touched.as_deref());
    }
    Ok(changed)
}

/// Applies a one-key edit (a Bézier handle, a rotation key's hemisphere); returns the
/// coordinates of the key's channel.
fn change_one_key(clip: &mut Clip, edit: AnimationEdit) -> Vec<usize> {
    let key = match edit {
        AnimationEdit::SetHandle { key, side, handle } => {
            if let Channel::Curve(d) = key.channel
                && let Some(c) = clip.curve_mut(d)
            {
                c.set_handle(key.index, side, handle);
            }
            key
        }
        AnimationEdit::FlipRotationKey { key } => {
            if let Channel::Rotation(t) = key.channel
                && let Some(track) = clip.track_mut(t)
            {
                track.flip(key.index);
            }
            key
        }
        _ => return Vec::new(),
    };
    channel_dofs(clip, [key.channel])
}

/// Changes `clip` (made for `skeleton`; `pose` is the document's pose) by a validated `edit`.
/// Returns the coordinates whose pose shows the clip again afterwards (`None`: all of them).
fn change_clip(
    clip: &mut Clip,
    skeleton: &Skeleton,
    pose: &[f64],
    edit: AnimationEdit,
) -> Option<Vec<usize>> {
    let dofs_of = |clip: &Clip, keys: &[KeyRef]| channel_dofs(clip, keys.iter().map(|k| k.channel));
    match edit {
        AnimationEdit::InsertKeys { time, dofs, mode } => {
            clip.key_pose(skeleton, pose, time, &dofs, mode);
            Some(dofs)
        }
        AnimationEdit::DeleteKeysAt { time, dofs } => {
            clip.delete_keys_at(time, &dofs);
            Some(dofs)
        }
        AnimationEdit::PasteKeys { keys, time } => {
            keys.paste_into(clip, time);
            Some(keys.dofs())
        }
        AnimationEdit::DeleteKeys { keys } => {
            let dofs = dofs_of(clip, &keys);
            clip.delete_keys(&keys);
            Some(dofs)
        }
        AnimationEdit::MoveKeys { keys, dt, dv } => {
            let dofs = dofs_of(clip, &keys);
            clip.move_keys(&keys, dt, dv);
            Some(dofs)
        }
        AnimationEdit::ScaleTimeRange {
            start,
            end,
            pivot,
            factor,
        } => {
            clip.scale_time_range(start, end, pivot, factor);
            None
        }
        AnimationEdit::SetInterpolation {
            keys,
            interpolation,
        } => {
            let dofs = dofs_of(clip, &keys);
            clip.set_interpolation(&keys, interpolation);
            Some(dofs)
        }
        AnimationEdit::SetHandleType { keys, handle_type } => {
            let dofs = dofs_of(clip, &keys);
            clip.set_handle_type(&keys, handle_type);
            Some(dofs)
        }
        edit @ (AnimationEdit::SetHandle { .. } | AnimationEdit::FlipRotationKey { .. }) => {
            Some(change_one_key(clip, edit))
        }
        AnimationEdit::EulerFilter { bones } => {
            clip.euler_filter(skeleton, &bones);
            None
        }
        AnimationEdit::SetSettings {
            frame_rate,
            duration,
            looping,
        } => {
            clip.frame_rate = frame_rate;
            clip.duration = duration;
            clip.looping = looping;
            Some(Vec::new())
        }
        AnimationEdit::SetClip { .. }
        | AnimationEdit::SetTime { .. }
        | AnimationEdit::ShowAnimation { .. } => None,
    }
}
