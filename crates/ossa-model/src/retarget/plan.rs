//! What the per-frame solve needs, worked out once from the two rest poses: per mapped target bone
//! its aims (the next mapped joints down each of its chains and their source counterparts), the
//! rest alignment that turns the target's rest directions onto the source's (so a T-pose target
//! follows an A-pose capture), and the hinge limbs solved as two-bone problems.

use glam::{Affine3A, DQuat, DVec3};

use super::bone_map::ResolvedMap;
use super::fit::{DirectionPair, fit_directions};
use crate::fk;
use crate::ik::limb_of;
use crate::joint::Joint;
use crate::mocap::leg::rotation_of;
use crate::mocap::skeleton_height;
use crate::skeleton::Skeleton;

/// A direction the solve reproduces: from target bone `from` to `to` (the next mapped joint down
/// one chain), as the source points from `source_from` to `source_to`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Aim {
    /// The target bone whose rotation sets the direction.
    pub from: usize,
    /// The next mapped target joint down the chain.
    pub to: usize,
    /// The source bone paired with `from`.
    pub source_from: usize,
    /// The source bone paired with `to`.
    pub source_to: usize,
    /// The direction in `from`'s own frame (unit).
    pub local: DVec3,
}

/// One mapped target bone's plan.
#[derive(Clone, Debug, PartialEq)]
pub struct BonePlan {
    /// The target bone.
    pub target: usize,
    /// Its source bone.
    pub source: usize,
    /// Its aims, the primary (the chain with the most mapped bones) first.
    pub aims: Vec<Aim>,
    /// `K` with `world_rotation(target) = world_rotation(source) · K` before the aims correct it:
    /// `source_rest⁻¹ · alignment · target_rest`, so the target turns with the source relative
    /// to the aligned rest (the source's twist, not its rest, is copied).
    pub offset: DQuat,
    /// Set for the upper bone of a limb whose middle joint is a hinge: the middle and end bones.
    pub hinge_limb: Option<(usize, usize)>,
}

/// The plan of a whole retarget.
#[derive(Clone, Debug, PartialEq)]
pub struct RetargetPlan {
    /// Plans of the mapped target bones, in bone order.
    pub bones: Vec<BonePlan>,
    /// Target bones the hinge-limb solve sets (they skip the general solve).
    pub solved_by_limb: Vec<bool>,
}

/// The rest pose's world transforms.
fn rest_world(skeleton: &Skeleton) -> Vec<Affine3A> {
    fk::world_transforms(skeleton, &skeleton.rest_pose())
}

fn position(world: &[Affine3A], b: usize) -> DVec3 {
    glam::Vec3::from(world[b].translation).as_dvec3()
}

/// The first mapped bones down each chain below `bone` that sit away from it (unmapped bones in
/// between are passed through: they keep their rest, so the direction turns with `bone`; a
/// mapped bone at `bone`'s own place ends the chain, it turns on its own).
fn next_mapped(
    skeleton: &Skeleton,
    map: &ResolvedMap,
    world: &[Affine3A],
    bone: usize,
    eps: f64,
) -> Vec<usize> {
    let origin = position(world, bone);
    let mut found = Vec::new();
    let mut stack: Vec<usize> = children(skeleton, bone).collect();
    while let Some(c) = stack.pop() {
        if map.source_of_target[c].is_none() {
            stack.extend(children(skeleton, c));
        } else if (position(world, c) - origin).length() > eps {
            found.push(c);
        }
    }
    found.sort_unstable();
    found
}

fn children(skeleton: &Skeleton, bone: usize) -> impl Iterator<Item = usize> + '_ {
    let bones = skeleton.bones();
    skeleton
        .subtree(bone)
        .skip(1)
        .filter(move |&c| bones[c].parent == Some(bone))
}

impl RetargetPlan {
    /// Plans the retarget of `source` onto `target` under `map`, from both rest poses.
    pub fn new(source: &Skeleton, target: &Skeleton, map: &ResolvedMap) -> RetargetPlan {
        let (sw, tw) = (rest_world(source), rest_world(target));
        let (se, te) = (
            1e-4 * skeleton_height(source),
            1e-4 * skeleton_height(target),
        );
        let mapped_below = |b: usize| {
            target
                .subtree(b)
                .filter(|&c| map.source_of_target[c].is_some())
                .count()
        };
        let mut alignment = vec![DQuat::IDENTITY; target.len()];
        let mut bones = Vec::new();
        let mut solved_by_limb = vec![false; target.len()];
        for pair in &map.pairs {
            let (t, s) = (pair.target, pair.source);
            let rest_t = rotation_of(&tw[t]);
            let mut aims: Vec<Aim> = next_mapped(target, map, &tw, t, te)
                .into_iter()
                .filter_map(|k| {
                    let sk = map.source_of_target[k]?;
                    let inside = source.subtree(s).contains(&sk) && sk != s;
                    let source_dir = position(&sw, sk) - position(&sw, s);
                    (inside && source_dir.length() > se).then(|| Aim {
                        from: t,
                        to: k,
                        source_from: s,
                        source_to: sk,
                        local: rest_t.inverse() * (position(&tw, k) - position(&tw, t)).normalize(),
                    })
                })
                .collect();
            aims.sort_by_key(|a| std::cmp::Reverse(mapped_below(a.to)));
            let inherited = target
                .ancestors(t)
                .skip(1)
                .find(|&a| map.source_of_target[a].is_some())
                .map_or(DQuat::IDENTITY, |a| alignment[a]);
            let pairs: Vec<DirectionPair> = aims
                .iter()
                .map(|a| DirectionPair {
                    now: inherited * rest_t * a.local,
                    wanted: (position(&sw, a.source_to) - position(&sw, a.source_from)).normalize(),
                    weight: 1.0,
                })
                .collect();
            alignment[t] = fit_directions(&pairs) * inherited;
            let hinge_limb = hinge_limb_of(target, map, t, &aims);
            if let Some((m, _)) = hinge_limb {
                solved_by_limb[m] = true;
            }
            bones.push(BonePlan {
                target: t,
                source: s,
                offset: rotation_of(&sw[s]).inverse() * alignment[t] * rest_t,
                aims,
                hinge_limb,
            });
        }
        RetargetPlan {
            bones,
            solved_by_limb,
        }
    }

    /// Every aim of the plan.
    pub fn aims(&self) -> impl Iterator<Item = &Aim> {
        self.bones.iter().flat_map(|b| b.aims.iter())
    }

    /// The plan of target bone `bone`, if it is mapped.
    pub fn of_target(&self, bone: usize) -> Option<&BonePlan> {
        self.bones.iter().find(|b| b.target == bone)
    }
}

/// `(middle, end)` when `upper` is the ball of a limb whose middle joint is a hinge, and the
/// limb's three joints are aimed along it (upper → middle, middle → end).
fn hinge_limb_of(
    target: &Skeleton,
    map: &ResolvedMap,
    upper: usize,
    aims: &[Aim],
) -> Option<(usize, usize)> {
    let limb = limb_of(target, upper).filter(|l| l.upper == upper)?;
    let bones = target.bones();
    let hinge = matches!(bones[limb.middle].joint, Joint::Hinge { .. });
    let ball = matches!(bones[upper].joint, Joint::Ball { .. } | Joint::Free { .. });
    let mapped = map.source_of_target[limb.middle].is_some() && map.source_of_target[limb.end].is_some();
    let aimed = aims.first().is_some_and(|a| a.to == limb.middle);
    (hinge && ball && mapped && aimed).then_some((limb.middle, limb.end))
}
