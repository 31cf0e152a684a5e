//! What each line shows (pure: plain numbers, no egui): its values sampled over the visible time
//! range, its keys in display units, which keys get a marker (decimated to the plot's width,
//! selected ones moved by the drag in progress) and the Bézier handles of selected keys.
//! Sampling writes through callbacks, so the caller fills its own reused buffers.

use super::layout::{Framing, Normalization, Plotted, TimeRange, unit_factor};
use crate::model::animation::{Channel, Clip, Handle, Interpolation, Side};
use crate::model::document::Document;
use crate::model::rotation::{EulerOrder, quat_to_euler_nearest};

/// A key of a line in display units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LineKey {
    /// Index of the key in its channel.
    pub index: usize,
    /// Time, seconds.
    pub time: f64,
    /// Value in display units (degrees for angles), before normalization.
    pub value: f64,
}

/// One plotted line of a document's clip: what its samples and keys are read from.
#[derive(Copy, Clone, Debug)]
pub struct LineSource<'a> {
    /// The document (rest pose, units).
    pub doc: &'a Document,
    /// Its clip.
    pub clip: &'a Clip,
    /// The line.
    pub line: Plotted,
    /// The order Euler lines are shown in.
    pub order: EulerOrder,
}

impl LineSource<'_> {
    /// The line's value at each of `times` (display units), continuous for Euler views.
    pub fn values_at(&self, times: impl Iterator<Item = f64>, mut emit: impl FnMut(f64, f64)) {
        let (doc, clip) = (self.doc, self.clip);
        let factor = unit_factor(doc, self.line);
        match self.line {
            Plotted::Scalar(d) => {
                let Some(curve) = clip.curve(d) else { return };
                let rest = doc.pose.get(d).copied().unwrap_or(0.0);
                for t in times {
                    emit(t, curve.sample(t).unwrap_or(rest) * factor);
                }
            }
            Plotted::Component(track, c) => {
                let tr = &clip.tracks()[track].track;
                tr.sample_each(times, |t, q| emit(t, [q.w, q.x, q.y, q.z][c]));
            }
            Plotted::Euler(track, axis) => {
                self.euler_at(track, times, |t, e| emit(t, e[axis] * factor));
            }
        }
    }

    /// The Euler angles (radians, continuous) of rotation track `track` at each of `times`.
    pub fn euler_at(
        &self,
        track: usize,
        times: impl Iterator<Item = f64>,
        mut emit: impl FnMut(f64, [f64; 3]),
    ) {
        let Some(tr) = self.clip.tracks().get(track).map(|t| &t.track) else {
            return;
        };
        let mut reference = [0.0; 3];
        tr.sample_each(times, |t, q| {
            let e = quat_to_euler_nearest(self.order, q, reference).angles;
            reference = e;
            emit(t, e);
        });
    }

    /// The line sampled at `count + 1` evenly spaced times over `range`, shown values.
    pub fn sample(
        &self,
        range: TimeRange,
        count: usize,
        normalization: Normalization,
        mut emit: impl FnMut(f64, f64),
    ) {
        let times = (0..=count).map(|i| range.sample_time(i, count));
        self.values_at(times, |t, v| emit(t, normalization.shown(v)));
    }

    /// The keys of the line, into `out` (cleared first).
    pub fn keys(&self, out: &mut Vec<LineKey>) {
        out.clear();
        match self.line {
            Plotted::Scalar(d) => {
                let factor = unit_factor(self.doc, self.line);
                if let Some(c) = self.clip.curve(d) {
                    out.extend(c.keys().iter().enumerate().map(|(index, k)| LineKey {
                        index,
                        time: k.time,
                        value: k.value * factor,
                    }));
                }
            }
            Plotted::Euler(track, _) | Plotted::Component(track, _) => {
                let times = self.clip.tracks()[track].track.times();
                let mut index = 0;
                self.values_at(times.iter().copied(), |time, value| {
                    out.push(LineKey { index, time, value });
                    index += 1;
                });
            }
        }
    }

    /// The two handle points (side, (time, shown value)) of key `index` drawn at `at`: only for
    /// a Bézier key of a scalar curve shown without normalization.
    pub fn bezier_handles(
        &self,
        index: usize,
        at: [f64; 2],
        normalized: bool,
    ) -> Option<[(Side, [f64; 2]); 2]> {
        let Plotted::Scalar(d) = self.line else {
            return None;
        };
        if normalized {
            return None;
        }
        let k = self.clip.curve(d)?.keys().get(index)?;
        if k.interpolation != Interpolation::Bezier {
            return None;
        }
        let f = unit_factor(self.doc, self.line);
        let point = |h: Handle| [at[0] + h.dt, at[1] + h.dv * f];
        Some([(Side::Left, point(k.left)), (Side::Right, point(k.right))])
    }
}

/// Whether the key of `channel` at `time` is in `selected`.
pub fn selection_contains(selected: &[(Channel, f64)], channel: Channel, time: f64) -> bool {
    selected
        .iter()
        .any(|(c, t)| *c == channel && (t - time).abs() <= 1e-9)
}

/// A key that gets a marker.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PlacedKey {
    /// Index of the key in its channel.
    pub index: usize,
    /// Where it is drawn: (time, shown value), moved by the drag when selected.
    pub at: [f64; 2],
    /// Whether the key is selected.
    pub selected: bool,
}

/// Places the markers of one line's keys (a job: fill the fields, then [`PlaceKeys::run`]).
#[derive(Copy, Clone, Debug)]
pub struct PlaceKeys<'a> {
    /// The line's keys.
    pub keys: &'a [LineKey],
    /// The line's channel.
    pub channel: Channel,
    /// The line's normalization.
    pub normalization: Normalization,
    /// The visible time range: unselected keys outside get no marker.
    pub range: TimeRange,
    /// Unselected keys closer than this (seconds) to the last marker get none.
    pub min_gap: f64,
    /// The selected keys (channel, time): always placed, moved by `drag_offset`.
    pub selected: &'a [(Channel, f64)],
    /// (time, shown value) offset of the key drag in progress.
    pub drag_offset: [f64; 2],
}

impl PlaceKeys<'_> {
    /// Calls `emit` for each key that gets a marker, in key order; every key goes into `framing`
    /// (undragged).
    pub fn run(&self, framing: &mut Framing, mut emit: impl FnMut(PlacedKey)) {
        let mut last_t = f64::NEG_INFINITY;
        for k in self.keys {
            let t = k.time;
            let shown = self.normalization.shown(k.value);
            framing.include(t, shown);
            let selected = selection_contains(self.selected, self.channel, t);
            if !selected && (!self.range.contains(t) || t - last_t < self.min_gap) {
                continue;
            }
            let at = if selected {
                [t + self.drag_offset[0], shown + self.drag_offset[1]]
            } else {
                [t, shown]
            };
            last_t = t;
            emit(PlacedKey {
                index: k.index,
                at,
                selected,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::animation::{Curve, Key};
    use crate::model::joint::Joint;
    use crate::model::skeleton::{Bone, Skeleton};

    /// A slider (dof 0, a length) with a hinge child (dof 1, an angle), keyed with `keys` on
    /// the slider and, in radians, on the hinge.
    fn document(keys: &[Key]) -> Document {
        let bones = vec![
            Bone::new(
                "slide",
                None,
                glam::Vec3::ZERO,
                Joint::Slider {
                    axis: [1.0, 0.0, 0.0],
                    limit: None,
                },
            ),
            Bone::new(
                "hinge",
                Some(0),
                glam::Vec3::Y,
                Joint::Hinge {
                    axis: [0.0, 0.0, 1.0],
                    limit: None,
                },
            ),
        ];
        let skeleton = Skeleton::new(bones).expect("a valid skeleton");
        let mut doc = Document::new("test", skeleton);
        let mut clip = Clip::new("test", &doc.skeleton);
        for d in 0..2 {
            let curve = Curve::from_keys(keys.to_vec()).expect("finite keys");
            *clip.curve_mut(d).expect("two coordinates") = curve;
        }
        clip.extend_to_keys();
        doc.clip = Some(clip);
        doc
    }

    fn linear(t: f64, v: f64) -> Key {
        Key::new(t, v).with_interpolation(Interpolation::Linear)
    }

    /// The scalar line of coordinate `dof`.
    fn source(doc: &Document, dof: usize) -> LineSource<'_> {
        LineSource {
            doc,
            clip: doc.clip.as_ref().expect("a clip"),
            line: Plotted::Scalar(dof),
            order: EulerOrder::XYZ,
        }
    }

    #[test]
    fn a_linear_curves_samples_lie_on_the_line() {
        let doc = document(&[linear(0.0, 1.0), linear(2.0, 5.0)]);
        let range = TimeRange {
            start: 0.0,
            end: 2.0,
        };
        let mut samples = Vec::new();
        source(&doc, 0).sample(range, 8, Normalization::IDENTITY, |t, v| {
            samples.push((t, v));
        });
        assert_eq!(samples.len(), 9);
        assert_eq!(samples[0].0, 0.0);
        assert_eq!(samples[8].0, 2.0);
        for (t, v) in samples {
            assert!(
                (v - (1.0 + 2.0 * t)).abs() < 1e-9,
                "({t}, {v}) on v = 1 + 2t"
            );
        }
    }

    #[test]
    fn angles_are_shown_in_degrees_and_normalized_to_the_key_range() {
        let doc = document(&[linear(0.0, 0.0), linear(1.0, 0.5)]);
        let mut keys = Vec::new();
        source(&doc, 1).keys(&mut keys);
        assert_eq!(keys.len(), 2);
        assert_eq!(keys[1].index, 1);
        assert!((keys[1].value - 0.5f64.to_degrees()).abs() < 1e-9);
        let n = Normalization::of(keys.iter().map(|k| k.value), true);
        let range = TimeRange {
            start: 0.0,
            end: 1.0,
        };
        let mut samples = Vec::new();
        source(&doc, 1).sample(range, 4, n, |t, v| samples.push((t, v)));
        for (t, v) in samples {
            assert!((v - (2.0 * t - 1.0)).abs() < 1e-9, "({t}, {v}) on [−1, 1]");
        }
    }

    #[test]
    fn markers_are_decimated_but_selected_keys_always_shown_and_dragged() {
        let keys: Vec<LineKey> = (0..10)
            .map(|i| LineKey {
                index: i,
                time: i as f64 * 0.1,
                value: i as f64,
            })
            .collect();
        let selected = [(Channel::Curve(0), 0.1)];
        let job = PlaceKeys {
            keys: &keys,
            channel: Channel::Curve(0),
            normalization: Normalization::IDENTITY,
            range: TimeRange {
                start: 0.0,
                end: 0.75,
            },
            min_gap: 0.25,
            selected: &selected,
            drag_offset: [0.5, 2.0],
        };
        let mut framing = Framing::default();
        let mut placed = Vec::new();
        job.run(&mut framing, |k| placed.push(k));
        let indices: Vec<usize> = placed.iter().map(|k| k.index).collect();
        assert_eq!(
            indices,
            [0, 1, 4, 7],
            "one per 0.25 s after the last, in range"
        );
        assert_eq!(
            placed[1].at,
            [0.6, 3.0],
            "the selected key moves with the drag"
        );
        assert!(placed[1].selected && !placed[0].selected);
        assert_eq!(placed[2].at, [0.4, 4.0]);
        assert_eq!(
            framing.keys,
            Some([0.0, 0.0, 0.9, 9.0]),
            "framing sees every key"
        );
    }

    #[test]
    fn handles_only_for_bezier_keys_of_unnormalized_scalar_curves() {
        let doc = document(&[Key::new(0.0, 0.0), linear(1.0, 1.0), Key::new(2.0, 0.0)]);
        let clip = doc.clip.as_ref().expect("a clip");
        let line = source(&doc, 0);
        let at = [0.0, 0.0];
        let bezier = line.bezier_handles(0, at, false);
        let [(left_side, _), (right_side, right)] = bezier.expect("a Bézier key has handles");
        assert_eq!((left_side, right_side), (Side::Left, Side::Right));
        let key = clip.curve(0).expect("a curve").keys()[0];
        assert_eq!(right, [key.right.dt, key.right.dv]);
        assert!(line.bezier_handles(1, at, false).is_none(), "linear");
        assert!(line.bezier_handles(0, at, true).is_none(), "normalized");
        assert!(line.bezier_handles(9, at, false).is_none(), "no such key");
    }
}
