//! Footskate cleanup (Kovar, Schreiner & Gleicher 2002, adapted):
//! 1. one target per plant: the joint's mean position over the plant, on its floor (a heel
//!    target is moved along the foot so that heel and toe targets of overlapping plants lie the
//!    foot's own length apart);
//! 2. per frame, the travel joint (root or hips) moves as little as makes every planted ankle
//!    reachable with its leg (projection onto the reach spheres, alternated for two legs), the
//!    path is smoothed, then projected again;
//! 3. analytic two-bone leg IK per frame (see `leg`), the knee kept in the motion's own plane, the
//!    ankle turned so that heel→toe points as the plant says;
//! 4. every correction fades into the frames around a plant over `blend` seconds with a
//!    smoothstep weight (C¹), so nothing pops.
//!
//! The output is a new [`MotionFrames`]; the input is not changed.

use glam::{Affine3A, DQuat, DVec3, Vec3};
use serde::{Deserialize, Serialize};

use super::feet::Foot;
use super::leg::{Leg, LegGoal, LegState, legs_of, origin, rotation_of, solve_leg};
use super::motion::{MotionFrames, WorldPositions, skeleton_height, travel_joint};
use super::plants::Plant;
use super::{MocapError, check_setting, smoothstep};
use crate::fk;
use crate::skeleton::Skeleton;

/// How cleanup corrects.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CleanupSettings {
    /// Seconds over which a plant's correction fades in before it and out after it.
    pub blend: f64,
    /// Largest bone stretch (fraction of the bone's length), used only when a planted foot is out
    /// of reach and the leg's joints translate.
    pub max_stretch: f64,
    /// Seconds of smoothing (Gaussian σ) of the root's path correction.
    pub root_smoothing: f64,
}

impl Default for CleanupSettings {
    fn default() -> Self {
        CleanupSettings {
            blend: 0.15,
            max_stretch: 0.02,
            root_smoothing: 0.05,
        }
    }
}

impl CleanupSettings {
    /// Refuses settings out of range (naming the setting).
    pub fn validate(&self) -> Result<(), MocapError> {
        check_setting("blend", self.blend, 0.0, 10.0, "0 to 10 s")?;
        check_setting("max_stretch", self.max_stretch, 0.0, 0.5, "0 to 0.5")?;
        check_setting(
            "root_smoothing",
            self.root_smoothing,
            0.0,
            10.0,
            "0 to 10 s",
        )
    }
}

/// The share of a leg's length the root correction keeps a planted ankle within before
/// smoothing (the margin the smoothing eats into).
const SOFT_REACH: f64 = 0.985;
/// The share after smoothing (the IK reaches it exactly).
const HARD_REACH: f64 = 0.9995;

/// The most rounds of projecting the root's shift again with the goals it makes.
const REPROJECTIONS: usize = 4;

/// Removes footskate: validate, then run. Inputs are named fields; the output is a
/// [`CleanupOutput`].
#[derive(Clone, Debug)]
pub struct CleanupJob<'a> {
    /// The skeleton.
    pub skeleton: &'a Skeleton,
    /// The motion to clean (not changed).
    pub motion: &'a MotionFrames,
    /// Its world positions ([`WorldPositions::of`] the motion).
    pub positions: &'a WorldPositions,
    /// The contact joints the plants refer to.
    pub feet: &'a [Foot],
    /// The plants to enforce (from [`PlantDetectionJob`](super::PlantDetectionJob) or the user).
    pub plants: &'a [Plant],
    /// How to correct.
    pub settings: CleanupSettings,
}

/// What cleanup made.
#[derive(Clone, Debug, PartialEq)]
pub struct CleanupOutput {
    /// The cleaned motion (same frames, frame time and layout as the input).
    pub motion: MotionFrames,
    /// Per plant (in input order), where its joint was held.
    pub targets: Vec<Vec3>,
    /// Per frame, how far the travel joint was moved (world).
    pub root_correction: Vec<Vec3>,
    /// The largest bone stretch applied (0: none).
    pub stretch_max: f64,
}

/// Per contact joint and frame: inside a plant its target; around it the plant's correction at
/// its nearest end (target − captured position there), faded by a smoothstep weight.
struct Pull {
    /// 1 inside a plant and between two close ones, the fading weight around it, else 0.
    weight: Vec<f64>,
    /// Inside a plant, its target and first frame.
    planted: Vec<Option<(DVec3, usize)>>,
    /// Outside a plant, the correction (already weighted).
    offset: Vec<DVec3>,
}

impl Pull {
    /// Where the joint at `current` should go at frame `f`, the travel joint moved by `root`:
    /// as far as it is pulled, it does not follow the root's shift (so that the goal of a
    /// fading contact does not chase the shift made to reach it).
    fn desired(&self, f: usize, current: DVec3, root: DVec3) -> DVec3 {
        self.planted[f].map_or(current + self.offset[f] - root * self.weight[f], |(t, _)| t)
    }
}

impl CleanupJob<'_> {
    /// Refuses input the job cannot run on, saying what is wrong.
    pub fn validate(&self) -> Result<(), MocapError> {
        self.settings.validate()?;
        let frames = self.motion.frames();
        if self.motion.dofs != self.skeleton.layout().len() {
            return Err(MocapError::Layout {
                expected: self.skeleton.layout().len(),
                found: self.motion.dofs,
            });
        }
        if frames < 2 {
            return Err(MocapError::TooFewFrames(frames));
        }
        if self.positions.frames() != frames || self.positions.bones != self.skeleton.len() {
            return Err(MocapError::Layout {
                expected: self.skeleton.len(),
                found: self.positions.bones,
            });
        }
        for (index, p) in self.plants.iter().enumerate() {
            let reason = if !self.feet.iter().any(|f| f.bone == p.foot) {
                format!("joint {} is not one of the feet", p.foot)
            } else if p.start > p.end || p.end >= frames {
                format!(
                    "frames {}..={} are not within 0..={}",
                    p.start,
                    p.end,
                    frames - 1
                )
            } else if !p.position.is_finite() {
                "its position is not finite".into()
            } else {
                continue;
            };
            return Err(MocapError::Plant { index, reason });
        }
        legs_of(self.skeleton, self.feet).map(|_| ())
    }

    /// Cleans the motion.
    pub fn run(&self) -> Result<CleanupOutput, MocapError> {
        self.validate()?;
        let legs = legs_of(self.skeleton, self.feet)?;
        let targets = self.targets(&legs);
        let pulls: Vec<Pull> = self
            .feet
            .iter()
            .map(|foot| self.pull(foot.bone, &targets))
            .collect();
        let root_correction = self.root_correction(&legs, &pulls);
        let mut motion = self.motion.clone();
        let stretch_max = self.solve_frames(&legs, &pulls, &root_correction, &mut motion);
        Ok(CleanupOutput {
            motion,
            targets: targets.iter().map(|t| t.as_vec3()).collect(),
            root_correction: root_correction.iter().map(|d| d.as_vec3()).collect(),
            stretch_max,
        })
    }

    /// One target per plant: its position (mean, on the floor). Where a heel plant and a toe
    /// plant of one foot overlap, the later one's target is moved along the foot to lie the
    /// foot's length from the earlier one's (the one it overlaps most), so that the foot can stand
    /// on both; plants are taken in the order they start, so chains stay consistent.
    fn targets(&self, legs: &[Leg]) -> Vec<DVec3> {
        let mut targets: Vec<DVec3> = self.plants.iter().map(|p| p.position.as_dvec3()).collect();
        let mut order: Vec<usize> = (0..self.plants.len()).collect();
        order.sort_by_key(|&i| self.plants[i].start);
        for leg in legs {
            let (Some(heel), Some(toe)) = (leg.heel, leg.toe) else {
                continue;
            };
            let (heel, toe) = (self.feet[heel].bone, self.feet[toe].bone);
            for &i in &order {
                let p = &self.plants[i];
                let other = match p.foot {
                    b if b == heel => toe,
                    b if b == toe => heel,
                    _ => continue,
                };
                let overlap =
                    |q: &Plant| (p.end.min(q.end) + 1).saturating_sub(p.start.max(q.start));
                let earlier = (0..self.plants.len())
                    .filter(|&j| {
                        let q = &self.plants[j];
                        q.foot == other
                            && overlap(q) > 0
                            && (q.start < p.start || (q.start == p.start && q.foot == heel))
                    })
                    .max_by_key(|&j| overlap(&self.plants[j]));
                let Some(j) = earlier else { continue };
                let f = p.start.max(self.plants[j].start);
                let length =
                    f64::from((self.positions.at(f, toe) - self.positions.at(f, heel)).length());
                targets[i] = at_length(targets[j], targets[i], length);
            }
        }
        targets
    }

    /// The pull on joint `bone`: its plants' targets inside them; outside, the correction at the
    /// nearest plant end (target − captured position there) fading over `blend` seconds by a
    /// smoothstep, or, between two plants less than two windows apart, going from one's to the
    /// other's.
    fn pull(&self, bone: usize, targets: &[DVec3]) -> Pull {
        let frames = self.motion.frames();
        let blend = (self.settings.blend / self.motion.frame_time).max(1e-9);
        let mut pull = Pull {
            weight: vec![0.0; frames],
            planted: vec![None; frames],
            offset: vec![DVec3::ZERO; frames],
        };
        let captured = |f: usize| self.positions.at(f, bone).as_dvec3();
        let mut mine: Vec<(&Plant, DVec3)> = self
            .plants
            .iter()
            .zip(targets.iter().copied())
            .filter(|(p, _)| p.foot == bone)
            .collect();
        mine.sort_by_key(|(p, _)| p.start);
        let mut next = 0;
        for f in 0..frames {
            while next < mine.len() && mine[next].0.end < f {
                next += 1;
            }
            if let Some((p, target)) = mine.get(next).filter(|(p, _)| p.start <= f) {
                debug_assert!(p.frames().contains(&f));
                pull.weight[f] = 1.0;
                pull.planted[f] = Some((*target, p.start));
                continue;
            }
            let fade = |d: usize| smoothstep(1.0 - d as f64 / blend);
            let after = next
                .checked_sub(1)
                .map(|i| mine[i])
                .map(|(p, t)| (fade(f - p.end), t - captured(p.end), p.end));
            let before = mine
                .get(next)
                .map(|&(p, t)| (fade(p.start - f), t - captured(p.start), p.start));
            let (weight, offset) = match (after, before) {
                (Some((wa, a, end)), Some((wb, b, start))) if wa > 0.0 && wb > 0.0 => {
                    let s = smoothstep((f - end) as f64 / (start - end) as f64);
                    (1.0, a.lerp(b, s))
                }
                (Some((w, a, _)), _) if w > 0.0 => (w, a * w),
                (_, Some((w, b, _))) if w > 0.0 => (w, b * w),
                _ => (0.0, DVec3::ZERO),
            };
            pull.weight[f] = weight;
            pull.offset[f] = offset;
        }
        pull
    }

    /// Where leg `leg`'s ankle should be at frame `f` (from the foot as placed in `world`, the
    /// travel joint moved by `root`), how the foot should turn; `None` when none of its contacts
    /// is pulled.
    fn leg_goal(
        &self,
        leg: &Leg,
        pulls: &[Pull],
        (f, root): (usize, DVec3),
        world: &[Affine3A],
    ) -> Option<LegGoal> {
        let weight = |c: Option<usize>| c.map_or(0.0, |c| pulls[c].weight[f].min(1.0));
        let (wh, wt) = (weight(leg.heel), weight(leg.toe));
        if wh <= 0.0 && wt <= 0.0 {
            return None;
        }
        let ankle = origin(world, leg.end);
        let point = |c: Option<usize>| c.map_or(ankle, |c| origin(world, self.feet[c].bone));
        let (heel, toe) = (point(leg.heel), point(leg.toe));
        let desired = |c: Option<usize>, p: DVec3| c.map_or(p, |c| pulls[c].desired(f, p, root));
        let (heel_to, toe_to) = (desired(leg.heel, heel), desired(leg.toe, toe));
        let both = wh.min(wt);
        let turn = match (
            (toe - heel).normalize_or_zero(),
            (toe_to - heel_to).normalize_or_zero(),
        ) {
            (a, b) if both > 0.0 && a != DVec3::ZERO && b != DVec3::ZERO => {
                DQuat::IDENTITY.slerp(DQuat::from_rotation_arc(a, b), both)
            }
            _ => DQuat::IDENTITY,
        };
        let moved = |p: DVec3| ankle + turn * (p - ankle);
        // A fully planted point is held exactly, the other follows as far as its weight says;
        // between, the share goes smoothly from one to the other.
        // Planted points outrank corrected ones (around or between plants); of two planted
        // ones, the one planted first leads (the other joined a foot already standing).
        let since = |c: Option<usize>| c.and_then(|c| pulls[c].planted[f]).map(|(_, s)| s);
        let rank = |c: Option<usize>, w: f64| if since(c).is_some() { 1.0 } else { 0.5 * w };
        let (rh, rt) = (rank(leg.heel, wh), rank(leg.toe, wt));
        let (h, t) = (rh * (1.0 - rt), rt * (1.0 - rh));
        let heel_share = match (since(leg.heel), since(leg.toe)) {
            (Some(a), Some(b)) => f64::from(u8::from(a <= b)),
            _ if h + t > 1e-12 => h / (h + t),
            _ => f64::from(u8::from(rh >= rt)),
        };
        let shift =
            heel_share * (heel_to - moved(heel)) + (1.0 - heel_share) * (toe_to - moved(toe));
        Some(LegGoal {
            end: ankle + shift,
            turn,
            pole: origin(world, leg.middle),
        })
    }

    /// The joint that carries the travel, above the first leg.
    fn travel(&self, legs: &[Leg]) -> Option<usize> {
        legs.first()
            .and_then(|l| travel_joint(self.skeleton, self.motion, l.upper))
    }

    /// Per frame, the world shift of the travel joint that keeps every pulled ankle within its
    /// leg's reach: projected with a margin, smoothed, projected again without it (until it
    /// settles: a fading contact's goal, and with it the ankle's, depends a little on the shift).
    fn root_correction(&self, legs: &[Leg], pulls: &[Pull]) -> Vec<DVec3> {
        let frames = self.motion.frames();
        let mut correction = vec![DVec3::ZERO; frames];
        if self.travel(legs).is_none() || legs.is_empty() {
            return correction;
        }
        let n = legs.len();
        let spheres = self.reach_spheres(legs, pulls, &correction);
        for (f, shift) in correction.iter_mut().enumerate() {
            *shift = project(DVec3::ZERO, &spheres[f * n..(f + 1) * n], SOFT_REACH);
        }
        let smoothed = gaussian(
            &correction,
            self.settings.root_smoothing / self.motion.frame_time,
        );
        // The goals depend on the shift at the plant ends: project again with the goals of the
        // last round until the shift settles.
        correction.clone_from(&smoothed);
        let settled = 1e-7 * skeleton_height(self.skeleton);
        for _ in 0..REPROJECTIONS {
            let spheres = self.reach_spheres(legs, pulls, &correction);
            let mut change: f64 = 0.0;
            for (f, (shift, smooth)) in correction.iter_mut().zip(&smoothed).enumerate() {
                let next = project(*smooth, &spheres[f * n..(f + 1) * n], HARD_REACH);
                change = change.max((next - *shift).length());
                *shift = next;
            }
            if change <= settled {
                break;
            }
        }
        correction
    }

    /// Per frame and leg (frame-major), the reach sphere `(hip, ankle goal, leg length × slack)`
    /// of every pulled leg, the tightest of a frame last (so that alternating projections end on
    /// it). The goals are those of the motion with the travel joint moved by `shift` (a fading
    /// contact's goal turns the foot towards a point that moves with it), the hips those of the
    /// motion as captured.
    fn reach_spheres(
        &self,
        legs: &[Leg],
        pulls: &[Pull],
        shift: &[DVec3],
    ) -> Vec<Option<(DVec3, DVec3, f64)>> {
        let frames = self.motion.frames();
        let p = self.positions;
        let lengths: Vec<f64> = legs
            .iter()
            .map(|l| {
                let (hip, knee, ankle) = (p.at(0, l.upper), p.at(0, l.middle), p.at(0, l.end));
                f64::from((knee - hip).length() + (ankle - knee).length())
            })
            .collect();
        let mut world = vec![Affine3A::IDENTITY; self.skeleton.len()];
        let mut spheres: Vec<Option<(DVec3, DVec3, f64)>> = vec![None; frames * legs.len()];
        for (f, frame) in spheres.chunks_mut(legs.len()).enumerate() {
            fk::forward(
                self.skeleton,
                self.motion.pose(f),
                Affine3A::IDENTITY,
                &mut world,
            );
            // The legs hang below the travel joint: moving it moves them all by `shift`.
            let by = shift[f].as_vec3();
            for w in &mut world {
                w.translation += glam::Vec3A::from(by);
            }
            for ((leg, sphere), length) in legs.iter().zip(frame.iter_mut()).zip(&lengths) {
                // A leg fading in or out may fall a little short; a planted one may not.
                let weight = [leg.heel, leg.toe]
                    .iter()
                    .flatten()
                    .map(|&c| pulls[c].weight[f].min(1.0))
                    .fold(0.0, f64::max);
                let slack = 1.0 + 0.05 * (1.0 - weight);
                *sphere = self
                    .leg_goal(leg, pulls, (f, shift[f]), &world)
                    .map(|g| (origin(&world, leg.upper) - shift[f], g.end, length * slack));
            }
            let r = |s: &Option<(DVec3, DVec3, f64)>| s.map_or(f64::INFINITY, |s| s.2);
            frame.sort_by(|a, b| r(b).total_cmp(&r(a)));
        }
        spheres
    }

    /// Applies the root correction and the leg IK to every frame of `motion`; returns the largest
    /// stretch applied.
    fn solve_frames(
        &self,
        legs: &[Leg],
        pulls: &[Pull],
        root: &[DVec3],
        motion: &mut MotionFrames,
    ) -> f64 {
        let skeleton = self.skeleton;
        let travel = self.travel(legs);
        let mut world = vec![Affine3A::IDENTITY; skeleton.len()];
        let mut states = vec![LegState::default(); legs.len()];
        let mut stretch_max: f64 = 0.0;
        for (f, shift) in root.iter().enumerate() {
            let q = motion.pose_mut(f);
            fk::forward(skeleton, q, Affine3A::IDENTITY, &mut world);
            if let Some(t) = travel.filter(|_| *shift != DVec3::ZERO) {
                let parent = skeleton.bones()[t]
                    .parent
                    .map_or(DQuat::IDENTITY, |p| rotation_of(&world[p]));
                let local = parent.inverse() * *shift;
                let start = skeleton.layout().bone_dofs(t).start;
                for (c, d) in q[start..start + 3].iter_mut().zip(local.to_array()) {
                    *c += d;
                }
                fk::forward(skeleton, q, Affine3A::IDENTITY, &mut world);
            }
            for (leg, state) in legs.iter().zip(&mut states) {
                if let Some(goal) = self.leg_goal(leg, pulls, (f, *shift), &world) {
                    let s = solve_leg(
                        skeleton,
                        leg,
                        &goal,
                        self.settings.max_stretch,
                        q,
                        &mut world,
                        state,
                    );
                    stretch_max = stretch_max.max(s - 1.0);
                }
            }
        }
        stretch_max
    }
}

/// `point` moved horizontally towards or away from `anchor` so that it lies `length` from it
/// (unchanged when directly above or below it).
fn at_length(anchor: DVec3, point: DVec3, length: f64) -> DVec3 {
    let flat = DVec3::new(point.x - anchor.x, 0.0, point.z - anchor.z).normalize_or_zero();
    let dy = point.y - anchor.y;
    let reach = (length * length - dy * dy).max(0.0).sqrt();
    if flat == DVec3::ZERO {
        point
    } else {
        DVec3::new(anchor.x, point.y, anchor.z) + flat * reach
    }
}

/// A small change of `shift` (alternating projections, a few rounds: a point of the spheres'
/// intersection near, not always at, the nearest one) that puts every hip
/// `(hip, goal, length)` of `spheres` within `reach × length` of its goal.
fn project(mut shift: DVec3, spheres: &[Option<(DVec3, DVec3, f64)>], reach: f64) -> DVec3 {
    for _ in 0..8 {
        let mut moved = false;
        for &(hip, goal, length) in spheres.iter().flatten() {
            let radius = reach * length;
            let from_goal = hip + shift - goal;
            let d = from_goal.length();
            if d > radius && d > 1e-12 {
                shift += from_goal * (radius / d - 1.0);
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    shift
}

/// `values` smoothed by a Gaussian of `sigma` frames (truncated at 3σ, renormalized at the
/// ends); unchanged for σ below half a frame.
fn gaussian(values: &[DVec3], sigma: f64) -> Vec<DVec3> {
    if sigma < 0.5 {
        return values.to_vec();
    }
    let radius = (3.0 * sigma).ceil() as usize;
    let weights: Vec<f64> = (0..=radius)
        .map(|k| (-0.5 * (k as f64 / sigma).powi(2)).exp())
        .collect();
    let n = values.len();
    (0..n)
        .map(|i| {
            let (first, last) = (i.saturating_sub(radius), (i + radius).min(n - 1));
            let (mut sum, mut total) = (DVec3::ZERO, 0.0);
            for (j, v) in values.iter().enumerate().take(last + 1).skip(first) {
                let w = weights[i.abs_diff(j)];
                sum += *v * w;
                total += w;
            }
            sum / total
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_reaches_both_spheres() {
        let spheres = [
            Some((DVec3::new(0.0, 1.0, 0.0), DVec3::new(-0.5, 0.0, 0.0), 0.9)),
            Some((DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.5, 0.0, 0.0), 0.9)),
        ];
        let shift = project(DVec3::ZERO, &spheres, 1.0);
        for (hip, goal, length) in spheres.iter().flatten() {
            assert!((*hip + shift - *goal).length() <= length + 1e-3);
        }
        // A point of the intersection near the nearest one (alternating projections do not
        // find the nearest exactly): the hip has to come down by 1 − √(0.9² − 0.5²) at least.
        let least = 1.0 - (0.81f64 - 0.25).sqrt();
        assert!(shift.y < 0.0 && shift.length() < 1.15 * least, "{shift}");
        assert_eq!(project(DVec3::X, &[None], 1.0), DVec3::X);
    }

    #[test]
    fn gaussian_keeps_constants_and_spreads_a_spike() {
        let flat = vec![DVec3::ONE; 9];
        assert!(
            gaussian(&flat, 2.0)
                .iter()
                .all(|v| (*v - DVec3::ONE).length() < 1e-12)
        );
        let mut spike = vec![DVec3::ZERO; 21];
        spike[10] = DVec3::X;
        let s = gaussian(&spike, 2.0);
        assert!(s[10].x < 1.0 && s[8].x > 0.0 && s[0].x == 0.0);
    }
}
