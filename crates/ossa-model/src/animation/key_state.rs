//! What the editor shows about a coordinate at the current time: whether it is keyed there,
//! animated, or changed without a key (the slider colors), which coordinates hold unkeyed changes
//! (the warning before scrubbing away), and the onion-skin poses around the current time.

use super::clip::{Channel, Clip};
use super::rotation_track::quat_from_wxyz;

/// The key state of one coordinate at one time.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum KeyState {
    /// The coordinate has no keys.
    NotAnimated,
    /// Animated, between keys, and the value is the clip's.
    Animated,
    /// There is a key at this time and the value is the key's.
    OnKey,
    /// The value differs from what the clip gives at this time (an unkeyed change).
    Changed,
}

/// Values closer than this (relative to their size, at least absolute) count as equal.
const VALUE_TOLERANCE: f64 = 1e-7;

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= VALUE_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// The key state of coordinate `dof` showing `value` at `time`. A quaternion component is
/// compared up to the sign of its quaternion (q and −q are one rotation).
pub fn key_state(clip: &Clip, dof: usize, time: f64, value: f64) -> KeyState {
    let channel = clip.channel_of_dof(dof);
    let (sampled, on_key) = match channel {
        Channel::Curve(d) => match clip.curve(d) {
            Some(c) if !c.is_empty() => (c.sample(time).unwrap_or(value), c.key_at(time).is_some()),
            _ => return KeyState::NotAnimated,
        },
        Channel::Rotation(t) => {
            let bt = &clip.tracks()[t];
            let Some(q) = bt.track.sample(time) else {
                return KeyState::NotAnimated;
            };
            let c = [q.w, q.x, q.y, q.z][dof - bt.first_dof];
            let c = if same(c, value) || !same(-c, value) {
                c
            } else {
                -c
            };
            (c, bt.track.key_at(time).is_some())
        }
    };
    match (same(sampled, value), on_key) {
        (false, _) => KeyState::Changed,
        (true, true) => KeyState::OnKey,
        (true, false) => KeyState::Animated,
    }
}

/// The animated coordinates of `pose` that differ from the clip at `time` (unkeyed changes that
/// sampling the clip would overwrite). Quaternions are compared as rotations.
pub fn unkeyed_changes(clip: &Clip, pose: &[f64], time: f64) -> Vec<usize> {
    let mut changed = Vec::new();
    for (d, curve) in clip.curves().iter().enumerate() {
        if let (Some(v), Some(&p)) = (curve.sample(time), pose.get(d))
            && !same(v, p)
        {
            changed.push(d);
        }
    }
    for bt in clip.tracks() {
        let (Some(q), Some(c)) = (
            bt.track.sample(time),
            pose.get(bt.first_dof..bt.first_dof + 4),
        ) else {
            continue;
        };
        let current = quat_from_wxyz([c[0], c[1], c[2], c[3]]).normalize();
        if 1.0 - q.dot(current).abs() > 1e-12 {
            changed.extend(bt.first_dof..bt.first_dof + 4);
        }
    }
    changed.sort_unstable();
    changed
}

/// Where onion-skin ghosts are taken.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnionSpacing {
    /// At the neighbouring key times (any channel).
    #[default]
    Keys,
    /// Every frame before and after the current one.
    Frames,
}

/// One ghost pose: how many steps from the current time (negative: before), its time, the pose.
#[derive(Clone, Debug, PartialEq)]
pub struct OnionPose {
    /// Steps from the current time: −1 is the previous key (or frame), +1 the next.
    pub offset: i32,
    /// Clip time of the ghost, seconds.
    pub time: f64,
    /// The pose q there (`base` with the animated coordinates set).
    pub pose: Vec<f64>,
}

/// Up to `n` ghost poses on each side of `time` (earliest first), inside the clip's range.
pub fn onion_poses(
    clip: &Clip,
    base: &[f64],
    time: f64,
    n: usize,
    spacing: OnionSpacing,
) -> Vec<OnionPose> {
    let mut times: Vec<(i32, f64)> = Vec::with_capacity(2 * n);
    match spacing {
        OnionSpacing::Keys => {
            let keys = clip.key_times(None);
            let before: Vec<f64> = keys.iter().copied().filter(|&t| t < time - 5e-4).collect();
            for (i, &t) in before.iter().rev().take(n).enumerate() {
                times.push((-(i as i32) - 1, t));
            }
            for (i, &t) in keys
                .iter()
                .filter(|&&t| t > time + 5e-4)
                .take(n)
                .enumerate()
            {
                times.push((i as i32 + 1, t));
            }
        }
        OnionSpacing::Frames => {
            let frame = clip.frame_at(time);
            for k in 1..=n as i64 {
                for offset in [-k, k] {
                    let t = clip.time_of_frame(frame + offset);
                    if (0.0..=clip.duration + 1e-9).contains(&t) {
                        times.push((offset as i32, t));
                    }
                }
            }
        }
    }
    times.sort_by_key(|&(offset, _)| offset);
    times
        .into_iter()
        .map(|(offset, t)| OnionPose {
            offset,
            time: t,
            pose: clip.sample(base, t),
        })
        .collect()
}
