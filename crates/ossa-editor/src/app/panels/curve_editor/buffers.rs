//! The plot's point buffers, reused between frames (no allocation once they have grown): each
//! line's samples, key markers and selected keys' handles, and the selected keys' markers,
//! filled from the pure [`sampling`](super::sampling). A line is resampled only when what it is
//! made from changed ([`SampledFrom`]); the markers are placed anew on every refill.

use std::cell::RefCell;

use egui_plot::PlotPoint;

use super::lines::LineMeshCache;
use super::sampled::SampledFrom;

use super::DrawnKey;
use super::layout::{Framing, Normalization, Plotted, TimeRange, unit_factor};
use super::sampling::{LineKey, LineSource, PlaceKeys, PlacedKey};
use crate::model::animation::{Channel, Clip, KeyRef, Side};
use crate::model::document::Document;
use crate::model::rotation::EulerOrder;

/// The plot's buffers (one entry per line where a vector of vectors).
#[derive(Clone, Debug, Default)]
pub struct PlotBuffers {
    /// Each line's samples.
    pub samples: Vec<Vec<PlotPoint>>,
    /// Each line's unselected key markers.
    pub keys: Vec<Vec<PlotPoint>>,
    /// Every selected key's marker.
    pub selected: Vec<PlotPoint>,
    /// Each line's handle points (of its selected Bézier keys).
    pub handles: Vec<Vec<PlotPoint>>,
    /// The key and side of each handle point.
    pub handle_owners: Vec<Vec<(KeyRef, Side)>>,
    /// Grows with every refill.
    pub generation: u64,
    /// The refill that last resampled each line (its cached mesh is remade then).
    pub line_generations: Vec<u64>,
    /// What each line's samples were made from.
    sampled_from: Vec<SampledFrom>,
    /// The tessellated lines of an earlier frame.
    pub line_mesh: RefCell<LineMeshCache>,
    /// Scratch: the keys of the line being filled.
    line_keys: Vec<LineKey>,
    /// Scratch: the Euler angles of one rotation track over the range (its three lines share
    /// them), and which track they are of.
    euler: Vec<(f64, [f64; 3])>,
}

/// What filling the buffers found.
#[derive(Copy, Clone, Debug, Default)]
pub struct Filled {
    /// The box around every key, for framing.
    pub framing: Framing,
    /// Curve samples in the buffers.
    pub samples: usize,
    /// Lines resampled (the others kept their samples).
    pub resampled: usize,
}

/// Fills [`PlotBuffers`] and the drawn keys for one frame (a job: fill the fields, then
/// [`FillBuffers::run`]).
#[derive(Copy, Clone, Debug)]
pub struct FillBuffers<'a> {
    /// The document.
    pub doc: &'a Document,
    /// Its clip.
    pub clip: &'a Clip,
    /// The plotted lines.
    pub lines: &'a [(Plotted, String)],
    /// The selected keys (channel, time).
    pub selected: &'a [(Channel, f64)],
    /// The order Euler lines are shown in.
    pub order: EulerOrder,
    /// The time range to sample.
    pub range: TimeRange,
    /// Sampling intervals per line.
    pub samples_per_line: usize,
    /// Whether each line is normalized to [−1, 1].
    pub normalize: bool,
    /// (time, display value) offset of the key drag in progress.
    pub drag_offset: [f64; 2],
}

impl FillBuffers<'_> {
    /// Refills `buffers` and `drawn` (the keys that get a marker).
    pub fn run(&self, buffers: &mut PlotBuffers, drawn: &mut Vec<DrawnKey>) -> Filled {
        let n_lines = self.lines.len();
        buffers.samples.resize_with(n_lines, Vec::new);
        buffers.keys.resize_with(n_lines, Vec::new);
        buffers.handles.resize_with(n_lines, Vec::new);
        buffers.handle_owners.resize_with(n_lines, Vec::new);
        buffers.line_generations.resize(n_lines, 0);
        buffers
            .sampled_from
            .resize_with(n_lines, SampledFrom::default);
        buffers.selected.clear();
        buffers.generation += 1;
        drawn.clear();
        let mut filled = Filled::default();
        let mut keys = std::mem::take(&mut buffers.line_keys);
        let mut euler_of = None;
        for (l, &(line, _)) in self.lines.iter().enumerate() {
            let source = LineSource {
                doc: self.doc,
                clip: self.clip,
                line,
                order: self.order,
            };
            source.keys(&mut keys);
            let normalization = Normalization::of(keys.iter().map(|k| k.value), self.normalize);
            let count = self.samples_per_line;
            let stale = buffers.sampled_from[l].update(&source, self.range, count, self.normalize);
            let samples = &mut buffers.samples[l];
            if stale {
                filled.resampled += 1;
                buffers.line_generations[l] = buffers.generation;
                samples.clear();
                if let Plotted::Euler(track, axis) = line {
                    // The track's three lines sample it once.
                    let euler = &mut buffers.euler;
                    if euler_of != Some(track) {
                        euler.clear();
                        let times = (0..=count).map(|i| self.range.sample_time(i, count));
                        source.euler_at(track, times, |t, e| euler.push((t, e)));
                        euler_of = Some(track);
                    }
                    let factor = unit_factor(self.doc, line);
                    samples.extend(
                        euler.iter().map(|&(t, e)| {
                            PlotPoint::new(t, normalization.shown(e[axis] * factor))
                        }),
                    );
                } else {
                    source.sample(self.range, count, normalization, |t, v| {
                        samples.push(PlotPoint::new(t, v));
                    });
                }
            }
            filled.samples += samples.len();
            let channel = line.channel();
            let mut sink = MarkerSink::clear_line(buffers, drawn, l, channel);
            let place = PlaceKeys {
                keys: &keys,
                channel,
                normalization,
                range: self.range,
                min_gap: 2.0 * (self.range.end - self.range.start) / count as f64,
                selected: self.selected,
                drag_offset: match line {
                    Plotted::Scalar(_) => self.drag_offset,
                    _ => [self.drag_offset[0], 0.0],
                },
            };
            place.run(&mut filled.framing, |k| {
                sink.push(k, &source, self.normalize)
            });
        }
        buffers.line_keys = keys;
        filled
    }
}

/// Where one line's markers go.
struct MarkerSink<'b> {
    line: usize,
    channel: Channel,
    keys: &'b mut Vec<PlotPoint>,
    handles: &'b mut Vec<PlotPoint>,
    handle_owners: &'b mut Vec<(KeyRef, Side)>,
    selected: &'b mut Vec<PlotPoint>,
    drawn: &'b mut Vec<DrawnKey>,
}

impl<'b> MarkerSink<'b> {
    /// The sink of line `line` (showing `channel`), its buffers cleared.
    fn clear_line(
        buffers: &'b mut PlotBuffers,
        drawn: &'b mut Vec<DrawnKey>,
        line: usize,
        channel: Channel,
    ) -> MarkerSink<'b> {
        let sink = MarkerSink {
            line,
            channel,
            keys: &mut buffers.keys[line],
            handles: &mut buffers.handles[line],
            handle_owners: &mut buffers.handle_owners[line],
            selected: &mut buffers.selected,
            drawn,
        };
        sink.keys.clear();
        sink.handles.clear();
        sink.handle_owners.clear();
        sink
    }

    /// Records a placed key of `source`: a drawn key, its marker, and its handles if selected.
    fn push(&mut self, k: PlacedKey, source: &LineSource<'_>, normalized: bool) {
        let key = KeyRef {
            channel: self.channel,
            index: k.index,
        };
        self.drawn.push(DrawnKey {
            key,
            line: self.line,
            at: k.at,
            screen: eframe::egui::Pos2::ZERO,
        });
        let point = PlotPoint::new(k.at[0], k.at[1]);
        if !k.selected {
            self.keys.push(point);
            return;
        }
        self.selected.push(point);
        for (side, [t, v]) in source
            .bezier_handles(k.index, k.at, normalized)
            .into_iter()
            .flatten()
        {
            self.handles.push(PlotPoint::new(t, v));
            self.handle_owners.push((key, side));
        }
    }
}
