//! A scalar animation curve: keys sorted by time, sampled by binary search over a packed time
//! array (no allocation), held constant before the first and after the last key.

use serde::{Deserialize, Serialize};

use super::bezier::Segment;
use super::handles::{aligned_partner, update_handles};
use super::key::{Handle, HandleType, Interpolation, Key, Side};
use super::key_times::{Span, key_index_at, span_of};

/// Two keys closer than this (seconds) are at the same time.
pub const TIME_EPSILON: f64 = 1e-9;

/// A curve of one generalized coordinate over time.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(try_from = "Vec<Key>", into = "Vec<Key>")]
pub struct Curve {
    keys: Vec<Key>,
    /// `keys[i].time`, packed for the binary search.
    times: Vec<f64>,
    /// Segment `k` as a cubic in `u = (t − t_k)/(t_{k+1} − t_k)`: `c0 + c1 u + c2 u² + c3 u³`
    /// (constant, linear and Bézier segments whose handles sit at thirds); packed for sampling.
    poly: Vec<[f64; 4]>,
    /// Whether every segment is in `poly` (otherwise Bézier segments are solved for u).
    poly_exact: bool,
}

/// Why keys cannot make a [`Curve`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// A key's time, value or handle is NaN or infinite.
    #[error("key {0} is not finite")]
    NotFinite(usize),
    /// A key's time is not after the one before it.
    #[error("key times are not increasing (key {index} at {time} s after {previous} s)")]
    TimesNotIncreasing {
        /// Index of the offending key.
        index: usize,
        /// Its time, seconds.
        time: f64,
        /// The time of the key before it, seconds.
        previous: f64,
    },
}

impl TryFrom<Vec<Key>> for Curve {
    type Error = CurveError;

    fn try_from(keys: Vec<Key>) -> Result<Curve, CurveError> {
        Curve::from_keys(keys)
    }
}

impl From<Curve> for Vec<Key> {
    fn from(curve: Curve) -> Vec<Key> {
        curve.keys
    }
}

impl Curve {
    /// An empty curve (the coordinate is not animated).
    pub fn new() -> Curve {
        Curve::default()
    }

    /// A curve of `keys` (strictly increasing, finite times and values); computed handles are
    /// recomputed, stored ones kept.
    pub fn from_keys(keys: Vec<Key>) -> Result<Curve, CurveError> {
        if let Some(i) = keys.iter().position(|k| !k.is_finite()) {
            return Err(CurveError::NotFinite(i));
        }
        if let Some(i) = keys.windows(2).position(|w| w[1].time <= w[0].time) {
            return Err(CurveError::TimesNotIncreasing {
                index: i + 1,
                time: keys[i + 1].time,
                previous: keys[i].time,
            });
        }
        let mut curve = Curve {
            keys,
            times: Vec::new(),
            poly: Vec::new(),
            poly_exact: true,
        };
        curve.refresh();
        Ok(curve)
    }

    /// Recomputes what is derived from the keys: computed handles, packed times, polynomials.
    fn refresh(&mut self) {
        update_handles(&mut self.keys);
        self.times.clear();
        self.times.extend(self.keys.iter().map(|k| k.time));
        self.poly.clear();
        self.poly_exact = true;
        for k in 0..self.keys.len().saturating_sub(1) {
            let (a, b) = (&self.keys[k], &self.keys[k + 1]);
            let c = match a.interpolation {
                Interpolation::Constant => [a.value, 0.0, 0.0, 0.0],
                Interpolation::Linear => [a.value, b.value - a.value, 0.0, 0.0],
                Interpolation::Bezier => {
                    let s = self.segment(k);
                    self.poly_exact &= s.has_uniform_time();
                    let v = s.v;
                    [
                        v[0],
                        3.0 * (v[1] - v[0]),
                        3.0 * (v[0] - 2.0 * v[1] + v[2]),
                        v[3] - v[0] + 3.0 * (v[1] - v[2]),
                    ]
                }
            };
            self.poly.push(c);
        }
    }

    /// The keys, by time.
    pub fn keys(&self) -> &[Key] {
        &self.keys
    }

    /// Key times, seconds.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Number of keys.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether the curve has no keys.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The index of the key at `time` (within [`TIME_EPSILON`]).
    pub fn key_at(&self, time: f64) -> Option<usize> {
        key_index_at(&self.times, time)
    }

    /// The Bézier segment from key `k` to key `k + 1` (also for other interpolations, for drawing).
    pub fn segment(&self, k: usize) -> Segment {
        let (a, b) = (&self.keys[k], &self.keys[k + 1]);
        Segment::new(
            a.time,
            a.value,
            (a.right.dt, a.right.dv),
            (b.left.dt, b.left.dv),
            b.time,
            b.value,
        )
    }

    /// The value at `time`, `None` for an empty curve. Exactly the key's value at a key's time.
    #[inline]
    pub fn sample(&self, time: f64) -> Option<f64> {
        let k = match span_of(&self.times, time) {
            Span::Empty => return None,
            Span::First => return Some(self.keys[0].value),
            Span::Last => return self.keys.last().map(|key| key.value),
            Span::From(k) => k,
        };
        let next = k + 1;
        if self.poly_exact {
            let (t0, t1) = (self.times[k], self.times[next]);
            let u = (time - t0) / (t1 - t0);
            let c = &self.poly[k];
            return Some(c[0] + u * (c[1] + u * (c[2] + u * c[3])));
        }
        let (a, b) = (&self.keys[next - 1], &self.keys[next]);
        Some(match a.interpolation {
            Interpolation::Constant => a.value,
            Interpolation::Linear => {
                let u = (time - a.time) / (b.time - a.time);
                a.value + (b.value - a.value) * u
            }
            Interpolation::Bezier => self.segment(next - 1).value_at(time),
        })
    }

    /// Inserts a key at `time` with `value`, or sets the value of the key already there; a new key
    /// takes the interpolation of the key before it (Bézier when it is first). Returns its index.
    pub fn insert(&mut self, time: f64, value: f64) -> usize {
        if let Some(i) = self.key_at(time) {
            self.keys[i].value = value;
            self.refresh();
            return i;
        }
        let i = self.times.partition_point(|&t| t < time);
        let interpolation = if i > 0 {
            self.keys[i - 1].interpolation
        } else {
            self.keys
                .first()
                .map_or(Interpolation::default(), |k| k.interpolation)
        };
        let mut key = Key::new(time, value).with_interpolation(interpolation);
        if let Some(neighbour) = self.keys.get(i.saturating_sub(1))
            && neighbour.handle_type.is_computed()
        {
            key.handle_type = neighbour.handle_type;
        }
        self.keys.insert(i, key);
        self.refresh();
        i
    }

    /// Removes key `index`; returns it.
    pub fn remove(&mut self, index: usize) -> Option<Key> {
        if index >= self.keys.len() {
            return None;
        }
        let key = self.keys.remove(index);
        self.refresh();
        Some(key)
    }

    /// Removes every key for which `remove(index, key)` is true; returns how many.
    pub fn remove_where(&mut self, mut remove: impl FnMut(usize, &Key) -> bool) -> usize {
        let before = self.keys.len();
        let mut i = 0;
        self.keys.retain(|k| {
            let drop = remove(i, k);
            i += 1;
            !drop
        });
        self.refresh();
        before - self.keys.len()
    }

    /// Replaces the keys by `keys` (sorted by time on the way; of keys at the same time the
    /// last one wins), recomputing computed handles.
    pub fn set_keys(&mut self, mut keys: Vec<Key>) {
        keys.retain(Key::is_finite);
        keys.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut merged: Vec<Key> = Vec::with_capacity(keys.len());
        for k in keys {
            match merged.last_mut() {
                Some(last) if (k.time - last.time).abs() <= TIME_EPSILON => *last = k,
                _ => merged.push(k),
            }
        }
        self.keys = merged;
        self.refresh();
    }

    /// Sets the interpolation of the segment after key `index`.
    pub fn set_interpolation(&mut self, index: usize, interpolation: Interpolation) {
        if let Some(k) = self.keys.get_mut(index) {
            k.interpolation = interpolation;
            self.refresh();
        }
    }

    /// Sets the handle type of key `index` (computed types recompute the handles).
    pub fn set_handle_type(&mut self, index: usize, handle_type: HandleType) {
        if let Some(k) = self.keys.get_mut(index) {
            k.handle_type = handle_type;
            self.refresh();
        }
    }

    /// Sets a handle of key `index` (offset from the key). A computed handle becomes aligned (as
    /// in other animation editors), an aligned key turns its other handle to stay on the line.
    /// The time offset is kept on its side of the key.
    pub fn set_handle(&mut self, index: usize, side: Side, handle: Handle) {
        let Some(k) = self.keys.get_mut(index) else {
            return;
        };
        if !handle.is_finite() {
            return;
        }
        let handle = match side {
            Side::Left => Handle {
                dt: handle.dt.min(0.0),
                dv: handle.dv,
            },
            Side::Right => Handle {
                dt: handle.dt.max(0.0),
                dv: handle.dv,
            },
        };
        if k.handle_type.is_computed() {
            k.handle_type = HandleType::Aligned;
        }
        match side {
            Side::Left => k.left = handle,
            Side::Right => k.right = handle,
        }
        if k.handle_type == HandleType::Aligned {
            match side {
                Side::Left => k.right = aligned_partner(handle, k.right),
                Side::Right => k.left = aligned_partner(handle, k.left),
            }
        }
        self.refresh();
    }

    /// Adds `delta` to the value of key `index` (its handles move along).
    pub fn shift_value(&mut self, index: usize, delta: f64) {
        if let Some(k) = self.keys.get_mut(index) {
            k.value += delta;
            self.refresh();
        }
    }

    /// Multiplies every value and handle value offset by `factor` (a change of length unit).
    pub fn scale_values(&mut self, factor: f64) {
        for k in &mut self.keys {
            k.value *= factor;
            k.left.dv *= factor;
            k.right.dv *= factor;
        }
        self.refresh();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(points: &[(f64, f64)]) -> Curve {
        let mut c = Curve::new();
        for &(t, v) in points {
            c.insert(t, v);
        }
        c
    }

    #[test]
    fn computed_handles_are_not_stored_and_come_back_exactly() {
        let mut c = curve(&[(0.0, 1.0), (0.7, -2.5), (1.3, 0.25), (2.0, 3.0)]);
        c.set_handle_type(2, HandleType::Vector);
        c.set_handle(1, Side::Right, Handle { dt: 0.1, dv: 0.37 });
        let text = serde_json::to_string(&c).unwrap();
        // Only key 1 (now aligned: user-set) stores its handles.
        assert_eq!(text.matches("\"left\"").count(), 1, "{text}");
        let back: Curve = serde_json::from_str(&text).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn default_interpolation_and_handle_type_are_left_out_and_read_back() {
        let mut c = curve(&[(0.0, 1.0), (0.5, 2.0)]);
        c.set_interpolation(1, Interpolation::Linear);
        let text = serde_json::to_string(&c).unwrap();
        assert_eq!(
            text,
            r#"[{"time":0.0,"value":1.0},{"time":0.5,"value":2.0,"interpolation":"linear"}]"#
        );
        // Files that spell the defaults out (older ones) read the same.
        let spelled = r#"[{"time":0.0,"value":1.0,"interpolation":"bezier","handle_type":"auto_clamped"},
            {"time":0.5,"value":2.0,"interpolation":"linear","handle_type":"auto_clamped"}]"#;
        let back: Curve = serde_json::from_str(spelled).unwrap();
        assert_eq!(back, c);
        assert_eq!(serde_json::from_str::<Curve>(&text).unwrap(), c);
    }

    #[test]
    fn keys_are_hit_exactly_and_held_outside() {
        let c = curve(&[(0.0, 1.0), (0.7, -2.5), (1.3, 0.25), (2.0, 3.0)]);
        for k in c.keys() {
            assert_eq!(c.sample(k.time), Some(k.value));
        }
        assert_eq!(c.sample(-5.0), Some(1.0));
        assert_eq!(c.sample(9.0), Some(3.0));
        assert_eq!(Curve::new().sample(0.0), None);
    }

    #[test]
    fn insert_keeps_order_and_replaces_at_same_time() {
        let mut c = curve(&[(1.0, 1.0), (0.0, 0.0), (2.0, 2.0)]);
        assert_eq!(c.times(), &[0.0, 1.0, 2.0]);
        assert_eq!(c.insert(1.0 + 1e-12, 5.0), 1);
        assert_eq!(c.len(), 3);
        assert_eq!(c.sample(1.0), Some(5.0));
        assert_eq!(c.remove(0).map(|k| k.value), Some(0.0));
        assert_eq!(c.times(), &[1.0, 2.0]);
    }

    #[test]
    fn linear_and_constant_segments() {
        let mut c = curve(&[(0.0, 0.0), (2.0, 4.0)]);
        c.set_interpolation(0, Interpolation::Linear);
        assert_eq!(c.sample(0.5), Some(1.0));
        c.set_interpolation(0, Interpolation::Constant);
        assert_eq!(c.sample(1.99), Some(0.0));
        assert_eq!(c.sample(2.0), Some(4.0));
    }

    #[test]
    fn aligned_handles_stay_collinear() {
        let mut c = curve(&[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
        c.set_handle(1, Side::Right, Handle { dt: 0.3, dv: 0.6 });
        let k = c.keys()[1];
        assert_eq!(k.handle_type, HandleType::Aligned);
        let cross = k.left.dt * k.right.dv - k.left.dv * k.right.dt;
        assert!(cross.abs() < 1e-12 && k.left.dt < 0.0);
        c.set_handle_type(1, HandleType::Free);
        c.set_handle(1, Side::Left, Handle { dt: -0.2, dv: 0.0 });
        assert_eq!(c.keys()[1].right, Handle { dt: 0.3, dv: 0.6 });
    }

    #[test]
    fn bad_key_lists_are_refused() {
        assert!(Curve::from_keys(vec![Key::new(1.0, 0.0), Key::new(1.0, 1.0)]).is_err());
        assert!(Curve::from_keys(vec![Key::new(f64::NAN, 0.0)]).is_err());
        assert_eq!(
            Curve::from_keys(vec![Key::new(1.0, 0.0), Key::new(0.5, 1.0)])
                .map_err(|e| e.to_string()),
            Err("key times are not increasing (key 1 at 0.5 s after 1 s)".to_string())
        );
        let json = serde_json::to_string(&curve(&[(0.0, 1.0), (1.0, 2.0)])).unwrap_or_default();
        let back: Curve = serde_json::from_str(&json).unwrap_or_default();
        assert_eq!(
            back.sample(0.5),
            curve(&[(0.0, 1.0), (1.0, 2.0)]).sample(0.5)
        );
    }
}
