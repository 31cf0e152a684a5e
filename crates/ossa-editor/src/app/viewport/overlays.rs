//! What the viewport paints with egui over the 3D image: the hovered bone's name, the small
//! orientation gizmo in the corner, the projection label, and a 2D fallback drawing of the bones
//! when no GPU renderer is available.

use eframe::egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Stroke, pos2, vec2};
use glam::{Affine3A, Vec2, Vec3};

use super::pick::bone_segment;
use crate::app::camera::{Camera, ViewportRect};
use crate::model::document::Document;

/// Radius of the corner orientation gizmo, points.
const ORIENTATION_RADIUS: f32 = 34.0;

/// The bone's name in a small label next to the cursor.
pub fn bone_name(painter: &Painter, cursor: Pos2, name: &str) {
    let galley =
        painter.layout_no_wrap(name.to_owned(), FontId::proportional(13.0), Color32::WHITE);
    boxed(painter, cursor + vec2(14.0, 12.0), galley);
}

/// `galley` with its top left at `at` on a dark rounded background.
fn boxed(painter: &Painter, at: Pos2, galley: std::sync::Arc<eframe::egui::Galley>) {
    let rect = Rect::from_min_size(at, galley.size()).expand2(vec2(5.0, 2.0));
    painter.rect_filled(rect, 3.0, Color32::from_black_alpha(170));
    painter.galley(at, galley, Color32::WHITE);
}

/// A short label centered above `at` on a dark background (the LBS / DQS copies, the gizmo's
/// value read-out).
pub fn tag(painter: &Painter, at: Pos2, text: &str) {
    let galley =
        painter.layout_no_wrap(text.to_owned(), FontId::proportional(13.0), Color32::WHITE);
    let min = at - vec2(galley.size().x * 0.5, galley.size().y + 4.0);
    boxed(painter, min, galley);
}

/// The world axes as seen by `camera`, drawn in the top right corner of `rect` (back axes first).
pub fn orientation_gizmo(painter: &Painter, rect: Rect, camera: &Camera) {
    let center = pos2(
        rect.right() - ORIENTATION_RADIUS - 14.0,
        rect.top() + ORIENTATION_RADIUS + 14.0,
    );
    painter.circle_filled(
        center,
        ORIENTATION_RADIUS + 8.0,
        Color32::from_white_alpha(10),
    );
    let axes = [
        (Vec3::X, "X", Color32::from_rgb(255, 51, 82)),
        (Vec3::Y, "Y", Color32::from_rgb(139, 220, 0)),
        (Vec3::Z, "Z", Color32::from_rgb(40, 144, 255)),
    ];
    let (right, up, back) = (camera.right(), camera.up(), camera.back());
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| axes[a].0.dot(back).total_cmp(&axes[b].0.dot(back)));
    for i in order {
        let (axis, label, color) = axes[i];
        let tip = center + vec2(axis.dot(right), -axis.dot(up)) * ORIENTATION_RADIUS;
        let front = axis.dot(back) >= -1e-3;
        let color = if front {
            color
        } else {
            color.gamma_multiply(0.55)
        };
        painter.line_segment([center, tip], Stroke::new(2.0, color));
        painter.circle_filled(tip, 8.0, color);
        if front {
            painter.text(
                tip,
                Align2::CENTER_CENTER,
                label,
                FontId::proportional(11.0),
                Color32::BLACK,
            );
        }
    }
}

/// "User Perspective" / "Front Orthographic" … in the top left corner, as Blender labels views.
pub fn view_label(painter: &Painter, rect: Rect, camera: &Camera, extra: &str) {
    let projection = if camera.orthographic {
        "Orthographic"
    } else {
        "Perspective"
    };
    use std::f32::consts::{FRAC_PI_2, PI, TAU};
    let yaw_is = |yaw: f32| ((camera.yaw - yaw + PI).rem_euclid(TAU) - PI).abs() < 1e-3;
    let name = if (camera.pitch - FRAC_PI_2).abs() < 1e-3 {
        "Top"
    } else if (camera.pitch + FRAC_PI_2).abs() < 1e-3 {
        "Bottom"
    } else if camera.pitch.abs() >= 1e-3 {
        "User"
    } else if yaw_is(0.0) {
        "Front"
    } else if yaw_is(PI) {
        "Back"
    } else if yaw_is(FRAC_PI_2) {
        "Right"
    } else if yaw_is(-FRAC_PI_2) {
        "Left"
    } else {
        "User"
    };
    let text = format!("{name} {projection}{extra}");
    painter.text(
        rect.left_top() + vec2(10.0, 8.0),
        Align2::LEFT_TOP,
        text,
        FontId::proportional(13.0),
        Color32::from_gray(210),
    );
}

/// Bones as lines through the camera (when no GPU renderer exists: tests without an adapter,
/// or a backend without wgpu).
pub fn fallback_bones(
    painter: &Painter,
    viewport: ViewportRect,
    camera: &Camera,
    doc: &Document,
    world_from_bone: &[Affine3A],
    selection: Option<usize>,
    hover: Option<usize>,
) {
    painter.rect_filled(painter.clip_rect(), 0.0, Color32::from_rgb(48, 50, 56));
    let to_pos = |v: Vec2| pos2(v.x, v.y);
    for (b, (world, bone)) in world_from_bone.iter().zip(doc.skeleton.bones()).enumerate() {
        let (head, tail) = bone_segment(world, bone);
        let (Some(h), Some(t)) = (
            camera.world_to_screen(head, viewport),
            camera.world_to_screen(tail, viewport),
        ) else {
            continue;
        };
        let color = if selection == Some(b) {
            Color32::from_rgb(158, 217, 255)
        } else if hover == Some(b) {
            Color32::from_rgb(220, 220, 225)
        } else {
            Color32::from_rgb(160, 160, 165)
        };
        painter.line_segment([to_pos(h), to_pos(t)], Stroke::new(3.0, color));
        let pinned = doc.pins.contains(&b);
        painter.circle_filled(
            to_pos(h),
            if pinned { 5.0 } else { 3.0 },
            if pinned {
                Color32::from_rgb(255, 115, 40)
            } else {
                color
            },
        );
    }
}
