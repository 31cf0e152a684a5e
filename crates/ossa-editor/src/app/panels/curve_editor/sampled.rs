//! What one line's samples were made from: its line, the sampling and a copy of its curve's
//! keys. A refill resamples only the lines whose record no longer matches, so a key dragged on
//! one of the Fox's 113 curves resamples one curve, not all of them.

use super::layout::{Plotted, TimeRange};
use super::sampling::LineSource;
use crate::model::animation::{Key, RotationKey};
use crate::model::rotation::EulerOrder;

/// How a line was sampled (everything but its keys).
#[derive(Copy, Clone, Debug, PartialEq)]
struct Sampling {
    /// The line.
    line: Plotted,
    /// The sampled time range.
    range: TimeRange,
    /// Sampling intervals.
    count: usize,
    /// Whether it was normalized to [−1, 1].
    normalize: bool,
    /// The order Euler lines are shown in.
    order: EulerOrder,
    /// The coordinate's rest value (a scalar line without keys shows it).
    rest: f64,
}

/// What a line's samples were last made from (reused between frames; no allocation once its
/// key copies have grown).
#[derive(Clone, Debug, Default)]
pub struct SampledFrom {
    /// How, if the line was sampled at all.
    sampling: Option<Sampling>,
    /// The scalar curve's keys (empty for rotation lines).
    scalar_keys: Vec<Key>,
    /// The rotation track's keys (empty for scalar lines).
    rotation_keys: Vec<RotationKey>,
}

impl SampledFrom {
    /// Whether `source` sampled at `count` intervals over `range` would give other samples than
    /// those recorded; if so, records it as what they are now made from.
    pub fn update(
        &mut self,
        source: &LineSource<'_>,
        range: TimeRange,
        count: usize,
        normalize: bool,
    ) -> bool {
        let (scalar, rotation): (&[Key], &[RotationKey]) = match source.line {
            Plotted::Scalar(d) => (source.clip.curve(d).map_or(&[], |c| c.keys()), &[]),
            Plotted::Euler(track, _) | Plotted::Component(track, _) => (
                &[],
                source
                    .clip
                    .tracks()
                    .get(track)
                    .map_or(&[], |t| t.track.keys()),
            ),
        };
        let rest = match source.line {
            Plotted::Scalar(d) => source.doc.pose.get(d).copied().unwrap_or(0.0),
            _ => 0.0,
        };
        let sampling = Some(Sampling {
            line: source.line,
            range,
            count,
            normalize,
            order: source.order,
            rest,
        });
        if self.sampling == sampling && self.scalar_keys == scalar && self.rotation_keys == rotation
        {
            return false;
        }
        self.sampling = sampling;
        self.scalar_keys.clear();
        self.scalar_keys.extend_from_slice(scalar);
        self.rotation_keys.clear();
        self.rotation_keys.extend_from_slice(rotation);
        true
    }
}
