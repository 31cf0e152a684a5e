//! Keyframe animation: an authored t ↦ q. A [`Clip`] holds one scalar [`Curve`] per generalized
//! coordinate (constant, linear or Bézier segments with auto, auto-clamped, free, aligned or
//! vector handles) and a [`RotationTrack`] of quaternion keys per joint on a quaternion chart
//! (slerp, squad, or glTF's cubic Hermite). Sampling writes q(t) into a caller's buffer without
//! allocating.
//!
//! Continuity by construction: keying a pose picks the equivalent angles nearest to the clip
//! ([`KeyMode::Nearest`]); [`Clip::euler_filter`] repairs imported curves; a spin past 180° is
//! keyed on purpose with [`KeyMode::Exact`] or [`RotationTrack::flip`]. Imported glTF animations
//! become clips with the same sampled values ([`clip_from_imported`]). Poses mirror left ↔ right
//! by bone name ([`mirror_pose`]). The editor changes a clip only through [`AnimationEdit`]s.

mod bake;
mod bezier;
mod clip;
mod clip_file;
mod commands;
mod continuity;
mod curve;
mod editing;
mod handles;
pub mod imported;
mod key;
mod key_clipboard;
mod key_state;
mod key_times;
mod keying;
mod mirror;
mod pose_blend;
pub mod pose_library;
mod reduce;
mod rotation_track;
mod shown;
mod trail;

pub use bake::{BakeError, BakeReport, bake_ik, last_frame};
pub use bezier::Segment;
pub use clip::{
    BoneTrack, Channel, Clip, DEFAULT_FRAME_RATE, KeyRef, MAX_FRAMES, TooManyFrames, frame_count,
    rotation_lead, wraps, write_quaternion,
};
pub use clip_file::{ClipFile, ClipFileError};
pub use commands::{AnimationEdit, AnimationEditError, apply};
pub use continuity::unwrap_angles;
pub use curve::{Curve, CurveError, TIME_EPSILON};
pub use handles::computed_handles;
pub use imported::clip_from_imported;
pub use key::{Handle, HandleType, Interpolation, Key, Side};
pub use key_clipboard::KeyClipboard;
pub use key_state::{KeyState, OnionPose, OnionSpacing, key_state, onion_poses, unkeyed_changes};
pub use keying::{KeyMode, bone_dofs};
pub use mirror::{mirror_map, mirror_name, mirror_pose};
pub use pose_blend::{blend_bone, blend_joint};
pub use pose_library::{LibraryBone, LibraryPose, PoseLibraryEdit, PoseLibraryError};
pub use reduce::{ReduceTolerance, reduce_clip, reduce_curve, reduce_track};
pub use rotation_track::{
    RotationInterpolation, RotationKey, RotationTrack, RotationTrackError, quat_from_wxyz, wxyz,
};
pub use shown::{
    TimeSpan, show_time, shown_frame_rate, shown_imported, shown_scale, shown_scaled_bones_into,
    shown_scales_into, time_span,
};
pub use trail::{MAX_TRAIL_SAMPLES, MotionTrail, TrailSample};
