//! Editing keys of a clip by reference: move (in time and value), retime, scale a time range,
//! change interpolation and handle types, delete. Keys are addressed by [`KeyRef`]; after an
//! edit that moves keys their indices may change (address them by channel and time again).

use super::clip::{Channel, Clip, KeyRef};
use super::key::{HandleType, Interpolation, Key};
use super::rotation_track::{RotationInterpolation, RotationKey};

/// A selection of keys grouped by channel: each channel once, its key indices sorted.
fn group(keys: &[KeyRef]) -> Vec<(Channel, Vec<usize>)> {
    let mut sorted = keys.to_vec();
    sorted.sort();
    sorted.dedup();
    let mut out: Vec<(Channel, Vec<usize>)> = Vec::new();
    for k in sorted {
        match out.last_mut() {
            Some((c, list)) if *c == k.channel => list.push(k.index),
            _ => out.push((k.channel, vec![k.index])),
        }
    }
    out
}

impl Clip {
    /// Applies `map(time, value) -> (time, value)` to the selected keys of scalar curves and
    /// `map(time, _).0` to the times of selected rotation keys; moved keys replace unmoved keys at
    /// the same time. Handles keep their offsets (scaled by `time_scale` in time). Returns the
    /// number of keys moved.
    fn map_keys(
        &mut self,
        keys: &[KeyRef],
        time_scale: f64,
        map: impl Fn(f64, f64) -> (f64, f64),
    ) -> usize {
        let mut moved = 0;
        for (channel, indices) in group(keys) {
            match channel {
                Channel::Curve(d) => {
                    let Some(curve) = self.curve_mut(d) else {
                        continue;
                    };
                    let (mut keep, mut shifted): (Vec<Key>, Vec<Key>) = (Vec::new(), Vec::new());
                    for (i, k) in curve.keys().iter().enumerate() {
                        if indices.binary_search(&i).is_ok() {
                            let (t, v) = map(k.time, k.value);
                            let mut k = *k;
                            k.time = t;
                            k.value = v;
                            k.left.dt *= time_scale;
                            k.right.dt *= time_scale;
                            if t.is_finite() && v.is_finite() {
                                shifted.push(k);
                                moved += 1;
                            }
                        } else {
                            keep.push(*k);
                        }
                    }
                    keep.extend(shifted);
                    curve.set_keys(keep);
                }
                Channel::Rotation(t) => {
                    let Some(track) = self.track_mut(t) else {
                        continue;
                    };
                    let (mut keep, mut shifted): (Vec<RotationKey>, Vec<RotationKey>) =
                        (Vec::new(), Vec::new());
                    for (i, k) in track.keys().iter().enumerate() {
                        if indices.binary_search(&i).is_ok() {
                            let mut k = *k;
                            k.time = map(k.time, 0.0).0;
                            if k.time.is_finite() {
                                shifted.push(k);
                                moved += 1;
                            }
                        } else {
                            keep.push(*k);
                        }
                    }
                    keep.extend(shifted);
                    track.set_keys(keep);
                }
            }
        }
        moved
    }

    /// Moves the selected keys by `dt` seconds and (scalar keys) `dv`. Returns how many moved.
    pub fn move_keys(&mut self, keys: &[KeyRef], dt: f64, dv: f64) -> usize {
        if !dt.is_finite() || !dv.is_finite() {
            return 0;
        }
        let n = self.map_keys(keys, 1.0, |t, v| (t + dt, v + dv));
        self.extend_to_keys();
        n
    }

    /// Scales the times of every key in `[start, end]` about `pivot` by `factor` (> 0): retimes
    /// a range (slower above 1, faster below). Returns how many keys moved.
    pub fn scale_time_range(&mut self, start: f64, end: f64, pivot: f64, factor: f64) -> usize {
        if !(factor > 0.0
            && factor.is_finite()
            && start.is_finite()
            && end.is_finite()
            && pivot.is_finite())
        {
            return 0;
        }
        let (lo, hi) = (start.min(end), start.max(end));
        let mut selected = Vec::new();
        for d in 0..self.curves().len() {
            let times = self.channel_times(Channel::Curve(d));
            selected.extend(
                times
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| **t >= lo - 1e-9 && **t <= hi + 1e-9)
                    .map(|(index, _)| KeyRef {
                        channel: Channel::Curve(d),
                        index,
                    }),
            );
        }
        for tr in 0..self.tracks().len() {
            let times = self.channel_times(Channel::Rotation(tr));
            selected.extend(
                times
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| **t >= lo - 1e-9 && **t <= hi + 1e-9)
                    .map(|(index, _)| KeyRef {
                        channel: Channel::Rotation(tr),
                        index,
                    }),
            );
        }
        let n = self.map_keys(&selected, factor, |t, v| (pivot + (t - pivot) * factor, v));
        self.extend_to_keys();
        n
    }

    /// Deletes the selected keys; returns how many.
    pub fn delete_keys(&mut self, keys: &[KeyRef]) -> usize {
        let mut deleted = 0;
        for (channel, indices) in group(keys) {
            match channel {
                Channel::Curve(d) => {
                    if let Some(c) = self.curve_mut(d) {
                        deleted += c.remove_where(|i, _| indices.binary_search(&i).is_ok());
                    }
                }
                Channel::Rotation(t) => {
                    if let Some(track) = self.track_mut(t) {
                        for &i in indices.iter().rev() {
                            deleted += usize::from(track.remove(i).is_some());
                        }
                    }
                }
            }
        }
        deleted
    }

    /// Sets the interpolation of the segments after the selected keys. Scalar keys take
    /// `interpolation`; rotation keys the matching rotation interpolation (Bézier ↦ squad).
    pub fn set_interpolation(&mut self, keys: &[KeyRef], interpolation: Interpolation) {
        let rotation = match interpolation {
            Interpolation::Constant => RotationInterpolation::Constant,
            Interpolation::Linear => RotationInterpolation::Linear,
            Interpolation::Bezier => RotationInterpolation::Squad,
        };
        for k in keys {
            match k.channel {
                Channel::Curve(d) => {
                    if let Some(c) = self.curve_mut(d) {
                        c.set_interpolation(k.index, interpolation);
                    }
                }
                Channel::Rotation(t) => {
                    if let Some(track) = self.track_mut(t) {
                        track.set_interpolation(k.index, rotation);
                    }
                }
            }
        }
    }

    /// Sets the handle type of the selected scalar keys.
    pub fn set_handle_type(&mut self, keys: &[KeyRef], handle_type: HandleType) {
        for k in keys {
            if let Channel::Curve(d) = k.channel
                && let Some(c) = self.curve_mut(d)
            {
                c.set_handle_type(k.index, handle_type);
            }
        }
    }

    /// The reference of the key of `channel` at `time`, if there is one.
    pub fn key_ref_at(&self, channel: Channel, time: f64) -> Option<KeyRef> {
        let index = match channel {
            Channel::Curve(d) => self.curve(d)?.key_at(time)?,
            Channel::Rotation(t) => self.tracks().get(t)?.track.key_at(time)?,
        };
        Some(KeyRef { channel, index })
    }
}
