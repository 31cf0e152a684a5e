//! A clip: the animation t ↦ q of one skeleton. One scalar [`Curve`] per generalized coordinate
//! and, for every ball or free joint on a quaternion chart, one [`RotationTrack`] that drives its
//! four quaternion coordinates together (their scalar curves stay empty). Sampling writes the
//! animated coordinates into a caller's pose without allocating; coordinates without keys keep
//! the caller's values.

use glam::DQuat;

use super::curve::Curve;
use super::key::Interpolation;
use super::rotation_track::{RotationInterpolation, RotationTrack, quat_from_wxyz, wxyz};
use crate::joint::{Chart, DofKind, Joint};
use crate::skeleton::Skeleton;

/// The rotation track of one joint on a quaternion chart.
#[derive(Clone, Debug, PartialEq)]
pub struct BoneTrack {
    /// The bone.
    pub bone: usize,
    /// Index in q of the quaternion's `w` (then x, y, z).
    pub first_dof: usize,
    /// The keys.
    pub track: RotationTrack,
}

/// Which animated channel a key belongs to.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Channel {
    /// The scalar curve of coordinate `dof`.
    Curve(usize),
    /// Rotation track number `track` (an index into [`Clip::tracks`]).
    Rotation(usize),
}

/// One key of a clip: its channel and its index there.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KeyRef {
    /// The channel.
    pub channel: Channel,
    /// Index of the key in the channel.
    pub index: usize,
}

/// An animation of one skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// Display name.
    pub name: String,
    /// Frames per second (timeline steps, baking, BVH frames).
    pub frame_rate: f64,
    /// Length in seconds; the clip's range is `[0, duration]`.
    pub duration: f64,
    /// Whether playback wraps around at the end.
    pub looping: bool,
    curves: Vec<Curve>,
    tracks: Vec<BoneTrack>,
    track_of_dof: Vec<Option<usize>>,
}

/// Default frame rate of new clips.
pub const DEFAULT_FRAME_RATE: f64 = 30.0;

/// The most frames a clip may span (duration × frame rate, over 2 hours at 120 fps). Loaders
/// refuse longer clips and every job that runs per frame (baking, export, cleanup) checks, so
/// a broken or hostile file cannot ask for unbounded time or memory.
pub const MAX_FRAMES: usize = 1_000_000;

/// A clip spans more frames than [`MAX_FRAMES`] (or a number of frames that is not finite).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the clip spans {frames:.3e} frames ({} s at {} fps), more than the limit of {MAX_FRAMES}",
    readable(*duration),
    readable(*frame_rate)
)]
pub struct TooManyFrames {
    /// Duration × frame rate.
    pub frames: f64,
    /// The clip's duration, seconds.
    pub duration: f64,
    /// Its frame rate.
    pub frame_rate: f64,
}

/// `x` as plain digits when that is short (30, 0.5, 3600), else in scientific notation
/// (1.000e300), for messages.
fn readable(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:.3e}")
    }
}

/// [`Clip::frame_count`] of a clip `duration` seconds long at `frame_rate`.
pub fn frame_count(duration: f64, frame_rate: f64) -> Result<usize, TooManyFrames> {
    let frames = (duration.max(0.0) * frame_rate).round();
    if (0.0..MAX_FRAMES as f64).contains(&frames) {
        Ok(frames as usize + 1)
    } else {
        Err(TooManyFrames {
            frames,
            duration,
            frame_rate,
        })
    }
}

impl Clip {
    /// An empty clip for `skeleton` (no keys), 30 fps, one second long.
    pub fn new(name: &str, skeleton: &Skeleton) -> Clip {
        let layout = skeleton.layout();
        let mut tracks = Vec::new();
        let mut track_of_dof = vec![None; layout.len()];
        for (bone, b) in skeleton.bones().iter().enumerate() {
            let lead = match b.joint {
                Joint::Ball {
                    chart: Chart::Quaternion,
                    ..
                } => 0,
                Joint::Free {
                    chart: Chart::Quaternion,
                } => 3,
                _ => continue,
            };
            let first_dof = layout.bone_dofs(bone).start + lead;
            for slot in &mut track_of_dof[first_dof..first_dof + 4] {
                *slot = Some(tracks.len());
            }
            tracks.push(BoneTrack {
                bone,
                first_dof,
                track: RotationTrack::default(),
            });
        }
        Clip {
            name: name.to_string(),
            frame_rate: DEFAULT_FRAME_RATE,
            duration: 1.0,
            looping: true,
            curves: vec![Curve::new(); layout.len()],
            tracks,
            track_of_dof,
        }
    }

    /// Whether the clip was made for a skeleton with `skeleton`'s layout (same number of
    /// coordinates, quaternion tracks on the same coordinates).
    pub fn fits(&self, skeleton: &Skeleton) -> bool {
        let fresh = Clip::new("", skeleton);
        self.curves.len() == fresh.curves.len() && self.track_of_dof == fresh.track_of_dof
    }

    /// The scalar curves, one per coordinate of q.
    pub fn curves(&self) -> &[Curve] {
        &self.curves
    }

    /// The scalar curve of coordinate `dof`.
    pub fn curve(&self, dof: usize) -> Option<&Curve> {
        self.curves.get(dof)
    }

    /// The scalar curve of coordinate `dof`, for editing.
    pub fn curve_mut(&mut self, dof: usize) -> Option<&mut Curve> {
        self.curves.get_mut(dof)
    }

    /// The rotation tracks (one per joint on a quaternion chart), by coordinate.
    pub fn tracks(&self) -> &[BoneTrack] {
        &self.tracks
    }

    /// Rotation track `index`, for editing.
    pub fn track_mut(&mut self, index: usize) -> Option<&mut RotationTrack> {
        self.tracks.get_mut(index).map(|t| &mut t.track)
    }

    /// The rotation track driving coordinate `dof`, if it is a quaternion component.
    pub fn track_of_dof(&self, dof: usize) -> Option<usize> {
        self.track_of_dof.get(dof).copied().flatten()
    }

    /// The rotation track of `bone`, if its joint is on a quaternion chart.
    pub fn track_of_bone(&self, bone: usize) -> Option<usize> {
        // Tracks are made in bone order (a scan per bone made loading 10^5 tracks quadratic).
        self.tracks.binary_search_by_key(&bone, |t| t.bone).ok()
    }

    /// The channel that animates coordinate `dof`.
    pub fn channel_of_dof(&self, dof: usize) -> Channel {
        match self.track_of_dof(dof) {
            Some(t) => Channel::Rotation(t),
            None => Channel::Curve(dof),
        }
    }

    /// Key times of `channel`.
    pub fn channel_times(&self, channel: Channel) -> &[f64] {
        match channel {
            Channel::Curve(d) => self.curves.get(d).map_or(&[], |c| c.times()),
            Channel::Rotation(t) => self.tracks.get(t).map_or(&[], |t| t.track.times()),
        }
    }

    /// Whether any channel has a key.
    pub fn has_keys(&self) -> bool {
        self.curves.iter().any(|c| !c.is_empty()) || self.tracks.iter().any(|t| !t.track.is_empty())
    }

    /// Whether coordinate `dof` is animated (its channel has keys).
    pub fn is_animated(&self, dof: usize) -> bool {
        !self.channel_times(self.channel_of_dof(dof)).is_empty()
    }

    /// An estimate of the heap memory the clip holds (for the undo history's budget).
    pub fn heap_bytes(&self) -> usize {
        let curve_key = std::mem::size_of::<super::key::Key>() + 8;
        let rotation_key = std::mem::size_of::<super::rotation_track::RotationKey>() + 8;
        self.name.len()
            + self
                .curves
                .iter()
                .map(|c| std::mem::size_of::<Curve>() + c.len() * curve_key)
                .sum::<usize>()
            + self
                .tracks
                .iter()
                .map(|t| std::mem::size_of::<BoneTrack>() + t.track.len() * rotation_key)
                .sum::<usize>()
            + self.track_of_dof.len() * std::mem::size_of::<Option<usize>>()
    }

    /// Number of keys over all channels.
    pub fn key_count(&self) -> usize {
        self.curves.iter().map(Curve::len).sum::<usize>()
            + self.tracks.iter().map(|t| t.track.len()).sum::<usize>()
    }

    /// Writes the animated coordinates at `time` into `q` (a pose of the clip's skeleton);
    /// others keep their values. Quaternions are written in the hemisphere of `q`'s current
    /// values. No allocation.
    #[inline]
    pub fn sample_into(&self, time: f64, q: &mut [f64]) {
        debug_assert_eq!(q.len(), self.curves.len());
        for (value, curve) in q.iter_mut().zip(&self.curves) {
            if let Some(v) = curve.sample(time) {
                *value = v;
            }
        }
        for t in &self.tracks {
            if let Some(rotation) = t.track.sample(time)
                && let Some(coords) = q.get_mut(t.first_dof..t.first_dof + 4)
            {
                write_quaternion(rotation, coords);
            }
        }
    }

    /// The pose at `time`: `base` with the animated coordinates set.
    pub fn sample(&self, base: &[f64], time: f64) -> Vec<f64> {
        let mut q = base.to_vec();
        self.sample_into(time, &mut q);
        q
    }

    /// Clip time for a playback time: wrapped into `[0, duration)` when looping, else clamped.
    pub fn wrap_time(&self, time: f64) -> f64 {
        self.time_span().wrap_time(time)
    }

    /// The number of frames from 0 to the duration at the frame rate, both ends included (1 for
    /// an empty clip); refused past [`MAX_FRAMES`].
    pub fn frame_count(&self) -> Result<usize, TooManyFrames> {
        frame_count(self.duration, self.frame_rate)
    }

    /// The frame nearest to `time`.
    pub fn frame_at(&self, time: f64) -> i64 {
        (time * self.frame_rate).round() as i64
    }

    /// The time of `frame`.
    pub fn time_of_frame(&self, frame: i64) -> f64 {
        frame as f64 / self.frame_rate
    }

    /// Every key time of the channels animating any of `dofs` (all channels when `dofs` is
    /// `None`), sorted, duplicates within 1e-9 s merged.
    pub fn key_times(&self, dofs: Option<&[usize]>) -> Vec<f64> {
        let mut times: Vec<f64> = Vec::new();
        match dofs {
            None => {
                for c in &self.curves {
                    times.extend_from_slice(c.times());
                }
                for t in &self.tracks {
                    times.extend_from_slice(t.track.times());
                }
            }
            Some(dofs) => {
                let mut channels: Vec<Channel> =
                    dofs.iter().map(|&d| self.channel_of_dof(d)).collect();
                channels.sort();
                channels.dedup();
                for c in channels {
                    times.extend_from_slice(self.channel_times(c));
                }
            }
        }
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| (*a - *b).abs() <= super::curve::TIME_EPSILON);
        times
    }

    /// The first key time after `time` (by more than half a millisecond) among `dofs`' channels.
    pub fn next_key_time(&self, time: f64, dofs: Option<&[usize]>) -> Option<f64> {
        self.key_times(dofs).into_iter().find(|&t| t > time + 5e-4)
    }

    /// The last key time before `time` (by more than half a millisecond) among `dofs`' channels.
    pub fn previous_key_time(&self, time: f64, dofs: Option<&[usize]>) -> Option<f64> {
        self.key_times(dofs)
            .into_iter()
            .rev()
            .find(|&t| t < time - 5e-4)
    }

    /// The latest key time of any channel (0 without keys).
    pub fn last_key_time(&self) -> f64 {
        self.key_times(None).last().copied().unwrap_or(0.0)
    }

    /// Makes the range cover every key (extends `duration` if a key lies beyond it).
    pub fn extend_to_keys(&mut self) {
        self.duration = self.duration.max(self.last_key_time());
    }

    /// Multiplies the curves of every translation coordinate of `skeleton` by `factor` (a change
    /// of length unit; angles are unchanged).
    pub fn scale_lengths(&mut self, skeleton: &Skeleton, factor: f64) {
        for (d, info) in skeleton.layout().dofs().iter().enumerate() {
            if info.kind == DofKind::Translation
                && let Some(c) = self.curves.get_mut(d)
            {
                c.scale_values(factor);
            }
        }
    }

    /// Rebuilds the clip for `new` (another skeleton or the same one after a chart switch):
    /// channels are matched by coordinate and bone names; a joint whose rotational chart changed
    /// gets its rotation re-keyed in the new chart at its old key times (nearest equivalent
    /// coordinates, so curves stay continuous). Channels of coordinates `new` lacks are dropped.
    pub fn remap(&self, old: &Skeleton, new: &Skeleton) -> Clip {
        let mut out = Clip::new(&self.name, new);
        out.frame_rate = self.frame_rate;
        out.duration = self.duration;
        out.looping = self.looping;
        let (old_layout, new_layout) = (old.layout(), new.layout());
        for (d, info) in new_layout.dofs().iter().enumerate() {
            if out.track_of_dof(d).is_some() {
                continue;
            }
            if let Some(od) = old_layout.index(&info.name)
                && self.track_of_dof(od).is_none()
                && let Some(c) = self.curves.get(od)
            {
                out.curves[d] = c.clone();
            }
        }
        for (bone, nb) in new.bones().iter().enumerate() {
            if let Some(ob) = old.bone_index(&nb.name) {
                self.remap_rotation(old, ob, new, bone, &mut out);
            }
        }
        out
    }

    /// Carries the rotation of bone `ob` of `old` over to bone `bone` of `new` in `out`: the
    /// track as it is when the chart is the same, else re-keyed in the new chart.
    fn remap_rotation(
        &self,
        old: &Skeleton,
        ob: usize,
        new: &Skeleton,
        bone: usize,
        out: &mut Clip,
    ) {
        let (old_bone, new_bone) = (&old.bones()[ob], &new.bones()[bone]);
        let (Some(old_chart), Some(new_chart)) = (old_bone.joint.chart(), new_bone.joint.chart())
        else {
            return;
        };
        let (old_layout, new_layout) = (old.layout(), new.layout());
        let from = RotationSlot {
            chart: old_chart,
            lead: old_layout.bone_dofs(ob).start + rotation_lead(&old_bone.joint),
        };
        let to = RotationSlot {
            chart: new_chart,
            lead: new_layout.bone_dofs(bone).start + rotation_lead(&new_bone.joint),
        };
        let same = old_chart == new_chart
            && old_layout.bone_dofs(ob).len() == new_layout.bone_dofs(bone).len();
        if same {
            if let (Some(ot), Some(nt)) = (self.track_of_bone(ob), out.track_of_bone(bone)) {
                out.tracks[nt].track = self.tracks[ot].track.clone();
            }
            return;
        }
        let rest = &new_bone.rest[new_bone.rest.len() - new_chart.len()..];
        self.rekey_rotation(old, from, to, rest, out);
    }

    /// Re-keys the rotation in `from` (coordinates of `old`) as `to` in `out`, at the old key
    /// times, each key the equivalent nearest to the one before (the first nearest to `rest`).
    fn rekey_rotation(
        &self,
        old: &Skeleton,
        from: RotationSlot,
        to: RotationSlot,
        rest: &[f64],
        out: &mut Clip,
    ) {
        let old_dofs: Vec<usize> = (from.lead..from.lead + from.chart.len()).collect();
        let times = self.key_times(Some(&old_dofs));
        if times.is_empty() {
            return;
        }
        let mut q_old = old.rest_pose();
        let mut coords = [0.0; 4];
        coords[..to.chart.len()].copy_from_slice(rest);
        let smooth = old_dofs.iter().any(|&d| {
            self.curves[d]
                .keys()
                .iter()
                .any(|k| k.interpolation == Interpolation::Bezier)
        }) || self.track_of_dof(from.lead).is_some_and(|t| {
            self.tracks[t]
                .track
                .keys()
                .iter()
                .any(|k| k.interpolation == RotationInterpolation::Squad)
        });
        for &t in &times {
            self.sample_into(t, &mut q_old);
            let rotation = from
                .chart
                .to_quat(&q_old[from.lead..from.lead + from.chart.len()]);
            let reference = coords;
            to.chart
                .from_quat_nearest(rotation, &reference, &mut coords);
            out.insert_rotation_key(to, t, coords, smooth);
        }
    }

    /// Keys the rotation `coords` (in `slot`'s chart) at time `t`: smooth (squad, Bézier) or
    /// linear.
    fn insert_rotation_key(&mut self, slot: RotationSlot, t: f64, coords: [f64; 4], smooth: bool) {
        match self.track_of_dof(slot.lead) {
            Some(nt) => {
                let track = &mut self.tracks[nt].track;
                let i = track.insert(t, quat_from_wxyz(coords));
                let interpolation = if smooth {
                    RotationInterpolation::Squad
                } else {
                    RotationInterpolation::Linear
                };
                track.set_interpolation(i, interpolation);
            }
            None => {
                let interpolation = if smooth {
                    Interpolation::Bezier
                } else {
                    Interpolation::Linear
                };
                for (k, &value) in coords[..slot.chart.len()].iter().enumerate() {
                    let curve = &mut self.curves[slot.lead + k];
                    let i = curve.insert(t, value);
                    curve.set_interpolation(i, interpolation);
                }
            }
        }
    }
}

/// Where a joint's rotation lives in q: its chart and the index of its first coordinate.
#[derive(Clone, Copy, Debug)]
struct RotationSlot {
    chart: Chart,
    lead: usize,
}

/// Number of translation coordinates before a joint's rotation chart (3 for free joints).
pub fn rotation_lead(joint: &Joint) -> usize {
    if matches!(joint, Joint::Free { .. }) {
        3
    } else {
        0
    }
}

/// Writes `rotation` as `[w, x, y, z]` into `coords`, in the hemisphere of their current values.
#[inline]
pub fn write_quaternion(rotation: DQuat, coords: &mut [f64]) {
    let current = quat_from_wxyz([coords[0], coords[1], coords[2], coords[3]]);
    let r = if current.dot(rotation) < 0.0 {
        -rotation
    } else {
        rotation
    };
    coords.copy_from_slice(&wxyz(r));
}

/// Whether coordinate `dof` of `skeleton` is an angle that wraps (an unlimited hinge angle or an
/// Euler angle), so that adding 2π gives the same pose.
pub fn wraps(skeleton: &Skeleton, dof: usize) -> bool {
    let info = &skeleton.layout().dofs()[dof];
    info.kind == DofKind::Angle && info.min.is_none() && info.max.is_none()
}
