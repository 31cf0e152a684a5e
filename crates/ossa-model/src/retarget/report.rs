//! What a retarget did, as `ossa retarget --json` prints it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::bone_map::ResolvedMap;
use super::job::RetargetOutput;
use crate::skeleton::Skeleton;

/// `{"pairs", "unmapped_source", "unmapped_target", "scale", "frames", "plants", "seconds"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RetargetReport {
    /// Source bone name → target bone name.
    pub pairs: BTreeMap<String, String>,
    /// Source bones no target bone follows.
    pub unmapped_source: Vec<String>,
    /// Target bones that follow none (they keep their rest).
    pub unmapped_target: Vec<String>,
    /// The root translation's scale (target hip height over source hip height).
    pub scale: f64,
    /// Frames retargeted.
    pub frames: usize,
    /// Plants held on the target.
    pub plants: usize,
    /// Seconds the retarget took.
    pub seconds: f64,
}

impl RetargetReport {
    /// The report of `output`, made from `source` onto `target` by `map` in `seconds`.
    pub fn new(
        source: &Skeleton,
        target: &Skeleton,
        map: &ResolvedMap,
        output: &RetargetOutput,
        seconds: f64,
    ) -> RetargetReport {
        let names = |s: &Skeleton, bones: Vec<usize>| -> Vec<String> {
            bones
                .into_iter()
                .map(|b| s.bones()[b].name.clone())
                .collect()
        };
        RetargetReport {
            pairs: super::BoneMap::of_pairs(source, target, &map.pairs).pairs,
            unmapped_source: names(source, map.unmapped_source()),
            unmapped_target: names(target, map.unmapped_target()),
            scale: output.scale,
            frames: output.motion.frames(),
            plants: output.plants.len(),
            seconds,
        }
    }
}
