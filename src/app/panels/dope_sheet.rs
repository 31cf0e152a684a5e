//! The dope sheet: one row per animated bone (the summary row on top) with a diamond at each key
//! time, the current-time line, the selected bone's row highlighted. Clicking a row selects its
//! bone (see [`DopeSheetState::clicked_bone`]) and moves the time to the click; dragging a diamond
//! moves every key of that bone at that time (snapped to frames) on release.

use eframe::egui;
use eframe::egui::{Color32, Pos2, Sense, Stroke, Ui, Vec2};

use crate::model::animation::{AnimationEdit, Channel, Clip, KeyRef, bone_dofs};
use crate::model::document::Document;
use crate::model::edit::EditCommand;

/// The dope sheet's state (owned by the app, `Default`).
#[derive(Clone, Debug, Default)]
pub struct DopeSheetState {
    /// The bone whose row was clicked this frame (the app selects it).
    pub clicked_bone: Option<usize>,
    /// A key column being dragged: (bone or `None` for the summary, key time, pointer x at start).
    drag: Option<(Option<usize>, f64, f32)>,
}

/// Rows: bones whose channels have keys, in skeleton order.
pub fn animated_bones(doc: &Document, clip: &Clip) -> Vec<usize> {
    (0..doc.skeleton.len())
        .filter(|&b| {
            doc.skeleton
                .layout()
                .bone_dofs(b)
                .any(|d| clip.is_animated(d))
        })
        .collect()
}

/// Every key of `bone` (all bones for `None`) at `time`.
fn keys_at(doc: &Document, clip: &Clip, bone: Option<usize>, time: f64) -> Vec<KeyRef> {
    let dofs: Vec<usize> = match bone {
        Some(b) => bone_dofs(&doc.skeleton, &[b]),
        None => (0..doc.pose.len()).collect(),
    };
    let mut channels: Vec<Channel> = dofs.iter().map(|&d| clip.channel_of_dof(d)).collect();
    channels.sort();
    channels.dedup();
    channels
        .into_iter()
        .filter_map(|c| clip.key_ref_at(c, time))
        .collect()
}

/// Draws the dope sheet; returns the edits it asks for.
pub fn show(
    ui: &mut Ui,
    state: &mut DopeSheetState,
    doc: &Document,
    selection: Option<usize>,
) -> Vec<EditCommand> {
    let mut out = Vec::new();
    state.clicked_bone = None;
    let Some(clip) = doc.clip.as_ref() else {
        return out;
    };
    let rows: Vec<Option<usize>> = std::iter::once(None)
        .chain(animated_bones(doc, clip).into_iter().map(Some))
        .collect();
    let name_width = 120.0;
    let row_height = 18.0;
    let span = clip.duration.max(1.0 / clip.frame_rate);
    egui::ScrollArea::vertical()
        .id_salt("ossa.dope_sheet")
        .max_height(ui.available_height())
        .show(ui, |ui| {
            for bone in rows {
                let (rect, response) = ui.allocate_exact_size(
                    Vec2::new(ui.available_width(), row_height),
                    Sense::click_and_drag(),
                );
                let label = bone.map_or("summary", |b| doc.skeleton.bones()[b].name.as_str());
                ui.ctx().accesskit_node_builder(response.id, |node| {
                    node.set_label(format!("dope sheet {label}"))
                });
                let painter = ui.painter_at(rect);
                if bone.is_some() && bone == selection {
                    painter.rect_filled(
                        rect,
                        0.0,
                        ui.visuals().selection.bg_fill.gamma_multiply(0.4),
                    );
                }
                painter.text(
                    rect.left_center() + Vec2::new(4.0, 0.0),
                    egui::Align2::LEFT_CENTER,
                    label,
                    egui::FontId::proportional(12.0),
                    ui.visuals().text_color(),
                );
                let track = egui::Rect::from_min_max(
                    Pos2::new(rect.left() + name_width, rect.top()),
                    rect.max,
                );
                let x_of = |t: f64| track.left() + (t / span) as f32 * track.width();
                let t_of =
                    |x: f32| ((x - track.left()) / track.width()).clamp(0.0, 1.0) as f64 * span;
                let dofs = bone.map(|b| bone_dofs(&doc.skeleton, &[b]));
                let times = clip.key_times(dofs.as_deref());
                let dragging = state.drag.filter(|(b, _, _)| *b == bone);
                let offset = match (dragging, response.interact_pointer_pos()) {
                    (Some((_, _, x0)), Some(p)) => p.x - x0,
                    _ => 0.0,
                };
                let mut last_x = f32::NEG_INFINITY;
                for &t in &times {
                    let moved = dragging.is_some_and(|(_, dt, _)| (dt - t).abs() < 1e-9);
                    let x = x_of(t) + if moved { offset } else { 0.0 };
                    if !moved && x - last_x < 2.0 {
                        continue;
                    }
                    last_x = x;
                    let c = Pos2::new(x, rect.center().y);
                    let d = if bone.is_none() { 5.0 } else { 4.0 };
                    let color = if moved {
                        Color32::WHITE
                    } else {
                        Color32::from_rgb(230, 200, 60)
                    };
                    painter.add(egui::Shape::convex_polygon(
                        vec![
                            c + Vec2::new(0.0, -d),
                            c + Vec2::new(d, 0.0),
                            c + Vec2::new(0.0, d),
                            c + Vec2::new(-d, 0.0),
                        ],
                        color,
                        Stroke::NONE,
                    ));
                }
                let x = x_of(doc.time);
                painter.line_segment(
                    [Pos2::new(x, rect.top()), Pos2::new(x, rect.bottom())],
                    Stroke::new(1.5, Color32::from_rgb(80, 160, 255)),
                );
                if response.drag_started()
                    && let Some(p) = response.interact_pointer_pos()
                    && let Some(&t) = times
                        .iter()
                        .min_by(|a, b| (x_of(**a) - p.x).abs().total_cmp(&(x_of(**b) - p.x).abs()))
                    && (x_of(t) - p.x).abs() < 6.0
                {
                    state.drag = Some((bone, t, p.x));
                }
                if response.drag_stopped()
                    && let Some((b, t, x0)) = state.drag.take()
                    && let Some(p) = response.interact_pointer_pos()
                {
                    let dt = ((t_of(x_of(t) + p.x - x0) - t) * clip.frame_rate).round()
                        / clip.frame_rate;
                    if dt != 0.0 {
                        out.push(EditCommand::Animation(AnimationEdit::MoveKeys {
                            keys: keys_at(doc, clip, b, t),
                            dt,
                            dv: 0.0,
                        }));
                    }
                }
                if response.clicked() {
                    state.clicked_bone = bone;
                    if let Some(p) = response.interact_pointer_pos()
                        && p.x >= track.left()
                    {
                        let t = (t_of(p.x) * clip.frame_rate).round() / clip.frame_rate;
                        out.push(EditCommand::Animation(AnimationEdit::SetTime { time: t }));
                    }
                }
            }
        });
    out
}
