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
    /// Its aims, the primary (the chain with the most mapped bones, the direction the bone
    /// points along) first, the others setting its twist; empty when the source's bone has no
    /// length along the primary chain.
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

/// The two rest poses and the map, as the planning reads them.
struct Rests<'a> {
    source: &'a Skeleton,
    target: &'a Skeleton,
    map: &'a ResolvedMap,
    source_world: Vec<Affine3A>,
    target_world: Vec<Affine3A>,
    source_eps: f64,
    target_eps: f64,
}

impl Rests<'_> {
    /// How many mapped bones lie in `bone`'s subtree (target).
    fn mapped_below(&self, bone: usize) -> usize {
        self.target
            .subtree(bone)
            .filter(|&c| self.map.source_of_target[c].is_some())
            .count()
    }

    /// The aims of target bone `t` (paired with `s`), the chain with the most mapped bones
    /// first; a bone whose main chain starts at its own place on the source side (a zero-length
    /// source bone) has no direction, and no aims.
    fn aims(&self, t: usize, s: usize) -> (Vec<Aim>, Vec<Aim>) {
        let (sw, tw) = (&self.source_world, &self.target_world);
        let rest_t = rotation_of(&tw[t]);
        let mut next = next_mapped(self.target, self.map, tw, t, self.target_eps);
        next.sort_by_key(|&k| (std::cmp::Reverse(self.mapped_below(k)), k));
        let candidates: Vec<(Aim, bool)> = next
            .into_iter()
            .filter_map(|k| {
                let sk = self.map.source_of_target[k]?;
                let inside = self.source.subtree(s).contains(&sk) && sk != s;
                let long = (position(sw, sk) - position(sw, s)).length() > self.source_eps;
                let aim = Aim {
                    from: t,
                    to: k,
                    source_from: s,
                    source_to: sk,
                    local: rest_t.inverse() * (position(tw, k) - position(tw, t)).normalize(),
                };
                inside.then_some((aim, long))
            })
            .collect();
        let hints: Vec<Aim> = candidates.iter().filter(|c| c.1).map(|c| c.0).collect();
        let aimed = candidates.first().is_some_and(|c| c.1);
        (if aimed { hints.clone() } else { Vec::new() }, hints)
    }

    /// The rest directions of `aims`: the target's (turned by `inherited`) and the source's.
    fn rest_pairs(&self, aims: &[Aim], inherited: DQuat) -> Vec<DirectionPair> {
        let (sw, tw) = (&self.source_world, &self.target_world);
        aims.iter()
            .map(|a| DirectionPair {
                now: inherited * rotation_of(&tw[a.from]) * a.local,
                wanted: (position(sw, a.source_to) - position(sw, a.source_from)).normalize(),
                weight: 1.0,
            })
            .collect()
    }
}

/// The turn about +Y that best puts the horizontal parts of the pairs' `now` onto their
/// `wanted`: the root only turns to face the source's way (both stand upright).
fn facing(pairs: &[DirectionPair]) -> DQuat {
    let flat = |v: DVec3| DVec3::new(v.x, 0.0, v.z);
    let (mut sin, mut cos) = (0.0, 0.0);
    for p in pairs {
        let (a, b) = (flat(p.now), flat(p.wanted));
        sin += p.weight * a.cross(b).y;
        cos += p.weight * a.dot(b);
    }
    if sin.abs() + cos.abs() <= 1e-12 {
        DQuat::IDENTITY
    } else {
        DQuat::from_rotation_y(sin.atan2(cos))
    }
}

impl RetargetPlan {
    /// Plans the retarget of `source` onto `target` under `map`, from both rest poses.
    pub fn new(source: &Skeleton, target: &Skeleton, map: &ResolvedMap) -> RetargetPlan {
        let rests = Rests {
            source,
            target,
            map,
            source_world: rest_world(source),
            target_world: rest_world(target),
            source_eps: 1e-4 * skeleton_height(source),
            target_eps: 1e-4 * skeleton_height(target),
        };
        let mut alignment = vec![DQuat::IDENTITY; target.len()];
        let mut bones = Vec::new();
        let mut solved_by_limb = vec![false; target.len()];
        for pair in &map.pairs {
            let (t, s) = (pair.target, pair.source);
            let (aims, hints) = rests.aims(t, s);
            let parent = target
                .ancestors(t)
                .skip(1)
                .find(|&a| map.source_of_target[a].is_some());
            alignment[t] = match parent {
                Some(p) => fit_directions(&rests.rest_pairs(&aims, alignment[p])) * alignment[p],
                None => facing(&rests.rest_pairs(&hints, DQuat::IDENTITY)),
            };
            let hinge_limb = hinge_limb_of(target, map, t, &aims);
            if let Some((m, _)) = hinge_limb {
                solved_by_limb[m] = true;
            }
            let rest_t = rotation_of(&rests.target_world[t]);
            bones.push(BonePlan {
                target: t,
                source: s,
                offset: rotation_of(&rests.source_world[s]).inverse() * alignment[t] * rest_t,
                aims,
                hinge_limb,
            });
        }
        RetargetPlan {
            bones,
            solved_by_limb,
        }
    }

    /// The aim each bone points along (its first), over the bones that have one.
    pub fn primary_aims(&self) -> impl Iterator<Item = &Aim> {
        self.bones.iter().filter_map(|b| b.aims.first())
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
    let mapped =
        map.source_of_target[limb.middle].is_some() && map.source_of_target[limb.end].is_some();
    let aimed = aims.first().is_some_and(|a| a.to == limb.middle);
    (hinge && ball && mapped && aimed).then_some((limb.middle, limb.end))
}
