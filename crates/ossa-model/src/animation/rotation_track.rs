//! A rotation track: quaternion keys of one ball or free joint on a quaternion chart, interpolated
//! by slerp (linear), squad (smooth), a cubic Hermite on the components (glTF CUBICSPLINE), or
//! held. Keys are stored with their sign: consecutive keys in the same hemisphere take the short
//! way, a key flipped on purpose ([`RotationTrack::flip`]) makes the segment turn the long way
//! (more than 180°).

use glam::DQuat;
use serde::{Deserialize, Serialize};

use super::curve::TIME_EPSILON;
use super::key_times::{Span, key_index_at, span_of};
use crate::rotation::{slerp, squad, squad_control};

/// How a rotation track goes from one key to the next.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RotationInterpolation {
    /// Hold the key's rotation.
    Constant,
    /// Slerp: constant angular speed along the great arc between the keys.
    Linear,
    /// Squad (Shoemake): smooth (C¹) through the keys.
    #[default]
    Squad,
    /// glTF CUBICSPLINE: a cubic Hermite on the quaternion components with the keys' tangents,
    /// normalized.
    CubicSpline,
}

impl RotationInterpolation {
    /// Every rotation interpolation, in menu order.
    pub const ALL: [RotationInterpolation; 4] = [
        RotationInterpolation::Constant,
        RotationInterpolation::Linear,
        RotationInterpolation::Squad,
        RotationInterpolation::CubicSpline,
    ];

    /// The name shown in menus.
    pub fn name(self) -> &'static str {
        match self {
            RotationInterpolation::Constant => "Constant",
            RotationInterpolation::Linear => "Slerp",
            RotationInterpolation::Squad => "Squad",
            RotationInterpolation::CubicSpline => "Cubic (glTF)",
        }
    }
}

/// One key of a rotation track.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotationKey {
    /// Time, seconds.
    pub time: f64,
    /// The rotation `[w, x, y, z]` (unit length; the sign chooses the path to the neighbours).
    pub rotation: [f64; 4],
    /// Interpolation of the segment from this key to the next.
    #[serde(default)]
    pub interpolation: RotationInterpolation,
    /// Incoming tangent `[w, x, y, z]` per second (CubicSpline only).
    #[serde(default, skip_serializing_if = "is_zero4")]
    pub in_tangent: [f64; 4],
    /// Outgoing tangent `[w, x, y, z]` per second (CubicSpline only).
    #[serde(default, skip_serializing_if = "is_zero4")]
    pub out_tangent: [f64; 4],
}

fn is_zero4(v: &[f64; 4]) -> bool {
    v.iter().all(|&x| x == 0.0)
}

/// `[w, x, y, z]` → glam quaternion.
pub fn quat_from_wxyz(c: [f64; 4]) -> DQuat {
    DQuat::from_xyzw(c[1], c[2], c[3], c[0])
}

/// glam quaternion → `[w, x, y, z]`.
pub fn wxyz(q: DQuat) -> [f64; 4] {
    [q.w, q.x, q.y, q.z]
}

impl RotationKey {
    /// A key holding `rotation` (normalized) with the default interpolation (squad).
    pub fn new(time: f64, rotation: DQuat) -> RotationKey {
        RotationKey {
            time,
            rotation: wxyz(rotation.normalize()),
            interpolation: RotationInterpolation::default(),
            in_tangent: [0.0; 4],
            out_tangent: [0.0; 4],
        }
    }

    /// The rotation as a quaternion.
    pub fn quat(&self) -> DQuat {
        quat_from_wxyz(self.rotation)
    }

    fn is_valid(&self) -> bool {
        let n: f64 = self.rotation.iter().map(|c| c * c).sum();
        self.time.is_finite()
            && self
                .rotation
                .iter()
                .chain(&self.in_tangent)
                .chain(&self.out_tangent)
                .all(|c| c.is_finite())
            && (n - 1.0).abs() < 1e-3
    }
}

/// The quaternion keys of one joint.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(try_from = "Vec<RotationKey>", into = "Vec<RotationKey>")]
pub struct RotationTrack {
    keys: Vec<RotationKey>,
    times: Vec<f64>,
}

/// Why keys cannot make a [`RotationTrack`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RotationTrackError {
    /// A key's time or quaternion is not finite, or the quaternion is not unit length.
    #[error("rotation key {0} is not a finite unit quaternion")]
    NotUnit(usize),
    /// A key's time is not after the one before it.
    #[error("rotation key times are not increasing (key {index} at {time} s)")]
    TimesNotIncreasing {
        /// Index of the offending key.
        index: usize,
        /// Its time, seconds.
        time: f64,
    },
}

impl TryFrom<Vec<RotationKey>> for RotationTrack {
    type Error = RotationTrackError;

    fn try_from(keys: Vec<RotationKey>) -> Result<RotationTrack, RotationTrackError> {
        RotationTrack::from_keys(keys)
    }
}

impl From<RotationTrack> for Vec<RotationKey> {
    fn from(track: RotationTrack) -> Vec<RotationKey> {
        track.keys
    }
}

impl RotationTrack {
    /// A track of `keys` (strictly increasing finite times, unit quaternions; renormalized).
    pub fn from_keys(mut keys: Vec<RotationKey>) -> Result<RotationTrack, RotationTrackError> {
        if let Some(i) = keys.iter().position(|k| !k.is_valid()) {
            return Err(RotationTrackError::NotUnit(i));
        }
        if let Some(i) = keys.windows(2).position(|w| w[1].time <= w[0].time) {
            return Err(RotationTrackError::TimesNotIncreasing {
                index: i + 1,
                time: keys[i + 1].time,
            });
        }
        for k in &mut keys {
            // Keys unit to round-off are kept bit for bit, so saved clips reload exactly.
            let n2: f64 = k.rotation.iter().map(|c| c * c).sum();
            if (n2 - 1.0).abs() > 1e-12 {
                k.rotation = wxyz(k.quat().normalize());
            }
        }
        let times = keys.iter().map(|k| k.time).collect();
        Ok(RotationTrack { keys, times })
    }

    /// The keys, by time.
    pub fn keys(&self) -> &[RotationKey] {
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

    /// Whether the track has no keys.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The index of the key at `time` (within [`TIME_EPSILON`]).
    pub fn key_at(&self, time: f64) -> Option<usize> {
        key_index_at(&self.times, time)
    }

    /// The rotation at `time` (unit; `None` when empty); exactly the key's rotation at a key time.
    pub fn sample(&self, time: f64) -> Option<DQuat> {
        match self.locate(time)? {
            Located::Key(q) => Some(q),
            Located::Within(k, u) => Some(self.interpolate(k, u, self.squad_controls(k))),
        }
    }

    /// The rotation at each of `times`, passed to `emit` with its time (skipped when empty).
    /// The same values as [`RotationTrack::sample`]; for ascending times a segment's squad
    /// controls are computed once rather than per sample (the curve editor samples thousands).
    pub fn sample_each(&self, times: impl Iterator<Item = f64>, mut emit: impl FnMut(f64, DQuat)) {
        let mut controls: Option<(usize, [DQuat; 2])> = None;
        for t in times {
            let q = match self.locate(t) {
                None => return,
                Some(Located::Key(q)) => q,
                Some(Located::Within(k, u)) => {
                    let c = match controls {
                        Some((at, c)) if at == k => c,
                        _ => {
                            let c = self.squad_controls(k);
                            controls = Some((k, c));
                            c
                        }
                    };
                    self.interpolate(k, u, c)
                }
            };
            emit(t, q);
        }
    }

    /// Where `time` falls: before the first or after the last key (that key's rotation), or in
    /// the segment from key `k` at parameter `u` ∈ [0, 1]; `None` when empty.
    fn locate(&self, time: f64) -> Option<Located> {
        let k = match span_of(&self.times, time) {
            Span::Empty => return None,
            Span::First => return Some(Located::Key(self.keys[0].quat())),
            Span::Last => return self.keys.last().map(|k| Located::Key(k.quat())),
            Span::From(k) => k,
        };
        let (a, b) = (&self.keys[k], &self.keys[k + 1]);
        Some(Located::Within(
            k,
            ((time - a.time) / (b.time - a.time)).clamp(0.0, 1.0),
        ))
    }

    /// The squad inner controls of the segment from key `k` (identity when it is not squad).
    fn squad_controls(&self, k: usize) -> [DQuat; 2] {
        let a = &self.keys[k];
        if a.interpolation != RotationInterpolation::Squad {
            return [DQuat::IDENTITY; 2];
        }
        let b = self.keys[k + 1].quat();
        let prev = if k > 0 {
            self.keys[k - 1].quat()
        } else {
            a.quat()
        };
        let after = self.keys.get(k + 2).map_or(b, RotationKey::quat);
        [
            squad_control(prev, a.quat(), b),
            squad_control(a.quat(), b, after),
        ]
    }

    /// The rotation at parameter `u` of the segment from key `k`, with its squad `controls`.
    fn interpolate(&self, k: usize, u: f64, controls: [DQuat; 2]) -> DQuat {
        let (a, b) = (&self.keys[k], &self.keys[k + 1]);
        let dt = b.time - a.time;
        match a.interpolation {
            RotationInterpolation::Constant => a.quat(),
            RotationInterpolation::Linear => slerp(a.quat(), b.quat(), u, false),
            RotationInterpolation::Squad => squad(a.quat(), controls[0], controls[1], b.quat(), u),
            RotationInterpolation::CubicSpline => {
                let (u2, u3) = (u * u, u * u * u);
                let (p0, p1) = (
                    glam::DVec4::from_array(a.rotation),
                    glam::DVec4::from_array(b.rotation),
                );
                let (m0, m1) = (
                    glam::DVec4::from_array(a.out_tangent),
                    glam::DVec4::from_array(b.in_tangent),
                );
                let v = p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
                    + m0 * (dt * (u3 - 2.0 * u2 + u))
                    + p1 * (-2.0 * u3 + 3.0 * u2)
                    + m1 * (dt * (u3 - u2));
                let n = v.length();
                if n > 1e-12 {
                    quat_from_wxyz((v / n).to_array())
                } else {
                    a.quat()
                }
            }
        }
    }

    /// Inserts a key at `time` holding `rotation`, in the hemisphere of the track's rotation at
    /// that time (so the new key never flips the path); a key already there is replaced. New keys
    /// take the interpolation of the key before them. Returns the index.
    pub fn insert(&mut self, time: f64, rotation: DQuat) -> usize {
        let reference = self.sample(time);
        let mut q = rotation.normalize();
        if reference.is_some_and(|r| r.dot(q) < 0.0) {
            q = -q;
        }
        self.insert_exact(time, q)
    }

    /// Inserts a key holding exactly `rotation` (its sign too: a key in the far hemisphere of its
    /// neighbour turns the long way). Returns the index.
    pub fn insert_exact(&mut self, time: f64, rotation: DQuat) -> usize {
        if let Some(i) = self.key_at(time) {
            self.keys[i].rotation = wxyz(rotation.normalize());
            return i;
        }
        let i = self.times.partition_point(|&t| t < time);
        let mut key = RotationKey::new(time, rotation);
        if let Some(before) = i
            .checked_sub(1)
            .map(|b| self.keys[b].interpolation)
            .or(self.keys.first().map(|k| k.interpolation))
        {
            key.interpolation = if before == RotationInterpolation::CubicSpline {
                RotationInterpolation::Squad
            } else {
                before
            };
        }
        self.keys.insert(i, key);
        self.times.insert(i, time);
        i
    }

    /// Removes key `index`; returns it.
    pub fn remove(&mut self, index: usize) -> Option<RotationKey> {
        if index >= self.keys.len() {
            return None;
        }
        self.times.remove(index);
        Some(self.keys.remove(index))
    }

    /// Replaces the keys (sorted by time; of keys at one time the last wins; invalid keys dropped).
    pub fn set_keys(&mut self, mut keys: Vec<RotationKey>) {
        keys.retain(RotationKey::is_valid);
        keys.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut merged: Vec<RotationKey> = Vec::with_capacity(keys.len());
        for k in keys {
            match merged.last_mut() {
                Some(last) if (k.time - last.time).abs() <= TIME_EPSILON => *last = k,
                _ => merged.push(k),
            }
        }
        self.times = merged.iter().map(|k| k.time).collect();
        self.keys = merged;
    }

    /// Sets the interpolation of the segment after key `index`.
    pub fn set_interpolation(&mut self, index: usize, interpolation: RotationInterpolation) {
        if let Some(k) = self.keys.get_mut(index) {
            k.interpolation = interpolation;
        }
    }

    /// Negates key `index` (same rotation, other hemisphere): the segments to its neighbours turn
    /// the other way round (a spin past 180° keyed on purpose).
    pub fn flip(&mut self, index: usize) {
        if let Some(k) = self.keys.get_mut(index) {
            k.rotation = k.rotation.map(|c| -c);
            k.in_tangent = k.in_tangent.map(|c| -c);
            k.out_tangent = k.out_tangent.map(|c| -c);
        }
    }

    /// Flips keys so that each is in the hemisphere of the one before (every segment takes the
    /// short way); returns how many were flipped. CubicSpline keys are left alone (flipping
    /// them would change the curve).
    pub fn align_hemispheres(&mut self) -> usize {
        let mut flipped = 0;
        for i in 1..self.keys.len() {
            let cubic = self.keys[i - 1].interpolation == RotationInterpolation::CubicSpline;
            if !cubic && self.keys[i - 1].quat().dot(self.keys[i].quat()) < 0.0 {
                self.flip(i);
                flipped += 1;
            }
        }
        flipped
    }
}

/// Where a time falls on a track (see [`RotationTrack::sample`]).
#[derive(Copy, Clone, Debug)]
enum Located {
    /// Outside the keys, or on an end: that key's rotation.
    Key(DQuat),
    /// In the segment from key `.0` at parameter `.1`.
    Within(usize, f64),
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn angle_between(a: DQuat, b: DQuat) -> f64 {
        2.0 * (a.conjugate() * b)
            .xyz()
            .length()
            .atan2((a.conjugate() * b).w.abs())
    }

    #[test]
    fn sampling_many_times_gives_what_sampling_each_time_gives() {
        let mut t = RotationTrack::default();
        let kinds = [
            RotationInterpolation::Squad,
            RotationInterpolation::Linear,
            RotationInterpolation::Squad,
            RotationInterpolation::Constant,
            RotationInterpolation::Squad,
        ];
        for (i, kind) in kinds.iter().enumerate() {
            let axis = DVec3::new(1.0, i as f64, 0.5).normalize();
            let k = t.insert(i as f64 * 0.5, DQuat::from_axis_angle(axis, 0.4 * i as f64));
            t.set_interpolation(k, *kind);
        }
        // Before, across and after the keys, with key times hit exactly.
        let times: Vec<f64> = (0..=60).map(|i| -0.25 + i as f64 * 0.05).collect();
        let mut each = Vec::new();
        t.sample_each(times.iter().copied(), |time, q| each.push((time, q)));
        assert_eq!(each.len(), times.len());
        for (time, q) in each {
            let one = t.sample(time).unwrap_or_default();
            assert!((q - one).length() < 1e-15, "at {time}: {q} vs {one}");
        }
        let mut none = 0;
        RotationTrack::default().sample_each(times.into_iter(), |_, _| none += 1);
        assert_eq!(none, 0, "an empty track emits nothing");
    }

    #[test]
    fn slerp_segments_turn_at_constant_speed() {
        let mut t = RotationTrack::default();
        t.insert(0.0, DQuat::IDENTITY);
        t.insert(
            2.0,
            DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 2.5),
        );
        t.set_interpolation(0, RotationInterpolation::Linear);
        let steps: Vec<f64> = (0..20)
            .map(|i| {
                let (a, b) = (
                    t.sample(i as f64 * 0.1).unwrap_or_default(),
                    t.sample((i + 1) as f64 * 0.1).unwrap_or_default(),
                );
                angle_between(a, b)
            })
            .collect();
        for s in &steps {
            assert!((s - 0.125).abs() < 1e-9, "{steps:?}");
        }
    }

    #[test]
    fn keys_are_hit_and_hemisphere_is_kept() {
        let mut t = RotationTrack::default();
        let q1 = DQuat::from_rotation_z(1.0);
        t.insert(0.0, DQuat::IDENTITY);
        t.insert(1.0, -q1);
        assert!(
            t.keys()[1].quat().dot(DQuat::IDENTITY) > 0.0,
            "inserted in the previous key's hemisphere"
        );
        assert_eq!(t.sample(1.0), Some(t.keys()[1].quat()));
        t.insert(0.5, DQuat::from_rotation_x(0.3));
        for k in t.keys() {
            assert_eq!(t.sample(k.time), Some(k.quat()));
        }
    }

    #[test]
    fn a_flipped_key_spins_the_long_way() {
        let mut t = RotationTrack::default();
        t.insert(0.0, DQuat::IDENTITY);
        t.insert(1.0, DQuat::from_rotation_z(1.0));
        t.set_interpolation(0, RotationInterpolation::Linear);
        t.flip(1);
        // Half way along the long arc: −(2π − 1)/2 about z, i.e. the rotation by π − 0.5 the other way.
        let mid = t.sample(0.5).unwrap_or_default();
        let expected = DQuat::from_rotation_z(-(std::f64::consts::TAU - 1.0) / 2.0);
        assert!(angle_between(mid, expected) < 1e-9);
        assert_eq!(t.align_hemispheres(), 1);
        assert!(
            angle_between(
                t.sample(0.5).unwrap_or_default(),
                DQuat::from_rotation_z(0.5)
            ) < 1e-9
        );
    }
}
