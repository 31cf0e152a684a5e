//! Key reduction: a curve or rotation track keyed at every frame (an imported animation turned
//! into keys) keeps only the keys a curve fit needs. The fit is the cubic Hermite through a
//! subset of the original keys with the original's slopes there (central differences), which is
//! a Bézier curve with aligned handles for scalars and glTF's CUBICSPLINE for rotations. The
//! subset is chosen by Douglas–Peucker splitting: a span between two kept keys is split at its
//! worst key until the fit is within the tolerance at every original key and at three points
//! between each two; a span between neighbouring original keys keeps the original's segment.
//! Curves or tracks with held (constant) segments are left as they are (a smooth fit cannot
//! reproduce a step).

use glam::{DQuat, DVec4};

use super::clip::Clip;
use super::curve::Curve;
use super::key::{Handle, HandleType, Interpolation, Key};
use super::rotation_track::{
    RotationInterpolation, RotationKey, RotationTrack, quat_from_wxyz, wxyz,
};
use crate::skeleton::Skeleton;

/// How far a reduced clip may deviate from the original.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ReduceTolerance {
    /// For angle curves and rotation tracks, radians.
    pub angle: f64,
    /// For length curves (translations), in the skeleton's length unit.
    pub length: f64,
}

impl Default for ReduceTolerance {
    /// A quarter of a degree; half a millimetre.
    fn default() -> Self {
        ReduceTolerance {
            angle: 0.25_f64.to_radians(),
            length: 5e-4,
        }
    }
}

/// A sample the fit is checked against: time, value (a scalar in `x`, or a quaternion `w, x, y,
/// z`), and whether a key may be kept there (original keys; points between are only checked).
#[derive(Copy, Clone, Debug)]
struct Sample {
    time: f64,
    value: DVec4,
    keyable: bool,
}

/// Checked points between two keys, as fractions of the interval.
const BETWEEN: [f64; 3] = [0.25, 0.5, 0.75];

/// The reference samples of a channel with key `times` sampled by `at`: each key time, and the
/// [`BETWEEN`] points after it.
fn reference(times: &[f64], at: impl Fn(f64) -> DVec4) -> Vec<Sample> {
    let mut out = Vec::with_capacity((1 + BETWEEN.len()) * times.len());
    for (i, &time) in times.iter().enumerate() {
        out.push(Sample {
            time,
            value: at(time),
            keyable: true,
        });
        if let Some(&next) = times.get(i + 1) {
            for f in BETWEEN {
                let time = time + f * (next - time);
                out.push(Sample {
                    time,
                    value: at(time),
                    keyable: false,
                });
            }
        }
    }
    out
}

/// Whether kept samples `a` and `b` are neighbouring original keys (the span copies the
/// original's segment instead of a fit).
fn adjacent(samples: &[Sample], a: usize, b: usize) -> bool {
    !samples[a + 1..b].iter().any(|s| s.keyable)
}

/// The derivative at each keyable sample: central differences of the neighbouring keyable
/// samples (one-sided at the ends); zero elsewhere.
fn slopes(samples: &[Sample]) -> Vec<DVec4> {
    let keys: Vec<usize> = (0..samples.len()).filter(|&i| samples[i].keyable).collect();
    let mut out = vec![DVec4::ZERO; samples.len()];
    for (j, &i) in keys.iter().enumerate() {
        let (a, b) = (keys[j.saturating_sub(1)], keys[(j + 1).min(keys.len() - 1)]);
        let dt = samples[b].time - samples[a].time;
        if dt > 0.0 {
            out[i] = (samples[b].value - samples[a].value) / dt;
        }
    }
    out
}

/// The cubic Hermite between samples `a` and `b` (with `slopes`) at `time`.
fn hermite(samples: &[Sample], slopes: &[DVec4], a: usize, b: usize, time: f64) -> DVec4 {
    let dt = samples[b].time - samples[a].time;
    let u = (time - samples[a].time) / dt;
    let (u2, u3) = (u * u, u * u * u);
    samples[a].value * (2.0 * u3 - 3.0 * u2 + 1.0)
        + slopes[a] * (dt * (u3 - 2.0 * u2 + u))
        + samples[b].value * (-2.0 * u3 + 3.0 * u2)
        + slopes[b] * (dt * (u3 - u2))
}

/// Douglas–Peucker with Hermite spans: the kept sample indices (the first and last key always),
/// splitting a span at its keyable sample of largest error while any sample inside is off by
/// more than `tolerance` (`error(fit, original)`). A span between neighbouring original keys is
/// never split (it keeps the original's segment).
fn fit(samples: &[Sample], tolerance: f64, error: impl Fn(DVec4, DVec4) -> f64) -> Vec<usize> {
    let (Some(first), Some(last)) = (
        samples.iter().position(|s| s.keyable),
        samples.iter().rposition(|s| s.keyable),
    ) else {
        return Vec::new();
    };
    let slopes = slopes(samples);
    let off = |a: usize, b: usize, r: usize| {
        error(
            hermite(samples, &slopes, a, b, samples[r].time),
            samples[r].value,
        )
    };
    let mut kept = vec![first];
    let mut stack = vec![(first, last)];
    while let Some((a, b)) = stack.pop().filter(|&(a, b)| b > a) {
        let worst = (a + 1..b).map(|r| off(a, b, r)).fold(0.0, f64::max);
        let split = (a + 1..b)
            .filter(|&r| samples[r].keyable)
            .max_by(|&r, &s| off(a, b, r).total_cmp(&off(a, b, s)));
        match split {
            Some(m) if worst > tolerance => {
                // The right half goes on the stack first, so spans come off left to right.
                stack.push((m, b));
                stack.push((a, m));
            }
            _ => kept.push(b),
        }
    }
    kept
}

/// `curve` reduced to Bézier keys (aligned handles: the Hermite through the kept keys with the
/// original's slopes) within `tolerance` of it at every key and between keys.
/// Unchanged when it holds a constant segment or has fewer than three keys; a flat curve keeps
/// one key.
pub fn reduce_curve(curve: &Curve, tolerance: f64) -> Curve {
    let keys = curve.keys();
    let held = keys[..keys.len().saturating_sub(1)]
        .iter()
        .any(|k| k.interpolation == Interpolation::Constant);
    if keys.len() < 3 || held {
        return curve.clone();
    }
    let samples = reference(curve.times(), |t| {
        DVec4::new(curve.sample(t).unwrap_or(0.0), 0.0, 0.0, 0.0)
    });
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.value.x), hi.max(s.value.x))
        });
    let mut kept = fit(&samples, tolerance, |a, b| (a.x - b.x).abs());
    if hi - lo <= tolerance {
        kept.truncate(1);
    }
    let slopes = slopes(&samples);
    let reduced: Vec<Key> = kept
        .iter()
        .enumerate()
        .map(|(j, &i)| {
            let s = samples[i];
            let mut key = Key::new(s.time, s.value.x);
            if let Some(&next) = kept.get(j + 1)
                && adjacent(&samples, i, next)
                && let Some(k) = curve.key_at(s.time).and_then(|k| keys.get(k))
            {
                key.interpolation = k.interpolation;
            }
            if kept.len() > 1 {
                key.handle_type = HandleType::Aligned;
                let before = j.checked_sub(1).map(|p| s.time - samples[kept[p]].time);
                let after = kept.get(j + 1).map(|&n| samples[n].time - s.time);
                let slope = slopes[i].x;
                key.left = Handle::with_slope(-before.or(after).unwrap_or(0.0) / 3.0, slope);
                key.right = Handle::with_slope(after.or(before).unwrap_or(0.0) / 3.0, slope);
            }
            key
        })
        .collect();
    Curve::from_keys(reduced).unwrap_or_else(|_| curve.clone())
}

/// The angle between two rotations given as `w, x, y, z` (normalized here), radians.
fn angle_between(a: DVec4, b: DVec4) -> f64 {
    let (a, b) = (a.normalize_or_zero(), b.normalize_or_zero());
    2.0 * a.dot(b).abs().min(1.0).acos()
}

/// `track` reduced to cubic-spline keys (the Hermite through the kept keys with the original's
/// tangents, renormalized, as glTF's CUBICSPLINE) within `tolerance` radians of it at every key
/// and between keys. Unchanged when it holds a constant segment or has fewer
/// than three keys; a still track keeps one key.
pub fn reduce_track(track: &RotationTrack, tolerance: f64) -> RotationTrack {
    let keys = track.keys();
    let held = keys[..keys.len().saturating_sub(1)]
        .iter()
        .any(|k| k.interpolation == RotationInterpolation::Constant);
    if keys.len() < 3 || held {
        return track.clone();
    }
    // At a key time the track gives that key's stored sign, so neighbours stay on one path.
    let samples = reference(track.times(), |t| {
        DVec4::from_array(wxyz(track.sample(t).unwrap_or(DQuat::IDENTITY)))
    });
    let mut kept = fit(&samples, tolerance, angle_between);
    if samples
        .iter()
        .all(|s| angle_between(s.value, samples[0].value) <= tolerance)
    {
        kept.truncate(1);
    }
    let slopes = slopes(&samples);
    let reduced: Vec<RotationKey> = kept
        .iter()
        .enumerate()
        .map(|(j, &i)| {
            let s = samples[i];
            let mut key = RotationKey::new(s.time, quat_from_wxyz(s.value.to_array()));
            key.rotation = s.value.to_array();
            if kept.len() > 1 {
                key.interpolation = RotationInterpolation::CubicSpline;
                key.in_tangent = slopes[i].to_array();
                key.out_tangent = slopes[i].to_array();
            }
            if let Some(&next) = kept.get(j + 1)
                && adjacent(&samples, i, next)
                && let Some(k) = track.key_at(s.time).and_then(|k| keys.get(k))
            {
                key.interpolation = k.interpolation;
            }
            key
        })
        .collect();
    RotationTrack::from_keys(reduced).unwrap_or_else(|_| track.clone())
}

/// `clip` (made for `skeleton`) with every curve and rotation track reduced: angle curves and
/// rotation tracks within `tolerance.angle`, the others within `tolerance.length`.
pub fn reduce_clip(clip: &Clip, skeleton: &Skeleton, tolerance: ReduceTolerance) -> Clip {
    let mut out = clip.clone();
    let layout = skeleton.layout();
    for (dof, info) in layout.dofs().iter().enumerate() {
        let tol = if info.kind.is_angle() {
            tolerance.angle
        } else {
            tolerance.length
        };
        if let Some(curve) = out.curve_mut(dof)
            && curve.len() > 2
        {
            *curve = reduce_curve(curve, tol);
        }
    }
    for t in 0..out.tracks().len() {
        if let Some(track) = out.track_mut(t) {
            *track = reduce_track(track, tolerance.angle);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn per_frame(f: impl Fn(f64) -> f64, frames: usize) -> Curve {
        let keys = (0..=frames)
            .map(|i| {
                let t = i as f64 / 30.0;
                Key::new(t, f(t)).with_interpolation(Interpolation::Linear)
            })
            .collect();
        Curve::from_keys(keys).unwrap_or_default()
    }

    #[test]
    fn a_linear_ramp_keyed_per_frame_reduces_to_two_keys() {
        let ramp = per_frame(|t| 0.3 + 1.7 * t, 60);
        assert_eq!(ramp.len(), 61);
        let reduced = reduce_curve(&ramp, 1e-6);
        assert_eq!(reduced.len(), 2);
        assert_eq!(reduced.times(), [0.0, 2.0]);
        for i in 0..=600 {
            let t = i as f64 / 300.0;
            let (a, b) = (ramp.sample(t).unwrap(), reduced.sample(t).unwrap());
            assert!((a - b).abs() < 1e-9, "t {t}: {a} vs {b}");
        }
    }

    #[test]
    fn a_sine_keeps_enough_keys_to_stay_within_tolerance_everywhere() {
        // Half a period a second, keyed at 30 fps for four seconds.
        let sine = per_frame(|t| (std::f64::consts::PI * t).sin(), 120);
        for tolerance in [1e-2, 3e-3] {
            let reduced = reduce_curve(&sine, tolerance);
            assert!(
                reduced.len() < sine.len() / 2 && reduced.len() > 4,
                "{} keys at tolerance {tolerance}",
                reduced.len()
            );
            for i in 0..=4800 {
                let t = i as f64 / 1200.0;
                let err = (sine.sample(t).unwrap() - reduced.sample(t).unwrap()).abs();
                assert!(err <= tolerance, "t {t}: off by {err}");
            }
        }
        assert_eq!(reduce_curve(&per_frame(|_| 0.4, 30), 1e-6).len(), 1);
    }

    #[test]
    fn rotation_tracks_keyed_per_frame_reduce_within_tolerance() {
        // A steady turn about Y with a wobble about X, slerp-keyed at 30 fps for two seconds.
        let truth = |t: f64| {
            DQuat::from_rotation_y(0.8 * t) * DQuat::from_rotation_x(0.3 * (3.0 * t).sin())
        };
        let keys = (0..=60)
            .map(|i| {
                let t = i as f64 / 30.0;
                let mut k = RotationKey::new(t, truth(t));
                k.interpolation = RotationInterpolation::Linear;
                k
            })
            .collect();
        let track = RotationTrack::from_keys(keys).unwrap();
        let tolerance = 0.25_f64.to_radians();
        let reduced = reduce_track(&track, tolerance);
        assert!(
            reduced.len() < 20 && reduced.len() >= 3,
            "{} keys",
            reduced.len()
        );
        let angle = |a: DQuat, b: DQuat| {
            angle_between(DVec4::from_array(wxyz(a)), DVec4::from_array(wxyz(b)))
        };
        for &t in track.times() {
            let err = angle(track.sample(t).unwrap(), reduced.sample(t).unwrap());
            assert!(err <= tolerance + 1e-9, "key at {t}: off by {err}");
        }
        for i in 0..=1200 {
            let t = i as f64 / 600.0;
            let err = angle(truth(t), reduced.sample(t).unwrap());
            assert!(err <= tolerance, "t {t}: off by {err}");
        }
    }

    #[test]
    fn held_segments_are_left_alone() {
        let keys = (0..5)
            .map(|i| {
                Key::new(f64::from(i), f64::from(i % 2)).with_interpolation(Interpolation::Constant)
            })
            .collect();
        let steps = Curve::from_keys(keys).unwrap();
        assert_eq!(reduce_curve(&steps, 0.1), steps);
    }
}
