//! Foot plants as bars, one row per foot, shared by the timeline, the dope sheet and the Mocap
//! tab (one selection for all three): a bar is clicked to select it, its ends are dragged (each
//! end is its own widget, labelled `"<foot> plant <n> start"` / `"… end"`, prefixed by where it
//! is drawn) and the plant moves once, on release, so one drag is one undo step. Every change
//! goes out as an [`EditCommand::Plants`].

use eframe::egui::{self, Color32, Rect, Sense, Stroke, Ui};

use crate::app::command::Command;
use crate::model::document::Document;
use crate::model::edit::EditCommand;
use crate::model::plant_track::{PlantEdit, source_clip};

/// Height of one foot's row of bars, points.
pub const ROW_HEIGHT: f32 = 18.0;
/// Half-width of a bar end's grab handle, points.
const HANDLE: f32 = 4.0;

/// The plant bars' state: the selected plant and the end being dragged.
#[derive(Clone, Debug, Default)]
pub struct PlantBars {
    /// The selected plant (index into the track's plants).
    pub selected: Option<usize>,
    /// The bar end being dragged.
    drag: Option<EndDrag>,
}

/// A bar end being dragged: the plant, which end, and the frame it is at now.
#[derive(Copy, Clone, Debug)]
struct EndDrag {
    index: usize,
    end: bool,
    frame: usize,
    /// The plant's frames before the drag.
    range: (usize, usize),
}

/// The frame the document's time shows on the source clip.
pub fn current_frame(doc: &Document, last: usize) -> usize {
    let rate = source_clip(doc).map_or(0.0, |c| c.frame_rate);
    ((doc.time * rate).round().max(0.0) as usize).min(last)
}

/// The last frame of the clip plants are read from (0 without one).
pub fn last_frame(doc: &Document) -> usize {
    source_clip(doc).map_or(0, |c| (c.duration.max(0.0) * c.frame_rate).round() as usize)
}

/// Maps frames to x (pure): frame 0 at `left`, `per_frame` points a frame, clamped to `last`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct FrameScale {
    /// The x of frame 0.
    pub left: f32,
    /// Points per frame.
    pub per_frame: f32,
    /// The last frame.
    pub last: usize,
}

impl FrameScale {
    /// Frames 0 to `last` spread from `left` to `right`.
    pub fn across(left: f32, right: f32, last: usize) -> FrameScale {
        FrameScale {
            left,
            per_frame: (right - left) / last.max(1) as f32,
            last,
        }
    }

    /// The frames of a clip at `frame_rate` on a track whose x of time `t` is `x_of(t)`.
    pub fn of_times(x_of: impl Fn(f64) -> f32, frame_rate: f64, last: usize) -> FrameScale {
        let left = x_of(0.0);
        FrameScale {
            left,
            per_frame: x_of(1.0 / frame_rate.max(1e-9)) - left,
            last,
        }
    }

    /// The x of `frame`.
    pub fn x_of(self, frame: usize) -> f32 {
        self.left + self.per_frame * frame as f32
    }

    /// The frame at `x`, clamped to `0..=last`.
    pub fn frame_of(self, x: f32) -> usize {
        let f = ((x - self.left) / self.per_frame.max(1e-6)).round();
        (f.max(0.0) as usize).min(self.last)
    }
}

/// Where a set of rows is drawn: a label prefix for its widgets (`""` in the Mocap tab) and the
/// width of the name column left of the bars (0: the name is written over the row).
#[derive(Copy, Clone, Debug)]
pub struct RowsAt<'a> {
    /// Prefixes the widgets' labels (`"timeline "`), so that each place's bars are found apart.
    pub prefix: &'a str,
    /// Width of the name column, points.
    pub name_width: f32,
}

impl PlantBars {
    /// One row per foot of the document's plant track; `scale_of(bar_left, bar_right)` places the
    /// frames across a row's bar area.
    pub fn rows(
        &mut self,
        ui: &mut Ui,
        doc: &Document,
        at: RowsAt<'_>,
        scale_of: impl Fn(f32, f32) -> FrameScale,
        out: &mut Vec<Command>,
    ) {
        if self
            .selected
            .is_some_and(|i| i >= doc.plant_track.plants.len())
        {
            self.selected = None;
        }
        for row in 0..doc.plant_track.feet.len() {
            self.foot_row(ui, doc, row, at, &scale_of, out);
        }
    }

    /// One foot's row: its name, then its plants as bars with draggable ends.
    fn foot_row(
        &mut self,
        ui: &mut Ui,
        doc: &Document,
        row: usize,
        at: RowsAt<'_>,
        scale_of: &impl Fn(f32, f32) -> FrameScale,
        out: &mut Vec<Command>,
    ) {
        let track = &doc.plant_track;
        let foot = &track.feet[row];
        let (rect, _) =
            ui.allocate_exact_size(egui::vec2(ui.available_width(), ROW_HEIGHT), Sense::hover());
        let painter = ui.painter_at(rect);
        let bars = Rect::from_min_max(rect.min + egui::vec2(at.name_width, 0.0), rect.max);
        painter.rect_filled(bars, 2.0, ui.visuals().extreme_bg_color);
        let scale = scale_of(bars.left(), bars.right());
        let now = scale.x_of(current_frame(doc, scale.last));
        painter.vline(
            now,
            bars.y_range(),
            Stroke::new(1.0, Color32::from_rgb(220, 80, 80)),
        );
        for (n, (i, plant)) in track.plants_of(foot.bone).enumerate() {
            let (mut start, mut end) = (plant.start, plant.end);
            if let Some(d) = self.drag.filter(|d| d.index == i) {
                if d.end {
                    end = d.frame.max(start);
                } else {
                    start = d.frame.min(end);
                }
            }
            let bar = Rect::from_x_y_ranges(
                scale.x_of(start)..=scale.x_of(end).max(scale.x_of(start) + 2.0),
                bars.y_range().shrink(2.0),
            );
            let alpha = (80.0 + 175.0 * plant.confidence.clamp(0.0, 1.0)) as u8;
            let fill = if self.selected == Some(i) {
                Color32::from_rgb(240, 190, 60)
            } else {
                Color32::from_rgba_unmultiplied(90, 160, 230, alpha)
            };
            painter.rect_filled(bar, 2.0, fill);
            let label = format!("{}{} plant {}", at.prefix, foot.name, n + 1);
            let body = ui.interact(
                bar,
                ui.make_persistent_id(("ossa.plant", at.prefix, i)),
                Sense::click(),
            );
            body.widget_info(|| {
                egui::WidgetInfo::labeled(egui::Role::Button, true, label.as_str())
            });
            if body.clicked() {
                self.selected = Some(i);
            }
            for is_end in [false, true] {
                let x = if is_end { bar.right() } else { bar.left() };
                let grab = Rect::from_x_y_ranges(x - HANDLE..=x + HANDLE, bar.y_range());
                let range = (plant.start, plant.end);
                self.handle(ui, &scale, (i, is_end, range), grab, &label, out);
            }
        }
        // The name last, on its own backing: over the bars where there is no name column.
        let color = ui.visuals().text_color();
        let galley =
            painter.layout_no_wrap(foot.name.clone(), egui::FontId::proportional(12.0), color);
        let name = Rect::from_min_size(
            rect.left_center() + egui::vec2(4.0, -0.5 * galley.size().y),
            galley.size(),
        );
        if at.name_width < name.width() + 4.0 {
            let backing = ui.visuals().extreme_bg_color.gamma_multiply(0.85);
            painter.rect_filled(name.expand(1.0), 2.0, backing);
        }
        painter.galley(name.min, galley, color);
    }

    /// One bar end: its grab handle, its drag, and the move on release.
    fn handle(
        &mut self,
        ui: &mut Ui,
        scale: &FrameScale,
        (index, is_end, range): (usize, bool, (usize, usize)),
        rect: Rect,
        label: &str,
        out: &mut Vec<Command>,
    ) {
        let id = ui.make_persistent_id(("ossa.plant end", label, is_end));
        let response = ui
            .interact(rect, id, Sense::drag())
            .on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
        let which = if is_end { "end" } else { "start" };
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::Role::Button, true, format!("{label} {which}"))
        });
        if response.drag_started() {
            self.selected = Some(index);
        }
        if response.dragged()
            && let Some(pos) = response.interact_pointer_pos()
        {
            self.drag = Some(EndDrag {
                index,
                end: is_end,
                frame: scale.frame_of(pos.x),
                range,
            });
        }
        if response.drag_stopped()
            && let Some(d) = self.drag.take()
        {
            let (start, end) = if d.end {
                (d.range.0, d.frame.max(d.range.0))
            } else {
                (d.frame.min(d.range.1), d.range.1)
            };
            out.push(Command::Edit(EditCommand::Plants(PlantEdit::SetRange {
                index: d.index,
                start,
                end,
            })));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_map_to_x_and_back() {
        let s = FrameScale::across(100.0, 300.0, 100);
        assert_eq!(s.x_of(0), 100.0);
        assert_eq!(s.x_of(100), 300.0);
        assert_eq!(s.frame_of(200.8), 50);
        assert_eq!(s.frame_of(201.2), 51);
        assert_eq!(s.frame_of(-5.0), 0);
        assert_eq!(s.frame_of(900.0), 100);
        // A track in seconds: frame 30 of a 30 fps clip sits at t = 1.
        let t = FrameScale::of_times(|t| 10.0 + 50.0 * t as f32, 30.0, 60);
        assert!((t.x_of(30) - 60.0).abs() < 1e-3);
        assert_eq!(t.frame_of(60.0), 30);
    }
}
