//! Standard viewport navigation on top of the [`super::show`] response, Blender style.
//!
//! Middle drag (or Alt + left drag) orbits, with Shift it pans; the wheel zooms toward the cursor,
//! as does a pinch or Ctrl + wheel; over the viewport the number keys 1/3/7 pick the front/right/top
//! views (with Ctrl the opposite ones) and 5 toggles orthographic.

use eframe::egui;
use glam::Vec2;

use crate::app::camera::{Camera, StandardView, ViewportRect, ZOOM_FACTOR_PER_NOTCH};

/// Scroll distance in points that counts as one wheel notch (egui's native line scroll speed).
const POINTS_PER_NOTCH: f32 = 40.0;

/// Applies navigation input for this frame to `camera`; returns true when it changed.
pub fn camera_controls(
    ui: &egui::Ui,
    response: &egui::Response,
    camera: &mut Camera,
    viewport: ViewportRect,
) -> bool {
    let before = *camera;
    let modifiers = ui.input(|input| input.modifiers);
    let navigating_drag = response.dragged_by(egui::PointerButton::Middle)
        || (modifiers.alt && response.dragged_by(egui::PointerButton::Primary));
    if navigating_drag {
        let delta = response.drag_delta();
        if modifiers.shift {
            camera.pan(Vec2::new(delta.x, delta.y), viewport.size);
        } else {
            camera.orbit(delta.x, delta.y);
        }
    }
    if response.hovered() {
        let (scroll, zoom, pointer) = ui.input(|input| {
            (
                input.smooth_scroll_delta.y,
                input.zoom_delta(),
                input.pointer.hover_pos(),
            )
        });
        let notches = scroll / POINTS_PER_NOTCH + zoom.ln() / ZOOM_FACTOR_PER_NOTCH.ln();
        if notches != 0.0 && notches.is_finite() {
            let cursor = pointer.map_or(viewport.center(), |p| Vec2::new(p.x, p.y));
            camera.zoom_to(notches, cursor - viewport.min, viewport.size);
        }
        apply_view_keys(ui, camera);
    }
    *camera != before
}

/// Number-key views (Blender's numpad layout, which egui reports as the digit keys).
fn apply_view_keys(ui: &egui::Ui, camera: &mut Camera) {
    let bindings = [
        (egui::Key::Num1, StandardView::Front, StandardView::Back),
        (egui::Key::Num3, StandardView::Right, StandardView::Left),
        (egui::Key::Num7, StandardView::Top, StandardView::Bottom),
    ];
    ui.input(|input| {
        for (key, view, opposite) in bindings {
            if input.key_pressed(key) {
                camera.set_view(if input.modifiers.ctrl { opposite } else { view });
            }
        }
        if input.key_pressed(egui::Key::Num5) {
            camera.orthographic = !camera.orthographic;
        }
    });
}
