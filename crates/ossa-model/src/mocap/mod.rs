//! Motion-capture cleanup after Kovar, Schreiner & Gleicher, *Footskate Cleanup for Motion
//! Capture Editing* (SCA 2002): find the joints that touch the floor ([`feet`]), find when they
//! stand still ([`plants`]), and move the legs so that they do ([`cleanup`]), with numbers that
//! say how well it went ([`metrics`]). Pure: no files, no UI; every length is a fraction of the
//! skeleton's height ([`skeleton_height`]) so that units do not matter. Y is up.
//!
//! The flow, headless or in the editor:
//! 1. [`MotionFrames::from_clip`] samples a clip once per frame, [`WorldPositions::of`] runs FK;
//! 2. [`find_feet`] (or [`feet_named`]) picks the contact joints (toe, and heel or ankle);
//! 3. [`PlantDetectionJob`] finds the plants ([`Plant`]: a joint, a frame range, a position);
//! 4. [`CleanupJob`] returns new frames ([`CleanupOutput`]) that keep the planted joints at their
//!    plant's position; [`MotionFrames::to_clip`] makes the new clip (the original is kept);
//! 5. [`ClipMetrics::measure`] before and after.
//!
//! [`clean`] runs steps 3 to 5 in one call.

pub mod cleanup;
pub mod feet;
pub(crate) mod leg;
pub mod metrics;
pub mod motion;
pub mod pipeline;
pub mod plants;

pub use cleanup::{CleanupJob, CleanupOutput, CleanupSettings};
pub use feet::{ContactKind, Foot, FoundBy, Side, feet_named, find_feet};
pub use metrics::{ClipMetrics, SKATE_SPEED};
pub use motion::{
    MAX_MOTION_VALUES, MotionFrames, MotionTooLarge, WorldPositions, skeleton_height, travel_joint,
};
pub use pipeline::{BeforeAfter, CleanupReport, clean, detect_plants};
pub use plants::{FootSignals, Plant, PlantDetectionJob, PlantSettings};

/// Why a mocap job cannot run: what is wrong, naming the bone, plant or setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MocapError {
    /// The clip is too long to sample frame by frame.
    #[error("{0}")]
    TooLarge(#[from] MotionTooLarge),
    /// The motion has fewer than two frames.
    #[error("the motion has {0} frames; plants need at least 2")]
    TooFewFrames(usize),
    /// The motion's poses do not match the skeleton.
    #[error("the motion has {found} coordinates per frame; the skeleton has {expected}")]
    Layout {
        /// Coordinates per frame of the skeleton.
        expected: usize,
        /// Coordinates per frame of the motion.
        found: usize,
    },
    /// No contact joints were found by name and none were given.
    #[error("no feet found (no bone named like toe, foot, ankle or heel); name them with --feet")]
    NoFeet,
    /// A named foot is not a bone of the skeleton.
    #[error("no bone named '{0}'")]
    UnknownBone(String),
    /// A contact joint has no leg above it (end, knee and hip joints that rotate).
    #[error("bone '{0}' has no leg above it (ankle, knee and hip joints that rotate)")]
    NoLeg(String),
    /// A setting is out of its range.
    #[error("{name} = {value} is out of range ({range})")]
    Setting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        range: &'static str,
    },
    /// A plant names a joint that is not one of the feet, or frames outside the motion.
    #[error("plant {index}: {reason}")]
    Plant {
        /// The plant's index in the list.
        index: usize,
        /// What is wrong.
        reason: String,
    },
}

/// Checks that `value` lies in `[min, max]` (and is finite).
pub(crate) fn check_setting(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
    range: &'static str,
) -> Result<(), MocapError> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(MocapError::Setting { name, value, range })
    }
}

/// Hermite smoothstep 3t² − 2t³ of `t` clamped to [0, 1]: C¹, flat at both ends.
pub fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_is_flat_at_its_ends() {
        assert_eq!(smoothstep(-1.0), 0.0);
        assert_eq!(smoothstep(0.5), 0.5);
        assert_eq!(smoothstep(2.0), 1.0);
        let slope = |t: f64| (smoothstep(t + 1e-6) - smoothstep(t - 1e-6)) / 2e-6;
        assert!(slope(1e-6).abs() < 1e-4 && slope(1.0 - 1e-6).abs() < 1e-4);
    }
}
