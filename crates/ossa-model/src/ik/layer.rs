//! IK on top of an animation: the pose shown at time t is q(t) from the clip followed by a solve
//! that keeps each hold target (a pinned bone, a limb's end) at its world place, blended with the
//! animated coordinates by the target's weight (0 = pure animation, 1 = the target reached;
//! rotations by slerp, see [`blend_joint`](crate::animation::blend_joint)). Joint-space blending
//! alone would not put a target of weight w a fraction w of the way: a knee's height is far from
//! linear in its angle (at weight 0.5 a pinned foot of a hip bobbing 10 cm showed 75 mm below its
//! pin, not 50). So a target of weight 0 < w < 1 then gets a second solve from the blended pose to
//! its aim, the point a fraction w of the way from its animated place to its target.
//!
//! [`IkLayerJob`] is an ozz-style job: named inputs (`skeleton`, `animated`, `targets`) and output
//! (`out`), [`IkLayerJob::validate`] then [`IkLayerJob::run`]. Which joints move for a target: its
//! limb ([`limb_chain_length`]: knee and thigh for a foot, elbow, shoulder and clavicle for a
//! hand), the root locked. Pins are solved by DLS, limb targets by two-bone IK with their pole
//! (DLS and a swivel towards the pole on rigs whose limbs are not ball + hinge). A joint in
//! several targets' limbs takes the largest of their weights.
//!
//! Keep one [`LayerScratch`]: after the first run with the same skeleton and number of targets a
//! run does not allocate.

use glam::{Affine3A, Quat, Vec3};

use super::limb::{limb_of, swivel_to_pole};
use super::{
    Effector, IkError, IkReport, IkSettings, IkSolver, Solver, limb_chain_length, push_chain,
};
use crate::animation::blend_bone;
use crate::fk;
use crate::skeleton::Skeleton;

/// Distance (meters) under which a target counts as held and no solve runs.
const HELD: f64 = 1e-5;

/// What a hold target is.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum HoldKind {
    /// A pinned bone (its limb solved by damped least squares).
    Pin,
    /// A limb's end (hand, foot) held by two-bone IK, its middle joint turned towards the pole.
    Limb,
}

/// One target of the IK layer: a bone whose origin (and, for a pin, orientation) stays at a
/// world place.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct HoldTarget {
    /// The held bone.
    pub bone: usize,
    /// Where its origin belongs, world meters.
    pub at: Vec3,
    /// Pins: the world orientation the bone is held at; `None` is a position-only pin (its
    /// origin holds, the bone turns freely). Limb targets ignore it.
    pub orientation: Option<Quat>,
    /// How much of the solve is shown: 0 = pure animation, 1 = the target fully reached.
    pub weight: f64,
    /// Pin or limb target.
    pub kind: HoldKind,
    /// Limb targets: the world point the middle joint (knee, elbow) turns towards.
    pub pole: Option<Vec3>,
}

impl HoldTarget {
    /// A target of weight 1 holding `bone`'s origin at `at`, without a pole or orientation.
    pub fn new(bone: usize, at: Vec3, kind: HoldKind) -> HoldTarget {
        HoldTarget {
            bone,
            at,
            orientation: None,
            weight: 1.0,
            kind,
            pole: None,
        }
    }

    /// A pin of weight 1 holding `bone`'s whole transform where `world_from_bone` puts it
    /// (`position_only`: only its origin).
    pub fn pin(bone: usize, world_from_bone: Affine3A, position_only: bool) -> HoldTarget {
        let (_, rotation, at) = world_from_bone.to_scale_rotation_translation();
        HoldTarget {
            orientation: (!position_only).then_some(rotation),
            ..HoldTarget::new(bone, at, HoldKind::Pin)
        }
    }

    /// Whether this is a pin holding only its bone's origin.
    pub fn position_only(&self) -> bool {
        self.kind == HoldKind::Pin && self.orientation.is_none()
    }

    /// The orientation this target holds: a pin's, `None` for position-only pins and limbs.
    fn held_orientation(&self) -> Option<Quat> {
        self.orientation.filter(|_| self.kind == HoldKind::Pin)
    }
}

/// The document's IK layer: the targets that hold while the clip plays or is scrubbed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IkLayer {
    /// The targets, at most one per bone and kind.
    pub targets: Vec<HoldTarget>,
    /// The poles placed for limbs (by dragging their handle), per limb end bone (hand, foot):
    /// where the middle joint turns, world meters. A held limb's target carries its own copy.
    pub poles: Vec<(usize, Vec3)>,
}

impl IkLayer {
    /// The placed pole of the limb ending at bone `end`.
    pub fn pole(&self, end: usize) -> Option<Vec3> {
        self.poles.iter().find(|p| p.0 == end).map(|p| p.1)
    }

    /// The index of `bone`'s target of `kind`.
    pub fn find(&self, bone: usize, kind: HoldKind) -> Option<usize> {
        self.targets
            .iter()
            .position(|t| t.bone == bone && t.kind == kind)
    }

    /// Whether any target has a weight above 0 (the layer changes what is shown).
    pub fn is_active(&self) -> bool {
        self.targets.iter().any(|t| t.weight > 0.0)
    }
}

/// Why the IK layer refused its input (the output is left unchanged).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayerError {
    /// The animated pose or the output has the wrong length.
    #[error("IK layer: the {what} pose has {found} coordinates, the skeleton needs {expected}")]
    PoseLength {
        /// `"animated"` or `"output"`.
        what: &'static str,
        /// Coordinates the skeleton has.
        expected: usize,
        /// Coordinates given.
        found: usize,
    },
    /// The animated pose has a NaN or infinite coordinate.
    #[error("IK layer: the animated pose has a non-finite coordinate at index {0}")]
    PoseNotFinite(usize),
    /// A target names a bone the skeleton does not have.
    #[error("IK layer: target {index} holds bone {bone}, the skeleton has {count} bones")]
    NoSuchBone {
        /// Index of the target.
        index: usize,
        /// The bone given.
        bone: usize,
        /// Bones of the skeleton.
        count: usize,
    },
    /// A target's place, pole or orientation is not finite (or the orientation is zero).
    #[error("IK layer: target {0}'s place, pole or orientation is not finite")]
    NotFinite(usize),
    /// A weight is outside [0, 1].
    #[error("IK layer: target {index}'s weight {weight} is not between 0 and 1")]
    Weight {
        /// Index of the target.
        index: usize,
        /// The weight given.
        weight: f64,
    },
    /// The solver refused a group of targets.
    #[error("IK layer: {0}")]
    Solve(#[from] IkError),
}

/// What a run did.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct LayerReport {
    /// Targets with a weight above 0.
    pub targets: usize,
    /// Whether a solve ran (some target had moved off its place).
    pub solved: bool,
    /// Largest distance of a weight-1 target from its place in the output, meters.
    pub residual: f64,
}

/// The buffers of [`IkLayerJob`] (keep one across frames).
#[derive(Debug, Default)]
pub struct LayerScratch {
    solver: IkSolver,
    effectors: Vec<Effector>,
    solved: Vec<f64>,
    world: Vec<Affine3A>,
    chain: Vec<usize>,
    /// Per target: joints of its limb that move it.
    lengths: Vec<usize>,
    /// Per target: where the solve in progress puts it, and the orientation it holds (`None`:
    /// not in this solve).
    aims: Vec<Option<(Vec3, Option<Quat>)>>,
    /// Per bone: the weight its joint is blended with.
    weights: Vec<f64>,
    /// The pose the next run's solve starts from on the held joints (empty: the animated pose).
    start: Vec<f64>,
}

impl LayerScratch {
    /// Makes the next runs' solves start from `pose` on the joints the layer moves (a bake
    /// passes the previous frame's result, so that each frame continues the last instead of
    /// settling anew from the animated pose); `None` starts from the animated pose again.
    pub fn warm_start(&mut self, pose: Option<&[f64]>) {
        self.start.clear();
        if let Some(p) = pose {
            self.start.extend_from_slice(p);
        }
    }

    /// Solves `self.effectors` from `self.solved` with `solver`, moving `chain_length` joints
    /// per effector.
    fn solve(
        &mut self,
        skeleton: &Skeleton,
        solver: Solver,
        chain_length: usize,
    ) -> Result<&IkReport, IkError> {
        self.solver.solve(
            skeleton,
            Affine3A::IDENTITY,
            &mut self.solved,
            &self.effectors,
            &[],
            &settings(solver, chain_length),
        )
    }
}

impl Clone for LayerScratch {
    /// Fresh buffers (they are scratch).
    fn clone(&self) -> Self {
        LayerScratch::default()
    }
}

/// The IK layer job: `animated` (q(t)) and `targets` in, the shown pose out.
pub struct IkLayerJob<'a> {
    /// The skeleton being posed (its roots at the world origin).
    pub skeleton: &'a Skeleton,
    /// The animated pose q(t).
    pub animated: &'a [f64],
    /// The hold targets.
    pub targets: &'a [HoldTarget],
    /// The shown pose (written whole).
    pub out: &'a mut [f64],
    /// Buffers.
    pub scratch: &'a mut LayerScratch,
}

impl IkLayerJob<'_> {
    /// Checks the input: pose lengths, finite values, bones, places, poles and weights.
    pub fn validate(&self) -> Result<(), LayerError> {
        let expected = self.skeleton.layout().len();
        for (what, found) in [
            ("animated", self.animated.len()),
            ("output", self.out.len()),
        ] {
            if found != expected {
                return Err(LayerError::PoseLength {
                    what,
                    expected,
                    found,
                });
            }
        }
        if let Some(i) = self.animated.iter().position(|v| !v.is_finite()) {
            return Err(LayerError::PoseNotFinite(i));
        }
        let count = self.skeleton.len();
        for (index, t) in self.targets.iter().enumerate() {
            if t.bone >= count {
                return Err(LayerError::NoSuchBone {
                    index,
                    bone: t.bone,
                    count,
                });
            }
            if !t.at.is_finite()
                || t.pole.is_some_and(|p| !p.is_finite())
                || t.orientation
                    .is_some_and(|o| !o.is_finite() || o.length() < 1e-6)
            {
                return Err(LayerError::NotFinite(index));
            }
            if !(0.0..=1.0).contains(&t.weight) {
                return Err(LayerError::Weight {
                    index,
                    weight: t.weight,
                });
            }
        }
        Ok(())
    }

    /// Validates, then writes the shown pose into `out`: `animated` where no target acts, the
    /// solved coordinates blended in by weight on the targets' limbs.
    pub fn run(self) -> Result<LayerReport, LayerError> {
        self.validate()?;
        let IkLayerJob {
            skeleton,
            animated,
            targets,
            out,
            scratch: s,
        } = self;
        let mut report = LayerReport {
            targets: targets.iter().filter(|t| t.weight > 0.0).count(),
            ..LayerReport::default()
        };
        out.copy_from_slice(animated);
        if report.targets == 0 {
            return Ok(report);
        }
        fk::forward_into(skeleton, animated, &mut s.world);
        // Held already: nothing to solve — unless the solve continues a previous one (a bake),
        // whose pose may be far from the animated one on the held joints.
        let warm = s.start.len() == animated.len();
        if !warm && targets.iter().all(|t| t.weight <= 0.0 || held(&s.world, t)) {
            return Ok(report);
        }
        report.solved = true;
        s.solved.clear();
        s.solved.extend_from_slice(animated);
        if warm {
            s.chain.clear();
            held_joints(skeleton, targets, &mut s.chain);
            let layout = skeleton.layout();
            for &b in &s.chain {
                let range = layout.bone_dofs(b);
                s.solved[range.clone()].copy_from_slice(&s.start[range]);
            }
        }
        s.lengths.clear();
        s.lengths.extend(
            targets
                .iter()
                .map(|t| limb_chain_length(skeleton, t.bone, Vec3::ZERO, true)),
        );
        s.aims.clear();
        s.aims.extend(
            targets
                .iter()
                .map(|t| (t.weight > 0.0).then_some((t.at, t.held_orientation()))),
        );
        solve_pins(skeleton, targets, s)?;
        solve_limbs(skeleton, targets, s)?;
        blend(skeleton, animated, targets, out, s);
        if targets.iter().any(|t| t.weight > 0.0 && t.weight < 1.0) {
            // The aims of partial weights, from the animated places still in `s.world`.
            s.aims.clear();
            s.aims.extend(targets.iter().map(|t| {
                let (_, animated_rotation, animated_at) =
                    s.world[t.bone].to_scale_rotation_translation();
                let w = t.weight as f32;
                let orientation = t.held_orientation().map(|o| animated_rotation.slerp(o, w));
                (t.weight > 0.0 && t.weight < 1.0).then(|| (animated_at.lerp(t.at, w), orientation))
            }));
            s.solved.copy_from_slice(out);
            solve_pins(skeleton, targets, s)?;
            solve_limbs(skeleton, targets, s)?;
            out.copy_from_slice(&s.solved);
        }
        fk::forward(skeleton, out, Affine3A::IDENTITY, &mut s.world);
        report.residual = targets
            .iter()
            .filter(|t| t.weight >= 1.0)
            .map(|t| off(&s.world, t))
            .fold(0.0, f64::max);
        Ok(report)
    }
}

/// Appends to `out` the joints that move targets of `targets` with a weight above 0 (their limbs),
/// sorted, each once: the bones the layer changes.
pub fn held_joints(skeleton: &Skeleton, targets: &[HoldTarget], out: &mut Vec<usize>) {
    for t in targets
        .iter()
        .filter(|t| t.weight > 0.0 && t.bone < skeleton.len())
    {
        push_limb(skeleton, t, out);
    }
    out.sort_unstable();
    out.dedup();
}

/// Appends the joints that move target `t`: its limb's joints that move its origin (the root
/// locked), and the bone's own joint when it is a pin holding its orientation.
fn push_limb(skeleton: &Skeleton, t: &HoldTarget, out: &mut Vec<usize>) {
    let length = limb_chain_length(skeleton, t.bone, Vec3::ZERO, true);
    if length > 0 {
        push_chain(skeleton, t.bone, Vec3::ZERO, length, true, out);
        if t.held_orientation().is_some() && !skeleton.layout().bone_dofs(t.bone).is_empty() {
            out.push(t.bone);
        }
    }
}

/// Distance of `t`'s bone from its place in `world`.
fn off(world: &[Affine3A], t: &HoldTarget) -> f64 {
    f64::from(Vec3::from(world[t.bone].translation).distance(t.at))
}

/// Whether `t` holds in `world`: its origin within [`HELD`] of its place, and a pin holding its
/// orientation turned less than [`HELD`] radians.
fn held(world: &[Affine3A], t: &HoldTarget) -> bool {
    off(world, t) <= HELD
        && t.held_orientation().is_none_or(|o| {
            let (_, rotation, _) = world[t.bone].to_scale_rotation_translation();
            turn_angle(rotation, o) <= HELD
        })
}

/// The angle (radians) between two rotations, accurate for small angles.
pub fn turn_angle(a: Quat, b: Quat) -> f64 {
    let d = a.normalize().conjugate() * b.normalize();
    2.0 * f64::from(d.xyz().length()).min(1.0).asin()
}

/// The settings of a layer solve moving `chain_length` joints per target.
fn settings(solver: Solver, chain_length: usize) -> IkSettings {
    IkSettings {
        solver,
        tolerance: Some(HELD),
        max_iterations: 60,
        chain_length,
        lock_root: true,
        ..IkSettings::default()
    }
}

/// Solves the pins with an aim in groups of equal limb length, into `s.solved`.
fn solve_pins(
    skeleton: &Skeleton,
    targets: &[HoldTarget],
    s: &mut LayerScratch,
) -> Result<(), LayerError> {
    let longest = s.lengths.iter().copied().max().unwrap_or(0);
    for length in 1..=longest {
        s.effectors.clear();
        for ((t, &l), aim) in targets.iter().zip(&s.lengths).zip(&s.aims) {
            if let Some((at, orientation)) = *aim
                && l == length
                && t.kind == HoldKind::Pin
            {
                let effector = Effector::new(t.bone, at);
                s.effectors
                    .push(orientation.map_or(effector, |o| effector.with_orientation(o)));
            }
        }
        if s.effectors.is_empty() {
            continue;
        }
        s.solver.solve_position_first(
            skeleton,
            &mut s.solved,
            &mut s.effectors,
            &settings(Solver::Dls, length),
        )?;
    }
    Ok(())
}

/// Solves the limb targets with an aim into `s.solved`: two-bone IK with their poles, or
/// DLS on the limb and a swivel towards the pole where the limb is not ball + hinge.
fn solve_limbs(
    skeleton: &Skeleton,
    targets: &[HoldTarget],
    s: &mut LayerScratch,
) -> Result<(), LayerError> {
    for (i, t) in targets.iter().enumerate() {
        let (length, aim) = (s.lengths[i], s.aims[i]);
        let Some((aim, _)) = aim.filter(|_| t.kind == HoldKind::Limb) else {
            continue;
        };
        s.effectors.clear();
        let mut effector = Effector::new(t.bone, aim);
        effector.pole = t.pole;
        s.effectors.push(effector);
        let two_bone = s.solve(skeleton, Solver::TwoBone, 2);
        match two_bone {
            Ok(_) => continue,
            Err(IkError::NotTwoBone { .. }) if length > 0 => {}
            Err(IkError::NotTwoBone { .. }) => continue,
            Err(e) => return Err(e.into()),
        }
        s.solve(skeleton, Solver::Dls, length)?;
        if let (Some(pole), Some(limb)) = (t.pole, limb_of(skeleton, t.bone)) {
            fk::forward(skeleton, &s.solved, Affine3A::IDENTITY, &mut s.world);
            swivel_to_pole(
                skeleton,
                Affine3A::IDENTITY,
                &mut s.solved,
                &mut s.world,
                limb,
                pole,
                false,
            );
        }
    }
    Ok(())
}

/// Blends `s.solved` into `out` on every target's limb joints by the target's weight.
fn blend(
    skeleton: &Skeleton,
    animated: &[f64],
    targets: &[HoldTarget],
    out: &mut [f64],
    s: &mut LayerScratch,
) {
    s.weights.clear();
    s.weights.resize(skeleton.len(), 0.0);
    for t in targets {
        s.chain.clear();
        push_limb(skeleton, t, &mut s.chain);
        for &b in &s.chain {
            s.weights[b] = s.weights[b].max(t.weight);
        }
    }
    for (bone, &w) in s.weights.iter().enumerate() {
        if w > 0.0 {
            blend_bone(skeleton, bone, animated, &s.solved, w, out);
        }
    }
}
