//! The curve editor (egui_plot): the curves of the selected bone's coordinates (every animated
//! channel when no bone is selected) over time, angles in degrees, with a legend, the current-time
//! cursor and the keys as points. Drag keys (time snapped to frames) and Bézier handles, click or
//! Ctrl+drag to select (Shift adds), set the interpolation or handle type of the selection, frame
//! all (Home while hovered, or the button), normalize the view. Quaternion tracks show as Euler
//! angles in a chosen order or as their four components.
//!
//! As in the egui_plot interaction example, hit testing happens inside `plot.show` and the edits
//! after it; plot panning is off while a key or handle is hovered or dragged. Drawing is
//! decimated to the plot's pixel width (one sample per pixel, at most one key marker per two
//! pixels), with sample buffers reused between frames.

use eframe::egui;
use eframe::egui::{Color32, Pos2, Ui};
use egui_plot::{
    Legend, Line, MarkerShape, Plot, PlotBounds, PlotPoint, PlotPoints, Points, VLine,
};

use super::shortcuts::{Command, shortcut_for};
use crate::model::animation::{
    AnimationEdit, Channel, Clip, Handle, HandleType, Interpolation, KeyRef, Side, bone_dofs,
};
use crate::model::document::Document;
use crate::model::edit::EditCommand;
use crate::model::rotation::{EulerOrder, quat_to_euler_nearest};

/// How rotation tracks are plotted.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum QuaternionView {
    /// As three Euler angles in this order (degrees).
    Euler(EulerOrder),
    /// As the four components w, x, y, z.
    Components,
}

/// One line of the plot.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Plotted {
    /// The scalar curve of a coordinate.
    Scalar(usize),
    /// Euler angle `axis` (0..3) of rotation track `track`.
    Euler(usize, usize),
    /// Component `component` (w, x, y, z) of rotation track `track`.
    Component(usize, usize),
}

impl Plotted {
    /// The channel whose keys the line shows.
    pub fn channel(self) -> Channel {
        match self {
            Plotted::Scalar(d) => Channel::Curve(d),
            Plotted::Euler(t, _) | Plotted::Component(t, _) => Channel::Rotation(t),
        }
    }
}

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

/// What the pointer is over.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Hit {
    Key(usize),
    Handle {
        line: usize,
        key: KeyRef,
        side: Side,
    },
}

/// A gesture in progress.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Drag {
    Keys {
        start: PlotPoint,
        current: PlotPoint,
        vertical: bool,
    },
    Handle {
        line: usize,
        key: KeyRef,
        side: Side,
        current: PlotPoint,
    },
    Box {
        start: PlotPoint,
        current: PlotPoint,
    },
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
    /// The lines drawn in the last frame, with their legend names.
    pub lines: Vec<(Plotted, String)>,
    /// The keys drawn in the last frame (after decimation).
    pub drawn_keys: Vec<DrawnKey>,
    /// Curve samples drawn in the last frame.
    pub samples_drawn: usize,
    drag: Option<Drag>,
    hovered: Option<Hit>,
    bounds: Option<PlotBounds>,
    width_px: f32,
    buffers: Vec<Vec<PlotPoint>>,
    key_buffers: Vec<Vec<PlotPoint>>,
    selected_buffer: Vec<PlotPoint>,
    handle_buffers: Vec<Vec<PlotPoint>>,
    handle_owners: Vec<Vec<(KeyRef, Side)>>,
    /// Framed for these lines, with keys spanning a range (re-frame when either changes).
    framed: Option<(Vec<Plotted>, bool)>,
}

impl Default for CurveEditorState {
    fn default() -> Self {
        CurveEditorState {
            selected: Vec::new(),
            quaternion_view: QuaternionView::Euler(EulerOrder::XYZ),
            normalize: false,
            snap_to_frames: true,
            frame_all: true,
            lines: Vec::new(),
            drawn_keys: Vec::new(),
            samples_drawn: 0,
            drag: None,
            hovered: None,
            bounds: None,
            width_px: 600.0,
            buffers: Vec::new(),
            key_buffers: Vec::new(),
            selected_buffer: Vec::new(),
            handle_buffers: Vec::new(),
            handle_owners: Vec::new(),
            framed: None,
        }
    }
}

/// The lines to plot: the selected bone's channels, or every animated channel.
pub fn plotted_lines(
    doc: &Document,
    clip: &Clip,
    selection: Option<usize>,
    view: QuaternionView,
) -> Vec<(Plotted, String)> {
    let layout = doc.skeleton.layout();
    let dofs: Vec<usize> = match selection.filter(|&b| b < doc.skeleton.len()) {
        Some(b) => bone_dofs(&doc.skeleton, &[b]),
        None => (0..layout.len()).filter(|&d| clip.is_animated(d)).collect(),
    };
    let mut out = Vec::new();
    let mut tracks_done = Vec::new();
    for d in dofs {
        let info = &layout.dofs()[d];
        match clip.track_of_dof(d) {
            None => {
                let unit = if info.kind.is_angle() { " (°)" } else { "" };
                out.push((Plotted::Scalar(d), format!("{}{unit}", info.name)));
            }
            Some(t) if !tracks_done.contains(&t) => {
                tracks_done.push(t);
                let bone = &doc.skeleton.bones()[clip.tracks()[t].bone].name;
                match view {
                    QuaternionView::Euler(order) => {
                        let letters = order.name();
                        for (axis, letter) in letters.chars().enumerate().take(3) {
                            out.push((
                                Plotted::Euler(t, axis),
                                format!("{bone} {letters}.{letter} (°)"),
                            ));
                        }
                    }
                    QuaternionView::Components => {
                        for (c, name) in ["w", "x", "y", "z"].iter().enumerate() {
                            out.push((Plotted::Component(t, c), format!("{bone}.q{name}")));
                        }
                    }
                }
            }
            Some(_) => {}
        }
    }
    out
}

/// Display factor of a line (degrees for angles).
fn unit_factor(doc: &Document, line: Plotted) -> f64 {
    match line {
        Plotted::Scalar(d) if doc.skeleton.layout().dofs()[d].kind.is_angle() => {
            180.0 / std::f64::consts::PI
        }
        Plotted::Euler(..) => 180.0 / std::f64::consts::PI,
        _ => 1.0,
    }
}

/// The line's value at each of `times` (display units), continuous for Euler views.
fn values_at(
    doc: &Document,
    clip: &Clip,
    line: Plotted,
    order: EulerOrder,
    times: impl Iterator<Item = f64>,
    mut emit: impl FnMut(f64, f64),
) {
    let factor = unit_factor(doc, line);
    match line {
        Plotted::Scalar(d) => {
            let Some(curve) = clip.curve(d) else { return };
            let rest = doc.pose.get(d).copied().unwrap_or(0.0);
            for t in times {
                emit(t, curve.sample(t).unwrap_or(rest) * factor);
            }
        }
        Plotted::Component(track, c) => {
            let tr = &clip.tracks()[track].track;
            for t in times {
                if let Some(q) = tr.sample(t) {
                    emit(t, [q.w, q.x, q.y, q.z][c]);
                }
            }
        }
        Plotted::Euler(track, axis) => {
            let tr = &clip.tracks()[track].track;
            let mut reference = [0.0; 3];
            for t in times {
                if let Some(q) = tr.sample(t) {
                    let e = quat_to_euler_nearest(order, q, reference).angles;
                    reference = e;
                    emit(t, e[axis] * factor);
                }
            }
        }
    }
}

/// The keys of a line: (index, time, display value).
fn line_keys(
    doc: &Document,
    clip: &Clip,
    line: Plotted,
    order: EulerOrder,
    out: &mut Vec<(usize, f64, f64)>,
) {
    out.clear();
    match line {
        Plotted::Scalar(d) => {
            let factor = unit_factor(doc, line);
            if let Some(c) = clip.curve(d) {
                out.extend(
                    c.keys()
                        .iter()
                        .enumerate()
                        .map(|(i, k)| (i, k.time, k.value * factor)),
                );
            }
        }
        Plotted::Euler(track, _) | Plotted::Component(track, _) => {
            let times = clip.tracks()[track].track.times();
            let mut i = 0;
            values_at(doc, clip, line, order, times.iter().copied(), |t, v| {
                out.push((i, t, v));
                i += 1;
            });
        }
    }
}

fn is_selected(state: &CurveEditorState, channel: Channel, time: f64) -> bool {
    selection_contains(&state.selected, channel, time)
}

fn selection_contains(selected: &[(Channel, f64)], channel: Channel, time: f64) -> bool {
    selected
        .iter()
        .any(|(c, t)| *c == channel && (t - time).abs() <= 1e-9)
}

/// Display-space normalization of a line: (offset, scale) so that shown = (v − offset)·scale.
fn normalization(keys: &[(usize, f64, f64)], on: bool) -> (f64, f64) {
    if !on || keys.is_empty() {
        return (0.0, 1.0);
    }
    let (lo, hi) = keys
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), k| {
            (lo.min(k.2), hi.max(k.2))
        });
    let half = 0.5 * (hi - lo);
    (0.5 * (hi + lo), if half > 1e-12 { 1.0 / half } else { 1.0 })
}

/// Draws the curve editor; returns the edits it asks for.
pub fn show(
    ui: &mut Ui,
    state: &mut CurveEditorState,
    doc: &Document,
    selection: Option<usize>,
) -> Vec<EditCommand> {
    let mut out = Vec::new();
    let Some(clip) = doc.clip.as_ref() else {
        state.lines.clear();
        state.drawn_keys.clear();
        ui.label(egui::RichText::new("No clip: key a pose (I) to start an animation.").weak());
        return out;
    };
    toolbar(ui, state, clip, &mut out);
    let order = match state.quaternion_view {
        QuaternionView::Euler(o) => o,
        QuaternionView::Components => EulerOrder::XYZ,
    };
    state.lines = plotted_lines(doc, clip, selection, state.quaternion_view);
    let plotted: Vec<Plotted> = state.lines.iter().map(|l| l.0).collect();
    let spans = clip.key_count() > 1;
    if state
        .framed
        .as_ref()
        .is_none_or(|(p, s)| *p != plotted || (*s != spans && spans))
    {
        state.frame_all = true;
        state.framed = Some((plotted, spans));
    }
    // Sample every line at one point per pixel over the visible time range (last frame's bounds).
    let (x0, x1) = match state.bounds {
        Some(b) if !state.frame_all => (b.min()[0], b.max()[0]),
        _ => (
            -0.05 * clip.duration.max(0.1),
            clip.duration.max(0.1) * 1.05,
        ),
    };
    let n = (state.width_px.max(50.0) as usize).min(4000);
    let n_lines = state.lines.len();
    state.buffers.resize_with(n_lines, Vec::new);
    state.key_buffers.resize_with(n_lines, Vec::new);
    state.handle_buffers.resize_with(n_lines, Vec::new);
    state.handle_owners.resize_with(n_lines, Vec::new);
    state.selected_buffer.clear();
    state.drawn_keys.clear();
    state.samples_drawn = 0;
    let drag_offset = match state.drag {
        Some(Drag::Keys {
            start,
            current,
            vertical,
        }) => {
            let dt = snap(current.x - start.x, clip.frame_rate, state.snap_to_frames);
            (
                dt,
                if vertical && !state.normalize {
                    current.y - start.y
                } else {
                    0.0
                },
            )
        }
        _ => (0.0, 0.0),
    };
    let mut keys = Vec::new();
    let mut frame_bounds: Option<[f64; 4]> = None;
    for (l, &(line, _)) in state.lines.iter().enumerate() {
        line_keys(doc, clip, line, order, &mut keys);
        let (offset, scale) = normalization(&keys, state.normalize);
        let buffer = &mut state.buffers[l];
        buffer.clear();
        values_at(
            doc,
            clip,
            line,
            order,
            (0..=n).map(|i| x0 + (x1 - x0) * i as f64 / n as f64),
            |t, v| buffer.push(PlotPoint::new(t, (v - offset) * scale)),
        );
        state.samples_drawn += buffer.len();
        let kb = &mut state.key_buffers[l];
        kb.clear();
        let hb = &mut state.handle_buffers[l];
        hb.clear();
        let owners = &mut state.handle_owners[l];
        owners.clear();
        let min_gap = 2.0 * (x1 - x0) / n as f64;
        let mut last_t = f64::NEG_INFINITY;
        let channel = line.channel();
        for &(index, t, v) in &keys {
            let shown = (v - offset) * scale;
            frame_bounds = Some(match frame_bounds {
                None => [t, shown, t, shown],
                Some([a, b, c, d]) => [a.min(t), b.min(shown), c.max(t), d.max(shown)],
            });
            let selected = selection_contains(&state.selected, channel, t);
            if !selected && (t < x0 || t > x1 || t - last_t < min_gap) {
                continue;
            }
            let at = if selected {
                let dv = if matches!(line, Plotted::Scalar(_)) {
                    drag_offset.1
                } else {
                    0.0
                };
                [t + drag_offset.0, shown + dv]
            } else {
                [t, shown]
            };
            last_t = t;
            state.drawn_keys.push(DrawnKey {
                key: KeyRef { channel, index },
                line: l,
                at,
                screen: Pos2::ZERO,
            });
            if selected {
                state.selected_buffer.push(PlotPoint::new(at[0], at[1]));
                if let (Plotted::Scalar(d), false) = (line, state.normalize)
                    && let Some(k) = clip.curve(d).and_then(|c| c.keys().get(index))
                    && k.interpolation == Interpolation::Bezier
                {
                    let f = unit_factor(doc, line);
                    for (h, side) in [(k.left, Side::Left), (k.right, Side::Right)] {
                        hb.push(PlotPoint::new(at[0] + h.dt, at[1] + h.dv * f));
                        owners.push((KeyRef { channel, index }, side));
                    }
                }
            } else {
                kb.push(PlotPoint::new(at[0], at[1]));
            }
        }
    }
    let plot_height = ui.available_height().max(120.0);
    let box_mode = ui.input(|i| i.modifiers.command);
    let panning = state.hovered.is_none() && state.drag.is_none() && !box_mode;
    let frame_all = std::mem::take(&mut state.frame_all);
    let time = doc.time;
    let lines = &state.lines;
    let buffers = &state.buffers;
    let key_buffers = &state.key_buffers;
    let handle_buffers = &state.handle_buffers;
    let handle_owners = &state.handle_owners;
    let selected_buffer = &state.selected_buffer;
    let drawn = &state.drawn_keys;
    let plot = Plot::new("ossa.curve_editor")
        .legend(Legend::default())
        .height(plot_height)
        .allow_drag(panning)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_axis_label("time (s)");
    let response = plot.show(ui, |plot_ui| {
        if frame_all {
            let [a, b, c, d] = frame_bounds.unwrap_or([0.0, -1.0, clip.duration.max(0.1), 1.0]);
            let mx = 0.05 * (c - a).max(0.1);
            let my = (0.1 * (d - b)).max(0.05 * b.abs().max(d.abs())).max(1e-3);
            plot_ui.set_plot_bounds(PlotBounds::from_min_max([a - mx, b - my], [c + mx, d + my]));
        }
        for (l, (_, name)) in lines.iter().enumerate() {
            let color = line_color(l);
            plot_ui.line(
                Line::new(name.clone(), PlotPoints::Borrowed(&buffers[l]))
                    .color(color)
                    .width(1.5),
            );
            if !key_buffers[l].is_empty() {
                plot_ui.points(
                    Points::new(name.clone(), PlotPoints::Borrowed(&key_buffers[l]))
                        .color(color)
                        .radius(3.0)
                        .shape(MarkerShape::Diamond)
                        .filled(true),
                );
            }
            if !handle_buffers[l].is_empty() {
                plot_ui.points(
                    Points::new(name.clone(), PlotPoints::Borrowed(&handle_buffers[l]))
                        .color(Color32::LIGHT_GRAY)
                        .radius(2.5)
                        .shape(MarkerShape::Circle),
                );
            }
        }
        if !selected_buffer.is_empty() {
            plot_ui.points(
                Points::new("selected", PlotPoints::Borrowed(selected_buffer))
                    .color(Color32::WHITE)
                    .radius(4.5)
                    .shape(MarkerShape::Diamond)
                    .filled(true),
            );
        }
        plot_ui.vline(
            VLine::new("time", time)
                .color(Color32::from_rgb(80, 160, 255))
                .width(1.5),
        );
        // Hit testing in screen space.
        let pointer = plot_ui.pointer_coordinate();
        let screens: Vec<Pos2> = drawn
            .iter()
            .map(|k| plot_ui.screen_from_plot(PlotPoint::new(k.at[0], k.at[1])))
            .collect();
        let mut hit: Option<(f32, Hit)> = None;
        if let Some(p) = pointer {
            let ps = plot_ui.screen_from_plot(p);
            for (i, s) in screens.iter().enumerate() {
                let d = s.distance(ps);
                if d < 8.0 && hit.is_none_or(|(best, _)| d < best) {
                    hit = Some((d, Hit::Key(i)));
                }
            }
            for (l, (hb, owners)) in handle_buffers.iter().zip(handle_owners).enumerate() {
                for (h, &(key, side)) in hb.iter().zip(owners) {
                    let d = plot_ui.screen_from_plot(*h).distance(ps);
                    if d < 7.0 && hit.is_none_or(|(best, _)| d < best) {
                        hit = Some((d, Hit::Handle { line: l, key, side }));
                    }
                }
            }
        }
        (hit.map(|h| h.1), pointer, screens, plot_ui.plot_bounds())
    });
    let (hit, pointer, screens, bounds) = response.inner;
    for (k, s) in state.drawn_keys.iter_mut().zip(screens) {
        k.screen = s;
    }
    state.bounds = Some(bounds);
    state.width_px = response.response.rect.width();
    state.hovered = hit;
    interact(
        ui,
        state,
        doc,
        clip,
        &response.response,
        hit,
        pointer,
        &mut out,
    );
    if response.response.hovered() && take_frame_all(ui.ctx()) {
        state.frame_all = true;
        ui.ctx().request_repaint();
    }
    out
}

/// Takes the "Frame all" shortcut (from the single table) out of this frame's input.
fn take_frame_all(ctx: &egui::Context) -> bool {
    let Some(shortcut) = shortcut_for(Command::FrameAll) else {
        return false;
    };
    let mut hit = false;
    ctx.input_mut(|input| {
        input.events.retain(|e| {
            let egui::Event::Key {
                key,
                pressed: true,
                modifiers,
                ..
            } = e
            else {
                return true;
            };
            let m = shortcut.matches(*modifiers, *key);
            hit |= m;
            !m
        });
    });
    hit
}

fn snap(dt: f64, frame_rate: f64, on: bool) -> f64 {
    if on {
        (dt * frame_rate).round() / frame_rate
    } else {
        dt
    }
}

fn line_color(i: usize) -> Color32 {
    const COLORS: [Color32; 8] = [
        Color32::from_rgb(230, 90, 90),
        Color32::from_rgb(110, 200, 90),
        Color32::from_rgb(90, 140, 240),
        Color32::from_rgb(230, 190, 70),
        Color32::from_rgb(190, 110, 230),
        Color32::from_rgb(80, 200, 200),
        Color32::from_rgb(240, 140, 60),
        Color32::from_rgb(170, 170, 170),
    ];
    COLORS[i % COLORS.len()]
}

/// Presses, drags and releases on the plot.
#[allow(clippy::too_many_arguments)]
fn interact(
    ui: &Ui,
    state: &mut CurveEditorState,
    doc: &Document,
    clip: &Clip,
    response: &egui::Response,
    hit: Option<Hit>,
    pointer: Option<PlotPoint>,
    out: &mut Vec<EditCommand>,
) {
    let shift = ui.input(|i| i.modifiers.shift);
    let command = ui.input(|i| i.modifiers.command);
    let drawn = state.drawn_keys.clone();
    let key_of = |i: usize| drawn.get(i).copied();
    if response.drag_started()
        && let Some(p) = pointer
    {
        state.drag = match hit {
            Some(Hit::Key(i)) => key_of(i).map(|k| {
                let time = clip
                    .channel_times(k.key.channel)
                    .get(k.key.index)
                    .copied()
                    .unwrap_or(k.at[0]);
                if !is_selected(state, k.key.channel, time) {
                    if !shift {
                        state.selected.clear();
                    }
                    state.selected.push((k.key.channel, time));
                }
                Drag::Keys {
                    start: p,
                    current: p,
                    vertical: matches!(state.lines.get(k.line), Some((Plotted::Scalar(_), _))),
                }
            }),
            Some(Hit::Handle { line, key, side }) => Some(Drag::Handle {
                line,
                key,
                side,
                current: p,
            }),
            None if command => Some(Drag::Box {
                start: p,
                current: p,
            }),
            None => None,
        };
    }
    if let (Some(p), Some(drag)) = (pointer, state.drag.as_mut()) {
        match drag {
            Drag::Keys { current, .. }
            | Drag::Handle { current, .. }
            | Drag::Box { current, .. } => *current = p,
        }
    }
    if response.drag_stopped()
        && let Some(drag) = state.drag.take()
    {
        finish_drag(state, doc, clip, drag, shift, out);
    }
    if response.clicked() {
        match hit.and_then(|h| if let Hit::Key(i) = h { key_of(i) } else { None }) {
            Some(k) => {
                let time = clip
                    .channel_times(k.key.channel)
                    .get(k.key.index)
                    .copied()
                    .unwrap_or(k.at[0]);
                if shift {
                    if let Some(pos) = state
                        .selected
                        .iter()
                        .position(|(c, t)| *c == k.key.channel && (t - time).abs() < 1e-9)
                    {
                        state.selected.remove(pos);
                    } else {
                        state.selected.push((k.key.channel, time));
                    }
                } else {
                    state.selected = vec![(k.key.channel, time)];
                }
            }
            None if !shift => state.selected.clear(),
            None => {}
        }
    }
    if state.drag.is_some() {
        ui.ctx().request_repaint();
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

fn finish_drag(
    state: &mut CurveEditorState,
    doc: &Document,
    clip: &Clip,
    drag: Drag,
    shift: bool,
    out: &mut Vec<EditCommand>,
) {
    match drag {
        Drag::Keys {
            start,
            current,
            vertical,
        } => {
            let dt = snap(current.x - start.x, clip.frame_rate, state.snap_to_frames);
            let dv_display = if vertical && !state.normalize {
                current.y - start.y
            } else {
                0.0
            };
            if dt == 0.0 && dv_display == 0.0 {
                return;
            }
            // One command per unit: angle curves move by radians, others by their own unit.
            let refs = selected_refs(state, clip);
            let (angles, others): (Vec<KeyRef>, Vec<KeyRef>) =
                refs.iter().partition(|k| match k.channel {
                    Channel::Curve(d) => doc.skeleton.layout().dofs()[d].kind.is_angle(),
                    Channel::Rotation(_) => false,
                });
            if !angles.is_empty() {
                out.push(EditCommand::Animation(AnimationEdit::MoveKeys {
                    keys: angles,
                    dt,
                    dv: dv_display.to_radians(),
                }));
            }
            if !others.is_empty() {
                out.push(EditCommand::Animation(AnimationEdit::MoveKeys {
                    keys: others,
                    dt,
                    dv: dv_display,
                }));
            }
            for (_, t) in &mut state.selected {
                *t += dt;
            }
        }
        Drag::Handle {
            line,
            key,
            side,
            current,
        } => {
            let Some(&(Plotted::Scalar(d), _)) = state.lines.get(line) else {
                return;
            };
            let Some(k) = clip.curve(d).and_then(|c| c.keys().get(key.index)) else {
                return;
            };
            let factor = unit_factor(doc, Plotted::Scalar(d));
            let handle = Handle {
                dt: current.x - k.time,
                dv: (current.y / factor) - k.value,
            };
            out.push(EditCommand::Animation(AnimationEdit::SetHandle {
                key,
                side,
                handle,
            }));
        }
        Drag::Box { start, current } => {
            if !shift {
                state.selected.clear();
            }
            let (tx0, tx1) = (start.x.min(current.x), start.x.max(current.x));
            let (vy0, vy1) = (start.y.min(current.y), start.y.max(current.y));
            for k in &state.drawn_keys {
                if (tx0..=tx1).contains(&k.at[0]) && (vy0..=vy1).contains(&k.at[1]) {
                    let time = clip
                        .channel_times(k.key.channel)
                        .get(k.key.index)
                        .copied()
                        .unwrap_or(k.at[0]);
                    if !is_selected(state, k.key.channel, time) {
                        state.selected.push((k.key.channel, time));
                    }
                }
            }
        }
    }
}

/// Interpolation, handle types, delete, flip, framing and view switches.
fn toolbar(ui: &mut Ui, state: &mut CurveEditorState, clip: &Clip, out: &mut Vec<EditCommand>) {
    let refs = selected_refs(state, clip);
    ui.horizontal_wrapped(|ui| {
        ui.label(format!("{} selected", refs.len()));
        ui.add_enabled_ui(!refs.is_empty(), |ui| {
            for i in Interpolation::ALL {
                if ui
                    .button(i.name())
                    .on_hover_text("Interpolation after the selected keys")
                    .clicked()
                {
                    out.push(EditCommand::Animation(AnimationEdit::SetInterpolation {
                        keys: refs.clone(),
                        interpolation: i,
                    }));
                }
            }
            let combo = egui::ComboBox::from_id_salt("ossa.curves.handles")
                .selected_text("Handles")
                .show_ui(ui, |ui| {
                    for h in HandleType::ALL {
                        if ui.selectable_label(false, h.name()).clicked() {
                            out.push(EditCommand::Animation(AnimationEdit::SetHandleType {
                                keys: refs.clone(),
                                handle_type: h,
                            }));
                        }
                    }
                });
            ui.ctx()
                .accesskit_node_builder(combo.response.id, |node| node.set_label("handle type"));
            if ui.button("Delete keys").clicked() {
                out.push(EditCommand::Animation(AnimationEdit::DeleteKeys {
                    keys: refs.clone(),
                }));
                state.selected.clear();
            }
            let rotation: Vec<KeyRef> = refs
                .iter()
                .copied()
                .filter(|k| matches!(k.channel, Channel::Rotation(_)))
                .collect();
            if !rotation.is_empty()
                && ui
                    .button("Flip")
                    .on_hover_text(
                        "Negate the rotation key: the path to its neighbours turns the other way",
                    )
                    .clicked()
            {
                for key in rotation {
                    out.push(EditCommand::Animation(AnimationEdit::FlipRotationKey {
                        key,
                    }));
                }
            }
        });
        ui.separator();
        if ui
            .button("Frame all")
            .on_hover_text("Fit every curve (Home over the plot)")
            .clicked()
        {
            state.frame_all = true;
        }
        if ui.toggle_value(&mut state.normalize, "Normalize").changed() {
            state.frame_all = true;
        }
        ui.checkbox(&mut state.snap_to_frames, "Snap");
        let text = match state.quaternion_view {
            QuaternionView::Euler(o) => format!("Quaternions as Euler {o}"),
            QuaternionView::Components => "Quaternions as w x y z".into(),
        };
        let combo = egui::ComboBox::from_id_salt("ossa.curves.quat_view")
            .selected_text(text)
            .show_ui(ui, |ui| {
                ui.selectable_value(
                    &mut state.quaternion_view,
                    QuaternionView::Components,
                    "components w x y z",
                );
                for o in EulerOrder::ALL.iter().filter(|o| o.intrinsic) {
                    ui.selectable_value(
                        &mut state.quaternion_view,
                        QuaternionView::Euler(*o),
                        format!("Euler {o}"),
                    );
                }
            });
        ui.ctx()
            .accesskit_node_builder(combo.response.id, |node| node.set_label("quaternion view"));
    });
}
