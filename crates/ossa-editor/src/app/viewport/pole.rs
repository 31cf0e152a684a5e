//! Pole targets of limbs in the viewport: the selected bone's limb (shoulder → elbow → hand,
//! thigh → knee → foot) shows a diamond handle with a line to its middle joint. Until it is
//! dragged the handle sits where the elbow or knee points (dim, not used by IK); dragging it
//! places the pole (the limb swings so the middle joint faces it, the hand staying), and IK drags
//! of that limb keep the middle joint turned towards it. Placed poles are part of the document
//! (`IkLayer::poles`, changed by `LayerEdit::SetPole`), so they are undone and saved.

use glam::{Affine3A, Vec2, Vec3};

use crate::app::camera::{Camera, ViewportRect};
use crate::app::render::LineList;
use crate::model::ik::limb::default_pole;
use crate::model::ik::{IkLayer, Limb, limb_of};
use crate::model::skeleton::Skeleton;

/// Screen distance (points) within which a press grabs a pole handle.
pub const GRAB_RADIUS: f32 = 10.0;

/// Color of a placed pole.
const PLACED: [f32; 4] = [0.35, 0.9, 1.0, 1.0];
/// Color of a pole not placed yet.
const SUGGESTED: [f32; 4] = [0.35, 0.9, 1.0, 0.45];

/// The pole handle shown for `bone`'s limb: the limb, where the handle is, and whether the pole
/// was placed (else the handle is a suggestion where the middle joint points).
pub fn handle(
    skeleton: &Skeleton,
    world_from_bone: &[Affine3A],
    poles: &IkLayer,
    bone: usize,
) -> Option<(Limb, Vec3, bool)> {
    if world_from_bone.len() != skeleton.len() || bone >= skeleton.len() {
        return None;
    }
    let limb = limb_of(skeleton, bone)?;
    match poles.pole(limb.end) {
        Some(at) => Some((limb, at, true)),
        None => default_pole(skeleton, world_from_bone, limb).map(|at| (limb, at, false)),
    }
}

/// A pole handle being dragged.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PoleDrag {
    /// The limb whose pole moves.
    pub limb: Limb,
    /// Pole minus the cursor's point on the pole's view plane (kept for the whole drag).
    pub offset: Vec3,
    /// Where the pole is, world meters.
    pub at: Vec3,
}

impl PoleDrag {
    /// Moves the pole for the cursor at `cursor` on the view plane through it; returns whether
    /// it moved.
    pub fn follow(&mut self, camera: &Camera, viewport: ViewportRect, cursor: Vec2) -> bool {
        let at = super::ik_drag::view_plane_point(camera, viewport, self.at, cursor) + self.offset;
        let moved = at.is_finite() && at != self.at;
        if moved {
            self.at = at;
        }
        moved
    }
}

/// Whether `cursor` (screen points) is on the handle at `at`.
pub fn hit(camera: &Camera, viewport: ViewportRect, at: Vec3, cursor: Vec2) -> bool {
    camera
        .world_to_screen(at, viewport)
        .is_some_and(|p| p.distance(cursor) <= GRAB_RADIUS)
}

/// Draws the handle at `at`: a diamond facing the camera and a line to the middle joint.
pub fn draw(
    lines: &mut LineList,
    camera: &Camera,
    viewport: ViewportRect,
    (middle, at): (Vec3, Vec3),
    placed: bool,
    active: bool,
) {
    let color = if placed { PLACED } else { SUGGESTED };
    let size = camera.world_per_pixel(at, viewport.size.y) * if active { 8.0 } else { 6.0 };
    let (r, u) = (camera.right() * size, camera.up() * size);
    let corners = [at + u, at + r, at - u, at - r];
    for i in 0..4 {
        lines.wide_line(corners[i], corners[(i + 1) % 4], color, 2.0);
    }
    lines.wide_line(at - r * 0.4, at + r * 0.4, color, 2.0);
    lines.wide_line(
        middle,
        at,
        [color[0], color[1], color[2], color[3] * 0.6],
        1.0,
    );
}
