//! Imported glTF animations as editable clips, keeping their sampled values: rotation channels of
//! joints on a quaternion chart become rotation tracks (STEP ↦ constant, LINEAR ↦ slerp,
//! CUBICSPLINE ↦ the same Hermite with its tangents); translation channels of free joints become
//! three scalar curves (STEP ↦ constant, LINEAR ↦ linear, CUBICSPLINE ↦ Bézier segments with
//! handles a third of the way along, which is the same cubic). A joint the user switched to
//! another chart gets its rotation keyed in that chart at the channel's key times.

use glam::{DQuat, DVec4};

use super::{
    AnimationChannel, ChannelTarget, ImportedAnimation, Interpolation as GltfInterpolation,
};
use crate::animation::clip::{Clip, DEFAULT_FRAME_RATE, MAX_FRAMES, rotation_lead};
use crate::animation::curve::Curve;
use crate::animation::key::{Handle, HandleType, Interpolation, Key};
use crate::animation::rotation_track::{RotationInterpolation, RotationKey, RotationTrack};
use crate::joint::{Chart, Joint};
use crate::skeleton::Skeleton;

/// The clip equivalent to `animation` on `skeleton`. Scale channels, and channels whose joint
/// cannot take them, are left out (as the importer's own sampling does).
pub fn clip_from_imported(skeleton: &Skeleton, animation: &ImportedAnimation) -> Clip {
    let mut clip = Clip::new(&animation.name, skeleton);
    clip.duration = animation.duration();
    clip.frame_rate = guess_frame_rate(animation);
    if clip.frame_count().is_err() && clip.duration > 0.0 {
        // Keys stay where they are; only the frame grid of an absurdly long animation coarsens.
        clip.frame_rate = clip.frame_rate.min((MAX_FRAMES - 1) as f64 / clip.duration);
    }
    let layout = skeleton.layout();
    for channel in &animation.channels {
        let Some(bone) = skeleton.bones().get(channel.bone) else {
            continue;
        };
        let start = layout.bone_dofs(channel.bone).start;
        match (channel.target, &bone.joint) {
            (ChannelTarget::Translation, Joint::Free { .. }) => {
                for axis in 0..3 {
                    if let Some(curve) = clip.curve_mut(start + axis) {
                        *curve = translation_curve(channel, axis);
                    }
                }
            }
            (ChannelTarget::Rotation, Joint::Ball { chart, .. } | Joint::Free { chart }) => {
                let pre_inverse = bone.pre_rotation.as_dquat().inverse();
                let lead = start + rotation_lead(&bone.joint);
                match (chart, clip.track_of_dof(lead)) {
                    (Chart::Quaternion, Some(t)) => {
                        if let Some(track) = clip.track_mut(t) {
                            *track = rotation_track(channel, pre_inverse);
                        }
                    }
                    _ => key_rotation_in_chart(
                        &mut clip,
                        *chart,
                        lead,
                        &bone.rest[bone.rest.len() - chart.len()..],
                        channel,
                        pre_inverse,
                    ),
                }
            }
            (ChannelTarget::Rotation, Joint::Hinge { .. })
            | (ChannelTarget::Translation, Joint::Slider { .. }) => {
                key_one_coordinate(&mut clip, skeleton, channel)
            }
            _ => {}
        }
    }
    clip
}

/// Keys a hinge's angle (from a rotation channel) or a slider's travel (from a translation
/// channel) at the channel's key times, with the matching interpolation (CUBICSPLINE ↦ Bézier
/// with automatic handles, an approximation).
fn key_one_coordinate(clip: &mut Clip, skeleton: &Skeleton, channel: &AnimationChannel) {
    let bone = &skeleton.bones()[channel.bone];
    let dof = skeleton.layout().bone_dofs(channel.bone).start;
    let interpolation = curve_interpolation(channel.interpolation);
    let mut value = bone.rest.first().copied().unwrap_or(0.0);
    let mut keys = Vec::with_capacity(channel.times().len());
    for &t in channel.times() {
        let v = channel.sample(f64::from(t));
        value = match (&bone.joint, channel.target) {
            (Joint::Hinge { axis, .. }, ChannelTarget::Rotation) => {
                super::hinge_angle(bone.pre_rotation.as_dquat(), *axis, v, value)
            }
            (Joint::Slider { axis, .. }, ChannelTarget::Translation) => {
                super::slider_travel(bone.offset, *axis, v)
            }
            _ => return,
        };
        keys.push(Key::new(f64::from(t), value).with_interpolation(interpolation));
    }
    if let (Some(curve), Ok(c)) = (clip.curve_mut(dof), Curve::from_keys(keys)) {
        *curve = c;
    }
}

/// 1 / the shortest key interval, rounded to a whole number of frames per second (30 when
/// unclear).
pub fn guess_frame_rate(animation: &ImportedAnimation) -> f64 {
    let dt = animation
        .channels
        .iter()
        .flat_map(|c| c.times().windows(2).map(|w| f64::from(w[1] - w[0])))
        .filter(|d| *d > 1e-4)
        .fold(f64::INFINITY, f64::min);
    let fps = (1.0 / dt).round();
    if fps.is_finite() && (1.0..=1000.0).contains(&fps) {
        fps
    } else {
        DEFAULT_FRAME_RATE
    }
}

/// The scalar-curve interpolation that matches a glTF one (CUBICSPLINE ↦ Bézier).
fn curve_interpolation(interpolation: GltfInterpolation) -> Interpolation {
    match interpolation {
        GltfInterpolation::Step => Interpolation::Constant,
        GltfInterpolation::Linear => Interpolation::Linear,
        GltfInterpolation::CubicSpline => Interpolation::Bezier,
    }
}

fn translation_curve(channel: &AnimationChannel, axis: usize) -> Curve {
    let times = channel.times();
    let values = channel.values();
    let n = times.len();
    let cubic = channel.interpolation == GltfInterpolation::CubicSpline;
    let keys: Vec<Key> = (0..n)
        .map(|k| {
            let t = f64::from(times[k]);
            let at = |i: usize| f64::from(values[i][axis]);
            let mut key = Key::new(t, if cubic { at(3 * k + 1) } else { at(k) });
            key.interpolation = curve_interpolation(channel.interpolation);
            key.handle_type = HandleType::Vector;
            if cubic {
                // Hermite tangent m over an interval dt = Bézier handle (dt/3, m·dt/3).
                key.handle_type = HandleType::Free;
                let before = (k > 0).then(|| t - f64::from(times[k - 1]));
                let after = (k + 1 < n).then(|| f64::from(times[k + 1]) - t);
                let (in_tangent, out_tangent) = (at(3 * k), at(3 * k + 2));
                let dl = before.or(after).unwrap_or(0.0);
                let dr = after.or(before).unwrap_or(0.0);
                key.left = Handle::with_slope(-dl / 3.0, in_tangent);
                key.right = Handle::with_slope(dr / 3.0, out_tangent);
            }
            key
        })
        .collect();
    Curve::from_keys(keys).unwrap_or_default()
}

fn rotation_track(channel: &AnimationChannel, pre_inverse: DQuat) -> RotationTrack {
    let times = channel.times();
    let values = channel.values();
    let cubic = channel.interpolation == GltfInterpolation::CubicSpline;
    let quat = |v: glam::Vec4| {
        DQuat::from_xyzw(
            f64::from(v.x),
            f64::from(v.y),
            f64::from(v.z),
            f64::from(v.w),
        )
    };
    // A tangent is a 4-vector: left-multiplying by the pre-rotation's inverse is linear.
    let tangent = |v: glam::Vec4| {
        let t = pre_inverse * quat(v);
        [t.w, t.x, t.y, t.z]
    };
    let keys: Vec<RotationKey> = (0..times.len())
        .map(|k| {
            let value = if cubic { values[3 * k + 1] } else { values[k] };
            let q = pre_inverse * quat(value);
            let mut key = RotationKey::new(f64::from(times[k]), q);
            key.interpolation = match channel.interpolation {
                GltfInterpolation::Step => RotationInterpolation::Constant,
                GltfInterpolation::Linear => RotationInterpolation::Linear,
                GltfInterpolation::CubicSpline => RotationInterpolation::CubicSpline,
            };
            if cubic {
                key.in_tangent = tangent(values[3 * k]);
                key.out_tangent = tangent(values[3 * k + 2]);
            }
            key
        })
        .collect();
    let mut track = RotationTrack::from_keys(keys).unwrap_or_default();
    if !cubic {
        // glTF slerps the short way; stored keys in one hemisphere do the same.
        track.align_hemispheres();
    }
    track
}

/// Keys a rotation channel into an Euler or rotation-vector triple at the channel's key times.
fn key_rotation_in_chart(
    clip: &mut Clip,
    chart: Chart,
    lead: usize,
    rest: &[f64],
    channel: &AnimationChannel,
    pre_inverse: DQuat,
) {
    let interpolation = curve_interpolation(channel.interpolation);
    let mut coords = [0.0; 4];
    coords[..rest.len().min(4)].copy_from_slice(&rest[..rest.len().min(4)]);
    let mut per_axis: [Vec<Key>; 3] = Default::default();
    for &t in channel.times() {
        let v: DVec4 = channel.sample(f64::from(t));
        let q = pre_inverse * DQuat::from_xyzw(v.x, v.y, v.z, v.w);
        let reference = coords;
        chart.from_quat_nearest(q, &reference, &mut coords);
        for (axis, keys) in per_axis.iter_mut().enumerate() {
            keys.push(Key::new(f64::from(t), coords[axis]).with_interpolation(interpolation));
        }
    }
    for (axis, keys) in per_axis.into_iter().enumerate() {
        if let (Some(curve), Ok(c)) = (clip.curve_mut(lead + axis), Curve::from_keys(keys)) {
            *curve = c;
        }
    }
}
