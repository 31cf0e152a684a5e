//! What goes wrong while reading a BVH file; every message names the line.

use ossa_model::skeleton::SkeletonError;

/// Why a BVH file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParseError {
    /// The file stops early.
    #[error("line {line}: the file ends where {what} was expected")]
    UnexpectedEnd {
        /// The last line.
        line: usize,
        /// What was expected.
        what: String,
    },
    /// A keyword is missing.
    #[error("line {line}: expected '{word}', found '{found}'")]
    Expected {
        /// Where.
        line: usize,
        /// The keyword.
        word: String,
        /// What is there instead.
        found: String,
    },
    /// A word that should be a finite number is no number at all (`abc`).
    #[error("line {line}: {what}: '{text}' is not a number")]
    NotANumber {
        /// Where.
        line: usize,
        /// What the number is.
        what: String,
        /// The word.
        text: String,
    },
    /// A word that should be a finite number is NaN or infinite (`nan`, `inf`).
    #[error("line {line}: {what}: '{text}' is not a finite number")]
    NotFinite {
        /// Where.
        line: usize,
        /// What the number is.
        what: String,
        /// The word.
        text: String,
    },
    /// `CHANNELS` with a count that is not 0 to 6.
    #[error("line {line}: CHANNELS count {count} is not 0 to 6")]
    ChannelCount {
        /// Where.
        line: usize,
        /// The count given.
        count: f64,
    },
    /// A channel name that is not `[XYZ]position` or `[XYZ]rotation`.
    #[error("line {line}: unknown channel '{name}'")]
    UnknownChannel {
        /// Where.
        line: usize,
        /// The name.
        name: String,
    },
    /// A channel given twice for one joint.
    #[error("line {line}: channel '{name}' is listed twice")]
    DuplicateChannel {
        /// Where.
        line: usize,
        /// The name.
        name: String,
    },
    /// More joints than a skeleton may have.
    #[error(
        "line {0}: more than {max} joints (the limit of bones a skeleton may have)",
        max = ossa_model::skeleton::MAX_BONES
    )]
    TooManyJoints(usize),
    /// A word that has no place in a joint block.
    #[error("line {line}: unexpected '{word}' in joint '{joint}'")]
    UnexpectedInJoint {
        /// Where.
        line: usize,
        /// The word.
        word: String,
        /// The joint.
        joint: String,
    },
    /// Rotation channels that are no Euler order (an axis twice).
    #[error("line {line}: rotation channels {axes:?} are not an Euler order")]
    NotAnEulerOrder {
        /// The joint's CHANNELS line.
        line: usize,
        /// The rotation axes in channel order (0 = X).
        axes: Vec<usize>,
    },
    /// HIERARCHY has no ROOT.
    #[error("line {0}: expected 'ROOT'")]
    NoRoot(usize),
    /// The joints do not make a skeleton.
    #[error("skeleton: {0}")]
    Skeleton(#[from] SkeletonError),
    /// HIERARCHY is not followed by MOTION.
    #[error("line {0}: the file ends before MOTION")]
    EndsBeforeMotion(usize),
    /// `Frames:` is not a count.
    #[error("line {line}: Frames {frames} is not a frame count")]
    FrameCount {
        /// Where.
        line: usize,
        /// The value given.
        frames: f64,
    },
    /// More frames than ossa loads ([`MAX_FRAMES`](ossa_model::animation::MAX_FRAMES)).
    #[error("line {line}: {frames} frames: {source}")]
    TooManyFrames {
        /// Where `Frames:` is.
        line: usize,
        /// The frames declared.
        frames: usize,
        /// The limit it breaks.
        source: ossa_model::animation::TooManyFrames,
    },
    /// `Frame Time:` is not positive.
    #[error("line {line}: Frame Time {frame_time} is not positive")]
    FrameTime {
        /// Where.
        line: usize,
        /// The value given.
        frame_time: f64,
    },
    /// The file stops inside the motion data.
    #[error(
        "line {line}: the file ends in frame {frame} of {frames} (channel {channel} of {channels})"
    )]
    EndsInFrame {
        /// Where.
        line: usize,
        /// The frame, from 1.
        frame: usize,
        /// Frames declared.
        frames: usize,
        /// The channel, from 1.
        channel: usize,
        /// Channels per frame.
        channels: usize,
    },
    /// More values than frames × channels.
    #[error("line {line}: more values than {frames} frames of {channels} channels")]
    TrailingValues {
        /// Where the first extra value is.
        line: usize,
        /// Frames declared.
        frames: usize,
        /// Channels per frame.
        channels: usize,
    },
    /// The keys of a channel do not make a curve.
    #[error("MOTION: {0}")]
    Motion(String),
}
