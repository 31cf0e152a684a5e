//! The Mocap panel (a tab beside the curve editor and the dope sheet): the foot plants of the
//! open clip as bars, one row per foot, over the clip's frames; buttons to detect plants, add one
//! at the current frame, delete the selected one and clean the motion; after a cleanup the
//! before/after metrics.
//!
//! A bar's ends are dragged (each end is its own widget, labelled `"<foot> plant <n> start"` /
//! `"… end"`); the plant moves once, on release, so one drag is one undo step. Every change goes
//! out as an [`EditCommand::Plants`].

use eframe::egui::{self, Color32, Rect, Sense, Stroke, Ui};

use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::model::document::Document;
use crate::model::edit::EditCommand;
use crate::model::mocap::{CleanupSettings, PlantSettings};
use crate::model::plant_track::{PlantEdit, source_clip};

/// Height of one foot's row of bars, points.
const ROW_HEIGHT: f32 = 18.0;
/// Width of the label column left of the bars, points.
const LABEL_WIDTH: f32 = 110.0;
/// Half-width of a bar end's grab handle, points.
const HANDLE: f32 = 4.0;

/// The Mocap panel's state (owned by the app).
#[derive(Clone, Debug, Default)]
pub struct MocapPanel {
    /// The selected plant (index into the track's plants).
    pub selected: Option<usize>,
    /// The bar end being dragged.
    drag: Option<EndDrag>,
    /// The before/after plots.
    pub plots: super::mocap_plots::MocapPlots,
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
fn current_frame(doc: &Document, last: usize) -> usize {
    let rate = source_clip(doc).map_or(0.0, |c| c.frame_rate);
    ((doc.time * rate).round().max(0.0) as usize).min(last)
}

/// The last frame of the clip plants are read from (0 without one).
fn last_frame(doc: &Document) -> usize {
    source_clip(doc).map_or(0, |c| (c.duration.max(0.0) * c.frame_rate).round() as usize)
}

/// Maps frames to x across a row's bar area.
#[derive(Copy, Clone, Debug)]
struct FrameScale {
    left: f32,
    width: f32,
    last: usize,
}

impl FrameScale {
    fn x_of(self, frame: usize) -> f32 {
        self.left + self.width * frame as f32 / self.last.max(1) as f32
    }

    fn frame_of(self, x: f32) -> usize {
        let t = ((x - self.left) / self.width.max(1.0)).clamp(0.0, 1.0);
        (t * self.last as f32).round() as usize
    }
}

impl Panel for MocapPanel {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let doc = view.document;
        let track = &doc.plant_track;
        if self.selected.is_some_and(|i| i >= track.plants.len()) {
            self.selected = None;
        }
        let edit = |e: PlantEdit| Command::Edit(EditCommand::Plants(e));
        let has_clip = source_clip(doc).is_some();
        let last = last_frame(doc);
        ui.horizontal(|ui| {
            if ui
                .add_enabled(has_clip, egui::Button::new("Detect plants"))
                .clicked()
            {
                out.push(edit(PlantEdit::Detect(PlantSettings::default())));
            }
            let foot = self
                .selected
                .map(|i| track.plants[i].foot)
                .or_else(|| track.feet.first().map(|f| f.bone));
            if let Some(foot) = foot.filter(|_| has_clip)
                && ui.button("Add plant").clicked()
            {
                let start = current_frame(doc, last);
                let end = (start + 10).min(last);
                out.push(edit(PlantEdit::Add { foot, start, end }));
            }
            if let Some(i) = self.selected
                && ui.button("Delete plant").clicked()
            {
                out.push(edit(PlantEdit::Delete(i)));
                self.selected = None;
            }
            if ui
                .add_enabled(has_clip, egui::Button::new("Clean up"))
                .clicked()
            {
                out.push(edit(PlantEdit::Clean(CleanupSettings::default())));
            }
            ui.label(format!("{} plants", track.plants.len()));
        });
        for row in 0..track.feet.len() {
            self.foot_row(ui, doc, row, last, out);
        }
        if let Some(report) = &track.report {
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| metrics_table(ui, report));
                ui.vertical(|ui| self.plots.ui(ui, doc, view.revision));
            });
        }
    }
}

impl MocapPanel {
    /// One foot's row: its name, then its plants as bars with draggable ends.
    fn foot_row(
        &mut self,
        ui: &mut Ui,
        doc: &Document,
        row: usize,
        last: usize,
        out: &mut Vec<Command>,
    ) {
        let track = &doc.plant_track;
        let foot = &track.feet[row];
        let (rect, _) =
            ui.allocate_exact_size(egui::vec2(ui.available_width(), ROW_HEIGHT), Sense::hover());
        let painter = ui.painter_at(rect);
        painter.text(
            rect.left_center() + egui::vec2(4.0, 0.0),
            egui::Align2::LEFT_CENTER,
            &foot.name,
            egui::FontId::proportional(12.0),
            ui.visuals().text_color(),
        );
        let bars = Rect::from_min_max(rect.min + egui::vec2(LABEL_WIDTH, 0.0), rect.max);
        painter.rect_filled(bars, 2.0, ui.visuals().extreme_bg_color);
        let scale = FrameScale {
            left: bars.left(),
            width: bars.width(),
            last,
        };
        let now = scale.x_of(current_frame(doc, last));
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
            let selected = self.selected == Some(i);
            let alpha = (80.0 + 175.0 * plant.confidence.clamp(0.0, 1.0)) as u8;
            let fill = if selected {
                Color32::from_rgb(240, 190, 60)
            } else {
                Color32::from_rgba_unmultiplied(90, 160, 230, alpha)
            };
            painter.rect_filled(bar, 2.0, fill);
            let label = format!("{} plant {}", foot.name, n + 1);
            let body = ui.interact(
                bar,
                ui.make_persistent_id(("ossa.plant", i)),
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
        let id = ui.make_persistent_id(("ossa.plant end", index, is_end));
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

/// The before/after metrics of the last cleanup as a small grid.
fn metrics_table(ui: &mut Ui, report: &crate::model::mocap::BeforeAfter) {
    let (b, a) = (&report.before, &report.after);
    egui::Grid::new("ossa.mocap.metrics")
        .striped(true)
        .show(ui, |ui| {
            ui.strong("Metric");
            ui.strong("Before");
            ui.strong("After");
            ui.end_row();
            let rows = [
                ("Drift (largest)", b.drift_max, a.drift_max),
                (
                    "Planted speed (mean)",
                    b.contact_speed_mean,
                    a.contact_speed_mean,
                ),
                ("Skating ratio", b.skating_ratio, a.skating_ratio),
                (
                    "Bone length change",
                    b.bone_length_change_max,
                    a.bone_length_change_max,
                ),
                (
                    "Root correction",
                    b.root_correction_max,
                    a.root_correction_max,
                ),
                ("Joint jump (largest)", b.joint_jump_max, a.joint_jump_max),
            ];
            for (name, before, after) in rows {
                ui.label(name);
                ui.label(format!("{before:.4}"));
                ui.label(format!("{after:.4}"));
                ui.end_row();
            }
        });
}
