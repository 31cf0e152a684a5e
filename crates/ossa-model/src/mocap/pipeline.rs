//! The whole flow in one call, as the CLI, the benchmark and the editor's Cleanup run it.

use serde::{Deserialize, Serialize};

use super::MocapError;
use super::cleanup::{CleanupJob, CleanupOutput, CleanupSettings};
use super::feet::Foot;
use super::metrics::ClipMetrics;
use super::motion::{MotionFrames, WorldPositions};
use super::plants::{Plant, PlantDetectionJob, PlantSettings};
use crate::skeleton::Skeleton;

/// Plants of `feet` in `motion` (FK included).
pub fn detect_plants(
    skeleton: &Skeleton,
    motion: &MotionFrames,
    feet: &[Foot],
    settings: PlantSettings,
) -> Result<Vec<Plant>, MocapError> {
    let positions = WorldPositions::of(skeleton, motion);
    PlantDetectionJob {
        skeleton,
        positions: &positions,
        frame_time: motion.frame_time,
        feet,
        settings,
    }
    .run()
}

/// Everything cleanup made and measured.
#[derive(Clone, Debug, PartialEq)]
pub struct CleanupReport {
    /// The plants enforced (given, or detected).
    pub plants: Vec<Plant>,
    /// The input's metrics.
    pub before: ClipMetrics,
    /// The output's metrics.
    pub after: ClipMetrics,
    /// The cleaned motion and the corrections.
    pub output: CleanupOutput,
}

/// The metrics before and after, as the CLI prints them with `--json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BeforeAfter {
    /// The input's metrics.
    pub before: ClipMetrics,
    /// The output's metrics.
    pub after: ClipMetrics,
}

/// Detects the plants of `feet` in `motion` (unless `plants` are given), cleans, and measures
/// the input and the output.
pub fn clean(
    skeleton: &Skeleton,
    motion: &MotionFrames,
    feet: &[Foot],
    plants: Option<Vec<Plant>>,
    detection: PlantSettings,
    settings: CleanupSettings,
) -> Result<CleanupReport, MocapError> {
    let positions = WorldPositions::of(skeleton, motion);
    let plants = match plants {
        Some(p) => p,
        None => PlantDetectionJob {
            skeleton,
            positions: &positions,
            frame_time: motion.frame_time,
            feet,
            settings: detection,
        }
        .run()?,
    };
    let output = CleanupJob {
        skeleton,
        motion,
        positions: &positions,
        feet,
        plants: &plants,
        settings,
    }
    .run()?;
    let after_positions = WorldPositions::of(skeleton, &output.motion);
    let measure = |p: &WorldPositions, root: &[glam::Vec3]| {
        ClipMetrics::measure(
            skeleton,
            p,
            motion.frame_time,
            &plants,
            feet,
            &positions,
            root,
        )
    };
    Ok(CleanupReport {
        before: measure(&positions, &[]),
        after: measure(&after_positions, &output.root_correction),
        plants,
        output,
    })
}
