//! IK dragging in the viewport (Blender's auto-IK): the grabbed bone's end becomes an effector
//! whose target moves in the view plane through it, following the cursor; the solver runs every
//! frame warm-started from the current pose, holding the document's pins; the wheel changes the
//! chain length while dragging.

use std::time::Duration;

use glam::{Affine3A, Vec2, Vec3};
use serde::{Deserialize, Serialize};

use super::pick::is_point_bone;
use crate::app::camera::{Camera, ViewportRect};
use crate::model::document::Document;
use crate::model::ik::{Effector, IkSettings, IkSolver, Solver, push_chain};
use crate::model::skeleton::Skeleton;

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
    /// Joints taking part, counted from the dragged bone up (0 = up to the root).
    pub chain_length: usize,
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
            chain_length: d.chain_length,
            lock_root: d.lock_root,
        }
    }
}

impl IkOptions {
    /// The chosen solver (DLS when the stored name is unknown).
    pub fn solver(&self) -> Solver {
        Solver::parse(&self.solver).unwrap_or_default()
    }

    /// The solver settings for an interactive drag (no restarts, so frames stay continuous).
    pub fn settings(&self) -> IkSettings {
        IkSettings {
            solver: self.solver(),
            tolerance: self.tolerance.filter(|t| t.is_finite() && *t > 0.0),
            max_iterations: self.max_iterations.max(1),
            damping: if self.damping.is_finite() {
                self.damping.max(0.0)
            } else {
                IkSettings::default().damping
            },
            chain_length: self.chain_length,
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

/// `out` = the bones whose joints take part in moving `point` on `bone`, as the solver chooses
/// them ([`push_chain`]); returns how many joints the whole chain up to the root has.
pub fn chain_bones(
    skeleton: &Skeleton,
    bone: usize,
    point: Vec3,
    chain_length: usize,
    lock_root: bool,
    out: &mut Vec<usize>,
) -> usize {
    out.clear();
    push_chain(skeleton, bone, point, chain_length, lock_root, out)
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
}

impl IkBuffers {
    /// Solves `drag` from the document's current pose; on success `self.pose` holds the new pose
    /// and the read-out is returned. Errors leave the pose untouched and return `None`.
    pub fn solve(
        &mut self,
        doc: &Document,
        drag: &mut IkDrag,
        options: &IkOptions,
        chain_joints: usize,
    ) -> Option<IkReadout> {
        self.pose.clear();
        self.pose.extend_from_slice(&doc.pose);
        self.pins.clear();
        self.pins.extend(
            doc.pins
                .iter()
                .copied()
                .filter(|&p| p != drag.bone && p < doc.skeleton.len()),
        );
        let effector = Effector::new(drag.bone, drag.target).with_point(drag.point);
        let settings = options.settings();
        let report = self
            .solver
            .solve(
                &doc.skeleton,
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
            chain_joints,
        })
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
        let total = chain_bones(&skeleton, hand, Vec3::ZERO, 2, true, &mut out);
        let names: Vec<&str> = out
            .iter()
            .map(|&b| skeleton.bones()[b].name.as_str())
            .collect();
        assert_eq!(names, ["elbow_l", "shoulder_l"]);
        assert_eq!(total, 5, "elbow, shoulder, clavicle, chest, spine");
        let total = chain_bones(&skeleton, hand, Vec3::X * 0.09, 0, false, &mut out);
        assert_eq!(total, 7);
        assert_eq!(out.len(), 7);
        assert_eq!(out.last(), Some(&0));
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
        let readout = buffers.solve(&doc, &mut drag, &options, 7).expect("solves");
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
