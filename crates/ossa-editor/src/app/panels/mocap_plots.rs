//! The Mocap panel's before/after plots: one foot's height above its floor and its horizontal
//! speed (fractions of the skeleton's height, and per second), over the frames, for the original
//! and the cleaned clip, with the foot's plants shaded. The series are computed once per document
//! revision.

use eframe::egui::{self, Color32, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoint, PlotPoints, Polygon};

use crate::model::document::Document;
use crate::model::mocap::{
    FootSignals, MotionFrames, PlantSettings, WorldPositions, skeleton_height,
};

/// One foot's series: height and speed before and after, and its plants' frame spans.
#[derive(Clone, Debug, Default)]
struct FootSeries {
    name: String,
    height: [Vec<PlotPoint>; 2],
    speed: [Vec<PlotPoint>; 2],
    plants: Vec<(f64, f64)>,
}

/// The plots' state: the chosen foot and the series of the last revision seen.
#[derive(Clone, Debug, Default)]
pub struct MocapPlots {
    /// The foot shown (index into the track's feet).
    pub foot: usize,
    revision: Option<u64>,
    feet: Vec<FootSeries>,
}

/// The signals of every foot of `doc` in `motion`.
fn signals(doc: &Document, motion: &MotionFrames) -> Vec<FootSignals> {
    let positions = WorldPositions::of(&doc.skeleton, motion);
    let height = skeleton_height(&doc.skeleton);
    let window = PlantSettings::default().window_frames(motion.frame_time);
    doc.plant_track
        .feet
        .iter()
        .map(|f| FootSignals::of(&positions, f.bone, motion.frame_time, height, window, None))
        .collect()
}

/// `values` against their frame numbers.
fn points(values: &[f64]) -> Vec<PlotPoint> {
    values
        .iter()
        .enumerate()
        .map(|(f, &v)| PlotPoint::new(f as f64, v))
        .collect()
}

impl MocapPlots {
    /// Recomputes the series when `revision` changed (only after a cleanup: both clips exist).
    fn update(&mut self, doc: &Document, revision: u64) {
        if self.revision == Some(revision) {
            return;
        }
        self.revision = Some(revision);
        self.feet.clear();
        let (Some(original), Some(cleaned)) = (&doc.plant_track.original, &doc.clip) else {
            return;
        };
        // A clip too long to sample (refused when cleaned) has no plot.
        let (Ok(original), Ok(cleaned)) = (
            MotionFrames::from_clip(original, &doc.pose),
            MotionFrames::from_clip(cleaned, &doc.pose),
        ) else {
            return;
        };
        let before = signals(doc, &original);
        let after = signals(doc, &cleaned);
        for ((foot, b), a) in doc.plant_track.feet.iter().zip(&before).zip(&after) {
            self.feet.push(FootSeries {
                name: foot.name.clone(),
                height: [points(&b.height), points(&a.height)],
                speed: [points(&b.speed), points(&a.speed)],
                plants: doc
                    .plant_track
                    .plants_of(foot.bone)
                    .map(|(_, p)| (p.start as f64, p.end as f64))
                    .collect(),
            });
        }
    }

    /// Draws the foot picker and the two plots (nothing before a cleanup).
    pub fn ui(&mut self, ui: &mut Ui, doc: &Document, revision: u64) {
        self.update(doc, revision);
        if self.feet.is_empty() {
            return;
        }
        self.foot = self.foot.min(self.feet.len() - 1);
        ui.horizontal(|ui| {
            ui.label("Plot:");
            for (i, f) in self.feet.iter().enumerate() {
                ui.selectable_value(&mut self.foot, i, f.name.as_str());
            }
        });
        let series = &self.feet[self.foot];
        let width = (ui.available_width() / 2.0 - 8.0).max(120.0);
        ui.horizontal(|ui| {
            plot(
                ui,
                "ossa.mocap.height",
                "height (H)",
                &series.height,
                &series.plants,
                width,
            );
            plot(
                ui,
                "ossa.mocap.speed",
                "speed (H/s)",
                &series.speed,
                &series.plants,
                width,
            );
        });
    }
}

/// One before/after plot with the plants shaded.
fn plot(
    ui: &mut Ui,
    id: &str,
    label: &str,
    lines: &[Vec<PlotPoint>; 2],
    plants: &[(f64, f64)],
    width: f32,
) {
    let top = lines
        .iter()
        .flatten()
        .map(|p| p.y)
        .fold(0.0f64, f64::max)
        .min(2.0);
    Plot::new(id)
        .width(width)
        .height(140.0)
        .y_axis_label(label)
        .x_axis_label("frame")
        .include_y(0.0)
        .include_y(top)
        .legend(Legend::default())
        .show(ui, |p| {
            for &(a, b) in plants {
                let corners = vec![[a, 0.0], [b, 0.0], [b, top], [a, top]];
                p.polygon(
                    Polygon::new("plants", PlotPoints::new(corners))
                        .fill_color(Color32::from_rgba_unmultiplied(90, 160, 230, 40))
                        .stroke(egui::Stroke::NONE),
                );
            }
            let colors = [
                Color32::from_rgb(230, 120, 90),
                Color32::from_rgb(110, 200, 110),
            ];
            for ((points, name), color) in lines.iter().zip(["before", "after"]).zip(colors) {
                p.line(Line::new(name, PlotPoints::Borrowed(points)).color(color));
            }
        });
}
