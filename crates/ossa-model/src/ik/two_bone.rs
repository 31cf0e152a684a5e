//! Analytic two-bone IK for limbs (shoulder ball + elbow hinge, thigh ball + knee hinge), in
//! world space like ozz-animation's `IKTwoBoneJob`, then written into the joints' charts:
//! 1. the hinge angle that puts the limb's ends as far apart as the (softened) target distance
//!    (law of cosines, solved about the hinge's real axis; every `acos` argument clamped);
//! 2. the upper joint's shortest rotation taking the end onto the line to the target, then a
//!    twist about that line so the middle joint points towards the pole, if one is given.
//!
//! Joint limits are applied to both joints; where they clip the analytic answer, a few DLS
//! iterations on the same two joints finish the job (and are counted as iterations).

use std::f64::consts::PI;

use glam::{Affine3A, DQuat, DVec3, Vec3};

use super::chain::moves_point;
use super::dls;
use super::motion::{Pair, best_motion, rotate_joint, world_from_joint};
use super::solver::Scratch;
use super::task::{Source, Task};
use super::vars::Vars;
use super::{Effector, IkError, IkSettings};
use crate::fk;
use crate::joint::{Joint, MAX_JOINT_DOFS};
use crate::rotation::wrap_to_pi;
use crate::skeleton::Skeleton;

/// Interior angle (radians) at the middle joint of a chain with bone lengths `l1`, `l2` whose
/// ends are `d` apart (law of cosines). The cosine is clamped to [−1, 1], so targets beyond reach
/// give a straight limb (π), targets too close a folded one, and zero lengths a finite answer.
pub fn interior_angle(l1: f64, l2: f64, d: f64) -> f64 {
    let denominator = 2.0 * l1 * l2;
    if denominator <= 1e-300 || !denominator.is_finite() {
        return PI;
    }
    ((l1 * l1 + l2 * l2 - d * d) / denominator)
        .clamp(-1.0, 1.0)
        .acos()
}

/// Soft reach: how far apart a limb of full `reach` should put its ends for a target `d` away.
/// Up to `soften × reach` the answer is `d`; beyond it approaches `reach` exponentially
/// (`da + ds (1 − e^{−(d − da)/ds})`, ozz's formula), so a limb never snaps straight.
pub fn soft_distance(d: f64, reach: f64, soften: f64) -> f64 {
    let start = reach * soften.clamp(0.0, 1.0);
    let span = reach - start;
    if span > 1e-12 && d > start {
        start + span * (1.0 - (-(d - start) / span).exp())
    } else {
        d
    }
}

/// Why an effector cannot be solved by two-bone IK.
#[derive(Copy, Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LimbError {
    /// Fewer than two joints above the effector point can move it.
    #[error("needs two joints above the point")]
    TooFewJoints,
    /// The nearest joint that moves the point is not a hinge.
    #[error("the joint above the point is not a hinge")]
    NoHinge,
    /// The joint above the hinge is neither a ball nor a free joint.
    #[error("the joint above the hinge is not a ball joint")]
    NoBall,
}

/// The hinge and upper joint above an effector point: the two nearest joints that move it.
fn limb(
    skeleton: &Skeleton,
    effector: &Effector,
    lock_root: bool,
) -> Result<(usize, usize), LimbError> {
    let mut found = [usize::MAX; 2];
    let mut count = 0;
    for j in skeleton.ancestors(effector.bone) {
        if count == 2 {
            break;
        }
        if moves_point(skeleton, j, effector.bone, effector.point, lock_root) {
            found[count] = j;
            count += 1;
        }
    }
    if count < 2 {
        return Err(LimbError::TooFewJoints);
    }
    let bones = skeleton.bones();
    if !matches!(bones[found[0]].joint, Joint::Hinge { .. }) {
        return Err(LimbError::NoHinge);
    }
    if !matches!(
        bones[found[1]].joint,
        Joint::Ball { .. } | Joint::Free { .. }
    ) {
        return Err(LimbError::NoBall);
    }
    Ok((found[0], found[1]))
}

/// Refuses effectors that do not sit below a hinge below a ball joint.
pub(crate) fn check_limbs(
    skeleton: &Skeleton,
    effectors: &[Effector],
    lock_root: bool,
) -> Result<(), IkError> {
    for e in effectors {
        limb(skeleton, e, lock_root).map_err(|reason| IkError::NotTwoBone {
            bone: skeleton.bones()[e.bone].name.clone(),
            reason,
        })?;
    }
    Ok(())
}

/// One limb of an effector: its task point and the two joints that move it.
#[derive(Copy, Clone, Debug)]
struct Limb {
    /// Index of the effector's point in `Task::points`.
    point: usize,
    /// The hinge (elbow, knee): the nearest joint above the point.
    hinge: usize,
    /// The ball joint above the hinge (shoulder, hip).
    upper: usize,
}

/// Two-bone IK of every effector (an ozz-style job): the problem in, the pose out. Built by the
/// solver on input that `task::validate` and [`check_limbs`] accepted, with a task whose chains
/// are the two joints of each limb.
pub(crate) struct TwoBoneJob<'a> {
    /// The skeleton being posed.
    pub skeleton: &'a Skeleton,
    /// Places the skeleton's roots in the world.
    pub world_from_root: Affine3A,
    /// The target points; effector targets are moved to the soft-reach aim during the solve and
    /// put back at the end.
    pub task: &'a mut Task,
    /// The unknowns of the limbs' joints, for the DLS refinement.
    pub vars: &'a Vars,
    /// Iteration limit, soft reach, and the settings of the DLS refinement.
    pub settings: &'a IkSettings,
    /// The effectors as given: targets and poles (world space).
    pub effectors: &'a [Effector],
    /// The pose: the start in, the result out (its FK in `scratch.world` both ways).
    pub q: &'a mut [f64],
    /// FK buffers and the point pairs of an orientation move.
    pub scratch: &'a mut Scratch,
    /// The DLS buffers of the refinement.
    pub buffers: &'a mut dls::Buffers,
    /// The RMS error (world units) at the start and after each iteration is appended here.
    pub history: &'a mut Vec<f64>,
}

impl TwoBoneJob<'_> {
    /// Solves every effector's limb analytically, then refines with DLS where limits
    /// interfered; returns the iterations used (the analytic pass counts as one).
    pub fn run(mut self) -> usize {
        let effectors = self.effectors;
        self.push_history();
        if self.settings.max_iterations == 0 {
            return 0;
        }
        for i in 0..self.task.points.len() {
            let Source::Effector(e) = self.task.points[i].source else {
                continue;
            };
            let chain = self.task.chain(i);
            let limb = Limb {
                point: i,
                hinge: chain[0],
                upper: chain[1],
            };
            let aim = self.solve_limb(limb, &effectors[e]);
            self.task.points[i].target = aim;
            self.orient(e, effectors[e].bone);
        }
        self.push_history();
        let mut iterations = 1;
        if !self.task.reached(&self.scratch.world) {
            let mut refine = *self.settings;
            refine.max_iterations = self.settings.max_iterations - 1;
            iterations += dls::DlsJob {
                skeleton: self.skeleton,
                world_from_root: self.world_from_root,
                task: &*self.task,
                vars: self.vars,
                settings: &refine,
                q: &mut *self.q,
                scratch: &mut *self.scratch,
                buffers: &mut *self.buffers,
                history: &mut *self.history,
            }
            .run();
        }
        for p in self.task.points.iter_mut() {
            if let Source::Effector(e) = p.source {
                p.target = effectors[e].target.as_dvec3();
            }
        }
        iterations
    }

    /// Appends the RMS error of the current pose to the history.
    fn push_history(&mut self) {
        let objective = self.task.objective(&self.scratch.world);
        self.history.push(self.task.rms(objective));
    }

    /// Places one limb; returns the point it aimed at (the target, pulled in by soft reach).
    fn solve_limb(&mut self, limb: Limb, effector: &Effector) -> DVec3 {
        let world = &self.scratch.world;
        let start = world[limb.upper].translation.as_dvec3();
        let middle = world[limb.hinge].translation.as_dvec3();
        let end = self.task.point_world(limb.point, world);
        let target = effector.target.as_dvec3();
        let (l1, l2) = ((middle - start).length(), (end - middle).length());
        let distance = (target - start).length();
        let reach_distance = self
            .settings
            .soft_reach
            .map_or(distance, |soften| soft_distance(distance, l1 + l2, soften));
        let aim = if distance > 1e-12 {
            start + (target - start) * (reach_distance / distance)
        } else {
            target
        };
        self.bend_hinge(limb, start, end, reach_distance);
        self.aim_upper(limb, start, middle, aim, effector.pole);
        aim
    }

    /// Step 1: the hinge angle that makes `|start − end|` (world) equal `reach_distance`.
    fn bend_hinge(&mut self, limb: Limb, start: DVec3, end: DVec3, reach_distance: f64) {
        let (skeleton, root) = (self.skeleton, self.world_from_root);
        let (s, q) = (&mut *self.scratch, &mut *self.q);
        let mid = limb.hinge;
        let hinge = &skeleton.bones()[mid];
        let range = skeleton.layout().bone_dofs(mid);
        let world_from_parent = hinge.parent.map_or(root, |p| s.world[p]);
        let frame = world_from_joint(hinge, &q[range.clone()], world_from_parent);
        let joint_from_world = frame.inverse();
        let scale = frame.matrix3.determinant().abs().cbrt().max(1e-300);
        if let Joint::Hinge { axis, limit } = &hinge.joint {
            let a = DVec3::from(*axis);
            let to_start = joint_from_world.transform_point3(start);
            let to_end = joint_from_world.transform_point3(end);
            let wanted = reach_distance / scale;
            let current = q[range.start];
            if let Some(delta) = hinge_delta(a, to_start, to_end, wanted, |d| {
                limit.is_none_or(|l| l.contains(current + d, 1e-9))
            }) {
                q[range.start] = current + delta;
                hinge.joint.enforce_limits(&mut q[range.clone()]);
                fk::forward_subtree(skeleton, q, root, &mut s.world, mid);
            }
        }
    }

    /// Step 2: the upper joint turns the limb's end (world) onto the line from `start` to `aim`,
    /// then bends the hinge at `middle` towards the pole (world), or, without one, swivels the
    /// limb into the upper joint's limits.
    fn aim_upper(
        &mut self,
        limb: Limb,
        start: DVec3,
        middle: DVec3,
        aim: DVec3,
        pole: Option<Vec3>,
    ) {
        let (skeleton, root, task) = (self.skeleton, self.world_from_root, &*self.task);
        let (s, q) = (&mut *self.scratch, &mut *self.q);
        let upper = limb.upper;
        let ball = &skeleton.bones()[upper];
        let range = skeleton.layout().bone_dofs(upper);
        let world_from_parent = ball.parent.map_or(root, |p| s.world[p]);
        let joint_from_world =
            world_from_joint(ball, &q[range.clone()], world_from_parent).inverse();
        let end = task.point_world(limb.point, &s.world);
        let u = joint_from_world
            .transform_vector3(end - start)
            .normalize_or_zero();
        let v = joint_from_world
            .transform_vector3(aim - start)
            .normalize_or_zero();
        let mut delta = if u == DVec3::ZERO || v == DVec3::ZERO {
            DQuat::IDENTITY
        } else {
            DQuat::from_rotation_arc(u, v)
        };
        if let Some(pole) = pole {
            let bend = delta * joint_from_world.transform_vector3(middle - start);
            let toward = joint_from_world.transform_vector3(pole.as_dvec3() - start);
            let (bend, toward) = (bend - v * v.dot(bend), toward - v * v.dot(toward));
            if v != DVec3::ZERO && bend.length() > 1e-9 && toward.length() > 1e-9 {
                let twist = v.dot(bend.cross(toward)).atan2(bend.dot(toward));
                delta = DQuat::from_axis_angle(v, twist) * delta;
            }
        } else if v != DVec3::ZERO {
            delta = DQuat::from_axis_angle(
                v,
                swivel_within_limits(&ball.joint, &q[range.clone()], v, delta),
            ) * delta;
        }
        rotate_joint(&ball.joint, &mut q[range.clone()], delta);
        ball.joint.enforce_limits(&mut q[range]);
        fk::forward_subtree(skeleton, q, root, &mut s.world, upper);
    }

    /// Turns effector `e`'s own joint (`bone`) towards its orientation target, if it has one.
    fn orient(&mut self, e: usize, bone: usize) {
        let (skeleton, root, task) = (self.skeleton, self.world_from_root, &*self.task);
        let (s, q) = (&mut *self.scratch, &mut *self.q);
        s.pairs.clear();
        for (i, p) in task.points.iter().enumerate() {
            if p.source == Source::Orientation(e) {
                s.pairs.push(Pair {
                    from: task.point_world(i, &s.world),
                    to: p.target,
                    weight: p.weight,
                });
            }
        }
        if s.pairs.is_empty() {
            return;
        }
        let b = &skeleton.bones()[bone];
        let range = skeleton.layout().bone_dofs(bone);
        let world_from_parent = b.parent.map_or(root, |p| s.world[p]);
        if best_motion(b, &mut q[range], world_from_parent, &s.pairs) {
            fk::forward_subtree(skeleton, q, root, &mut s.world, bone);
        }
    }
}

/// Without a pole the limb may swivel freely about the line to the target: the swivel angle
/// (about `axis`, joint frame, applied after `delta`) that keeps the upper joint within its limits
/// — 0 when it already is, else the least violating of 48 evenly spaced angles.
fn swivel_within_limits(joint: &Joint, coords: &[f64], axis: DVec3, delta: DQuat) -> f64 {
    let violation = |swivel: f64| {
        let mut moved = [0.0; MAX_JOINT_DOFS];
        moved[..coords.len()].copy_from_slice(coords);
        rotate_joint(
            joint,
            &mut moved[..coords.len()],
            DQuat::from_axis_angle(axis, swivel) * delta,
        );
        let wanted = joint.rotation(&moved[..coords.len()]);
        joint.enforce_limits(&mut moved[..coords.len()]);
        wanted
            .dot(joint.rotation(&moved[..coords.len()]))
            .abs()
            .min(1.0)
            .acos()
    };
    if violation(0.0) < 1e-9 {
        return 0.0;
    }
    const SAMPLES: usize = 48;
    (0..SAMPLES)
        .map(|k| wrap_to_pi(k as f64 * std::f64::consts::TAU / SAMPLES as f64))
        .map(|swivel| (violation(swivel), swivel.abs(), swivel))
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)))
        .map_or(0.0, |(_, _, swivel)| swivel)
}

/// The change of a hinge angle (axis `a`, joint frame with the hinge at the origin) that puts
/// `to_end` (rotating with the hinge) at distance `distance` from `to_start` (fixed): of the two
/// solutions, the smaller one that `allowed` accepts, else the smaller. `None` when the hinge
/// cannot change the distance (an end on the axis, a zero-length bone).
pub(crate) fn hinge_delta(
    a: DVec3,
    to_start: DVec3,
    to_end: DVec3,
    distance: f64,
    allowed: impl Fn(f64) -> bool,
) -> Option<f64> {
    let (sa, ea) = (to_start.dot(a), to_end.dot(a));
    let (sp, ep) = (to_start - a * sa, to_end - a * ea);
    let rho = sp.length() * ep.length();
    if rho.is_nan() || rho <= 1e-12 {
        return None;
    }
    // |s − R(Δ) e|² = |s|² + |e|² − 2 (sa ea + ρ cos(φ0 − Δ)), φ0 the angle from e⊥ to s⊥.
    let wanted_dot =
        0.5 * (to_start.length_squared() + to_end.length_squared() - distance * distance);
    let cos = ((wanted_dot - sa * ea) / rho).clamp(-1.0, 1.0);
    let phi0 = a.dot(ep.cross(sp)).atan2(ep.dot(sp));
    let alpha = cos.acos();
    let (d1, d2) = (wrap_to_pi(phi0 - alpha), wrap_to_pi(phi0 + alpha));
    let (small, large) = if d1.abs() <= d2.abs() {
        (d1, d2)
    } else {
        (d2, d1)
    };
    Some(if allowed(small) || !allowed(large) {
        small
    } else {
        large
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_of_cosines_and_its_clamps() {
        assert!((interior_angle(3.0, 4.0, 5.0) - PI / 2.0).abs() < 1e-12);
        assert!((interior_angle(1.0, 1.0, 1.0) - PI / 3.0).abs() < 1e-12);
        assert_eq!(interior_angle(1.0, 1.0, 5.0), PI);
        assert_eq!(interior_angle(1.0, 1.0, 0.0), 0.0);
        assert_eq!(interior_angle(0.0, 1.0, 0.5), PI);
        assert!(interior_angle(1.0, 2.0, f64::MAX).is_finite());
    }

    #[test]
    fn soft_reach_is_continuous_and_never_straightens() {
        assert_eq!(soft_distance(0.5, 1.0, 0.9), 0.5);
        assert!((soft_distance(0.9 + 1e-9, 1.0, 0.9) - 0.9).abs() < 1e-8);
        let far = soft_distance(1.0, 1.0, 0.9);
        assert!(far < 1.0 && far > 0.95);
        assert!(soft_distance(100.0, 1.0, 0.9) <= 1.0);
        assert_eq!(soft_distance(2.0, 1.0, 1.0), 2.0);
    }

    #[test]
    fn hinge_delta_reaches_the_distance() {
        let a = DVec3::Z;
        let start = DVec3::new(-1.0, 0.0, 0.0);
        let end = DVec3::new(1.0, 0.0, 0.0);
        let delta = hinge_delta(a, start, end, 2.0f64.sqrt(), |_| true).unwrap();
        let moved = DQuat::from_axis_angle(a, delta) * end;
        assert!(((moved - start).length() - 2.0f64.sqrt()).abs() < 1e-12);
        assert!((delta.abs() - PI / 2.0).abs() < 1e-12);
        let positive = hinge_delta(a, start, end, 2.0f64.sqrt(), |d| d > 0.0).unwrap();
        assert!(positive > 0.0);
        assert!(hinge_delta(a, start, DVec3::Z, 1.0, |_| true).is_none());
    }
}
