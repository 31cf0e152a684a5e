//! The scale channels of the imported animation the timeline shows, as read-only curves (scale is
//! not a generalized coordinate: it has no keys of the clip to drag). One line per axis
//! (`bone.sx`, `.sy`, `.sz`) of every scale channel of the selected bone (every bone's when none
//! is selected), sampled over the animation's length into buffers reused between frames: they
//! are refilled only when the animation or the selection changes, not while it plays.

use std::fmt::Write as _;

use eframe::egui::{self, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoint, PlotPoints, VLine};

use super::layout::MAX_PLOTTED_LINES;
use crate::model::animation::imported::{ChannelTarget, ImportedAnimation};
use crate::model::animation::shown_imported;
use crate::model::document::Document;

/// Samples per line (the curves are smooth or piecewise linear between a few keys).
const SAMPLES: usize = 256;

/// What the lines were sampled from: the shown animation, the selection, and the animation's
/// channel count and length (a safety net for another document with the same indices).
type FilledFor = (usize, Option<usize>, usize, u64);

/// The read-only scale curves (kept in the curve editor's state).
#[derive(Clone, Debug, Default)]
pub struct ScaleCurves {
    filled_for: Option<FilledFor>,
    /// The lines: legend name and samples (time, value).
    pub lines: Vec<(String, Vec<PlotPoint>)>,
    /// Scale channels left out past [`MAX_PLOTTED_LINES`] (nothing selected on a large rig).
    pub channels_left_out: usize,
}

impl ScaleCurves {
    /// Samples the scale channels of `doc`'s shown imported animation on `selection` (every
    /// bone's when `None`), unless they are what was sampled last; returns whether there is a
    /// line to show.
    pub fn fill(&mut self, doc: &Document, selection: Option<usize>) -> bool {
        let (Some(index), Some(animation)) = (doc.shown_animation, shown_imported(doc)) else {
            self.clear();
            return false;
        };
        let key = (
            index,
            selection,
            animation.channels.len(),
            animation.duration().to_bits(),
        );
        if self.filled_for != Some(key) {
            self.filled_for = Some(key);
            self.sample(doc, animation, selection);
        }
        !self.lines.is_empty()
    }

    fn clear(&mut self) {
        self.filled_for = None;
        self.lines.clear();
        self.channels_left_out = 0;
    }

    fn sample(&mut self, doc: &Document, animation: &ImportedAnimation, selection: Option<usize>) {
        let bones = doc.skeleton.bones();
        let duration = animation.duration().max(0.0);
        let mut n = 0;
        self.channels_left_out = 0;
        for c in animation.channels.iter().filter(|c| {
            c.target == ChannelTarget::Scale
                && c.bone < bones.len()
                && selection.is_none_or(|s| s == c.bone)
        }) {
            // The curve editor's cap: a mesh of every line of a 10^5-bone rig fits no GPU buffer.
            if n + 3 > MAX_PLOTTED_LINES {
                self.channels_left_out += 1;
                continue;
            }
            for (axis, suffix) in ["sx", "sy", "sz"].into_iter().enumerate() {
                if n == self.lines.len() {
                    self.lines
                        .push((String::new(), Vec::with_capacity(SAMPLES + 1)));
                }
                let (name, points) = &mut self.lines[n];
                name.clear();
                let _ = write!(name, "{}.{suffix}", bones[c.bone].name);
                points.clear();
                points.extend((0..=SAMPLES).map(|i| {
                    let t = duration * i as f64 / SAMPLES as f64;
                    PlotPoint::new(t, c.sample(t)[axis])
                }));
                n += 1;
            }
        }
        self.lines.truncate(n);
    }

    /// Draws the lines (read-only) with the current-time cursor at `time`.
    pub fn show(&self, ui: &mut Ui, time: f64) {
        ui.label(
            egui::RichText::new(
                "Animated scale (read-only): the imported animation drives it; it has no keys",
            )
            .weak(),
        );
        if self.channels_left_out > 0 {
            let note = format!(
                "Showing {} lines; {} more scale channels: select a bone to see its own",
                self.lines.len(),
                self.channels_left_out
            );
            ui.label(egui::RichText::new(note).weak());
        }
        Plot::new("ossa.scale_curves")
            .legend(Legend::default())
            .allow_boxed_zoom(false)
            .x_axis_label("time (s)")
            .y_axis_label("scale")
            .show(ui, |plot| {
                for (name, points) in &self.lines {
                    plot.line(Line::new(name.as_str(), PlotPoints::Borrowed(points)));
                }
                plot.vline(VLine::new("time", time));
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::animation::imported::{AnimationChannel, Interpolation};
    use crate::model::rigs;
    use glam::Vec4;

    /// The humanoid with an imported animation scaling bone 1 from 1 to 2 over 1 s.
    fn scaled_doc() -> Document {
        let mut doc = Document::new("humanoid", rigs::humanoid());
        doc.animations.push(ImportedAnimation {
            name: "grow".into(),
            channels: vec![
                AnimationChannel::new(
                    1,
                    ChannelTarget::Scale,
                    Interpolation::Linear,
                    vec![0.0, 1.0],
                    vec![Vec4::new(1.0, 1.0, 1.0, 0.0), Vec4::new(2.0, 1.0, 0.5, 0.0)],
                )
                .expect("a valid channel"),
            ],
        });
        doc
    }

    #[test]
    fn scale_lines_sample_the_channel_and_are_not_refilled_while_playing() {
        let mut doc = scaled_doc();
        let mut curves = ScaleCurves::default();
        assert!(!curves.fill(&doc, None), "nothing shown, no line");
        doc.shown_animation = Some(0);
        assert!(curves.fill(&doc, None));
        let names: Vec<&str> = curves.lines.iter().map(|l| l.0.as_str()).collect();
        let bone = doc.skeleton.bones()[1].name.clone();
        assert_eq!(
            names,
            [
                format!("{bone}.sx"),
                format!("{bone}.sy"),
                format!("{bone}.sz")
            ]
        );
        let half = &curves.lines[0].1[SAMPLES / 2];
        assert!((half.x - 0.5).abs() < 1e-12 && (half.y - 1.5).abs() < 1e-12);
        assert!((curves.lines[2].1[SAMPLES].y - 0.5).abs() < 1e-12);
        let address = curves.lines[0].1.as_ptr();
        doc.time = 0.7;
        assert!(curves.fill(&doc, None));
        assert_eq!(curves.lines[0].1.as_ptr(), address, "buffers reused");
        assert!(!curves.fill(&doc, Some(2)), "bone 2 has no scale channel");
        assert!(curves.fill(&doc, Some(1)));
    }

    #[test]
    fn with_nothing_selected_at_most_the_curve_editors_cap_of_lines_is_sampled() {
        let mut doc = scaled_doc();
        let channel = doc.animations[0].channels[0].clone();
        // 400 channels, 3 lines each, spread over the bones (a large rig's worth of lines).
        let bones = doc.skeleton.len();
        let channels = 400;
        doc.animations[0].channels = (0..channels)
            .map(|i| {
                let mut c = channel.clone();
                c.bone = i % bones;
                c
            })
            .collect();
        doc.shown_animation = Some(0);
        let mut curves = ScaleCurves::default();
        assert!(curves.fill(&doc, None));
        let shown = MAX_PLOTTED_LINES / 3;
        assert_eq!(curves.lines.len(), 3 * shown);
        assert_eq!(curves.channels_left_out, channels - shown);
        // A selected bone's channels are all shown.
        assert!(curves.fill(&doc, Some(1)));
        let of_bone_1 = (0..channels).filter(|i| i % bones == 1).count();
        assert_eq!(curves.lines.len(), 3 * of_bone_1);
        assert_eq!(curves.channels_left_out, 0);
    }
}
