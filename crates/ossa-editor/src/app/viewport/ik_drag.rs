//! IK dragging in the viewport (Blender's auto-IK): the grabbed bone's end becomes an effector
//! whose target moves in the view plane through it, following the cursor; the solver runs every
//! frame warm-started from the current pose, holding the document's pins; the wheel changes the
//! chain length while dragging. The chain defaults to the dragged bone's limb (up to the first
//! bone whose parent branches: clavicle, thigh, neck); when it is exactly a limb (shoulder →
//! elbow → hand, thigh → knee → foot) the analytic two-bone solver drives it, turned towards the
//! limb's pole if one was placed.

use std::time::Duration;

use glam::{Affine3A, Vec2, Vec3};
use serde::{Deserialize, Serialize};

use super::pick::is_point_bone;
use crate::app::camera::{Camera, ViewportRect};
use crate::model::document::Document;
use crate::model::fk;
use crate::model::ik::limb::swivel_to_pole;
use crate::model::ik::{
    Effector, IkSettings, IkSolver, Limb, Solver, limb_chain_length, limb_of, push_chain,
};
use crate::model::skeleton::Skeleton;

/// How many joints an IK drag moves (persisted with the IK settings).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ChainLength {
    /// The dragged bone's limb: up to the first bone whose parent branches (the default).
    #[default]
    Limb,
    /// This many joints, nearest first.
    Joints(usize),
    /// Every joint up to the root.
    Whole,
}

impl ChainLength {
    /// The joints taking part of a chain whose limb has `limb` joints and whose whole chain has
    /// `total` (at least one when there is any).
    pub fn resolve(self, limb: usize, total: usize) -> usize {
        let n = match self {
            ChainLength::Limb => limb,
            ChainLength::Joints(n) => n,
            ChainLength::Whole => total,
        };
        n.clamp(total.min(1), total)
    }

    /// The chain `steps` joints longer (negative: shorter), at least one joint; the whole chain
    /// and the limb keep their names when a step lands on them.
    pub fn stepped(self, limb: usize, total: usize, steps: i64) -> ChainLength {
        let current = self.resolve(limb, total) as i64;
        let wanted = (current + steps).clamp(1, total.max(1) as i64) as usize;
        if wanted >= total {
            ChainLength::Whole
        } else if wanted == limb {
            ChainLength::Limb
        } else {
            ChainLength::Joints(wanted)
        }
    }
}

/// The IK settings the editor uses for drags (persisted; the IK panel edits them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IkOptions {
    /// Solver name ([`Solver::name`]: `dls`, `ccd`, `fabrik`, `two-bone`).
    pub solver: String,
    /// Accepted distance from the target in meters; `None` = the solver's default (relative to
    /// the chain length).
    pub tolerance: Option<f64>,
    /// Most iterations per frame.
    pub max_iterations: usize,
    /// Smallest DLS damping as a fraction of the chain length.
    pub damping: f64,
    /// Joints taking part, counted from the dragged bone up.
    pub chain: ChainLength,
    /// Keep the root's translation and orientation out of the solve.
    pub lock_root: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        let d = IkSettings::default();
        IkOptions {
            solver: d.solver.name().to_string(),
            tolerance: d.tolerance,
            max_iterations: d.max_iterations,
            damping: d.damping,
            chain: ChainLength::default(),
            lock_root: d.lock_root,
        }
    }
}

impl IkOptions {
    /// The chosen solver (DLS when the stored name is unknown).
    pub fn solver(&self) -> Solver {
        Solver::parse(&self.solver).unwrap_or_default()
    }

    /// The solver settings for an interactive drag of `chain_joints` joints (no restarts, so
    /// frames stay continuous).
    pub fn settings(&self, chain_joints: usize) -> IkSettings {
        IkSettings {
            solver: self.solver(),
            tolerance: self.tolerance.filter(|t| t.is_finite() && *t > 0.0),
            max_iterations: self.max_iterations.max(1),
            damping: if self.damping.is_finite() {
                self.damping.max(0.0)
            } else {
                IkSettings::default().damping
            },
            chain_length: chain_joints,
            lock_root: self.lock_root,
            ..IkSettings::default()
        }
    }
}

/// What the last solve of a drag did, for the IK panel's read-out.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct IkReadout {
    /// Iterations used.
    pub iterations: usize,
    /// Distance from the effector to its target after the solve, meters.
    pub residual: f64,
    /// Largest distance a pin moved during the solve, meters.
    pub pin_residual: f64,
    /// Whether everything is within tolerance.
    pub reached: bool,
    /// Wall-clock time of the solve.
    pub elapsed: Duration,
    /// The bone being dragged.
    pub bone: usize,
    /// Joints taking part.
    pub chain_joints: usize,
}

/// One IK drag in progress.
#[derive(Clone, Debug, PartialEq)]
pub struct IkDrag {
    /// The dragged bone.
    pub bone: usize,
    /// The effector point in the bone's frame (its tail, or its origin for a point bone).
    pub point: Vec3,
    /// Target minus the cursor's point on the effector's view plane (kept for the whole drag).
    pub offset: Vec3,
    /// Where the effector should go, world meters.
    pub target: Vec3,
    /// Wheel notches not yet turned into chain-length steps.
    pub wheel: f32,
    /// Whether the target moved since the last solve.
    pub dirty: bool,
    /// Joints of the bone's limb (what [`ChainLength::Limb`] uses).
    pub limb_joints: usize,
}

/// The point on the plane through `plane_point` facing the camera that is under `cursor`.
pub fn view_plane_point(
    camera: &Camera,
    viewport: ViewportRect,
    plane_point: Vec3,
    cursor: Vec2,
) -> Vec3 {
    let (origin, dir) = camera.ray(cursor, viewport);
    let normal = camera.forward();
    let denom = dir.dot(normal);
    if denom.abs() < 1e-6 {
        return plane_point;
    }
    origin + dir * ((plane_point - origin).dot(normal) / denom)
}

/// The effector point of `bone`: its tail, or its origin for a point bone.
pub fn effector_point(skeleton: &Skeleton, bone: usize) -> Vec3 {
    let b = &skeleton.bones()[bone];
    if is_point_bone(b) { Vec3::ZERO } else { b.tail }
}

impl IkDrag {
    /// Starts a drag of `bone` grabbed with the cursor at `press` (screen points).
    pub fn new(
        skeleton: &Skeleton,
        world_from_bone: &[Affine3A],
        bone: usize,
        camera: &Camera,
        viewport: ViewportRect,
        press: Vec2,
    ) -> IkDrag {
        let point = effector_point(skeleton, bone);
        let effector = world_from_bone[bone].transform_point3(point);
        let offset = effector - view_plane_point(camera, viewport, effector, press);
        IkDrag {
            bone,
            point,
            offset,
            target: effector,
            wheel: 0.0,
            dirty: false,
            limb_joints: limb_chain_length(skeleton, bone, point, true),
        }
    }

    /// Moves the target for the cursor at `cursor`.
    pub fn follow(&mut self, camera: &Camera, viewport: ViewportRect, cursor: Vec2) {
        let plane_point = self.target;
        let target = view_plane_point(camera, viewport, plane_point, cursor) + self.offset;
        if target.is_finite() && target != self.target {
            self.target = target;
            self.dirty = true;
        }
    }
}

/// `out` = the bones whose joints take part in a drag of `point` on `bone`, as the solver chooses
/// them ([`push_chain`]) for `chain` with a limb of `limb_joints` joints; returns how many joints
/// the whole chain up to the root has.
pub fn chain_bones(
    skeleton: &Skeleton,
    (bone, point): (usize, Vec3),
    (chain, limb_joints): (ChainLength, usize),
    lock_root: bool,
    out: &mut Vec<usize>,
) -> usize {
    out.clear();
    let total = push_chain(skeleton, bone, point, 0, lock_root, out);
    out.truncate(chain.resolve(limb_joints, total));
    total
}

/// The limb whose chain `chain` (nearest first) is exactly, for a drag of `bone`: hand, elbow,
/// shoulder (or elbow, shoulder for a drag of the wrist or the forearm's tip).
pub fn exact_limb(skeleton: &Skeleton, bone: usize, chain: &[usize]) -> Option<Limb> {
    let limb = limb_of(skeleton, bone)?;
    let exact = match chain {
        [e, m, u] => [*e, *m, *u] == [limb.end, limb.middle, limb.upper] && bone == limb.end,
        [m, u] => {
            [*m, *u] == [limb.middle, limb.upper] && (bone == limb.end || bone == limb.middle)
        }
        _ => false,
    };
    exact.then_some(limb)
}

/// Buffers of the per-frame solve, reused across frames.
#[derive(Debug, Default)]
pub struct IkBuffers {
    /// The solver (owns its own scratch).
    pub solver: IkSolver,
    /// The pose being solved (warm start in, result out).
    pub pose: Vec<f64>,
    /// The pins handed to the solver (the document's, without the dragged bone).
    pub pins: Vec<usize>,
    /// World transforms of `pose`.
    pub world: Vec<Affine3A>,
}

impl IkBuffers {
    /// Solves `drag` from the document's current pose over the joints of `chain` (nearest first,
    /// as [`chain_bones`] made it), turning the limb towards `pole` when given; on success
    /// `self.pose` holds the new pose and the read-out is returned. Errors leave the pose
    /// untouched and return `None`.
    pub fn solve(
        &mut self,
        doc: &Document,
        skeleton: &Skeleton,
        drag: &mut IkDrag,
        options: &IkOptions,
        chain: &[usize],
        pole: Option<Vec3>,
    ) -> Option<IkReadout> {
        self.start(doc, skeleton);
        self.pins.clear();
        self.pins.extend(
            doc.pins
                .iter()
                .copied()
                .filter(|&p| p != drag.bone && p < skeleton.len()),
        );
        let mut effector = Effector::new(drag.bone, drag.target).with_point(drag.point);
        let mut settings = options.settings(chain.len());
        let limb = limb_of(skeleton, drag.bone);
        match exact_limb(skeleton, drag.bone, chain) {
            // Exactly a limb: analytic two-bone IK on the middle and upper joints, the end bone
            // riding rigidly on the middle one (its own joint keeps its coordinates).
            Some(limb) if settings.solver == Solver::Dls => {
                let world_point = self.world[drag.bone].transform_point3(drag.point);
                let point = self.world[limb.middle]
                    .inverse()
                    .transform_point3(world_point);
                effector = Effector::new(limb.middle, drag.target).with_point(point);
                effector.pole = pole;
                settings.solver = Solver::TwoBone;
                settings.chain_length = 2;
            }
            _ => {
                if let (Some(limb), Some(pole)) = (limb, pole)
                    && chain.contains(&limb.upper)
                    && chain.contains(&limb.middle)
                {
                    swivel_to_pole(
                        skeleton,
                        Affine3A::IDENTITY,
                        &mut self.pose,
                        &mut self.world,
                        limb,
                        pole,
                        false,
                    );
                }
            }
        }
        let report = self
            .solver
            .solve(
                skeleton,
                Affine3A::IDENTITY,
                &mut self.pose,
                &[effector],
                &self.pins,
                &settings,
            )
            .ok()?;
        drag.dirty = false;
        Some(IkReadout {
            iterations: report.iterations,
            residual: report.residuals.first().copied().unwrap_or(0.0),
            pin_residual: report.pin_residuals.iter().copied().fold(0.0, f64::max),
            reached: report.reached,
            elapsed: report.elapsed,
            bone: drag.bone,
            chain_joints: chain.len(),
        })
    }

    /// Turns `limb` about its root-to-end line so that its middle joint faces `pole`, the end
    /// bone keeping its world orientation (a pole handle's drag); `self.pose` holds the result.
    /// Returns whether the pose changed.
    pub fn swing(&mut self, doc: &Document, skeleton: &Skeleton, limb: Limb, pole: Vec3) -> bool {
        self.start(doc, skeleton);
        swivel_to_pole(
            skeleton,
            Affine3A::IDENTITY,
            &mut self.pose,
            &mut self.world,
            limb,
            pole,
            true,
        ) && self.pose != doc.pose
    }

    /// `pose` = the document's pose, `world` = its FK on `skeleton` (no allocation once sized).
    fn start(&mut self, doc: &Document, skeleton: &Skeleton) {
        self.pose.clear();
        self.pose.extend_from_slice(&doc.pose);
        fk::forward_into(skeleton, &self.pose, &mut self.world);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fk::world_transforms;
    use crate::model::rigs;

    #[test]
    fn the_target_follows_the_cursor_on_the_view_plane() {
        let skeleton = rigs::humanoid();
        let world = world_transforms(&skeleton, &skeleton.rest_pose());
        let camera = Camera {
            yaw: 0.3,
            pitch: 0.2,
            ..Camera::default()
        };
        let vp = ViewportRect::from_size(Vec2::new(1000.0, 700.0));
        let hand = skeleton.bone_index("hand_l").expect("the rig has hand_l");
        let tail = world[hand].transform_point3(skeleton.bones()[hand].tail);
        let tail_px = camera.world_to_screen(tail, vp).unwrap_or(Vec2::ZERO);
        let press = tail_px + Vec2::new(-12.0, 4.0);
        let mut drag = IkDrag::new(&skeleton, &world, hand, &camera, vp, press);
        assert!(drag.target.distance(tail) < 1e-6);
        drag.follow(&camera, vp, press + Vec2::new(40.0, -25.0));
        let moved_px = camera
            .world_to_screen(drag.target, vp)
            .unwrap_or(Vec2::ZERO);
        assert!(
            moved_px.distance(tail_px + Vec2::new(40.0, -25.0)) < 0.05,
            "{moved_px} vs {tail_px}"
        );
        let depth = |p: Vec3| (p - camera.eye()).dot(camera.forward());
        assert!(
            (depth(drag.target) - depth(tail)).abs() < 1e-4,
            "stays in the view plane"
        );
    }

    #[test]
    fn chain_bones_match_the_solver_chain() {
        let skeleton = rigs::humanoid();
        let hand = skeleton.bone_index("hand_l").expect("the rig has hand_l");
        let mut out = Vec::new();
        let total = chain_bones(
            &skeleton,
            (hand, Vec3::ZERO),
            (ChainLength::Joints(2), 3),
            true,
            &mut out,
        );
        let names: Vec<&str> = out
            .iter()
            .map(|&b| skeleton.bones()[b].name.as_str())
            .collect();
        assert_eq!(names, ["elbow_l", "shoulder_l"]);
        assert_eq!(total, 5, "elbow, shoulder, clavicle, chest, spine");
        let total = chain_bones(
            &skeleton,
            (hand, Vec3::X * 0.09),
            (ChainLength::Whole, 4),
            false,
            &mut out,
        );
        assert_eq!(total, 7);
        assert_eq!(out.len(), 7);
        assert_eq!(out.last(), Some(&0));
    }

    #[test]
    fn chain_lengths_step_between_limb_joints_and_whole() {
        assert_eq!(ChainLength::Limb.resolve(4, 6), 4);
        assert_eq!(ChainLength::Limb.resolve(0, 6), 1);
        assert_eq!(ChainLength::Whole.resolve(4, 6), 6);
        assert_eq!(ChainLength::Joints(9).resolve(4, 6), 6);
        assert_eq!(ChainLength::Limb.stepped(4, 6, 1), ChainLength::Joints(5));
        assert_eq!(ChainLength::Limb.stepped(4, 6, 2), ChainLength::Whole);
        assert_eq!(ChainLength::Whole.stepped(4, 6, -2), ChainLength::Limb);
        assert_eq!(ChainLength::Limb.stepped(4, 6, -9), ChainLength::Joints(1));
    }

    #[test]
    fn a_drag_on_the_shown_scaled_skeleton_reaches_its_target_where_it_is_drawn() {
        let mut doc = Document::new("h", rigs::humanoid());
        let elbow_dof = doc.skeleton.layout().index("elbow_l.angle").unwrap_or(0);
        doc.pose[elbow_dof] = 0.5;
        let b = |n: &str| doc.skeleton.bone_index(n).unwrap_or(0);
        let hand = b("hand_l");
        // What a scale animation shows: the upper arm and forearm stretched.
        let mut scales: Vec<Vec3> = doc.skeleton.bones().iter().map(|b| b.scale).collect();
        scales[b("shoulder_l")] = Vec3::new(1.4, 1.4, 1.4);
        scales[b("elbow_l")] = Vec3::new(1.0, 1.6, 1.0);
        let shown = doc.skeleton.with_scales(&scales).expect("finite scales");
        let world = world_transforms(&shown, &doc.pose);
        let camera = Camera::default();
        let vp = ViewportRect::from_size(Vec2::new(800.0, 600.0));
        let mut drag = IkDrag::new(&shown, &world, hand, &camera, vp, Vec2::ZERO);
        let mut chain = Vec::new();
        chain_bones(
            &shown,
            (hand, drag.point),
            (ChainLength::Limb, drag.limb_joints),
            true,
            &mut chain,
        );
        drag.target += Vec3::new(-0.05, -0.15, 0.05);
        let mut buffers = IkBuffers::default();
        let options = IkOptions::default();
        let readout = buffers
            .solve(&doc, &shown, &mut drag, &options, &chain, None)
            .expect("solves");
        assert!(readout.residual < 1e-3, "{readout:?}");
        let (point, target) = (drag.point, drag.target);
        let grabbed = |skeleton: &Skeleton, pose: &[f64]| {
            world_transforms(skeleton, pose)[hand].transform_point3(point)
        };
        // Where it is drawn (the scaled bones) the grabbed point is on the target ...
        let drawn = grabbed(&shown, &buffers.pose);
        assert!(drawn.distance(target) < 2e-3, "{drawn} vs {target}");
        // ... which the document's unscaled bones would have missed by centimetres.
        let mut unscaled = IkBuffers::default();
        unscaled.solve(&doc, &doc.skeleton, &mut drag, &options, &chain, None);
        let missed = grabbed(&shown, &unscaled.pose).distance(target);
        assert!(missed > 0.02, "{missed}");
    }

    #[test]
    fn an_exact_limb_is_solved_by_two_bone_ik_towards_its_pole() {
        let skeleton = rigs::humanoid();
        let mut doc = Document::new("h", skeleton);
        let b = |n: &str| doc.skeleton.bone_index(n).unwrap_or(0);
        let (hand, foot) = (b("hand_l"), b("foot_l"));
        let elbow_dof = doc.skeleton.layout().index("elbow_l.angle").unwrap_or(0);
        doc.pose[elbow_dof] = 0.5;
        let world = world_transforms(&doc.skeleton, &doc.pose);
        let camera = Camera::default();
        let vp = ViewportRect::from_size(Vec2::new(800.0, 600.0));
        let mut chain = Vec::new();
        // A leg's default chain is exactly its limb (foot, knee, thigh).
        let leg = IkDrag::new(&doc.skeleton, &world, foot, &camera, vp, Vec2::ZERO);
        chain_bones(
            &doc.skeleton,
            (foot, leg.point),
            (ChainLength::Limb, leg.limb_joints),
            true,
            &mut chain,
        );
        assert_eq!(chain, [foot, b("knee_l"), b("thigh_l")]);
        assert!(exact_limb(&doc.skeleton, foot, &chain).is_some());
        // An arm's is one joint longer (the clavicle); three joints make it exact.
        let mut drag = IkDrag::new(&doc.skeleton, &world, hand, &camera, vp, Vec2::ZERO);
        chain_bones(
            &doc.skeleton,
            (hand, drag.point),
            (ChainLength::Limb, drag.limb_joints),
            true,
            &mut chain,
        );
        assert_eq!(chain.len(), 4);
        assert!(exact_limb(&doc.skeleton, hand, &chain).is_none());
        chain.truncate(3);
        let limb = exact_limb(&doc.skeleton, hand, &chain).expect("hand, elbow, shoulder");
        let shoulder = Vec3::from(world[limb.upper].translation);
        drag.target += Vec3::new(-0.05, -0.15, 0.05);
        let pole = shoulder + Vec3::new(0.2, -0.4, -0.3);
        let mut buffers = IkBuffers::default();
        let readout = buffers
            .solve(
                &doc,
                &doc.skeleton,
                &mut drag,
                &IkOptions::default(),
                &chain,
                Some(pole),
            )
            .expect("solves");
        assert!(readout.residual < 1e-3, "{readout:?}");
        let after = world_transforms(&doc.skeleton, &buffers.pose);
        let clavicle = doc.skeleton.layout().bone_dofs(b("clavicle_l"));
        assert_eq!(
            buffers.pose[clavicle.clone()],
            doc.pose[clavicle],
            "only the limb moves"
        );
        let hand_dofs = doc.skeleton.layout().bone_dofs(hand);
        assert_eq!(
            buffers.pose[hand_dofs.clone()],
            doc.pose[hand_dofs],
            "the hand rides along"
        );
        let [root, middle, end] = crate::model::ik::limb::limb_points(&after, limb);
        let line = (end - root).normalize();
        let perp = |v: Vec3| v - line * line.dot(v);
        assert!(
            perp(middle - root).dot(perp(pole - root)) > 0.0,
            "the elbow faces the pole"
        );
    }

    #[test]
    fn a_solve_moves_the_hand_to_a_reachable_target_and_holds_pins() {
        let skeleton = rigs::humanoid();
        let mut doc = Document::new("h", skeleton);
        let foot = doc
            .skeleton
            .bone_index("foot_l")
            .expect("the rig has foot_l");
        doc.pins.push(foot);
        let world = world_transforms(&doc.skeleton, &doc.pose);
        let hand = doc
            .skeleton
            .bone_index("hand_l")
            .expect("the rig has hand_l");
        let camera = Camera::default();
        let vp = ViewportRect::from_size(Vec2::new(800.0, 600.0));
        let mut drag = IkDrag::new(
            &doc.skeleton,
            &world,
            hand,
            &camera,
            vp,
            Vec2::new(400.0, 300.0),
        );
        drag.target += Vec3::new(-0.1, 0.15, 0.1);
        let options = IkOptions {
            lock_root: false,
            ..IkOptions::default()
        };
        let mut buffers = IkBuffers::default();
        let mut chain = Vec::new();
        chain_bones(
            &doc.skeleton,
            (hand, drag.point),
            (ChainLength::Whole, drag.limb_joints),
            false,
            &mut chain,
        );
        let readout = buffers
            .solve(&doc, &doc.skeleton, &mut drag, &options, &chain, None)
            .expect("solves");
        let after = world_transforms(&doc.skeleton, &buffers.pose);
        let reached = after[hand].transform_point3(drag.point);
        assert!(
            reached.distance(drag.target) < 1e-3,
            "residual {}",
            readout.residual
        );
        assert!(
            Vec3::from(after[foot].translation).distance(Vec3::from(world[foot].translation))
                < 2e-3
        );
    }
}
