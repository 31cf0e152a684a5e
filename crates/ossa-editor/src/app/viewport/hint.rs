//! "Which slider raises the arm?": while a coordinate's row is hovered or its slider dragged,
//! the viewport shows on that coordinate's bone the ring it turns (the world axis about which a
//! change of the coordinate rotates the bone) or the arrow it moves along, and its value
//! ("elbow_l.angle 42.0°"); the same read-out follows a gizmo drag.

use std::fmt::Write as _;

use glam::{Affine3A, Vec3};

use super::gizmo::{self, Gizmo, GizmoDrag, Handle};
use crate::app::camera::{Camera, ViewportRect};
use crate::app::render::SceneDraw;
use crate::app::render::vertex::Rgba;
use crate::model::document::Document;
use crate::model::joint::{DofKind, Joint, MAX_JOINT_DOFS};
use crate::model::skeleton::Skeleton;

/// The highlight color.
const HIGHLIGHT: Rgba = [1.0, 0.95, 0.55, 1.0];

/// What a coordinate does to its bone.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Motion {
    /// Turns the bone about this world unit axis through the joint.
    Ring(Vec3),
    /// Moves the bone along this world unit direction.
    Arrow(Vec3),
}

/// The highlight of one coordinate on its bone.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CoordinateHint {
    /// The coordinate (index in q).
    pub dof: usize,
    /// Its bone.
    pub bone: usize,
    /// The joint center, world meters.
    pub center: Vec3,
    /// The ring radius (the gizmo's), world meters.
    pub radius: f32,
    /// The ring or arrow.
    pub motion: Motion,
    /// The handle of the bone's gizmo that does the same, when it has one.
    pub handle: Option<Handle>,
}

/// The hint of coordinate `dof` at the pose `q` (`None` for a quaternion component or a fixed
/// joint).
pub fn coordinate_hint(
    skeleton: &Skeleton,
    world_from_bone: &[Affine3A],
    q: &[f64],
    dof: usize,
    (camera, viewport): (&Camera, ViewportRect),
) -> Option<CoordinateHint> {
    let info = skeleton.layout().dofs().get(dof)?;
    let bone = info.bone;
    let g = gizmo::layout(skeleton, world_from_bone, q, bone, camera, viewport)?;
    let range = skeleton.layout().bone_dofs(bone);
    let i = dof - range.start;
    let joint = &skeleton.bones()[bone].joint;
    let motion = match (info.kind, joint) {
        (DofKind::QuaternionComponent, _) => return None,
        (DofKind::Translation, Joint::Free { .. } | Joint::Slider { .. }) => {
            Motion::Arrow(*g.arrows.get(i)?)
        }
        (DofKind::Translation, _) => return None,
        _ => Motion::Ring(turn_axis(&g, joint, &q[range], i)?),
    };
    let handle = match motion {
        Motion::Arrow(_) => Some(Handle::Arrow(i)),
        Motion::Ring(axis) => (0..g.ring_count)
            .find(|&r| g.rings[r].dot(axis).abs() > 0.9995)
            .map(Handle::Ring),
    };
    Some(CoordinateHint {
        dof,
        bone,
        center: g.center,
        radius: g.radius,
        motion,
        handle,
    })
}

/// The world axis about which a small increase of coordinate `i` of `coords` turns the joint.
fn turn_axis(g: &Gizmo, joint: &Joint, coords: &[f64], i: usize) -> Option<Vec3> {
    const H: f64 = 1e-5;
    let n = coords.len().min(MAX_JOINT_DOFS);
    let mut moved = [0.0; MAX_JOINT_DOFS];
    moved[..n].copy_from_slice(&coords[..n]);
    *moved.get_mut(i)? += H;
    let turn = joint.rotation(&moved[..n]) * joint.rotation(coords).inverse();
    let (axis, angle) = turn.to_axis_angle();
    (angle.abs() > H * 1e-3).then(|| (g.joint_rotation * axis.as_vec3()).normalize_or(Vec3::Y))
}

impl CoordinateHint {
    /// Appends the highlighted ring or arrow.
    pub fn draw(&self, scene: &mut SceneDraw, camera: &Camera) {
        match self.motion {
            Motion::Ring(axis) => scene.overlay_lines.front_circle(
                (self.center, axis, self.radius),
                HIGHLIGHT,
                4.5,
                camera.forward(),
            ),
            Motion::Arrow(d) => {
                let (a, b) = (
                    self.center + d * self.radius * 1.3,
                    self.center + d * self.radius * 1.9,
                );
                scene.overlay_lines.wide_line(a, b, HIGHLIGHT, 4.5);
                scene.overlay_solids.cone(
                    b,
                    b + d * self.radius * 0.22,
                    self.radius * 0.07,
                    HIGHLIGHT,
                );
            }
        }
    }

    /// Where its read-out goes: above the ring, world meters.
    pub fn label_anchor(&self, camera: &Camera) -> Vec3 {
        self.center + camera.up() * self.radius * 1.3
    }
}

/// Writes "elbow_l.angle 42.0°" (or "hip.ty 0.950 m") for coordinate `dof` of `doc` into `out`.
pub fn coordinate_text(doc: &Document, dof: usize, out: &mut String) {
    out.clear();
    let (Some(info), Some(&value)) = (doc.skeleton.layout().dofs().get(dof), doc.pose.get(dof))
    else {
        return;
    };
    let _ = match info.kind {
        DofKind::Angle | DofKind::RotationVectorComponent => {
            write!(out, "{} {:.1}°", info.name, value.to_degrees())
        }
        DofKind::Translation => write!(out, "{} {value:.3} m", info.name),
        DofKind::QuaternionComponent => write!(out, "{} {value:.3}", info.name),
    };
}

/// The coordinate a gizmo drag is changing: the one changed most since the press, else the one
/// its handle drives (a hinge's angle, an arrow's translation, a ball's first angle).
pub fn dragged_dof(doc: &Document, drag: &GizmoDrag) -> Option<usize> {
    let bone = drag.gizmo.bone;
    let range = doc.skeleton.layout().bone_dofs(bone);
    let coords = doc.pose.get(range.clone())?;
    let (changed, delta) = coords
        .iter()
        .zip(&drag.start_coords)
        .map(|(now, start)| (now - start).abs())
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (i, d)| if d > best.1 { (i, d) } else { best },
        );
    if delta > 1e-9 {
        return Some(range.start + changed);
    }
    let joint = &doc.skeleton.bones().get(bone)?.joint;
    let lead = match (drag.handle, joint) {
        (Handle::Arrow(i), _) => i,
        (_, Joint::Free { .. }) => 3,
        _ => 0,
    };
    (lead < range.len()).then_some(range.start + lead)
}
