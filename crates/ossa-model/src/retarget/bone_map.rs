//! The bone map: which target bone follows which source bone. Written and read as JSON
//! `{"pairs": {"SOURCE": "TARGET", ...}}`; a map naming a bone that is not there is refused,
//! naming the bone.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::RetargetError;
use crate::skeleton::Skeleton;

/// Source bone name → target bone name, as saved.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct BoneMap {
    /// The pairs, by source bone name.
    pub pairs: BTreeMap<String, String>,
}

/// One pair of a resolved map, by bone index, with how sure the guess is (1 for pairs the user
/// gave).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BonePair {
    /// The source bone.
    pub source: usize,
    /// The target bone.
    pub target: usize,
    /// How sure the pairing is, 0 to 1.
    pub confidence: f32,
}

/// A map checked against its two skeletons: pairs by index, each bone at most once on each side.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedMap {
    /// The pairs, in target bone order.
    pub pairs: Vec<BonePair>,
    /// For every target bone, its source bone (`None`: unmapped, keeps its rest).
    pub source_of_target: Vec<Option<usize>>,
    /// For every source bone, its target bone.
    pub target_of_source: Vec<Option<usize>>,
}

impl BoneMap {
    /// Parses the JSON form `{"pairs": {...}}`.
    pub fn from_json(text: &str) -> Result<BoneMap, RetargetError> {
        serde_json::from_str(text).map_err(|e| RetargetError::MapSyntax(e.to_string()))
    }

    /// The JSON form, pretty-printed.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| String::from("{\"pairs\": {}}"))
    }

    /// The map of `pairs` by the bones' names.
    pub fn of_pairs(source: &Skeleton, target: &Skeleton, pairs: &[BonePair]) -> BoneMap {
        let name = |s: &Skeleton, i: usize| s.bones()[i].name.clone();
        BoneMap {
            pairs: pairs
                .iter()
                .map(|p| (name(source, p.source), name(target, p.target)))
                .collect(),
        }
    }

    /// Checks the map against `source` and `target` (every named bone exists, no target bone
    /// follows two source bones) and resolves it to indices; every pair gets `confidence`.
    pub fn resolve(
        &self,
        source: &Skeleton,
        target: &Skeleton,
        confidence: f32,
    ) -> Result<ResolvedMap, RetargetError> {
        let mut pairs = Vec::with_capacity(self.pairs.len());
        for (s, t) in &self.pairs {
            let si = source
                .bone_index(s)
                .ok_or_else(|| RetargetError::UnknownSourceBone(s.clone()))?;
            let ti = target
                .bone_index(t)
                .ok_or_else(|| RetargetError::UnknownTargetBone(t.clone()))?;
            pairs.push(BonePair {
                source: si,
                target: ti,
                confidence,
            });
        }
        ResolvedMap::new(source, target, pairs)
    }
}

impl ResolvedMap {
    /// The map of `pairs`; refused when a bone appears twice on one side (naming it).
    pub fn new(
        source: &Skeleton,
        target: &Skeleton,
        mut pairs: Vec<BonePair>,
    ) -> Result<ResolvedMap, RetargetError> {
        let mut source_of_target = vec![None; target.len()];
        let mut target_of_source = vec![None; source.len()];
        for p in &pairs {
            if p.source >= source.len() || p.target >= target.len() {
                return Err(RetargetError::MapSyntax(format!(
                    "pair {} → {} is out of range",
                    p.source, p.target
                )));
            }
            if source_of_target[p.target].replace(p.source).is_some() {
                let name = target.bones()[p.target].name.clone();
                return Err(RetargetError::TargetTwice(name));
            }
            if target_of_source[p.source].replace(p.target).is_some() {
                let name = source.bones()[p.source].name.clone();
                return Err(RetargetError::SourceTwice(name));
            }
        }
        pairs.sort_by_key(|p| p.target);
        Ok(ResolvedMap {
            pairs,
            source_of_target,
            target_of_source,
        })
    }

    /// The source bones no target bone follows.
    pub fn unmapped_source(&self) -> Vec<usize> {
        unmapped(&self.target_of_source)
    }

    /// The target bones that follow no source bone (they keep their rest).
    pub fn unmapped_target(&self) -> Vec<usize> {
        unmapped(&self.source_of_target)
    }
}

fn unmapped(of: &[Option<usize>]) -> Vec<usize> {
    of.iter()
        .enumerate()
        .filter_map(|(i, o)| o.is_none().then_some(i))
        .collect()
}
