//! A clip as stored in the project file: channels by coordinate and bone name (so a file stays
//! readable and survives reordering), only channels with keys.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::clip::{Clip, TooManyFrames};
use super::curve::Curve;
use super::rotation_track::RotationTrack;
use crate::skeleton::Skeleton;

/// Why a stored clip does not fit a skeleton.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ClipFileError {
    /// The frame rate is not a positive number.
    #[error("frame_rate {0} is not a positive number")]
    FrameRate(f64),
    /// The duration is negative or not finite.
    #[error("duration {0} is not a non-negative number")]
    Duration(f64),
    /// A curve names a coordinate the skeleton does not have.
    #[error("curves.{0}: no such coordinate")]
    NoSuchCoordinate(String),
    /// A curve animates a quaternion component, which its rotation track animates.
    #[error("curves.{0}: a quaternion component is animated by its rotation track")]
    QuaternionComponent(String),
    /// A rotation track names a bone the skeleton does not have.
    #[error("rotations.{0}: no such bone")]
    NoSuchBone(String),
    /// A rotation track names a bone whose joint is not on a quaternion chart.
    #[error("rotations.{0}: the joint is not on a quaternion chart")]
    NotQuaternion(String),
    /// The clip spans more frames than ossa handles.
    #[error("{0}")]
    TooManyFrames(#[from] TooManyFrames),
}

/// The stored form of a [`Clip`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipFile {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// Frames per second.
    pub frame_rate: f64,
    /// Length, seconds.
    pub duration: f64,
    /// Whether playback loops.
    #[serde(default)]
    pub looping: bool,
    /// Scalar curves by coordinate name (`knee_l.angle`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub curves: BTreeMap<String, Curve>,
    /// Rotation tracks by bone name (joints on a quaternion chart).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub rotations: BTreeMap<String, RotationTrack>,
}

impl ClipFile {
    /// The stored form of `clip` (made for `skeleton`).
    pub fn from_clip(clip: &Clip, skeleton: &Skeleton) -> ClipFile {
        let layout = skeleton.layout();
        let curves = clip
            .curves()
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.is_empty())
            .filter_map(|(d, c)| {
                layout
                    .dofs()
                    .get(d)
                    .map(|info| (info.name.clone(), c.clone()))
            })
            .collect();
        let rotations = clip
            .tracks()
            .iter()
            .filter(|t| !t.track.is_empty())
            .filter_map(|t| {
                skeleton
                    .bones()
                    .get(t.bone)
                    .map(|b| (b.name.clone(), t.track.clone()))
            })
            .collect();
        ClipFile {
            name: clip.name.clone(),
            frame_rate: clip.frame_rate,
            duration: clip.duration,
            looping: clip.looping,
            curves,
            rotations,
        }
    }

    /// The clip for `skeleton`; errors name the coordinate or bone that does not fit.
    pub fn into_clip(self, skeleton: &Skeleton) -> Result<Clip, ClipFileError> {
        if !(self.frame_rate > 0.0 && self.frame_rate.is_finite()) {
            return Err(ClipFileError::FrameRate(self.frame_rate));
        }
        if !(self.duration >= 0.0 && self.duration.is_finite()) {
            return Err(ClipFileError::Duration(self.duration));
        }
        let mut clip = Clip::new(&self.name, skeleton);
        clip.frame_rate = self.frame_rate;
        clip.duration = self.duration;
        clip.looping = self.looping;
        clip.frame_count()?;
        for (name, curve) in self.curves {
            let d = skeleton
                .layout()
                .index(&name)
                .ok_or_else(|| ClipFileError::NoSuchCoordinate(name.clone()))?;
            if clip.track_of_dof(d).is_some() {
                return Err(ClipFileError::QuaternionComponent(name));
            }
            if let Some(c) = clip.curve_mut(d) {
                *c = curve;
            }
        }
        for (name, track) in self.rotations {
            let bone = skeleton
                .bone_index(&name)
                .ok_or_else(|| ClipFileError::NoSuchBone(name.clone()))?;
            let t = clip
                .track_of_bone(bone)
                .ok_or_else(|| ClipFileError::NotQuaternion(name.clone()))?;
            if let Some(slot) = clip.track_mut(t) {
                *slot = track;
            }
        }
        Ok(clip)
    }
}
