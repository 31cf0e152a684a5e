//! The timeline: transport (play/pause with Space, frame steps with ←/→, previous/next key with
//! ↓/↑, start/end, loop, speed), the current time and frame, a scrubber with the keys of the
//! selected bone, keying (I: the selected bone and every coordinate changed since its last key,
//! all bones when none is selected, or the hovered coordinate only; Alt+I deletes; the record button keys every change), the clip's frame rate
//! and range, the Euler filter, mirroring the pose, and making a clip from an imported animation.
//!
//! The panel draws from the [`ViewContext`] and pushes [`Command`]s; the app hands the timeline's
//! commands (keys, buttons, the scrubber) back to [`TimelineState::run`], which turns them into
//! [`EditCommand`]s. Moving away from a time whose pose has unkeyed changes on animated
//! coordinates asks first (key them, discard them, or stay) instead of losing them silently.

use eframe::egui;
use eframe::egui::{Color32, Pos2, Sense, Stroke, Ui, Vec2};

use super::dope_sheet::{TrackScale, diamond};
use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::model::animation::{
    AnimationEdit, Clip, KeyMode, KeyState, ReduceTolerance, TimeSpan, bone_dofs,
    clip_from_imported, key_state, mirror_pose, reduce_clip, shown_frame_rate, shown_imported,
    time_span, unkeyed_changes,
};
use crate::model::document::Document;
use crate::model::edit::EditCommand;

/// The timeline's state (owned by the app, `Default`).
#[derive(Clone, Debug)]
pub struct TimelineState {
    /// Whether playback runs.
    pub playing: bool,
    /// Playback speed (1 = real time).
    pub speed: f64,
    /// Record: every change of an animated or keyed pose is keyed at once.
    pub autokey: bool,
    /// How keys take the pose's values.
    pub key_mode: KeyMode,
    /// Set by the coordinates panel while a slider is hovered: I keys only that coordinate.
    pub hovered_dof: Option<usize>,
    /// Ghost poses on each side for onion skinning (0: off); the viewport reads it.
    pub onion_count: usize,
    /// A time change waiting for the answer about unkeyed changes.
    pub pending_time: Option<f64>,
    /// Playback started at (ui time, clip time).
    play_anchor: Option<(f64, f64)>,
    /// The pose last seen at this time (autokey compares against it).
    autokey_reference: Option<(f64, Vec<f64>)>,
}

impl Default for TimelineState {
    fn default() -> Self {
        TimelineState {
            playing: false,
            speed: 1.0,
            autokey: false,
            key_mode: KeyMode::Nearest,
            hovered_dof: None,
            onion_count: 0,
            pending_time: None,
            play_anchor: None,
            autokey_reference: None,
        }
    }
}

/// The color of a coordinate's key state (none when not animated): yellow on a key, green
/// animated, orange changed without a key.
pub fn key_state_color(state: KeyState) -> Option<Color32> {
    match state {
        KeyState::NotAnimated => None,
        KeyState::OnKey => Some(Color32::from_rgb(235, 200, 60)),
        KeyState::Animated => Some(Color32::from_rgb(110, 200, 110)),
        KeyState::Changed => Some(Color32::from_rgb(255, 140, 40)),
    }
}

/// A coordinate slider's label colored by its key state at the document's time.
pub fn key_state_label(doc: &Document, dof: usize, text: &str) -> egui::RichText {
    let state = doc.clip.as_ref().map_or(KeyState::NotAnimated, |c| {
        key_state(c, dof, doc.time, doc.pose.get(dof).copied().unwrap_or(0.0))
    });
    match key_state_color(state) {
        Some(color) => egui::RichText::new(text).color(color).strong(),
        None => egui::RichText::new(text),
    }
}

/// The coordinates I keys: the hovered one, else the selected bone's and every coordinate the
/// edits since the last key changed (`changed`: an IK drag of a hand moves the spine too), else
/// every coordinate.
pub fn keyed_dofs(
    doc: &Document,
    selection: Option<usize>,
    hovered_dof: Option<usize>,
    changed: &[usize],
) -> Vec<usize> {
    if let Some(d) = hovered_dof.filter(|&d| d < doc.pose.len()) {
        return vec![d];
    }
    match selection.filter(|&b| b < doc.skeleton.len()) {
        Some(b) => {
            let mut dofs = bone_dofs(&doc.skeleton, &[b]);
            dofs.extend(changed.iter().copied().filter(|&d| d < doc.pose.len()));
            dofs.sort_unstable();
            dofs.dedup();
            dofs
        }
        None => (0..doc.pose.len()).collect(),
    }
}

/// What a key of `dofs` at the document's time keyed, for the status line: `"Keyed 14
/// coordinates on 5 bones at frame 12"`.
pub fn keyed_summary(doc: &Document, dofs: &[usize]) -> String {
    let info = doc.skeleton.layout().dofs();
    let mut bones: Vec<usize> = dofs
        .iter()
        .filter_map(|&d| info.get(d).map(|i| i.bone))
        .collect();
    bones.dedup();
    bones.sort_unstable();
    bones.dedup();
    let frame_rate = doc
        .clip
        .as_ref()
        .map_or(crate::model::animation::DEFAULT_FRAME_RATE, |c| {
            c.frame_rate
        });
    let frame = (doc.time * frame_rate).round() as i64;
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    format!(
        "Keyed {} on {} at frame {frame}",
        plural(dofs.len(), "coordinate"),
        plural(bones.len(), "bone")
    )
}

/// Asks for the current time to become `time` (clamped to the clip's range when there is one):
/// immediately, or after the user answers about unkeyed changes.
fn request_time(state: &mut TimelineState, doc: &Document, time: f64, out: &mut Vec<EditCommand>) {
    let time = time_span(doc).map_or(time.max(0.0), |s| time.clamp(0.0, s.duration.max(0.0)));
    let unkeyed = has_unkeyed_changes(doc);
    if unkeyed && !state.autokey && (time - doc.time).abs() > 1e-12 {
        state.pending_time = Some(time);
        state.playing = false;
        return;
    }
    out.push(EditCommand::Animation(AnimationEdit::SetTime { time }));
}

/// Whether the pose has changes on animated coordinates without keys (never while an imported
/// animation plays as is: its pose is not the clip's).
fn has_unkeyed_changes(doc: &Document) -> bool {
    doc.shown_animation.is_none()
        && doc
            .clip
            .as_ref()
            .is_some_and(|c| !unkeyed_changes(c, &doc.pose, doc.time).is_empty())
}

/// The editable clip, unless an imported animation is shown instead.
fn editable_clip(doc: &Document) -> Option<&Clip> {
    doc.clip.as_ref().filter(|_| doc.shown_animation.is_none())
}

fn key_command(doc: &Document, dofs: Vec<usize>, mode: KeyMode) -> EditCommand {
    EditCommand::Animation(AnimationEdit::InsertKeys {
        time: doc.time,
        dofs,
        mode,
    })
}

impl TimelineState {
    /// Runs one of the timeline's commands ([`Command::is_timeline`]) on `doc` at ui time `now`
    /// (`changed`: the coordinates changed since their last key, which I keys too); returns the
    /// edits it asks for.
    pub fn run(
        &mut self,
        command: &Command,
        doc: &Document,
        selection: Option<usize>,
        changed: &[usize],
        now: f64,
    ) -> Vec<EditCommand> {
        let mut out = Vec::new();
        let clip = editable_clip(doc);
        let frame_rate = shown_frame_rate(doc);
        let frame = (doc.time * frame_rate).round();
        let selected_dofs = selection.map(|b| bone_dofs(&doc.skeleton, &[b]));
        let time = match command {
            Command::PlayPause => {
                self.play_pause(doc, now);
                None
            }
            Command::NextFrame => Some((frame + 1.0) / frame_rate),
            Command::PreviousFrame => Some((frame - 1.0) / frame_rate),
            Command::NextKey => {
                clip.and_then(|c| c.next_key_time(doc.time, selected_dofs.as_deref()))
            }
            Command::PreviousKey => {
                clip.and_then(|c| c.previous_key_time(doc.time, selected_dofs.as_deref()))
            }
            Command::GoToStart => Some(0.0),
            Command::GoToEnd => Some(time_span(doc).map_or(0.0, |s| s.duration)),
            Command::SetTime(t) => Some(*t),
            Command::InsertKey => {
                let dofs = keyed_dofs(doc, selection, self.hovered_dof, changed);
                out.push(key_command(doc, dofs, self.key_mode));
                None
            }
            Command::DeleteKey => {
                out.push(EditCommand::Animation(AnimationEdit::DeleteKeysAt {
                    time: doc.time,
                    dofs: keyed_dofs(doc, selection, self.hovered_dof, &[]),
                }));
                None
            }
            _ => None,
        };
        if let Some(t) = time {
            request_time(self, doc, t, &mut out);
        }
        out
    }

    /// Starts or pauses playback (asking first about unkeyed changes before it starts).
    fn play_pause(&mut self, doc: &Document, now: f64) {
        let span = time_span(doc);
        if self.playing {
            self.playing = false;
        } else if span.is_some_and(|s| s.duration > 0.0) {
            if has_unkeyed_changes(doc) && !self.autokey {
                self.pending_time = Some(doc.time);
            } else {
                self.playing = true;
                let start = if span.is_some_and(|s| doc.time >= s.duration - 1e-9 && !s.looping) {
                    0.0
                } else {
                    doc.time
                };
                self.play_anchor = Some((now, start));
            }
        }
    }
}

/// Advances playback: the clip time for the ui time `now`.
fn playback(state: &mut TimelineState, span: TimeSpan, now: f64, out: &mut Vec<EditCommand>) {
    let Some((start_now, start_time)) = state.play_anchor else {
        state.playing = false;
        return;
    };
    let raw = start_time + (now - start_now) * state.speed;
    if !span.looping && (raw >= span.duration || raw < 0.0) {
        state.playing = false;
        out.push(EditCommand::Animation(AnimationEdit::SetTime {
            time: raw.clamp(0.0, span.duration),
        }));
        return;
    }
    out.push(EditCommand::Animation(AnimationEdit::SetTime {
        time: span.wrap_time(raw),
    }));
}

/// Autokey: keys the coordinates that changed since last frame at the same time.
fn autokey(state: &mut TimelineState, doc: &Document, out: &mut Vec<EditCommand>) {
    if !state.autokey || state.playing || doc.shown_animation.is_some() {
        state.autokey_reference = None;
        return;
    }
    if let Some((time, pose)) = &state.autokey_reference
        && *time == doc.time
        && pose.len() == doc.pose.len()
    {
        let changed: Vec<usize> = pose
            .iter()
            .zip(&doc.pose)
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(d, _)| d)
            .collect();
        if !changed.is_empty() {
            out.push(key_command(doc, changed, state.key_mode));
        }
    }
    state.autokey_reference = Some((doc.time, doc.pose.clone()));
}

fn labelled(ui: &Ui, response: &egui::Response, label: &str) {
    ui.ctx()
        .accesskit_node_builder(response.id, |node| node.set_label(label));
}

impl Panel for TimelineState {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let doc = view.document;
        let now = ui.ctx().input(|i| i.time);
        let mut edits = Vec::new();
        ui.horizontal_wrapped(|ui| {
            transport(ui, self, doc, out, &mut edits);
            ui.separator();
            keying(ui, self, view.selection, out);
            ui.separator();
            ui.add(
                egui::DragValue::new(&mut self.onion_count)
                    .range(0..=5)
                    .prefix("onion "),
            )
            .on_hover_text("Ghosts at the neighbouring keys");
            if ui
                .button("Mirror pose")
                .on_hover_text("Swap left and right (_l/_r, Left/Right, .L/.R)")
                .clicked()
            {
                edits.push(EditCommand::SetPose {
                    pose: mirror_pose(&doc.skeleton, &doc.pose),
                    label: "Mirror pose".into(),
                });
            }
            settings(ui, doc, &mut edits);
        });
        if let Some(span) = time_span(doc) {
            scrubber(ui, self, doc, span, view.selection, out);
        } else {
            ui.label(
                egui::RichText::new(
                    "No clip yet: press I (or Key) to key the pose at the current time.",
                )
                .weak(),
            );
        }
        warning(ui, self, doc, &mut edits);
        if self.playing
            && let Some(span) = time_span(doc)
        {
            playback(self, span, now, &mut edits);
            ui.ctx().request_repaint();
        }
        autokey(self, doc, &mut edits);
        out.extend(edits.into_iter().map(Command::Edit));
    }
}

/// A transport button: `text` shown, `label` for accessibility, `hover` on hover; pushes
/// `command` when clicked.
fn button(
    ui: &mut Ui,
    text: &str,
    label: &str,
    hover: &str,
    command: Command,
    out: &mut Vec<Command>,
) {
    let r = ui.button(text).on_hover_text(hover);
    labelled(ui, &r, label);
    if r.clicked() {
        out.push(command);
    }
}

/// Start, previous key, previous frame, play, next frame, next key, end; the frame; loop and
/// speed.
fn transport(
    ui: &mut Ui,
    state: &mut TimelineState,
    doc: &Document,
    out: &mut Vec<Command>,
    edits: &mut Vec<EditCommand>,
) {
    let (play_text, play_label) = if state.playing {
        ("Pause", "pause")
    } else {
        ("Play", "play")
    };
    // (shown text, accessible label, hover text, command)
    let buttons = [
        ("|<", "start", "Go to the start", Command::GoToStart),
        (
            "<key",
            "previous key",
            "Previous key (Down)",
            Command::PreviousKey,
        ),
        (
            "<",
            "previous frame",
            "Previous frame (Left)",
            Command::PreviousFrame,
        ),
        (
            play_text,
            play_label,
            "Play / pause (Space)",
            Command::PlayPause,
        ),
        (">", "next frame", "Next frame (Right)", Command::NextFrame),
        ("key>", "next key", "Next key (Up)", Command::NextKey),
        (">|", "end", "Go to the end", Command::GoToEnd),
    ];
    for (text, label, hover, command) in buttons {
        button(ui, text, label, hover, command, out);
    }
    ui.separator();
    let frame = (doc.time * shown_frame_rate(doc)).round() as i64;
    ui.label(format!("frame {frame}  {:.3} s", doc.time));
    if let Some(c) = editable_clip(doc) {
        let mut looping = c.looping;
        let r = ui
            .toggle_value(&mut looping, "Loop")
            .on_hover_text("Loop playback");
        labelled(ui, &r, "loop");
        if looping != c.looping {
            edits.push(EditCommand::Animation(AnimationEdit::SetSettings {
                frame_rate: c.frame_rate,
                duration: c.duration,
                looping,
            }));
        }
    }
    let r = ui.add(
        egui::DragValue::new(&mut state.speed)
            .range(0.05..=8.0)
            .speed(0.01)
            .prefix("speed ×"),
    );
    labelled(ui, &r, "playback speed");
}

/// Record, key, unkey and the key mode.
fn keying(
    ui: &mut Ui,
    state: &mut TimelineState,
    selection: Option<usize>,
    out: &mut Vec<Command>,
) {
    let record_color = if state.autokey {
        Color32::RED
    } else {
        Color32::GRAY
    };
    let r = ui.toggle_value(
        &mut state.autokey,
        egui::RichText::new("Rec").color(record_color),
    );
    labelled(
        ui,
        &r.clone()
            .on_hover_text("Record: key every change (autokey)"),
        "autokey",
    );
    let what = if state.hovered_dof.is_some() {
        "the hovered coordinate"
    } else if selection.is_some() {
        "the selected bone and every coordinate changed since its last key"
    } else {
        "all bones"
    };
    let hover = format!("Key {what} at the current time (I)");
    button(ui, "Key", "insert key", &hover, Command::InsertKey, out);
    let hover = format!("Delete the keys of {what} at the current time (Alt+I)");
    button(ui, "Unkey", "delete key", &hover, Command::DeleteKey, out);
    let mut exact = state.key_mode == KeyMode::Exact;
    ui.checkbox(&mut exact, "exact")
        .on_hover_text("Key the values as they are (to key a spin past 180° on purpose)");
    state.key_mode = if exact {
        KeyMode::Exact
    } else {
        KeyMode::Nearest
    };
}

/// What the timeline plays, then the editable clip's frame rate, range, Euler filter and delete
/// button (or, while an imported animation plays, its conversion to keys).
fn settings(ui: &mut Ui, doc: &Document, out: &mut Vec<EditCommand>) {
    clip_picker(ui, doc, out);
    if let Some(a) = shown_imported(doc) {
        let r = ui.button("Convert to keys").on_hover_text(
            "Make the editable clip from this animation, keeping only the keys a curve fit needs",
        );
        labelled(ui, &r, "convert animation to keys");
        if r.clicked() {
            let clip = clip_from_imported(&doc.skeleton, a);
            let reduced = reduce_clip(&clip, &doc.skeleton, ReduceTolerance::default());
            out.push(EditCommand::Animation(AnimationEdit::SetClip {
                clip: Some(Box::new(reduced)),
                label: format!("Convert animation {} to keys", a.name),
            }));
        }
        ui.label(egui::RichText::new("playing as imported").weak());
        return;
    }
    let Some(c) = &doc.clip else { return };
    let (mut fps, mut duration) = (c.frame_rate, c.duration);
    let r = ui.add(
        egui::DragValue::new(&mut fps)
            .range(1.0..=240.0)
            .speed(0.1)
            .suffix(" fps"),
    );
    labelled(ui, &r, "frame rate");
    let r2 = ui.add(
        egui::DragValue::new(&mut duration)
            .range(0.0..=3600.0)
            .speed(0.01)
            .suffix(" s"),
    );
    labelled(ui, &r2, "duration");
    if (fps != c.frame_rate || duration != c.duration) && (r.changed() || r2.changed()) {
        out.push(EditCommand::Animation(AnimationEdit::SetSettings {
            frame_rate: fps,
            duration,
            looping: c.looping,
        }));
    }
    if ui
        .button("Euler filter")
        .on_hover_text("Unwrap angles and fix Euler flips in every curve (keeps the rotations)")
        .clicked()
    {
        out.push(EditCommand::Animation(AnimationEdit::EulerFilter {
            bones: Vec::new(),
        }));
    }
    if ui.button("Delete clip").clicked() {
        out.push(EditCommand::Animation(AnimationEdit::SetClip {
            clip: None,
            label: "Delete clip".into(),
        }));
    }
}

/// The clip picker (with imported animations only): the editable clip, or an imported animation
/// played as it is (choosing one changes neither the clip nor the file).
fn clip_picker(ui: &mut Ui, doc: &Document, out: &mut Vec<EditCommand>) {
    if doc.animations.is_empty() {
        return;
    }
    let clip_name = doc
        .clip
        .as_ref()
        .map_or("Editable clip (none)".to_string(), |c| {
            format!("Clip {}", c.name)
        });
    let selected = shown_imported(doc).map_or(clip_name.as_str(), |a| a.name.as_str());
    let mut chosen = doc.shown_animation;
    let combo = egui::ComboBox::from_id_salt("ossa.timeline.clip")
        .selected_text(selected)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut chosen, None, clip_name.as_str());
            for (i, a) in doc.animations.iter().enumerate() {
                ui.selectable_value(&mut chosen, Some(i), format!("{} (imported)", a.name));
            }
        });
    labelled(ui, &combo.response, "clip");
    combo.response.on_hover_text(
        "What the timeline plays: the editable clip, or an imported animation as it is",
    );
    if chosen != doc.shown_animation {
        out.push(EditCommand::Animation(AnimationEdit::ShowAnimation {
            animation: chosen,
        }));
    }
}

/// The scrubber: frame ticks, the keys of the selected bone (all keys without a selection; none
/// for an imported animation played as is), the current time; click or drag to move the time.
/// Keys at both ends are drawn whole.
fn scrubber(
    ui: &mut Ui,
    state: &mut TimelineState,
    doc: &Document,
    span: TimeSpan,
    selection: Option<usize>,
    out: &mut Vec<Command>,
) {
    let (rect, response) = ui.allocate_exact_size(
        Vec2::new(ui.available_width(), 30.0),
        Sense::click_and_drag(),
    );
    labelled(ui, &response, "scrubber");
    let length = span.duration.max(1.0 / span.frame_rate);
    let scale = TrackScale::within(rect.left(), rect.right(), length);
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
    let frames = (length * span.frame_rate).round() as i64;
    let step = ((frames as f32 * 4.0 / rect.width()).ceil() as i64).max(1);
    for f in (0..=frames).step_by(step as usize) {
        let x = scale.x_of(f as f64 / span.frame_rate);
        let h = if f % (step * 10) == 0 { 10.0 } else { 4.0 };
        painter.line_segment(
            [Pos2::new(x, rect.top()), Pos2::new(x, rect.top() + h)],
            Stroke::new(1.0, Color32::from_gray(90)),
        );
    }
    if let Some(clip) = editable_clip(doc) {
        let dofs = selection.map(|b| bone_dofs(&doc.skeleton, &[b]));
        let keys = clip.key_times(dofs.as_deref());
        scale.diamonds(&keys, None, 0.0, |x, _| {
            let c = Pos2::new(x, rect.center().y + 4.0);
            painter.add(diamond(c, 4.0, Color32::from_rgb(230, 200, 60)));
        });
    }
    let x = scale.x_of(doc.time);
    painter.line_segment(
        [Pos2::new(x, rect.top()), Pos2::new(x, rect.bottom())],
        Stroke::new(2.0, Color32::from_rgb(80, 160, 255)),
    );
    if (response.clicked() || response.dragged())
        && let Some(p) = response.interact_pointer_pos()
    {
        let t = scale.t_of(p.x);
        let snapped = (t * span.frame_rate).round() / span.frame_rate;
        if (snapped - doc.time).abs() > 1e-12 {
            state.playing = false;
            out.push(Command::SetTime(snapped));
        }
    }
}

/// The question about unkeyed changes before the time moves.
fn warning(ui: &mut Ui, state: &mut TimelineState, doc: &Document, out: &mut Vec<EditCommand>) {
    let Some(target) = state.pending_time else {
        return;
    };
    let Some(clip) = &doc.clip else {
        state.pending_time = None;
        return;
    };
    let changed = unkeyed_changes(clip, &doc.pose, doc.time);
    if changed.is_empty() {
        state.pending_time = None;
        out.push(EditCommand::Animation(AnimationEdit::SetTime {
            time: target,
        }));
        return;
    }
    ui.horizontal_wrapped(|ui| {
        ui.colored_label(
            Color32::from_rgb(255, 170, 60),
            format!(
                "{} coordinate(s) changed without a key; moving the time loses them.",
                changed.len()
            ),
        );
        if ui.button("Key them").clicked() {
            out.push(key_command(doc, changed.clone(), state.key_mode));
            out.push(EditCommand::Animation(AnimationEdit::SetTime {
                time: target,
            }));
            state.pending_time = None;
        }
        if ui.button("Discard").clicked() {
            out.push(EditCommand::Animation(AnimationEdit::SetTime {
                time: target,
            }));
            state.pending_time = None;
        }
        if ui.button("Stay").clicked() {
            state.pending_time = None;
        }
    });
}
