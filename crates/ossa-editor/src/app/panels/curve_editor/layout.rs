//! Which curves the editor shows and where the view goes (pure: plain numbers, no egui): the
//! plotted lines and their legend names, display units, the visible time range, the number of
//! samples per line, per-line normalization and the auto framing around every key.

use crate::model::animation::{Channel, Clip, bone_dofs};
use crate::model::document::Document;
use crate::model::rotation::EulerOrder;

/// How rotation tracks are plotted.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum QuaternionView {
    /// As three Euler angles in this order (degrees).
    Euler(EulerOrder),
    /// As the four components w, x, y, z.
    Components,
}

impl QuaternionView {
    /// The Euler order rotation tracks are sampled in (the first order for components).
    pub fn euler_order(self) -> EulerOrder {
        match self {
            QuaternionView::Euler(order) => order,
            QuaternionView::Components => EulerOrder::XYZ,
        }
    }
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

/// The lines to plot: the selected bone's channels, or every animated channel.
pub fn plotted_lines(
    doc: &Document,
    clip: &Clip,
    selection: Option<usize>,
    view: QuaternionView,
) -> PlottedLines {
    let layout = doc.skeleton.layout();
    let dofs: Vec<usize> = match selection.filter(|&b| b < doc.skeleton.len()) {
        Some(b) => bone_dofs(&doc.skeleton, &[b]),
        None => (0..layout.len()).filter(|&d| clip.is_animated(d)).collect(),
    };
    let mut out = PlottedLines::default();
    let mut last_track = None;
    for (i, &d) in dofs.iter().enumerate() {
        if out.lines.len() >= MAX_PLOTTED_LINES {
            out.coordinates_left_out = dofs.len() - i;
            break;
        }
        let info = &layout.dofs()[d];
        match clip.track_of_dof(d) {
            None => {
                let unit = if info.kind.is_angle() { " (°)" } else { "" };
                out.lines
                    .push((Plotted::Scalar(d), format!("{}{unit}", info.name)));
            }
            // A track's coordinates are consecutive: its lines are pushed at the first.
            Some(t) if last_track != Some(t) => {
                last_track = Some(t);
                let bone = &doc.skeleton.bones()[clip.tracks()[t].bone].name;
                push_track_lines(&mut out.lines, t, bone, view);
            }
            Some(_) => {}
        }
    }
    out
}

/// The most lines the editor plots when no bone is selected (a real rig's clip has a few
/// hundred at most; a 10^5-joint one would make a mesh no GPU buffer holds).
pub const MAX_PLOTTED_LINES: usize = 256;

/// The lines to plot, and how many animated coordinates were left out past
/// [`MAX_PLOTTED_LINES`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlottedLines {
    /// The lines with their legend names.
    pub lines: Vec<(Plotted, String)>,
    /// Animated coordinates not plotted (select a bone to see its own).
    pub coordinates_left_out: usize,
}

/// The lines of rotation track `track` (of bone `bone`) as `view` shows them.
fn push_track_lines(
    out: &mut Vec<(Plotted, String)>,
    track: usize,
    bone: &str,
    view: QuaternionView,
) {
    match view {
        QuaternionView::Euler(order) => {
            let letters = order.name();
            for (axis, letter) in letters.chars().enumerate().take(3) {
                out.push((
                    Plotted::Euler(track, axis),
                    format!("{bone} {letters}.{letter} (°)"),
                ));
            }
        }
        QuaternionView::Components => {
            for (c, name) in ["w", "x", "y", "z"].iter().enumerate() {
                out.push((Plotted::Component(track, c), format!("{bone}.q{name}")));
            }
        }
    }
}

/// Display factor of a line (degrees for angles).
pub fn unit_factor(doc: &Document, line: Plotted) -> f64 {
    match line {
        Plotted::Scalar(d) if doc.skeleton.layout().dofs()[d].kind.is_angle() => {
            180.0 / std::f64::consts::PI
        }
        Plotted::Euler(..) => 180.0 / std::f64::consts::PI,
        _ => 1.0,
    }
}

/// Whether the view must be framed again: the lines changed, or the keys came to span a range.
/// `framed` is what the view was last framed for (lines, keys spanning a range).
pub fn needs_reframe(
    framed: Option<&(Vec<Plotted>, bool)>,
    lines: &[(Plotted, String)],
    spans: bool,
) -> bool {
    framed.is_none_or(|(plotted, spanned)| {
        !plotted.iter().copied().eq(lines.iter().map(|l| l.0)) || (*spanned != spans && spans)
    })
}

/// A closed time interval, seconds.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TimeRange {
    /// The first time.
    pub start: f64,
    /// The last time.
    pub end: f64,
}

impl TimeRange {
    /// The time range to sample: the last frame's visible range (`shown`, if any), or the clip
    /// with a 5 % margin each side when the view is about to be framed.
    pub fn visible(shown: Option<TimeRange>, frame_all: bool, duration: f64) -> TimeRange {
        match shown {
            Some(range) if !frame_all => range,
            _ => TimeRange {
                start: -0.05 * duration.max(0.1),
                end: duration.max(0.1) * 1.05,
            },
        }
    }

    /// Whether `time` lies in the range.
    pub fn contains(self, time: f64) -> bool {
        time >= self.start && time <= self.end
    }

    /// The time of sample `i` of `count` intervals (`count + 1` samples, both ends included).
    pub fn sample_time(self, i: usize, count: usize) -> f64 {
        self.start + (self.end - self.start) * i as f64 / count as f64
    }
}

/// Curve samples per frame over all lines: with many curves shown (the Fox's 113), each gets a
/// share of this instead of one sample per pixel.
pub const SAMPLE_BUDGET: usize = 24_000;

/// Sampling intervals per line for a plot `width_px` wide showing `lines` lines: one per pixel
/// (50 to 4,000), or an equal share of [`SAMPLE_BUDGET`] when that is fewer (never under 50).
pub fn sample_count(width_px: f32, lines: usize) -> usize {
    let per_pixel = (width_px.max(50.0) as usize).min(4000);
    per_pixel.min((SAMPLE_BUDGET / lines.max(1)).max(50))
}

/// Value-axis tick spacing for ticks at least `min_step` apart (display units): the smallest
/// 1, 2 or 5 × 10ⁿ step not below it (labelled), and the minor step between (a fifth, or a
/// quarter of a 2 step). Never a decade-only choice that leaves a single "0" label.
pub fn tick_steps(min_step: f64) -> (f64, f64) {
    let min_step = if min_step.is_finite() && min_step > 0.0 {
        min_step
    } else {
        1.0
    };
    let decade = 10f64.powf(min_step.log10().floor());
    let (lead, major) = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|&m| (m, m * decade))
        .find(|&(_, step)| step >= min_step * (1.0 - 1e-9))
        .unwrap_or((10.0, 10.0 * decade));
    let minor = major / if lead == 2.0 { 4.0 } else { 5.0 };
    (major, minor)
}

/// The value axis: its label, the unit after each tick value, and the smallest half range the
/// auto framing shows (so one key, or a flat curve, never frames a degenerate range).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ValueAxis {
    /// The axis label.
    pub label: &'static str,
    /// Written after each tick value (`°`, ` m`, or nothing).
    pub suffix: &'static str,
    /// Smallest half height of a framed view, display units.
    pub min_half_span: f64,
}

/// The value axis of `lines` of `doc`: degrees when every line is an angle, metres when every
/// line is a length, otherwise a mixed or plain axis; a normalized view is unitless in [−1, 1].
pub fn value_axis(doc: &Document, lines: &[(Plotted, String)], normalize: bool) -> ValueAxis {
    if normalize {
        return ValueAxis {
            label: "normalized",
            suffix: "",
            min_half_span: 1.0,
        };
    }
    let layout = doc.skeleton.layout();
    let (mut angles, mut lengths, mut plain) = (false, false, false);
    for &(line, _) in lines {
        match line {
            Plotted::Euler(..) => angles = true,
            Plotted::Scalar(d) if layout.dofs()[d].kind.is_angle() => angles = true,
            Plotted::Scalar(_) => lengths = true,
            Plotted::Component(..) => plain = true,
        }
    }
    match (angles, lengths, plain) {
        (true, false, false) => ValueAxis {
            label: "angle (°)",
            suffix: "°",
            min_half_span: 5.0,
        },
        (false, true, false) => ValueAxis {
            label: "length (m)",
            suffix: " m",
            min_half_span: 0.05,
        },
        (false, false, _) => ValueAxis {
            label: "quaternion component",
            suffix: "",
            min_half_span: 0.1,
        },
        _ => ValueAxis {
            label: "value (° for angles, m for lengths)",
            suffix: "",
            min_half_span: if angles { 5.0 } else { 0.1 },
        },
    }
}

/// Display-space normalization of a line: shown = (value − offset)·scale.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Normalization {
    /// Subtracted from each value.
    pub offset: f64,
    /// Multiplies the offset value.
    pub scale: f64,
}

impl Normalization {
    /// Values shown as they are.
    pub const IDENTITY: Normalization = Normalization {
        offset: 0.0,
        scale: 1.0,
    };

    /// Scales the key values `values` to [−1, 1] when `on` (identity otherwise, or for no keys
    /// or a flat line).
    pub fn of(values: impl Iterator<Item = f64>, on: bool) -> Normalization {
        if !on {
            return Normalization::IDENTITY;
        }
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if lo > hi {
            return Normalization::IDENTITY;
        }
        let half = 0.5 * (hi - lo);
        Normalization {
            offset: 0.5 * (hi + lo),
            scale: if half > 1e-12 { 1.0 / half } else { 1.0 },
        }
    }

    /// The shown value of `value`.
    pub fn shown(self, value: f64) -> f64 {
        (value - self.offset) * self.scale
    }
}

/// The box around every key (time, shown value), for framing the view.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Framing {
    /// `[min time, min value, max time, max value]`, `None` before the first key.
    pub keys: Option<[f64; 4]>,
}

impl Framing {
    /// Grows the box to contain the key at `time` shown at `value`.
    pub fn include(&mut self, time: f64, value: f64) {
        self.keys = Some(match self.keys {
            None => [time, value, time, value],
            Some([t0, v0, t1, v1]) => [t0.min(time), v0.min(value), t1.max(time), v1.max(value)],
        });
    }

    /// The plot bounds `[min, max]` (each `[time, value]`) that frame every key with a margin,
    /// at least the whole clip (`duration`) wide and `2 · min_half_span` high (one key, or a
    /// flat curve, shows a readable range around its value); without keys, the clip over
    /// [−1, 1] (or the minimum span if larger).
    pub fn plot_bounds(self, duration: f64, min_half_span: f64) -> [[f64; 2]; 2] {
        let [t0, v0, t1, v1] = self.keys.unwrap_or([0.0, -1.0, duration.max(0.1), 1.0]);
        let (t0, t1) = (t0.min(0.0), t1.max(duration));
        let margin_t = 0.05 * (t1 - t0).max(0.1);
        let center = 0.5 * (v0 + v1);
        let half = (0.5 * (v1 - v0) * 1.1).max(min_half_span.abs()).max(1e-6);
        [
            [t0 - margin_t, center - half],
            [t1 + margin_t, center + half],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_contains_every_key_with_a_margin() {
        let keys = [(0.0, 1.0), (2.0, -3.0), (1.0, 5.0), (-0.5, 0.0)];
        let mut framing = Framing::default();
        for (t, v) in keys {
            framing.include(t, v);
        }
        assert_eq!(framing.keys, Some([-0.5, -3.0, 2.0, 5.0]));
        let [min, max] = framing.plot_bounds(1.0, 0.1);
        for (t, v) in keys {
            assert!(min[0] < t && t < max[0], "time {t} inside {min:?}..{max:?}");
            assert!(
                min[1] < v && v < max[1],
                "value {v} inside {min:?}..{max:?}"
            );
        }
    }

    #[test]
    fn framing_a_single_key_is_not_degenerate() {
        // Trap: after one key the value range was ±0.005.
        for value in [0.0, 1e-9, 42.0, -7.5] {
            let mut framing = Framing::default();
            framing.include(0.25, value);
            let [min, max] = framing.plot_bounds(1.0, 5.0);
            assert!(max[0] - min[0] >= 1.0, "the whole clip: {min:?}..{max:?}");
            assert!(max[1] - min[1] >= 10.0, "at least ±5°: {min:?}..{max:?}");
            assert!(min[0] < 0.25 && 0.25 < max[0]);
            assert!(min[1] < value && value < max[1]);
            // A flat curve of many keys, in metres.
            framing.include(0.75, value);
            let [min, max] = framing.plot_bounds(1.0, 0.05);
            assert!(
                max[1] - min[1] >= 0.1 - 1e-12,
                "at least ±5 cm: {min:?}..{max:?}"
            );
            assert!(min[1] < value && value < max[1]);
        }
    }

    #[test]
    fn ticks_are_one_two_five_steps_never_decades_only() {
        // Trap: a ±80° view 140 px high labelled only "0" (decade steps of 100°).
        assert_eq!(tick_steps(36.0), (50.0, 10.0));
        assert_eq!(tick_steps(12.0), (20.0, 5.0));
        assert_eq!(tick_steps(0.004), (0.005, 0.001));
        assert_eq!(tick_steps(1.0), (1.0, 0.2));
        let (major, _) = tick_steps(f64::NAN);
        assert!(major > 0.0);
        for min in [0.003, 0.7, 3.0, 42.0, 900.0] {
            let (major, minor) = tick_steps(min);
            assert!(
                major >= min * 0.999_999 && major < 2.5 * min + 1e-12,
                "{min}: {major}"
            );
            assert!(minor > 0.0 && minor < major);
        }
    }

    #[test]
    fn the_value_axis_has_units_and_a_minimum_span() {
        let doc = Document::new("h", crate::model::rigs::humanoid());
        let layout = doc.skeleton.layout();
        let knee = layout.index("knee_l.angle").unwrap_or_default();
        let hip_ty = layout.index("hip.ty").unwrap_or_default();
        let line = |d: usize| (Plotted::Scalar(d), String::new());
        let angles = value_axis(&doc, &[line(knee)], false);
        assert_eq!((angles.label, angles.suffix), ("angle (°)", "°"));
        let lengths = value_axis(&doc, &[line(hip_ty)], false);
        assert_eq!((lengths.label, lengths.suffix), ("length (m)", " m"));
        let mixed = value_axis(&doc, &[line(knee), line(hip_ty)], false);
        assert!(mixed.label.contains('°') && mixed.label.contains('m'));
        assert_eq!(value_axis(&doc, &[line(knee)], true).min_half_span, 1.0);
        assert!(angles.min_half_span >= 1.0 && lengths.min_half_span >= 0.01);
    }

    #[test]
    fn framing_without_keys_shows_the_clip_over_minus_one_to_one() {
        let [min, max] = Framing::default().plot_bounds(2.0, 0.1);
        assert!(min[0] < 0.0 && max[0] > 2.0);
        assert!(min[1] < -1.0 && max[1] > 1.0);
    }

    #[test]
    fn normalization_maps_the_key_range_to_minus_one_one() {
        let n = Normalization::of([3.0, 7.0, 5.0].into_iter(), true);
        assert_eq!(n.shown(3.0), -1.0);
        assert_eq!(n.shown(7.0), 1.0);
        assert_eq!(n.shown(5.0), 0.0);
        assert_eq!(
            Normalization::of([3.0, 7.0].into_iter(), false),
            Normalization::IDENTITY
        );
        assert_eq!(
            Normalization::of(std::iter::empty(), true),
            Normalization::IDENTITY
        );
        // A flat line is only shifted to 0.
        let flat = Normalization::of([2.0, 2.0].into_iter(), true);
        assert_eq!((flat.shown(2.0), flat.scale), (0.0, 1.0));
    }

    #[test]
    fn the_visible_range_is_last_frames_unless_framing() {
        let shown = TimeRange {
            start: 1.0,
            end: 2.0,
        };
        assert_eq!(TimeRange::visible(Some(shown), false, 10.0), shown);
        let framed = TimeRange::visible(Some(shown), true, 10.0);
        assert_eq!((framed.start, framed.end), (-0.5, 10.5));
        let empty_clip = TimeRange::visible(None, false, 0.0);
        assert!(empty_clip.start < 0.0 && empty_clip.end > 0.1);
        assert_eq!(framed.sample_time(0, 4), framed.start);
        assert_eq!(framed.sample_time(4, 4), framed.end);
        assert!(framed.contains(0.0) && !framed.contains(11.0));
    }

    #[test]
    fn one_sample_per_pixel_within_limits() {
        assert_eq!(sample_count(600.0, 1), 600);
        assert_eq!(sample_count(10.0, 1), 50);
        assert_eq!(sample_count(1e6, 1), 4000);
        // The Fox's 113 curves share the budget.
        assert_eq!(sample_count(1500.0, 113), SAMPLE_BUDGET / 113);
        assert_eq!(sample_count(1500.0, 10_000), 50);
    }

    #[test]
    fn reframes_when_the_lines_change_or_keys_come_to_span() {
        let lines = vec![(Plotted::Scalar(0), "a".to_string())];
        assert!(needs_reframe(None, &lines, false));
        let framed = (vec![Plotted::Scalar(0)], false);
        assert!(!needs_reframe(Some(&framed), &lines, false));
        assert!(needs_reframe(Some(&framed), &lines, true));
        let spanning = (vec![Plotted::Scalar(0)], true);
        assert!(!needs_reframe(Some(&spanning), &lines, false));
        let other = (vec![Plotted::Scalar(1)], false);
        assert!(needs_reframe(Some(&other), &lines, false));
    }
}
