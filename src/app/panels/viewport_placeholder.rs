//! A stand-in for the 3D viewport until `app::viewport` lands: the bones drawn from the front
//! (orthographic, x right, y up) with a 2D painter; click a joint to select it.

use eframe::egui;

use eframe::egui::{Color32, Sense, Stroke, Ui, pos2};
use glam::Affine3A;

use super::View;
use crate::app::action::Action;

/// Draws the rig from the front and turns a click near a joint into a selection.
pub fn placeholder_viewport(ui: &mut Ui, view: &View, world_from_bone: &[Affine3A], actions: &mut Vec<Action>) {
    let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_rgb(38, 40, 46));
    let bones = view.doc.skeleton.bones();
    if world_from_bone.len() != bones.len() || bones.is_empty() {
        return;
    }
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::INFINITY), glam::Vec2::splat(f32::NEG_INFINITY));
    for (w, b) in world_from_bone.iter().zip(bones) {
        for p in [w.translation, w.transform_point3a(b.tail.into())] {
            lo = lo.min(p.truncate());
            hi = hi.max(p.truncate());
        }
    }
    let extent = (hi - lo).max_element().max(1e-3);
    let scale = 0.8 * rect.width().min(rect.height()) / extent;
    let mid = (lo + hi) * 0.5;
    let to_screen = |p: glam::Vec3A| pos2(rect.center().x + (p.x - mid.x) * scale, rect.center().y - (p.y - mid.y) * scale);
    let bone_color = Color32::from_rgb(190, 195, 205);
    let selected_color = ui.visuals().selection.bg_fill;
    let mut nearest: Option<(usize, f32)> = None;
    let click = response.clicked().then(|| response.interact_pointer_pos()).flatten();
    for (i, (w, b)) in world_from_bone.iter().zip(bones).enumerate() {
        let head = to_screen(w.translation);
        let tail = to_screen(w.transform_point3a(b.tail.into()));
        let color = if view.selection == Some(i) { selected_color } else { bone_color };
        painter.line_segment([head, tail], Stroke::new(if view.selection == Some(i) { 4.0 } else { 2.5 }, color));
        let pin = view.doc.pins.contains(&i);
        painter.circle_filled(head, if pin { 5.0 } else { 3.5 }, if pin { Color32::from_rgb(240, 160, 60) } else { color });
        if let Some(c) = click {
            let d = c.distance(head).min(c.distance(tail) + 4.0);
            if d < 14.0 && nearest.is_none_or(|(_, best)| d < best) {
                nearest = Some((i, d));
            }
        }
    }
    painter.text(rect.left_top() + egui::vec2(10.0, 8.0), egui::Align2::LEFT_TOP, "Front (preview)", egui::FontId::proportional(13.0), Color32::GRAY);
    if click.is_some() {
        actions.push(Action::Select(nearest.map(|(i, _)| i)));
    }
}
