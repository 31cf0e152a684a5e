//! Looking up a time among a track's sorted key times: shared by scalar curves and rotation tracks.

use super::curve::TIME_EPSILON;

/// Where a time falls among sorted key times.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Span {
    /// There are no keys.
    Empty,
    /// Before the first key.
    First,
    /// At or after the last key.
    Last,
    /// At or after key `k` and before key `k + 1`.
    From(usize),
}

/// Where `time` falls among `times` (sorted ascending).
#[inline]
pub(crate) fn span_of(times: &[f64], time: f64) -> Span {
    let next = times.partition_point(|&t| t <= time);
    match next {
        _ if times.is_empty() => Span::Empty,
        0 => Span::First,
        n if n == times.len() => Span::Last,
        n => Span::From(n - 1),
    }
}

/// The index of the key at `time` (within [`TIME_EPSILON`]) among `times` (sorted ascending).
pub(crate) fn key_index_at(times: &[f64], time: f64) -> Option<usize> {
    let i = times.partition_point(|&t| t < time - TIME_EPSILON);
    (i < times.len() && (times[i] - time).abs() <= TIME_EPSILON).then_some(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_and_key_lookup() {
        let times = [0.0, 1.0, 2.5];
        assert_eq!(span_of(&[], 1.0), Span::Empty);
        assert_eq!(span_of(&times, -1.0), Span::First);
        assert_eq!(span_of(&times, 0.0), Span::From(0));
        assert_eq!(span_of(&times, 1.7), Span::From(1));
        assert_eq!(span_of(&times, 2.5), Span::Last);
        assert_eq!(span_of(&[3.0], 3.0), Span::Last);
        assert_eq!(key_index_at(&times, 1.0 + 0.5 * TIME_EPSILON), Some(1));
        assert_eq!(key_index_at(&times, 1.0 + 2.0 * TIME_EPSILON), None);
        assert_eq!(key_index_at(&[], 0.0), None);
    }
}
