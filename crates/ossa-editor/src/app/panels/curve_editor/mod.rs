//! The curve editor (egui_plot): the curves of the selected bone's coordinates (every animated
//! channel when no bone is selected) over time, angles in degrees, with a legend beside the plot
//! (Legend in the toolbar hides it), value ticks in ° or m, the current-time
//! cursor and the keys as points. Drag keys (time snapped to frames) and Bézier handles, click or
//! Ctrl+drag to select (Shift adds), set the interpolation or handle type of the selection, frame
//! all (Home while hovered, or the button), normalize the view. Quaternion tracks show as Euler
//! angles in a chosen order or as their four components.
//!
//! Each frame: `layout` picks the lines, the visible time range and the framing and `sampling`
//! samples them (both pure, no egui); `buffers` fills reused point buffers, decimated to the
//! plot's pixel width (one sample per pixel, at most one key marker per two pixels); `draw`
//! draws them and hit-tests the pointer (`hit`) inside `plot.show`, as in the egui_plot
//! interaction example; `interact` turns the gestures into edits after it; `toolbar` is the row
//! above the plot. Plot panning is off while a key or handle is hovered or dragged.

mod buffers;
mod draw;
mod hit;
mod interact;
mod layout;
mod lines;
mod markers;
mod sampled;
mod sampling;
mod scale_curves;
mod toolbar;

use eframe::egui::{self, Pos2, Ui};
use egui_plot::PlotBounds;

pub use layout::{Plotted, QuaternionView, plotted_lines};

use crate::model::animation::{Channel, Clip, KeyRef};
use crate::model::document::Document;
use crate::model::edit::EditCommand;
use crate::model::rotation::EulerOrder;
use layout::{Framing, TimeRange};

/// A key as drawn in the last frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DrawnKey {
    /// The key.
    pub key: KeyRef,
    /// Which line (index into [`CurveEditorState::lines`]).
    pub line: usize,
    /// Where it was drawn (time, display value).
    pub at: [f64; 2],
    /// Where it was on screen.
    pub screen: Pos2,
}

/// The curve editor's state (owned by the app, `Default`).
#[derive(Clone, Debug)]
pub struct CurveEditorState {
    /// Selected keys by channel and time.
    pub selected: Vec<(Channel, f64)>,
    /// How rotation tracks are plotted.
    pub quaternion_view: QuaternionView,
    /// Show each curve scaled to [−1, 1] (values cannot be dragged then).
    pub normalize: bool,
    /// Snap dragged key times to frames.
    pub snap_to_frames: bool,
    /// Frame all curves on the next frame.
    pub frame_all: bool,
    /// Whether the legend shows beside the plot.
    pub show_legend: bool,
    /// The lines drawn in the last frame, with their legend names.
    pub lines: Vec<(Plotted, String)>,
    /// The keys drawn in the last frame (after decimation).
    pub drawn_keys: Vec<DrawnKey>,
    /// Curve samples drawn in the last frame.
    pub samples_drawn: usize,
    /// Lines resampled by the last refill (a refill resamples only the lines that changed).
    pub lines_resampled: usize,
    /// Animated coordinates left out of the plot (past `MAX_PLOTTED_LINES`).
    pub coordinates_left_out: usize,
    /// The plot's rectangle in the last frame (the legend is beside it).
    pub plot_rect: egui::Rect,
    drag: Option<interact::Drag>,
    hovered: Option<hit::Hit>,
    bounds: Option<PlotBounds>,
    width_px: f32,
    buffers: buffers::PlotBuffers,
    /// Framed for these lines, with keys spanning a range (re-frame when either changes).
    framed: Option<(Vec<Plotted>, bool)>,
    /// What the lines and buffers were last made from, and the framing that gave.
    filled_from: Option<(FillKey, Framing)>,
    /// The key selection they were made with.
    filled_selected: Vec<(Channel, f64)>,
    /// The shown imported animation's scale channels (read-only curves).
    pub scale_curves: scale_curves::ScaleCurves,
}

/// Everything the plotted lines and the buffers are made from besides the document's content,
/// which `revision` stands for: the buffers are refilled only when this changes (hovering,
/// playing and panning-free frames reuse them).
#[derive(Clone, Debug, PartialEq)]
struct FillKey {
    /// The document's revision (grows with every edit, undo and redo).
    revision: u64,
    /// Safety net for a document replaced by one with the same revision: its clip's key count,
    /// duration and coordinate count.
    shape: (usize, f64, usize),
    /// The selected bone.
    selection: Option<usize>,
    /// How rotation tracks are plotted.
    view: QuaternionView,
    /// The sampled time range, samples per line, normalization and drag offset.
    sampling: (TimeRange, usize, bool, [f64; 2]),
}

impl Default for CurveEditorState {
    fn default() -> Self {
        CurveEditorState {
            selected: Vec::new(),
            quaternion_view: QuaternionView::Euler(EulerOrder::XYZ),
            normalize: false,
            snap_to_frames: true,
            frame_all: true,
            show_legend: true,
            lines: Vec::new(),
            drawn_keys: Vec::new(),
            samples_drawn: 0,
            lines_resampled: 0,
            coordinates_left_out: 0,
            plot_rect: egui::Rect::NOTHING,
            drag: None,
            hovered: None,
            bounds: None,
            width_px: 600.0,
            buffers: buffers::PlotBuffers::default(),
            framed: None,
            filled_from: None,
            filled_selected: Vec::new(),
            scale_curves: scale_curves::ScaleCurves::default(),
        }
    }
}

impl CurveEditorState {
    /// The plot bounds shown in the last frame, `[min, max]` (each `[time, value]`).
    pub fn shown_bounds(&self) -> Option<[[f64; 2]; 2]> {
        self.bounds.map(|b| [b.min(), b.max()])
    }
}

/// The key references of the selection (those that still exist).
pub fn selected_refs(state: &CurveEditorState, clip: &Clip) -> Vec<KeyRef> {
    state
        .selected
        .iter()
        .filter_map(|&(c, t)| clip.key_ref_at(c, t))
        .collect()
}

/// Draws the curve editor of `doc` at its `revision` (the editor's: it grows with every change
/// of the document, so unchanged curves are not resampled); returns the edits it asks for.
pub fn show(
    ui: &mut Ui,
    state: &mut CurveEditorState,
    doc: &Document,
    selection: Option<usize>,
    revision: u64,
) -> Vec<EditCommand> {
    let mut out = Vec::new();
    // An imported animation shown as is: its scale channels, read-only (it has no keys).
    if state.scale_curves.fill(doc, selection) {
        state.scale_curves.show(ui, doc.time);
        return out;
    }
    let Some(clip) = doc.clip.as_ref() else {
        state.lines.clear();
        state.drawn_keys.clear();
        ui.label(egui::RichText::new("No clip: key a pose (I) to start an animation.").weak());
        return out;
    };
    toolbar::toolbar(ui, state, clip, &mut out);
    let framing = refill(state, doc, clip, selection, revision);
    if state.coordinates_left_out > 0 {
        ui.label(
            egui::RichText::new(format!(
                "Showing the first {} curves; {} more animated coordinates: select a bone to see its own",
                state.lines.len(),
                state.coordinates_left_out
            ))
            .weak(),
        );
    }
    let axis = layout::value_axis(doc, &state.lines, state.normalize);
    if state.show_legend {
        egui::Panel::left("ossa.curves.legend")
            .resizable(true)
            .default_size(190.0)
            .min_size(80.0)
            .show(ui, |ui| draw::legend(ui, &state.lines));
    }
    let height = ui.available_height().max(120.0);
    let box_mode = ui.input(|i| i.modifiers.command);
    let plotted = draw::PlotFrame {
        lines: &state.lines,
        buffers: &state.buffers,
        drawn: &mut state.drawn_keys,
        time: doc.time,
        frame_to: std::mem::take(&mut state.frame_all)
            .then(|| framing.plot_bounds(clip.duration, axis.min_half_span)),
        panning: state.hovered.is_none() && state.drag.is_none() && !box_mode,
        height,
        axis,
    }
    .show(ui);
    state.bounds = Some(plotted.bounds);
    state.width_px = plotted.response.rect.width();
    state.plot_rect = plotted.response.rect;
    state.hovered = plotted.hit;
    let (shift, command) = ui.input(|i| (i.modifiers.shift, i.modifiers.command));
    let input = interact::PlotInput {
        doc,
        clip,
        response: &plotted.response,
        hit: plotted.hit,
        pointer: plotted.pointer,
        shift,
        command,
    };
    input.run(state, &mut out);
    if state.drag.is_some() {
        ui.ctx().request_repaint();
    }
    if plotted.response.hovered() && interact::take_frame_all(ui.ctx()) {
        state.frame_all = true;
        ui.ctx().request_repaint();
    }
    out
}

/// Picks the lines and samples them over the visible time range into the plot buffers (and
/// the drawn keys), unless nothing they are made from changed since the last frame; returns
/// the box around every key.
fn refill(
    state: &mut CurveEditorState,
    doc: &Document,
    clip: &Clip,
    selection: Option<usize>,
    revision: u64,
) -> Framing {
    state.lines_resampled = 0;
    let shown = state.bounds.map(|b| TimeRange {
        start: b.min()[0],
        end: b.max()[0],
    });
    let drag_offset = state.drag.map_or([0.0, 0.0], |drag| {
        drag.key_offset(clip.frame_rate, state.snap_to_frames, state.normalize)
    });
    let range = TimeRange::visible(shown, state.frame_all, clip.duration);
    let key = |state: &CurveEditorState, count| FillKey {
        revision,
        shape: (clip.key_count(), clip.duration, doc.pose.len()),
        selection,
        view: state.quaternion_view,
        sampling: (range, count, state.normalize, drag_offset),
    };
    let count = layout::sample_count(state.width_px, state.lines.len());
    if let Some((filled, framing)) = &state.filled_from
        && !state.frame_all
        && *filled == key(state, count)
        && state.filled_selected == state.selected
    {
        return *framing;
    }
    let plotted = plotted_lines(doc, clip, selection, state.quaternion_view);
    state.lines = plotted.lines;
    state.coordinates_left_out = plotted.coordinates_left_out;
    let spans = clip.key_count() > 1;
    if layout::needs_reframe(state.framed.as_ref(), &state.lines, spans) {
        state.frame_all = true;
        state.framed = Some((state.lines.iter().map(|l| l.0).collect(), spans));
    }
    let count = layout::sample_count(state.width_px, state.lines.len());
    let filled = buffers::FillBuffers {
        doc,
        clip,
        lines: &state.lines,
        selected: &state.selected,
        order: state.quaternion_view.euler_order(),
        range,
        samples_per_line: count,
        normalize: state.normalize,
        drag_offset,
    }
    .run(&mut state.buffers, &mut state.drawn_keys);
    state.samples_drawn = filled.samples;
    state.lines_resampled = filled.resampled;
    state.filled_from = Some((key(state, count), filled.framing));
    state.filled_selected.clone_from(&state.selected);
    filled.framing
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::animation::{Curve, Key, KeyMode};
    use crate::model::rigs;

    /// The humanoid with every coordinate keyed at 0 s and 1 s (a different pose at each).
    fn keyed_humanoid() -> Document {
        let mut doc = Document::new("humanoid", rigs::humanoid());
        let mut clip = Clip::new("walk", &doc.skeleton);
        let all: Vec<usize> = (0..doc.pose.len()).collect();
        clip.key_pose(&doc.skeleton, &doc.pose, 0.0, &all, KeyMode::Nearest);
        let mut pose = doc.pose.clone();
        let hinge = doc.skeleton.layout().index("knee_l.angle");
        pose[hinge.expect("the humanoid has a left knee")] = 1.0;
        clip.key_pose(&doc.skeleton, &pose, 1.0, &all, KeyMode::Nearest);
        clip.extend_to_keys();
        doc.clip = Some(clip);
        doc
    }

    /// The curve editor's state after four frames of `doc` at `revision` (600 × 300 points;
    /// the first frame frames the view, the next ones sample the range it shows).
    fn shown(ctx: &egui::Context, state: &mut CurveEditorState, doc: &Document, revision: u64) {
        for _ in 0..4 {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    Pos2::ZERO,
                    egui::vec2(600.0, 300.0),
                )),
                ..Default::default()
            };
            let mut out = ctx.run_ui(input, |ui| {
                let _ = show(ui, state, doc, None, revision);
            });
            out.textures_delta.clear();
        }
    }

    #[test]
    fn an_edit_resamples_only_the_changed_curve_and_gives_what_a_fresh_editor_shows() {
        let mut doc = keyed_humanoid();
        let ctx = egui::Context::default();
        let mut state = CurveEditorState::default();
        shown(&ctx, &mut state, &doc, 1);
        let before = state.buffers.line_generations.clone();
        let knee = doc.skeleton.layout().index("knee_l.angle");
        let knee = knee.expect("a left knee");
        let curve = Curve::from_keys(vec![Key::new(0.0, 0.2), Key::new(1.0, -0.4)]);
        let clip = doc.clip.as_mut().expect("a clip");
        *clip.curve_mut(knee).expect("the knee's curve") = curve.expect("finite keys");
        shown(&ctx, &mut state, &doc, 2);
        let knee_line = state
            .lines
            .iter()
            .position(|l| l.0 == Plotted::Scalar(knee));
        let knee_line = knee_line.expect("the knee's line is plotted");
        let changed: Vec<usize> = (0..state.lines.len())
            .filter(|&l| state.buffers.line_generations[l] != before[l])
            .collect();
        assert_eq!(changed, [knee_line], "only the edited curve is resampled");
        let mut fresh = CurveEditorState::default();
        shown(&egui::Context::default(), &mut fresh, &doc, 2);
        let time_range = |s: &CurveEditorState| s.shown_bounds().map(|[min, max]| [min[0], max[0]]);
        assert_eq!(
            time_range(&fresh),
            time_range(&state),
            "the same time range is sampled"
        );
        assert_eq!(
            fresh.buffers.samples, state.buffers.samples,
            "the reused and resampled lines are what a fresh editor samples"
        );
        assert_eq!(fresh.buffers.keys, state.buffers.keys);
    }
}
