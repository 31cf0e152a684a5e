//! The Mocap panel (a tab beside the curve editor and the dope sheet): the foot plants of the
//! open clip as bars, one row per foot, over the clip's frames (drawn and edited by
//! [`super::plant_bars`], as on the timeline and in the dope sheet); buttons to detect plants,
//! add one at the current frame, delete the selected one and clean the motion; the detection
//! settings and Re-detect; after a cleanup the before/after metrics.

use eframe::egui::{self, Ui};

use super::plant_bars::{FrameScale, PlantBars, RowsAt, current_frame, last_frame};
use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::model::edit::EditCommand;
use crate::model::mocap::{CleanupSettings, PlantSettings};
use crate::model::plant_track::{PlantEdit, source_clip};

/// Width of the label column left of the bars, points.
const LABEL_WIDTH: f32 = 110.0;

/// The Mocap panel's state (owned by the app).
#[derive(Clone, Debug, Default)]
pub struct MocapPanel {
    /// The plant bars (their selection is the one the timeline and dope sheet show too).
    pub bars: PlantBars,
    /// The detection settings Re-detect uses.
    pub detection: super::plant_settings::DetectionForm,
    /// The before/after plots.
    pub plots: super::mocap_plots::MocapPlots,
}

impl Panel for MocapPanel {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let doc = view.document;
        let track = &doc.plant_track;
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
                .bars
                .selected
                .and_then(|i| track.plants.get(i))
                .map(|p| p.foot)
                .or_else(|| track.feet.first().map(|f| f.bone));
            if let Some(foot) = foot.filter(|_| has_clip)
                && ui.button("Add plant").clicked()
            {
                let start = current_frame(doc, last);
                let end = (start + 10).min(last);
                out.push(edit(PlantEdit::Add { foot, start, end }));
            }
            if self.bars.selected.is_some()
                && ui
                    .button("Delete plant")
                    .on_hover_text(Command::DeleteSelectedPlant.tooltip())
                    .clicked()
            {
                out.push(Command::DeleteSelectedPlant);
            }
            if ui
                .add_enabled(has_clip, egui::Button::new("Clean up"))
                .clicked()
            {
                out.push(edit(PlantEdit::Clean(CleanupSettings::default())));
            }
            ui.label(format!("{} plants", track.plants.len()));
        });
        self.detection.ui(ui, has_clip, view.selected, out);
        let at = RowsAt {
            prefix: "",
            name_width: LABEL_WIDTH,
        };
        self.bars
            .rows(ui, doc, at, |l, r| FrameScale::across(l, r, last), out);
        if let Some(report) = &track.report {
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| metrics_table(ui, report));
                ui.vertical(|ui| self.plots.ui(ui, doc, view.revision));
            });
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
