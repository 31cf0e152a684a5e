//! Guessing the bone map: every bone's [`Role`] from its name, the side from the rest pose's x
//! where the name does not say, then chains of the same role paired end to end (a three-bone
//! spine onto a two-bone one pairs first with first and last with last, so the bones that branch
//! into neck and arms pair up), and bones without a role paired by equal names.

use std::collections::BTreeMap;

use super::RetargetError;
use super::bone_map::{BonePair, ResolvedMap};
use super::roles::{BodyPart, Role, base_name, part_word, role_of};
use crate::fk;
use crate::mocap::Side;
use crate::mocap::skeleton_height;
use crate::skeleton::Skeleton;

/// How sure a pair of equal-length chains of one role is.
const SAME_CHAIN: f32 = 0.9;
/// How sure a pair from chains of different lengths is.
const OTHER_CHAIN: f32 = 0.7;
/// The factor on a pair whose side came from the rest pose, not the name.
const SIDE_FROM_POSE: f32 = 0.8;

/// The roles a guess needs on the target when the source has them: without hips and legs a
/// walk cannot be put on the character.
const REQUIRED: [(BodyPart, Option<Side>); 7] = [
    (BodyPart::Hips, None),
    (BodyPart::UpperLeg, Some(Side::Left)),
    (BodyPart::LowerLeg, Some(Side::Left)),
    (BodyPart::Foot, Some(Side::Left)),
    (BodyPart::UpperLeg, Some(Side::Right)),
    (BodyPart::LowerLeg, Some(Side::Right)),
    (BodyPart::Foot, Some(Side::Right)),
];

/// A bone's role and whether its side came from the rest pose.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct BoneRole {
    /// The role.
    pub role: Role,
    /// Whether the side was read from the rest pose's x (the name did not say).
    pub side_from_pose: bool,
}

/// Every bone's role in `skeleton`: from its name; lateral parts without a side in the name get
/// the side of their rest position's x (+x is the left, as in ossa's humanoid and CMU captures);
/// a `shoulder` is the clavicle when an `arm` or `upperarm` bone of its side is there too
/// (Mixamo, Bandai Namco), else the upper arm (CMU, ossa).
pub fn skeleton_roles(skeleton: &Skeleton) -> Vec<Option<BoneRole>> {
    let world = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let margin = 1e-3 * skeleton_height(skeleton) as f32;
    let mut roles: Vec<Option<BoneRole>> = skeleton
        .bones()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let mut role = role_of(&b.name)?;
            let mut side_from_pose = false;
            if role.part.is_lateral() && role.side.is_none() {
                let x = world[i].translation.x;
                role.side = Some(if x > margin {
                    Side::Left
                } else if x < -margin {
                    Side::Right
                } else {
                    return None;
                });
                side_from_pose = true;
            }
            Some(BoneRole {
                role,
                side_from_pose,
            })
        })
        .collect();
    let bones = skeleton.bones();
    for side in [Side::Left, Side::Right] {
        let upper_arm = |r: &Option<BoneRole>| {
            r.is_some_and(|r| r.role.part == BodyPart::UpperArm && r.role.side == Some(side))
        };
        let has_arm = roles
            .iter()
            .zip(bones)
            .any(|(r, b)| upper_arm(r) && !part_word(&b.name).contains("shoulder"));
        if has_arm {
            for (r, b) in roles.iter_mut().zip(bones) {
                if upper_arm(r)
                    && part_word(&b.name).contains("shoulder")
                    && let Some(r) = r
                {
                    r.role.part = BodyPart::Clavicle;
                }
            }
        }
    }
    roles
}

/// The bones of each role, in bone order (root outwards along a chain).
fn chains(roles: &[Option<BoneRole>]) -> BTreeMap<Role, Vec<usize>> {
    let mut out: BTreeMap<Role, Vec<usize>> = BTreeMap::new();
    for (i, r) in roles.iter().enumerate() {
        if let Some(r) = r {
            out.entry(r.role).or_default().push(i);
        }
    }
    out
}

/// Pairs two chains of one role: equal lengths bone by bone, else the shorter chain's bones
/// spread over the longer from its first bone to its last.
fn pair_chains(source: &[usize], target: &[usize]) -> Vec<(usize, usize)> {
    let spread = |short: &[usize], long: &[usize]| -> Vec<(usize, usize)> {
        let (n, m) = (long.len(), short.len());
        (0..m)
            .map(|j| {
                let k = if m == 1 {
                    0
                } else {
                    (j * (n - 1) + (m - 1) / 2) / (m - 1)
                };
                (long[k], short[j])
            })
            .collect()
    };
    if source.len() >= target.len() {
        spread(target, source)
    } else {
        spread(source, target)
            .into_iter()
            .map(|(t, s)| (s, t))
            .collect()
    }
}

/// Guesses the map from `source` to `target` by roles and names (see the module). Refused when
/// the target has no bone for a role the source has among hips and legs (naming what is
/// missing).
pub fn guess_map(source: &Skeleton, target: &Skeleton) -> Result<ResolvedMap, RetargetError> {
    let (source_roles, target_roles) = (skeleton_roles(source), skeleton_roles(target));
    let (source_chains, target_chains) = (chains(&source_roles), chains(&target_roles));
    let missing: Vec<String> = REQUIRED
        .iter()
        .map(|&(part, side)| Role { part, side })
        .filter(|r| source_chains.contains_key(r) && !target_chains.contains_key(r))
        .map(|r| r.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(RetargetError::CannotFill(missing));
    }
    let mut pairs = Vec::new();
    let (mut source_used, mut target_used) = (vec![false; source.len()], vec![false; target.len()]);
    let same_name = |s: usize, t: usize| {
        base_name(&source.bones()[s].name).eq_ignore_ascii_case(base_name(&target.bones()[t].name))
    };
    for (role, s_chain) in &source_chains {
        let Some(t_chain) = target_chains.get(role) else {
            continue;
        };
        let base = if s_chain.len() == t_chain.len() {
            SAME_CHAIN
        } else {
            OTHER_CHAIN
        };
        for (s, t) in pair_chains(s_chain, t_chain) {
            let from_pose = |r: &Option<BoneRole>| r.is_some_and(|r| r.side_from_pose);
            let mut confidence = if same_name(s, t) { 1.0 } else { base };
            if from_pose(&source_roles[s]) || from_pose(&target_roles[t]) {
                confidence *= SIDE_FROM_POSE;
            }
            pairs.push(BonePair {
                source: s,
                target: t,
                confidence,
            });
            source_used[s] = true;
            target_used[t] = true;
        }
    }
    for s in (0..source.len()).filter(|&s| !source_used[s]) {
        if let Some(t) = (0..target.len()).find(|&t| !target_used[t] && same_name(s, t)) {
            pairs.push(BonePair {
                source: s,
                target: t,
                confidence: 1.0,
            });
            target_used[t] = true;
        }
    }
    ResolvedMap::new(source, target, pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_pair_end_to_end() {
        assert_eq!(pair_chains(&[1, 2, 3], &[7, 8]), vec![(1, 7), (3, 8)]);
        assert_eq!(pair_chains(&[7, 8], &[1, 2, 3]), vec![(7, 1), (8, 3)]);
        assert_eq!(pair_chains(&[4, 5], &[9]), vec![(4, 9)]);
        assert_eq!(pair_chains(&[1, 2], &[3, 4]), vec![(1, 3), (2, 4)]);
        assert_eq!(
            pair_chains(&[1, 2, 3, 4, 5], &[7, 8, 9]),
            vec![(1, 7), (3, 8), (5, 9)]
        );
    }

    #[test]
    fn the_humanoid_maps_onto_itself_bone_for_bone() {
        let h = crate::rigs::humanoid();
        let map = guess_map(&h, &h).unwrap();
        assert_eq!(map.pairs.len(), h.len());
        for p in &map.pairs {
            assert_eq!(p.source, p.target, "{}", h.bones()[p.source].name);
        }
    }
}
