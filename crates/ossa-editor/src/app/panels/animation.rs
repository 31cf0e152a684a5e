//! The bottom panel's animation editors: the timeline, then the curve editor or the dope sheet,
//! all behind the one [`Panel`] contract. The curve editor keeps its own
//! `show(ui, state, doc, selection) -> Vec<EditCommand>`, which the adapter here turns into
//! [`Command`]s; the dope sheet pushes commands itself.

use eframe::egui::Ui;

use super::dope_sheet::{DopeSheetState, TrackScale};
use super::plant_bars::{FrameScale, RowsAt, last_frame};
use super::timeline::TimelineState;
use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::app::panels::curve_editor::CurveEditorState;
use crate::model::animation::time_span;
use crate::model::animation::{Channel, Clip, KeyClipboard, KeyRef};
use crate::model::document::Document;
use crate::model::plant_track::source_clip;

/// The animation editors' states: timeline, curve editor, dope sheet (owned by the app).
#[derive(Clone, Debug, Default)]
pub struct AnimationPanels {
    /// The timeline.
    pub timeline: TimelineState,
    /// The curve editor.
    pub curves: CurveEditorState,
    /// The dope sheet.
    pub dope_sheet: DopeSheetState,
    /// Whether the dope sheet is shown instead of the curve editor.
    pub show_dope_sheet: bool,
    /// The keys Ctrl+C copied last (Ctrl+V pastes them).
    pub key_clipboard: KeyClipboard,
    /// The Mocap panel (foot plants, cleanup).
    pub mocap: super::mocap::MocapPanel,
    /// Whether the Mocap panel is shown instead of the curve editor or dope sheet.
    pub show_mocap: bool,
}

impl AnimationPanels {
    /// The keys selected in the editor that shows (dope sheet or curve editor).
    pub fn selected_keys(&self, doc: &Document, clip: &Clip) -> Vec<KeyRef> {
        if self.show_dope_sheet {
            self.dope_sheet.selected_refs(doc, clip)
        } else {
            crate::app::panels::curve_editor::selected_refs(&self.curves, clip)
        }
    }
}

impl AnimationPanels {
    /// Makes `keys` (channel, time) the key selection of the dope sheet (their bones' rows) and
    /// of the curve editor.
    pub fn select_keys(&mut self, doc: &Document, keys: &[(Channel, f64)]) {
        let bone_of = |c: Channel| match c {
            Channel::Curve(d) => doc.skeleton.layout().dofs().get(d).map(|d| d.bone),
            Channel::Rotation(t) => doc.clip.as_ref()?.tracks().get(t).map(|t| t.bone),
        };
        self.curves.selected = keys.to_vec();
        self.dope_sheet.selected.clear();
        for &(c, t) in keys {
            let row = (bone_of(c), t);
            if row.0.is_some() && !self.dope_sheet.selected.contains(&row) {
                self.dope_sheet.selected.push(row);
            }
        }
    }

    /// The foot plants under the timeline's scrubber, on its time scale.
    fn timeline_plants(&mut self, ui: &mut Ui, doc: &Document, out: &mut Vec<Command>) {
        let Some(span) = time_span(doc) else {
            return;
        };
        let length = span.duration.max(1.0 / span.frame_rate);
        let at = RowsAt {
            prefix: "timeline ",
            name_width: 0.0,
        };
        self.plants_on(ui, doc, at, length, out);
    }

    /// The foot plants at the top of the dope sheet, on its time scale.
    fn dope_sheet_plants(&mut self, ui: &mut Ui, doc: &Document, out: &mut Vec<Command>) {
        let Some(clip) = doc.clip.as_ref() else {
            return;
        };
        let length = clip.duration.max(1.0 / clip.frame_rate);
        let at = RowsAt {
            prefix: "dope sheet ",
            name_width: super::dope_sheet::NAME_WIDTH,
        };
        self.plants_on(ui, doc, at, length, out);
    }

    /// The plant rows on a key track showing times 0 to `length` ([`TrackScale::within`]).
    fn plants_on(
        &mut self,
        ui: &mut Ui,
        doc: &Document,
        at: RowsAt<'_>,
        length: f64,
        out: &mut Vec<Command>,
    ) {
        let Some(rate) = source_clip(doc).map(|c| c.frame_rate) else {
            return;
        };
        let last = last_frame(doc);
        let scale = |l: f32, r: f32| {
            let track = TrackScale::within(l, r, length);
            FrameScale::of_times(|t| track.x_of(t), rate, last)
        };
        self.mocap.bars.rows(ui, doc, at, scale, out);
    }
}

impl Panel for AnimationPanels {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        self.timeline.ui(ui, view, out);
        self.timeline_plants(ui, view.document, out);
        let mocap = view.document.clip.is_some();
        self.show_mocap &= mocap;
        ui.horizontal(|ui| {
            let tabs = [
                (false, false, "Curves"),
                (true, false, "Dope sheet"),
                (false, true, "Mocap"),
            ];
            for (dope, mocap_tab, name) in tabs.into_iter().filter(|t| mocap || !t.1) {
                let on = self.show_dope_sheet == dope && self.show_mocap == mocap_tab;
                if ui.selectable_label(on, name).clicked() {
                    (self.show_dope_sheet, self.show_mocap) = (dope, mocap_tab);
                }
            }
        });
        if self.show_mocap {
            self.mocap.ui(ui, view, out);
        } else if self.show_dope_sheet {
            self.dope_sheet_plants(ui, view.document, out);
            self.dope_sheet.ui(ui, view, out);
        } else {
            self.curves.ui(ui, view, out);
        }
    }
}

impl Panel for CurveEditorState {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let edits = crate::app::panels::curve_editor::show(
            ui,
            self,
            view.document,
            view.selection,
            view.revision,
        );
        out.extend(edits.into_iter().map(Command::Edit));
    }
}

impl Panel for DopeSheetState {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        super::dope_sheet::show(ui, self, view.document, view.selection, out);
    }
}
