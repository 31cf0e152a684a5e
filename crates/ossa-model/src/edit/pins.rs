//! Pins as constraints of every pose edit ([`PinHold`]): after a command changes the pose, a
//! solve puts each pinned bone back where it was when the step (or the gesture) began, moving
//! only joints the user did not set directly.
//!
//! A pin holds its bone's whole transform (origin and orientation: the bone's own joint turns
//! back too) unless its IK layer target is position-only ([`HoldTarget::position_only`]); the
//! orientation is not held in a step that set the bone's own joint directly.
//!
//! Which joints move for a pin: the joints above it that can move its origin
//! ([`push_chain`], the root locked), nearest first, up to (not including) the first bone
//! whose coordinates the step set directly. The root never moves to hold a pin; when the user
//! edits the root itself (the hip's `ty` slider or gizmo arrow), the edit stands and the legs
//! bend to keep pinned feet in place. Pins whose chains stop at different lengths are solved
//! in groups of equal length (two passes when the groups share joints).
//!
//! Everything is preallocated: keep one [`PinHold`] (the [`Editor`](super::Editor) does), and a
//! drag that calls it every frame does not allocate after its first frame.

use glam::{Affine3A, Quat, Vec3};

use crate::document::Document;
use crate::fk;
use crate::ik::layer::turn_angle;
use crate::ik::{Effector, HoldKind, IkSettings, IkSolver, Solver, push_chain};

#[cfg(doc)]
use crate::ik::HoldTarget;

/// Distance (meters) under which a pin counts as held and no solve runs (and the angle, radians,
/// of a pin holding its orientation).
const HELD: f64 = 1e-5;

/// Distance (meters) a pin that cannot be held must be off before it is reported stuck (an IK
/// drag that moved the pin's chain holds it itself, within its tolerance).
const STUCK: f64 = 5e-4;

/// What the last hold did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PinHoldReport {
    /// Pins the solve worked on (they had moved off their place).
    pub pins: usize,
    /// Largest distance of a pin from its place after the solve, meters.
    pub residual: f64,
    /// Largest angle (radians) a pin holding its orientation is turned from it after the solve.
    pub angle_residual: f64,
    /// Pins that could not be held: no joint between them and the bones the user set.
    pub stuck: Vec<usize>,
}

/// The solver, its buffers and the places of the pins for the step or gesture in progress.
#[derive(Debug, Default)]
pub struct PinHold {
    solver: IkSolver,
    /// Pinned bones and where they belong (world), captured when the step began.
    anchors: Vec<Anchor>,
    /// Whether anchors are captured for the step in progress.
    anchored: bool,
    /// Per bone: the step set its coordinates directly (its joint does not move for pins).
    set_directly: Vec<bool>,
    /// Per anchor: how many joints of its chain may move (0: stuck).
    lengths: Vec<usize>,
    chain: Vec<usize>,
    effectors: Vec<Effector>,
    world: Vec<Affine3A>,
    pose: Vec<f64>,
    /// Per bone: its joint is in the group being solved.
    moved: Vec<bool>,
    report: PinHoldReport,
}

/// Where a pinned bone belongs for the step in progress.
#[derive(Copy, Clone, Debug)]
struct Anchor {
    /// The pinned bone.
    bone: usize,
    /// Where its origin belongs, world.
    at: Vec3,
    /// Its world orientation (`None`: a position-only pin).
    orientation: Option<Quat>,
}

impl Anchor {
    /// Distance of the bone's origin from its place in `world`.
    fn off(&self, world: &[Affine3A]) -> f64 {
        f64::from(Vec3::from(world[self.bone].translation).distance(self.at))
    }

    /// Angle (radians) the bone is turned from its orientation in `world` (0 position-only).
    fn turned(&self, world: &[Affine3A]) -> f64 {
        self.orientation.map_or(0.0, |o| {
            let (_, rotation, _) = world[self.bone].to_scale_rotation_translation();
            turn_angle(rotation, o)
        })
    }
}

impl Clone for PinHold {
    /// A fresh hold (the buffers are scratch; nothing is anchored).
    fn clone(&self) -> Self {
        PinHold::default()
    }
}

impl PinHold {
    /// The report of the last hold.
    pub fn report(&self) -> &PinHoldReport {
        &self.report
    }

    /// Ends the step or gesture: the next edit captures the pins' places again.
    pub fn release(&mut self) {
        self.anchored = false;
    }

    /// Captures the places of `doc`'s pins, unless already captured for this step.
    pub(super) fn anchor(&mut self, doc: &Document) {
        if self.anchored {
            return;
        }
        self.anchored = true;
        self.anchors.clear();
        self.set_directly.clear();
        self.set_directly.resize(doc.skeleton.len(), false);
        if doc.pins.is_empty() {
            return;
        }
        fk::forward_into(&doc.skeleton, &doc.pose, &mut self.world);
        for &p in doc.pins.iter().filter(|&&p| p < self.world.len()) {
            let position_only = doc
                .ik_layer
                .find(p, HoldKind::Pin)
                .is_some_and(|i| doc.ik_layer.targets[i].position_only());
            let (_, rotation, at) = self.world[p].to_scale_rotation_translation();
            self.anchors.push(Anchor {
                bone: p,
                at,
                orientation: (!position_only).then_some(rotation),
            });
        }
    }

    /// Records the bones whose coordinates differ between `before` and `doc.pose` as set
    /// directly (call after the user's command, before [`PinHold::hold`]).
    pub(super) fn mark_set(&mut self, doc: &Document, before: &[f64]) {
        if before.len() != doc.pose.len() || self.set_directly.len() != doc.skeleton.len() {
            return;
        }
        let dofs = doc.skeleton.layout().dofs();
        for (d, (a, b)) in before.iter().zip(&doc.pose).enumerate() {
            if a != b {
                self.set_directly[dofs[d].bone] = true;
            }
        }
    }

    /// Moves the joints the user did not set so that every pin is back at its place; returns
    /// whether the pose changed.
    pub(super) fn hold(&mut self, doc: &mut Document) -> bool {
        self.report.pins = 0;
        self.report.residual = 0.0;
        self.report.angle_residual = 0.0;
        self.report.stuck.clear();
        if self.anchors.is_empty() || self.set_directly.len() != doc.skeleton.len() {
            return false;
        }
        fk::forward(
            &doc.skeleton,
            &doc.pose,
            Affine3A::IDENTITY,
            &mut self.world,
        );
        let set = &self.set_directly;
        let turned = |world: &[Affine3A], a: &Anchor| {
            if set[a.bone] { 0.0 } else { a.turned(world) }
        };
        if self
            .anchors
            .iter()
            .all(|a| a.off(&self.world) <= HELD && turned(&self.world, a) <= HELD)
        {
            return false;
        }
        self.measure_chains(doc);
        let mut changed = false;
        let longest = self.lengths.iter().copied().max().unwrap_or(0);
        let groups = (1..=longest).filter(|k| self.lengths.contains(k)).count();
        let passes = if groups > 1 { 2 } else { 1 };
        for _ in 0..passes {
            for length in 1..=longest {
                if self.lengths.contains(&length) {
                    changed |= self.solve_group(doc, length);
                }
            }
        }
        fk::forward(
            &doc.skeleton,
            &doc.pose,
            Affine3A::IDENTITY,
            &mut self.world,
        );
        let set = &self.set_directly;
        for (i, a) in self.anchors.iter().enumerate() {
            if self.lengths[i] == 0 {
                if a.off(&self.world) > STUCK {
                    self.report.stuck.push(a.bone);
                }
                continue;
            }
            self.report.pins += 1;
            self.report.residual = self.report.residual.max(a.off(&self.world));
            if !set[a.bone] {
                let angle = a.turned(&self.world);
                self.report.angle_residual = self.report.angle_residual.max(angle);
            }
        }
        changed
    }

    /// For every anchor, how many of its chain's joints (root locked) come before the first
    /// bone set directly.
    fn measure_chains(&mut self, doc: &Document) {
        self.lengths.clear();
        for a in &self.anchors {
            self.chain.clear();
            push_chain(&doc.skeleton, a.bone, Vec3::ZERO, 0, true, &mut self.chain);
            let free = self
                .chain
                .iter()
                .position(|&b| self.set_directly[b])
                .unwrap_or(self.chain.len());
            self.lengths.push(free);
        }
    }

    /// Solves the pins whose chains have `length` joints; copies only those joints' coordinates
    /// into the pose. Returns whether the pose changed.
    fn solve_group(&mut self, doc: &mut Document, length: usize) -> bool {
        self.effectors.clear();
        self.moved.clear();
        self.moved.resize(doc.skeleton.len(), false);
        for (a, _) in self
            .anchors
            .iter()
            .zip(&self.lengths)
            .filter(|&(_, &l)| l == length)
        {
            let bone = a.bone;
            let effector = Effector::new(bone, a.at);
            match a.orientation.filter(|_| !self.set_directly[bone]) {
                Some(o) => {
                    self.effectors.push(effector.with_orientation(o));
                    self.moved[bone] = true;
                }
                None => self.effectors.push(effector),
            }
            self.chain.clear();
            push_chain(
                &doc.skeleton,
                bone,
                Vec3::ZERO,
                length,
                true,
                &mut self.chain,
            );
            for &b in &self.chain {
                self.moved[b] = true;
            }
        }
        let settings = IkSettings {
            solver: Solver::Dls,
            tolerance: Some(HELD),
            max_iterations: 60,
            chain_length: length,
            lock_root: true,
            ..IkSettings::default()
        };
        self.pose.clear();
        self.pose.extend_from_slice(&doc.pose);
        let solved = self.solver.solve_position_first(
            &doc.skeleton,
            &mut self.pose,
            &mut self.effectors,
            &settings,
        );
        if solved.is_err() {
            return false;
        }
        let layout = doc.skeleton.layout();
        let mut changed = false;
        for b in (0..doc.skeleton.len()).filter(|&b| self.moved[b]) {
            let range = layout.bone_dofs(b);
            if doc.pose[range.clone()] != self.pose[range.clone()] {
                doc.pose[range.clone()].copy_from_slice(&self.pose[range]);
                changed = true;
            }
        }
        changed
    }
}
