//! The dope sheet: one row per animated bone (the summary row on top) with a diamond at each key
//! time, the current-time line, the selected bone's row highlighted. Clicking a row selects its
//! bone ([`Command::Select`]) and moves the time to the click; dragging a diamond
//! moves every key of that bone at that time (snapped to frames) on release.
//!
//! Keys are selected by column (a row's keys at one time): click a diamond to select it,
//! Shift-click to add or remove it, drag a box from a free spot (across rows) to select every
//! diamond inside (Shift adds); the selection is what Ctrl+C copies.
//!
//! Each row is laid out by a pure `TrackScale` (time ↔ x, which diamonds show, which one a
//! press grabs, the snapped drag), then drawn, then its pointer input becomes edits.

use eframe::egui;
use eframe::egui::{Color32, Pos2, Rect, Response, Sense, Stroke, Ui, Vec2};

use crate::app::command::Command;
use crate::model::animation::{AnimationEdit, Channel, Clip, KeyRef, bone_dofs};
use crate::model::document::Document;
use crate::model::edit::EditCommand;

/// Width of the bone names left of the key tracks, pixels.
pub(crate) const NAME_WIDTH: f32 = 120.0;
/// Height of a row, pixels.
const ROW_HEIGHT: f32 = 18.0;
/// How near (pixels) a press must be to a diamond to grab it.
const GRAB_RADIUS: f32 = 6.0;
/// Unmoved diamonds closer than this (pixels) to the last one drawn are skipped.
const MIN_DIAMOND_GAP: f32 = 2.0;
/// The largest key diamond's half size (pixels): key tracks leave this much room at each end,
/// so a key at time 0 or at the clip's last frame is drawn whole.
pub(crate) const DIAMOND_HALF: f32 = 5.0;

/// The dope sheet's state (owned by the app, `Default`).
#[derive(Clone, Debug, Default)]
pub struct DopeSheetState {
    /// The key column being dragged.
    drag: Option<ColumnDrag>,
    /// The selected diamonds: (row's bone, `None` for the summary; key time).
    pub selected: Vec<(Option<usize>, f64)>,
    /// The box being dragged: (start, now), screen points.
    boxing: Option<(Pos2, Pos2)>,
    /// The box was released this frame (select what it holds once every row is laid out).
    box_done: bool,
    /// Each row's layout this frame: bone, vertical centre, track, key times.
    rows: Vec<(Option<usize>, f32, TrackScale, Vec<f64>)>,
}

impl DopeSheetState {
    /// The keys of the selected diamonds (those that still exist).
    pub fn selected_refs(&self, doc: &Document, clip: &Clip) -> Vec<KeyRef> {
        let mut refs: Vec<KeyRef> = self
            .selected
            .iter()
            .flat_map(|&(bone, time)| keys_at(doc, clip, bone, time))
            .collect();
        refs.sort();
        refs.dedup();
        refs
    }

    /// Where the diamond of `bone`'s row (`None`: the summary) at `time` was drawn last frame.
    pub fn diamond_position(&self, bone: Option<usize>, time: f64) -> Option<Pos2> {
        let (_, y, scale, _) = self.rows.iter().find(|r| r.0 == bone)?;
        Some(Pos2::new(scale.x_of(time), *y))
    }

    /// Selects the diamonds inside the released box (Shift keeps the selection).
    fn finish_box(&mut self, shift: bool) {
        let Some((a, b)) = self.boxing.take() else {
            return;
        };
        self.box_done = false;
        let area = Rect::from_two_pos(a, b);
        if !shift {
            self.selected.clear();
        }
        for (bone, y, scale, times) in &self.rows {
            if !(area.top()..=area.bottom()).contains(y) {
                continue;
            }
            for &t in times {
                if (area.left()..=area.right()).contains(&scale.x_of(t))
                    && !self.is_selected(*bone, t)
                {
                    self.selected.push((*bone, t));
                }
            }
        }
    }

    /// Whether the diamond of `bone`'s row at `time` is selected.
    fn is_selected(&self, bone: Option<usize>, time: f64) -> bool {
        self.selected
            .iter()
            .any(|&(b, t)| b == bone && (t - time).abs() < 1e-9)
    }

    /// A click on the diamond of `bone` at `time` (`None`: off the diamonds).
    fn click_key(&mut self, bone: Option<usize>, time: Option<f64>, shift: bool) {
        match (time, shift) {
            (Some(t), true) => {
                if self.is_selected(bone, t) {
                    self.selected
                        .retain(|&(b, s)| !(b == bone && (s - t).abs() < 1e-9));
                } else {
                    self.selected.push((bone, t));
                }
            }
            (Some(t), false) => self.selected = vec![(bone, t)],
            (None, false) => self.selected.clear(),
            (None, true) => {}
        }
    }
}

/// A key column being dragged.
#[derive(Copy, Clone, Debug, PartialEq)]
struct ColumnDrag {
    /// The row's bone, `None` for the summary.
    bone: Option<usize>,
    /// The keys' time.
    time: f64,
    /// The pointer's x when the drag started.
    start_x: f32,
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

/// `time` rounded to the nearest frame.
fn to_frame(time: f64, frame_rate: f64) -> f64 {
    (time * frame_rate).round() / frame_rate
}

/// Where times sit along a key track (pure: screen x in pixels, times in seconds); the
/// timeline's scrubber uses it too.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct TrackScale {
    /// The track's left edge (time 0).
    left: f32,
    /// The track's width (time `span`).
    width: f32,
    /// The time the track's width shows.
    span: f64,
}

impl TrackScale {
    /// The track of a row from `row_left` to `row_right` (right of the bone names).
    fn of_row(row_left: f32, row_right: f32, span: f64) -> TrackScale {
        TrackScale::within(row_left + NAME_WIDTH, row_right, span)
    }

    /// A track drawn between `left` and `right` showing times 0 to `span`, inset by
    /// [`DIAMOND_HALF`] at each end so the diamonds at both ends are whole.
    pub(crate) fn within(left: f32, right: f32, span: f64) -> TrackScale {
        let left = left + DIAMOND_HALF;
        TrackScale {
            left,
            width: (right - DIAMOND_HALF - left).max(1.0),
            span,
        }
    }

    /// The x of `time`.
    pub(crate) fn x_of(self, time: f64) -> f32 {
        self.left + (time / self.span) as f32 * self.width
    }

    /// The time at `x`, clamped to the track.
    pub(crate) fn t_of(self, x: f32) -> f64 {
        ((x - self.left) / self.width).clamp(0.0, 1.0) as f64 * self.span
    }

    /// The key time of `times` whose diamond a press at `x` grabs.
    fn grabbed(self, times: &[f64], x: f32) -> Option<f64> {
        let distance = |t: f64| (self.x_of(t) - x).abs();
        let &t = times
            .iter()
            .min_by(|a, b| distance(**a).total_cmp(&distance(**b)))?;
        (distance(t) < GRAB_RADIUS).then_some(t)
    }

    /// How far (seconds, whole frames) dragging the keys at `time` from `start_x` to `x` moves
    /// them.
    fn drag_dt(self, time: f64, start_x: f32, x: f32, frame_rate: f64) -> f64 {
        to_frame(self.t_of(self.x_of(time) + x - start_x) - time, frame_rate)
    }

    /// Calls `emit(x, moved)` for each diamond drawn: the keys at `moved_time` shifted by
    /// `offset` pixels (the drag), the others skipped when closer than [`MIN_DIAMOND_GAP`] to
    /// the last one.
    pub(crate) fn diamonds(
        self,
        times: &[f64],
        moved_time: Option<f64>,
        offset: f32,
        mut emit: impl FnMut(f32, bool),
    ) {
        let mut last_x = f32::NEG_INFINITY;
        for &t in times {
            let moved = moved_time.is_some_and(|m| (m - t).abs() < 1e-9);
            let x = self.x_of(t) + if moved { offset } else { 0.0 };
            if !moved && x - last_x < MIN_DIAMOND_GAP {
                continue;
            }
            last_x = x;
            emit(x, moved);
        }
    }
}

/// A filled diamond around `center`, `half` pixels from its centre to each corner.
pub(crate) fn diamond(center: Pos2, half: f32, color: Color32) -> egui::Shape {
    egui::Shape::convex_polygon(
        vec![
            center + Vec2::new(0.0, -half),
            center + Vec2::new(half, 0.0),
            center + Vec2::new(0.0, half),
            center + Vec2::new(-half, 0.0),
        ],
        color,
        Stroke::NONE,
    )
}

/// Draws the dope sheet and pushes what it asks for (edits, a row's bone to select) to `out`.
pub fn show(
    ui: &mut Ui,
    state: &mut DopeSheetState,
    doc: &Document,
    selection: Option<usize>,
    out: &mut Vec<Command>,
) {
    let Some(clip) = doc.clip.as_ref() else {
        return;
    };
    let rows: Vec<Option<usize>> = std::iter::once(None)
        .chain(animated_bones(doc, clip).into_iter().map(Some))
        .collect();
    let span = clip.duration.max(1.0 / clip.frame_rate);
    state.rows.clear();
    egui::ScrollArea::vertical()
        .id_salt("ossa.dope_sheet")
        .max_height(ui.available_height())
        .show(ui, |ui| {
            for bone in rows {
                let row = Row {
                    doc,
                    clip,
                    bone,
                    selected: bone.is_some() && bone == selection,
                    span,
                };
                row.show(ui, state, out);
            }
            if state.box_done {
                state.finish_box(ui.input(|i| i.modifiers.shift));
            }
            if let Some((a, b)) = state.boxing {
                ui.painter().rect_stroke(
                    Rect::from_two_pos(a, b),
                    0.0,
                    Stroke::new(1.0, Color32::from_rgb(120, 170, 255)),
                    egui::StrokeKind::Inside,
                );
            }
        });
}

/// One row of the dope sheet.
struct Row<'a> {
    doc: &'a Document,
    clip: &'a Clip,
    /// The row's bone, `None` for the summary.
    bone: Option<usize>,
    /// Whether the bone is the selected one.
    selected: bool,
    /// The time the key track shows.
    span: f64,
}

/// What a row draws.
struct RowView<'a> {
    rect: Rect,
    label: &'a str,
    times: &'a [f64],
    scale: TrackScale,
    /// The dragged keys' time, if this row is dragged.
    moved_time: Option<f64>,
    /// The drag, pixels.
    offset: f32,
}

impl Row<'_> {
    /// Lays out, draws and handles the row.
    fn show(&self, ui: &mut Ui, state: &mut DopeSheetState, out: &mut Vec<Command>) {
        let (rect, response) = ui.allocate_exact_size(
            Vec2::new(ui.available_width(), ROW_HEIGHT),
            Sense::click_and_drag(),
        );
        let label = self
            .bone
            .map_or("summary", |b| self.doc.skeleton.bones()[b].name.as_str());
        ui.ctx().accesskit_node_builder(response.id, |node| {
            node.set_label(format!("dope sheet {label}"))
        });
        let scale = TrackScale::of_row(rect.left(), rect.right(), self.span);
        let dofs = self.bone.map(|b| bone_dofs(&self.doc.skeleton, &[b]));
        let times = self.clip.key_times(dofs.as_deref());
        let dragging = state.drag.filter(|d| d.bone == self.bone);
        let offset = match (dragging, response.interact_pointer_pos()) {
            (Some(d), Some(p)) => p.x - d.start_x,
            _ => 0.0,
        };
        let view = RowView {
            rect,
            label,
            times: &times,
            scale,
            moved_time: dragging.map(|d| d.time),
            offset,
        };
        self.draw(ui, &view);
        self.draw_selected(ui, state, &view);
        self.interact(state, &response, &view, out);
        state.rows.push((self.bone, rect.center().y, scale, times));
    }

    /// The selected diamonds of the row, white over the others.
    fn draw_selected(&self, ui: &Ui, state: &DopeSheetState, view: &RowView<'_>) {
        let painter = ui.painter_at(view.rect);
        for &(bone, t) in &state.selected {
            if bone == self.bone && view.moved_time.is_none() {
                let c = Pos2::new(view.scale.x_of(t), view.rect.center().y);
                painter.add(diamond(c, 5.5, Color32::from_rgb(255, 140, 40)));
            }
        }
    }

    /// The highlight, the name, the diamonds and the current-time line.
    fn draw(&self, ui: &Ui, view: &RowView<'_>) {
        let rect = view.rect;
        let painter = ui.painter_at(rect);
        if self.selected {
            painter.rect_filled(
                rect,
                0.0,
                ui.visuals().selection.bg_fill.gamma_multiply(0.4),
            );
        }
        painter.text(
            rect.left_center() + Vec2::new(4.0, 0.0),
            egui::Align2::LEFT_CENTER,
            view.label,
            egui::FontId::proportional(12.0),
            ui.visuals().text_color(),
        );
        let d = if self.bone.is_none() { 5.0 } else { 4.0 };
        view.scale
            .diamonds(view.times, view.moved_time, view.offset, |x, moved| {
                let c = Pos2::new(x, rect.center().y);
                let color = if moved {
                    Color32::WHITE
                } else {
                    Color32::from_rgb(230, 200, 60)
                };
                painter.add(diamond(c, d, color));
            });
        let x = view.scale.x_of(self.doc.time);
        painter.line_segment(
            [Pos2::new(x, rect.top()), Pos2::new(x, rect.bottom())],
            Stroke::new(1.5, Color32::from_rgb(80, 160, 255)),
        );
    }

    /// A press on a diamond starts dragging its column, the release moves the keys; a click
    /// selects the row's bone and moves the time there.
    fn interact(
        &self,
        state: &mut DopeSheetState,
        response: &Response,
        view: &RowView<'_>,
        out: &mut Vec<Command>,
    ) {
        let (scale, frame_rate) = (view.scale, self.clip.frame_rate);
        if response.drag_started()
            && let Some(p) = response.interact_pointer_pos()
        {
            let press = response
                .ctx
                .input(|i| i.pointer.press_origin())
                .unwrap_or(p);
            match scale.grabbed(view.times, press.x) {
                Some(time) => {
                    state.drag = Some(ColumnDrag {
                        bone: self.bone,
                        time,
                        start_x: press.x,
                    });
                }
                None => state.boxing = Some((press, p)),
            }
        }
        if let (Some((_, now)), Some(p)) = (&mut state.boxing, response.interact_pointer_pos())
            && response.dragged()
        {
            *now = p;
        }
        if response.drag_stopped() && state.boxing.is_some() {
            state.box_done = true;
        }
        if response.drag_stopped()
            && let Some(drag) = state.drag.take()
            && let Some(p) = response.interact_pointer_pos()
        {
            let dt = scale.drag_dt(drag.time, drag.start_x, p.x, frame_rate);
            if dt != 0.0 {
                out.push(Command::Edit(EditCommand::Animation(
                    AnimationEdit::MoveKeys {
                        keys: keys_at(self.doc, self.clip, drag.bone, drag.time),
                        dt,
                        dv: 0.0,
                    },
                )));
            }
        }
        if response.clicked() {
            let shift = response.ctx.input(|i| i.modifiers.shift);
            let on = response
                .interact_pointer_pos()
                .and_then(|p| scale.grabbed(view.times, p.x));
            state.click_key(self.bone, on, shift);
            if let Some(bone) = self.bone {
                out.push(Command::Select(Some(bone)));
            }
            if let Some(p) = response.interact_pointer_pos()
                && p.x >= scale.left
            {
                let time = to_frame(scale.t_of(p.x), frame_rate);
                out.push(Command::Edit(EditCommand::Animation(
                    AnimationEdit::SetTime { time },
                )));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 220 px row whose track (100 px right of the names, 90 px inside the diamond insets)
    /// shows 2 s.
    fn scale() -> TrackScale {
        TrackScale::of_row(0.0, 220.0, 2.0)
    }

    #[test]
    fn times_map_to_the_track_right_of_the_names() {
        let s = scale();
        assert_eq!(
            (s.left, s.width),
            (NAME_WIDTH + DIAMOND_HALF, 100.0 - 2.0 * DIAMOND_HALF)
        );
        assert_eq!(s.x_of(0.0), 125.0);
        assert_eq!(s.x_of(2.0), 215.0);
        assert_eq!(s.t_of(170.0), 1.0);
        assert_eq!(s.t_of(0.0), 0.0, "clamped to the track");
        assert_eq!(s.t_of(500.0), 2.0);
    }

    #[test]
    fn keys_at_the_first_and_last_frame_are_drawn_whole() {
        // Trap: a key at the clip's last frame was drawn at the row's right edge, cut in half.
        let (track_left, row_right) = (NAME_WIDTH, 220.0);
        let s = scale();
        assert!(s.x_of(2.0) + DIAMOND_HALF <= row_right, "last frame inside");
        assert!(
            s.x_of(0.0) - DIAMOND_HALF >= track_left,
            "first frame inside"
        );
        let scrubber = TrackScale::within(10.0, 610.0, 3.0);
        assert!(scrubber.x_of(3.0) + DIAMOND_HALF <= 610.0);
        assert!(scrubber.x_of(0.0) - DIAMOND_HALF >= 10.0);
        assert_eq!(scrubber.t_of(scrubber.x_of(3.0)), 3.0);
    }

    #[test]
    fn a_press_grabs_the_nearest_diamond_within_reach() {
        let s = scale();
        let times = [0.0, 1.0, 1.1];
        assert_eq!(s.grabbed(&times, 172.0), Some(1.0));
        assert_eq!(s.grabbed(&times, 175.0), Some(1.1));
        assert_eq!(s.grabbed(&times, 150.0), None);
        assert_eq!(s.grabbed(&[], 150.0), None);
    }

    #[test]
    fn a_column_drag_moves_by_whole_frames() {
        let s = scale();
        // 1 px ≈ 0.022 s; 2 px right of a key at 1 s is 0.044 s, one frame at 30 fps is 0.0333 s.
        assert!((s.drag_dt(1.0, 170.0, 172.0, 30.0) - 1.0 / 30.0).abs() < 1e-12);
        assert_eq!(s.drag_dt(1.0, 170.0, 170.2, 30.0), 0.0);
        assert_eq!(to_frame(0.52, 10.0), 0.5);
    }

    #[test]
    fn diamonds_closer_than_two_pixels_are_skipped_unless_dragged() {
        let s = scale();
        let times = [0.0, 0.01, 0.05, 0.06];
        let mut drawn = Vec::new();
        s.diamonds(&times, None, 0.0, |x, moved| drawn.push((x, moved)));
        assert_eq!(drawn, [(s.x_of(0.0), false), (s.x_of(0.05), false)]);
        drawn.clear();
        s.diamonds(&times, Some(0.01), 10.0, |x, moved| drawn.push((x, moved)));
        // The dragged diamond moves the gap's reference: the next ones are within 2 px of it.
        assert_eq!(drawn, [(s.x_of(0.0), false), (s.x_of(0.01) + 10.0, true)]);
    }
}
