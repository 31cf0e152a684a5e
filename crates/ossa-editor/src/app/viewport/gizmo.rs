//! The joint gizmo of the selected bone: rings and a trackball for ball joints (rings in the joint
//! frame, plus a screen-facing ring), one ring for a hinge, an arrow along a slider's rail, and
//! for a free root three translation arrows as well.
//!
//! A drag is computed from the whole cursor motion since the press (not frame by frame), so it is
//! exact and reversible: rings turn by the drag along the ring's screen tangent at the grabbed
//! point (one radian per ring radius of motion), the trackball about the axis perpendicular to the
//! drag, arrows by the drag projected on the arrow's screen direction. The new rotation is
//! composed as a quaternion and written back into the joint's chart nearest to the current
//! coordinates, then limited with [`Joint::enforce_limits`] when limits are enforced.

use glam::{Affine3A, DVec3, Quat, Vec2, Vec3};

use super::frames::{world_from_joint, world_from_parent};
use crate::app::camera::{Camera, ViewportRect};
use crate::app::render::vertex::Rgba;
use crate::app::render::{SceneDraw, palette};
use crate::model::joint::{Joint, MAX_JOINT_DOFS};
use crate::model::posing;
use crate::model::skeleton::Skeleton;

/// Ring radius on screen, points.
pub const RING_RADIUS_PX: f32 = 90.0;
/// How close (points) the cursor must be to a ring or arrow to grab it.
pub const HANDLE_TOLERANCE_PX: f32 = 9.0;
/// The screen-facing ring's radius relative to the axis rings.
const VIEW_RING_SCALE: f32 = 1.18;
/// Where translation arrows start and end, relative to the ring radius.
const ARROW_SPAN: (f32, f32) = (1.3, 1.9);
/// Points per ring for hit testing.
const RING_SAMPLES: usize = 48;
/// The trackball / view ring color.
const VIEW_RING: Rgba = [0.9, 0.9, 0.9, 0.85];
/// Highlight of a hovered or dragged handle.
const ACTIVE: Rgba = [1.0, 0.95, 0.55, 1.0];

/// A part of the gizmo that can be dragged.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Handle {
    /// Rotation ring `i` (about the joint frame's axis `i`; a hinge's single ring is `Ring(0)`).
    Ring(usize),
    /// The screen-facing ring: rotation about the view direction.
    ViewRing,
    /// Inside the rings: free rotation.
    Trackball,
    /// Translation arrow `i` (free joint: parent axis `i`; slider: `Arrow(0)` along the rail).
    Arrow(usize),
}

/// Where the gizmo of one bone is this frame and what it offers.
#[derive(Clone, Debug, PartialEq)]
pub struct Gizmo {
    /// The bone whose joint it moves.
    pub bone: usize,
    /// The joint center, world meters.
    pub center: Vec3,
    /// Ring radius, world meters.
    pub radius: f32,
    /// World unit axes of the rings (`ring_count` used).
    pub rings: [Vec3; 3],
    /// Number of rings (3 ball/free, 1 hinge, 0 otherwise).
    pub ring_count: usize,
    /// Whether the view ring and the trackball are offered (ball and free joints).
    pub free_rotation: bool,
    /// World unit directions of the translation arrows (`arrow_count` used).
    pub arrows: [Vec3; 3],
    /// World meters per unit of the arrow's coordinate.
    pub arrow_scale: [f32; 3],
    /// Number of arrows (3 free, 1 slider, 0 otherwise).
    pub arrow_count: usize,
    /// World rotation of the joint frame (turns joint-frame axes into world axes).
    pub joint_rotation: Quat,
}

/// One gizmo drag in progress.
#[derive(Clone, Debug, PartialEq)]
pub struct GizmoDrag {
    /// The gizmo as it was at the press.
    pub gizmo: Gizmo,
    /// The handle grabbed.
    pub handle: Handle,
    /// Cursor position at the press, points.
    pub start_cursor: Vec2,
    /// The grabbed point on a ring (world), for the screen tangent.
    pub grab_point: Vec3,
    /// The joint's coordinates at the press.
    pub start_coords: [f64; MAX_JOINT_DOFS],
}

/// The gizmo of `bone` at the pose `q`, or `None` for a fixed joint.
pub fn layout(
    skeleton: &Skeleton,
    world_from_bone: &[Affine3A],
    q: &[f64],
    bone: usize,
    camera: &Camera,
    viewport: ViewportRect,
) -> Option<Gizmo> {
    let b = skeleton.bones().get(bone)?;
    let joint_frame = world_from_joint(skeleton, world_from_bone, q, bone);
    let (_, joint_rotation, center) = joint_frame.to_scale_rotation_translation();
    let radius = RING_RADIUS_PX * camera.world_per_pixel(center, viewport.size.y);
    let mut g = Gizmo {
        bone,
        center,
        radius,
        rings: [Vec3::X, Vec3::Y, Vec3::Z].map(|a| joint_rotation * a),
        ring_count: 0,
        free_rotation: false,
        arrows: [Vec3::X; 3],
        arrow_scale: [1.0; 3],
        arrow_count: 0,
        joint_rotation,
    };
    let parent = world_from_parent(skeleton, world_from_bone, bone);
    match &b.joint {
        Joint::Fixed => return None,
        Joint::Ball { .. } => {
            g.ring_count = 3;
            g.free_rotation = true;
        }
        Joint::Free { .. } => {
            g.ring_count = 3;
            g.free_rotation = true;
            g.arrow_count = 3;
            for (i, axis) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
                let w = parent.transform_vector3(axis);
                g.arrows[i] = w.normalize_or(axis);
                g.arrow_scale[i] = w.length().max(1e-9);
            }
        }
        Joint::Hinge { axis, .. } => {
            g.ring_count = 1;
            g.rings[0] =
                (joint_rotation * Vec3::from(axis.map(|a| a as f32))).normalize_or(Vec3::Y);
        }
        Joint::Slider { axis, .. } => {
            let w = parent.transform_vector3(Vec3::from(axis.map(|a| a as f32)));
            g.arrow_count = 1;
            g.arrows[0] = w.normalize_or(Vec3::X);
            g.arrow_scale[0] = w.length().max(1e-9);
        }
    }
    Some(g)
}

impl Gizmo {
    /// The world point of ring `axis` at `angle` (radians from an arbitrary in-plane start).
    fn ring_point(&self, axis: Vec3, radius: f32, angle: f32) -> Vec3 {
        let u = super::frames::any_perpendicular(axis);
        let v = axis.cross(u);
        self.center + radius * (u * angle.cos() + v * angle.sin())
    }

    /// Start and end of arrow `i`, world.
    fn arrow_ends(&self, i: usize) -> (Vec3, Vec3) {
        let d = self.arrows[i];
        (
            self.center + d * self.radius * ARROW_SPAN.0,
            self.center + d * self.radius * ARROW_SPAN.1,
        )
    }

    /// The handle under `cursor` and the grabbed world point, if any.
    pub fn hit(
        &self,
        camera: &Camera,
        viewport: ViewportRect,
        cursor: Vec2,
    ) -> Option<(Handle, Vec3)> {
        // The nearest handle on screen wins; within TIE_PX the front half of a ring is preferred.
        const TIE_PX: f32 = 0.5;
        let mut best: Option<(f32, Handle, Vec3)> = None;
        let mut consider = |cost: f32, handle: Handle, point: Vec3| {
            if cost <= HANDLE_TOLERANCE_PX && best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, handle, point));
            }
        };
        let center_depth = (self.center - camera.eye()).dot(camera.forward());
        for i in 0..self.ring_count {
            if let Some((d, p)) =
                self.ring_distance(camera, viewport, self.rings[i], self.radius, cursor)
            {
                // Prefer the front half of a ring where rings cross.
                let behind =
                    (p - camera.eye()).dot(camera.forward()) > center_depth + 1e-4 * self.radius;
                consider(d + if behind { TIE_PX } else { 0.0 }, Handle::Ring(i), p);
            }
        }
        if self.free_rotation
            && let Some((d, p)) = self.ring_distance(
                camera,
                viewport,
                camera.back(),
                self.radius * VIEW_RING_SCALE,
                cursor,
            )
        {
            consider(d, Handle::ViewRing, p);
        }
        for i in 0..self.arrow_count {
            let (a, b) = self.arrow_ends(i);
            if let (Some(pa), Some(pb)) = (
                camera.world_to_screen(a, viewport),
                camera.world_to_screen(b, viewport),
            ) {
                let t = super::pick::closest_fraction(pa, pb, cursor);
                consider(
                    cursor.distance(pa.lerp(pb, t)),
                    Handle::Arrow(i),
                    a.lerp(b, t),
                );
            }
        }
        if let Some((_, handle, point)) = best {
            return Some((handle, point));
        }
        let center_px = camera.world_to_screen(self.center, viewport)?;
        let radius_px = self.radius
            / camera
                .world_per_pixel(self.center, viewport.size.y)
                .max(f32::MIN_POSITIVE);
        (self.free_rotation && cursor.distance(center_px) < radius_px)
            .then_some((Handle::Trackball, self.center))
    }

    /// Screen distance from `cursor` to the ring about `axis` and the nearest ring point.
    fn ring_distance(
        &self,
        camera: &Camera,
        viewport: ViewportRect,
        axis: Vec3,
        radius: f32,
        cursor: Vec2,
    ) -> Option<(f32, Vec3)> {
        let mut best: Option<(f32, Vec3)> = None;
        let mut previous: Option<(Vec2, Vec3)> = None;
        for k in 0..=RING_SAMPLES {
            let p = self.ring_point(
                axis,
                radius,
                k as f32 / RING_SAMPLES as f32 * std::f32::consts::TAU,
            );
            let Some(s) = camera.world_to_screen(p, viewport) else {
                previous = None;
                continue;
            };
            if let Some((ps, pw)) = previous {
                let t = super::pick::closest_fraction(ps, s, cursor);
                let d = cursor.distance(ps.lerp(s, t));
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, pw.lerp(p, t)));
                }
            }
            previous = Some((s, p));
        }
        best
    }

    /// Appends the gizmo to the overlay lists; `active` is hovered or dragged.
    pub fn draw(&self, scene: &mut SceneDraw, camera: &Camera, active: Option<Handle>) {
        let colors = [palette::AXIS_X, palette::AXIS_Y, palette::AXIS_Z];
        let lines = &mut scene.overlay_lines;
        let pick_color =
            |handle: Handle, base: Rgba| if active == Some(handle) { ACTIVE } else { base };
        let width = |handle: Handle| if active == Some(handle) { 4.0 } else { 2.5 };
        for (i, &color) in colors.iter().enumerate().take(self.ring_count) {
            let base = if self.ring_count == 1 {
                hinge_color(self.rings[0], self.joint_rotation)
            } else {
                color
            };
            lines.front_circle(
                (self.center, self.rings[i], self.radius),
                pick_color(Handle::Ring(i), base),
                width(Handle::Ring(i)),
                camera.forward(),
            );
        }
        if self.free_rotation {
            let view = camera.back();
            lines.circle(
                self.center,
                view,
                self.radius * VIEW_RING_SCALE,
                pick_color(Handle::ViewRing, VIEW_RING),
                width(Handle::ViewRing),
            );
            let trackball = if active == Some(Handle::Trackball) {
                [1.0, 1.0, 1.0, 0.35]
            } else {
                [1.0, 1.0, 1.0, 0.12]
            };
            lines.circle(self.center, view, self.radius, trackball, 1.0);
        }
        for (i, &color) in colors.iter().enumerate().take(self.arrow_count) {
            let (a, b) = self.arrow_ends(i);
            let base = if self.arrow_count == 1 {
                super::draw_bones::JOINT_AXIS
            } else {
                color
            };
            let color = pick_color(Handle::Arrow(i), base);
            lines.wide_line(a, b, color, width(Handle::Arrow(i)));
            scene.overlay_solids.cone(
                b,
                b + self.arrows[i] * self.radius * 0.22,
                self.radius * 0.07,
                color,
            );
        }
    }
}

/// A hinge ring's color: the color of the joint-frame axis it is closest to.
fn hinge_color(axis_world: Vec3, joint_rotation: Quat) -> Rgba {
    let local = (joint_rotation.inverse() * axis_world).abs();
    if local.x >= local.y && local.x >= local.z {
        palette::AXIS_X
    } else if local.y >= local.z {
        palette::AXIS_Y
    } else {
        palette::AXIS_Z
    }
}

impl GizmoDrag {
    /// Starts dragging `handle` grabbed at `grab_point` with the joint at `coords`.
    pub fn new(
        gizmo: Gizmo,
        handle: Handle,
        grab_point: Vec3,
        start_cursor: Vec2,
        coords: &[f64],
    ) -> GizmoDrag {
        let mut start_coords = [0.0; MAX_JOINT_DOFS];
        let n = coords.len().min(MAX_JOINT_DOFS);
        start_coords[..n].copy_from_slice(&coords[..n]);
        GizmoDrag {
            gizmo,
            handle,
            start_cursor,
            grab_point,
            start_coords,
        }
    }

    /// The world rotation (axis, angle) a ring, view ring or trackball drag to `cursor` asks for,
    /// or `None` for an arrow.
    pub fn world_rotation(
        &self,
        camera: &Camera,
        viewport: ViewportRect,
        cursor: Vec2,
    ) -> Option<(Vec3, f32)> {
        let drag = cursor - self.start_cursor;
        let g = &self.gizmo;
        let radius_px = (g.radius
            / camera
                .world_per_pixel(g.center, viewport.size.y)
                .max(f32::MIN_POSITIVE))
        .max(1.0);
        let ring = |axis: Vec3| {
            let tangent_world =
                axis.cross(self.grab_point - g.center).normalize_or_zero() * g.radius * 0.05;
            let a = camera.world_to_screen(self.grab_point, viewport);
            let b = camera.world_to_screen(self.grab_point + tangent_world, viewport);
            let tangent = match (a, b) {
                (Some(a), Some(b)) if (b - a).length() > 1e-3 => (b - a).normalize(),
                _ => {
                    // Edge-on at the grab point: turn like a wheel seen from the front.
                    let c = camera
                        .world_to_screen(g.center, viewport)
                        .unwrap_or(self.start_cursor);
                    let r = (self.start_cursor - c).normalize_or(Vec2::X);
                    let facing = if axis.dot(camera.back()) >= 0.0 {
                        1.0
                    } else {
                        -1.0
                    };
                    Vec2::new(r.y, -r.x) * facing
                }
            };
            (axis, drag.dot(tangent) / radius_px)
        };
        match self.handle {
            Handle::Ring(i) => Some(ring(g.rings[i])),
            Handle::ViewRing => Some(ring(camera.back())),
            Handle::Trackball => {
                let world_drag = camera.right() * drag.x - camera.up() * drag.y;
                let axis = camera.back().cross(world_drag).normalize_or_zero();
                (axis != Vec3::ZERO).then_some((axis, drag.length() / radius_px))
            }
            Handle::Arrow(_) => None,
        }
    }

    /// World meters an arrow drag to `cursor` moves along the arrow (`None` for rotations): the
    /// change of the point of the arrow's line nearest to the cursor's ray since the press, or,
    /// when the arrow points along the view, the drag projected on its screen direction.
    pub fn translation(
        &self,
        camera: &Camera,
        viewport: ViewportRect,
        cursor: Vec2,
    ) -> Option<f32> {
        let Handle::Arrow(i) = self.handle else {
            return None;
        };
        let g = &self.gizmo;
        let axis = g.arrows[i];
        let along = |screen: Vec2| {
            let (origin, dir) = camera.ray(screen, viewport);
            let b = axis.dot(dir);
            let denom = 1.0 - b * b;
            let w = self.grab_point - origin;
            (denom > 1e-3).then(|| (b * dir.dot(w) - axis.dot(w)) / denom)
        };
        if let (Some(now), Some(start)) = (along(cursor), along(self.start_cursor)) {
            return Some(now - start);
        }
        let a = camera.world_to_screen(g.center, viewport)?;
        let b = camera.world_to_screen(g.center + axis * g.radius, viewport)?;
        let s = b - a;
        let len2 = s.length_squared();
        (len2 > 1e-6).then(|| (cursor - self.start_cursor).dot(s) / len2 * g.radius)
    }

    /// Writes the joint coordinates for the cursor at `cursor` into `coords` (the bone's slice of
    /// the pose, holding the current values, which are the reference for the chart); limits are
    /// applied when `enforce_limits`. Returns false when the drag asks for nothing.
    pub fn apply(
        &self,
        joint: &Joint,
        camera: &Camera,
        viewport: ViewportRect,
        cursor: Vec2,
        enforce_limits: bool,
        coords: &mut [f64],
    ) -> bool {
        let n = coords.len().min(MAX_JOINT_DOFS);
        let start = &self.start_coords[..n];
        if let Some((axis_world, angle)) = self.world_rotation(camera, viewport, cursor) {
            let axis_joint = (self.gizmo.joint_rotation.inverse() * axis_world)
                .as_dvec3()
                .normalize_or(DVec3::X);
            posing::rotate_joint(
                joint,
                start,
                (axis_joint, f64::from(angle)),
                enforce_limits,
                coords,
            )
        } else if let (Some(meters), Handle::Arrow(i)) =
            (self.translation(camera, viewport, cursor), self.handle)
        {
            let amount = f64::from(meters / self.gizmo.arrow_scale[i]);
            let delta = match joint {
                Joint::Slider { axis, .. } => DVec3::from(*axis) * amount,
                _ => DVec3::AXES[i.min(2)] * amount,
            };
            posing::translate_joint(joint, start, delta, enforce_limits, coords)
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fk::world_transforms;
    use crate::model::rigs;

    fn setup() -> (Skeleton, Vec<f64>, Vec<Affine3A>, Camera, ViewportRect) {
        let skeleton = rigs::humanoid();
        let q = skeleton.rest_pose();
        let world = world_transforms(&skeleton, &q);
        let camera = Camera {
            target: Vec3::new(0.0, 1.2, 0.0),
            yaw: 0.4,
            pitch: 0.3,
            distance: 3.0,
            ..Camera::default()
        };
        (
            skeleton,
            q,
            world,
            camera,
            ViewportRect::from_size(Vec2::new(900.0, 700.0)),
        )
    }

    #[test]
    fn a_ring_drag_turns_the_joint_about_that_ring_axis() {
        let (skeleton, q, world, camera, vp) = setup();
        let shoulder = skeleton
            .bone_index("shoulder_l")
            .expect("the rig has shoulder_l");
        let g =
            layout(&skeleton, &world, &q, shoulder, &camera, vp).expect("ball joint has a gizmo");
        assert_eq!((g.ring_count, g.arrow_count, g.free_rotation), (3, 0, true));
        for ring in 0..3 {
            // Grab the ring halfway between the other two rings, on the side facing the camera,
            // and drag along its tangent.
            let axis = g.rings[ring];
            let between = (g.rings[(ring + 1) % 3] + g.rings[(ring + 2) % 3]).normalize();
            let between = if between.dot(camera.back()) < 0.0 {
                -between
            } else {
                between
            };
            let grab = g.center + g.radius * between;
            let grab_px = camera.world_to_screen(grab, vp).unwrap_or(Vec2::ZERO);
            let (handle, point) = g.hit(&camera, vp, grab_px).expect("grabbed");
            assert_eq!(handle, Handle::Ring(ring));
            let r = skeleton.layout().bone_dofs(shoulder);
            let drag = GizmoDrag::new(g.clone(), handle, point, grab_px, &q[r.clone()]);
            let tip = point + axis.cross(point - g.center).normalize() * g.radius * 0.05;
            let dir = (camera.world_to_screen(tip, vp).unwrap_or(Vec2::ZERO) - grab_px).normalize();
            let mut coords = q[r.clone()].to_vec();
            let joint = &skeleton.bones()[shoulder].joint;
            assert!(drag.apply(joint, &camera, vp, grab_px + dir * 20.0, false, &mut coords));
            let before = joint.rotation(&q[r.clone()]);
            let after = joint.rotation(&coords);
            let (turn_axis, angle) = (after * before.inverse()).to_axis_angle();
            let expected = 20.0 / RING_RADIUS_PX;
            assert!(
                (angle as f32 - expected).abs() < 0.02,
                "ring {ring}: angle {angle} vs {expected}"
            );
            let local = g.joint_rotation.inverse() * axis;
            assert!(
                turn_axis.as_vec3().dot(local) > 0.999,
                "ring {ring}: axis {turn_axis:?} vs {local:?}"
            );
            // A long drag stays within the joint's limits.
            assert!(drag.apply(
                joint,
                &camera,
                vp,
                grab_px + dir * 2000.0,
                true,
                &mut coords
            ));
            assert!(joint.within_limits(&coords, 1e-9), "{coords:?}");
        }
    }

    #[test]
    fn arrows_move_a_free_root_along_the_world_axes() {
        let (skeleton, q, world, camera, vp) = setup();
        let g = layout(&skeleton, &world, &q, 0, &camera, vp).expect("root gizmo");
        assert_eq!(g.arrow_count, 3);
        let (a, b) = g.arrow_ends(1);
        let mid = camera
            .world_to_screen(a.lerp(b, 0.5), vp)
            .unwrap_or(Vec2::ZERO);
        let (handle, point) = g.hit(&camera, vp, mid).expect("arrow grabbed");
        assert_eq!(handle, Handle::Arrow(1));
        let r = skeleton.layout().bone_dofs(0);
        let drag = GizmoDrag::new(g.clone(), handle, point, mid, &q[r.clone()]);
        // Move the cursor to where the point 0.1 m higher projects: the root rises 0.1 m.
        let target = camera
            .world_to_screen(a.lerp(b, 0.5) + Vec3::Y * 0.1, vp)
            .unwrap_or(Vec2::ZERO);
        let mut coords = q[r.clone()].to_vec();
        assert!(drag.apply(
            &skeleton.bones()[0].joint,
            &camera,
            vp,
            target,
            true,
            &mut coords
        ));
        assert!(
            (coords[1] - q[r.start + 1] - 0.1).abs() < 1e-4,
            "{coords:?}"
        );
        assert!((coords[0] - q[r.start]).abs() < 1e-9 && (coords[2] - q[r.start + 2]).abs() < 1e-9);
    }

    #[test]
    fn a_hinge_has_one_ring_and_respects_its_range() {
        let (skeleton, q, world, camera, vp) = setup();
        let knee = skeleton.bone_index("knee_l").expect("the rig has knee_l");
        let g = layout(&skeleton, &world, &q, knee, &camera, vp).expect("hinge gizmo");
        assert_eq!((g.ring_count, g.free_rotation), (1, false));
        let axis = g.rings[0];
        let grab = g.center + g.radius * axis.cross(camera.forward()).normalize();
        let grab_px = camera.world_to_screen(grab, vp).unwrap_or(Vec2::ZERO);
        let (handle, point) = g.hit(&camera, vp, grab_px).expect("ring grabbed");
        let r = skeleton.layout().bone_dofs(knee);
        let drag = GizmoDrag::new(g, handle, point, grab_px, &q[r.clone()]);
        let joint = &skeleton.bones()[knee].joint;
        for far in [-3000.0, 3000.0] {
            let mut coords = q[r.clone()].to_vec();
            drag.apply(
                joint,
                &camera,
                vp,
                grab_px + Vec2::new(far, far * 0.5),
                true,
                &mut coords,
            );
            assert!(
                coords[0] >= -1e-12 && coords[0] <= 150f64.to_radians() + 1e-12,
                "{coords:?}"
            );
        }
    }

    #[test]
    fn where_rings_overlap_the_nearest_on_screen_is_grabbed() {
        let (skeleton, q, world, camera, vp) = setup();
        let shoulder = skeleton.bone_index("shoulder_l").unwrap_or(0);
        let g = layout(&skeleton, &world, &q, shoulder, &camera, vp).expect("ball gizmo");
        let center = camera.world_to_screen(g.center, vp).unwrap_or(Vec2::ZERO);
        let r = RING_RADIUS_PX * VIEW_RING_SCALE + HANDLE_TOLERANCE_PX;
        let mut checked = 0;
        for i in 0..=80 {
            for j in 0..=80 {
                let cursor = center + Vec2::new(i as f32, j as f32) / 40.0 * r - Vec2::splat(r);
                let mut distances: Vec<(f32, Handle)> = (0..g.ring_count)
                    .filter_map(|k| {
                        let (d, _) = g.ring_distance(&camera, vp, g.rings[k], g.radius, cursor)?;
                        Some((d, Handle::Ring(k)))
                    })
                    .collect();
                if let Some((d, _)) = g.ring_distance(
                    &camera,
                    vp,
                    camera.back(),
                    g.radius * VIEW_RING_SCALE,
                    cursor,
                ) {
                    distances.push((d, Handle::ViewRing));
                }
                distances.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (nearest, handle) = distances[0];
                if nearest > HANDLE_TOLERANCE_PX - 0.6 || distances[1].0 - nearest < 0.6 {
                    continue;
                }
                checked += 1;
                let picked = g.hit(&camera, vp, cursor).map(|(h, _)| h);
                assert_eq!(picked, Some(handle), "at {cursor}: distances {distances:?}");
            }
        }
        assert!(checked > 300, "{checked} cursor positions near the rings");
    }
}
