//! Animations as imported from a file (glTF): per-bone channels of keyframes for translation,
//! rotation or scale, with STEP, LINEAR (slerp for rotations) or CUBICSPLINE (Hermite, rotations
//! renormalized) interpolation. Sampling at a time writes the animated joints' coordinates into
//! a pose q; bones without a channel keep their value. [`clip_from_imported`] turns one into an
//! editable [`Clip`](crate::animation::Clip) with the same sampled values.

use glam::{DQuat, DVec4, Vec4};

use crate::joint::{Chart, Joint};
use crate::rotation;
use crate::skeleton::Skeleton;

mod to_clip;

pub use to_clip::{clip_from_imported, guess_frame_rate};

/// Which part of a bone's transform a channel drives.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ChannelTarget {
    /// The translation (x, y, z in the parent frame).
    Translation,
    /// The rotation, a unit quaternion stored x, y, z, w.
    Rotation,
    /// The scale (x, y, z).
    Scale,
}

impl ChannelTarget {
    /// The glTF path name (`translation`, `rotation`, `scale`).
    pub fn name(self) -> &'static str {
        match self {
            ChannelTarget::Translation => "translation",
            ChannelTarget::Rotation => "rotation",
            ChannelTarget::Scale => "scale",
        }
    }
}

/// How values between keyframes are found.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Hold the previous keyframe's value.
    Step,
    /// Straight line (slerp for rotations).
    Linear,
    /// Cubic Hermite spline with per-key in and out tangents.
    CubicSpline,
}

/// Why keyframes cannot make an [`AnimationChannel`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ChannelError {
    /// The channel has no keyframes.
    #[error("no keyframes")]
    NoKeyframes,
    /// A keyframe time is NaN or infinite.
    #[error("keyframe time {0} is not finite")]
    TimeNotFinite(usize),
    /// A keyframe time is not after the one before it.
    #[error("keyframe times are not increasing (time {index} is {time} after {previous})")]
    TimesNotIncreasing {
        /// Index of the offending time.
        index: usize,
        /// Its value, seconds.
        time: f32,
        /// The time before it, seconds.
        previous: f32,
    },
    /// The number of values does not match the keyframes.
    #[error("{found} values for {keyframes} keyframes (expected {expected})")]
    ValueCount {
        /// Values given.
        found: usize,
        /// Keyframes given.
        keyframes: usize,
        /// Values needed (three per keyframe for CUBICSPLINE).
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error("value {0} is not finite")]
    ValueNotFinite(usize),
}

/// One animated property of one bone.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationChannel {
    /// The bone the channel drives.
    pub bone: usize,
    /// Which property.
    pub target: ChannelTarget,
    /// Interpolation between keyframes.
    pub interpolation: Interpolation,
    times: Vec<f32>,
    values: Vec<Vec4>,
}

impl AnimationChannel {
    /// A channel with keyframe `times` (seconds, strictly increasing, finite) and `values`: one
    /// per time, or for CUBICSPLINE three per time (in-tangent, value, out-tangent). Vectors use
    /// x, y, z (w ignored); rotations x, y, z, w. The error says what is wrong.
    pub fn new(
        bone: usize,
        target: ChannelTarget,
        interpolation: Interpolation,
        times: Vec<f32>,
        values: Vec<Vec4>,
    ) -> Result<AnimationChannel, ChannelError> {
        if times.is_empty() {
            return Err(ChannelError::NoKeyframes);
        }
        if let Some(i) = times.iter().position(|t| !t.is_finite()) {
            return Err(ChannelError::TimeNotFinite(i));
        }
        if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(ChannelError::TimesNotIncreasing {
                index: i + 1,
                time: times[i + 1],
                previous: times[i],
            });
        }
        let per_key = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        if values.len() != times.len() * per_key {
            return Err(ChannelError::ValueCount {
                found: values.len(),
                keyframes: times.len(),
                expected: times.len() * per_key,
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(ChannelError::ValueNotFinite(i));
        }
        Ok(AnimationChannel {
            bone,
            target,
            interpolation,
            times,
            values,
        })
    }

    /// Keyframe times, seconds.
    pub fn times(&self) -> &[f32] {
        &self.times
    }

    /// Keyframe values (three per key for CUBICSPLINE: in-tangent, value, out-tangent).
    pub fn values(&self) -> &[Vec4] {
        &self.values
    }

    /// The channel's value at `time` (held constant before the first and after the last key);
    /// rotations come out as unit quaternions (x, y, z, w).
    pub fn sample(&self, time: f64) -> DVec4 {
        let per_key = if self.interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let value = |k: usize| self.values[k * per_key + per_key / 2].as_dvec4();
        let next = self.times.partition_point(|&t| f64::from(t) <= time);
        let out = if next == 0 {
            value(0)
        } else if next == self.times.len() {
            value(next - 1)
        } else {
            let (k, t0, t1) = (
                next - 1,
                f64::from(self.times[next - 1]),
                f64::from(self.times[next]),
            );
            let u = ((time - t0) / (t1 - t0)).clamp(0.0, 1.0);
            match self.interpolation {
                Interpolation::Step => value(k),
                Interpolation::Linear if self.target == ChannelTarget::Rotation => {
                    let (a, b) = (value(k), value(k + 1));
                    let q = rotation::slerp(quat(a).normalize(), quat(b).normalize(), u, true);
                    DVec4::new(q.x, q.y, q.z, q.w)
                }
                Interpolation::Linear => value(k).lerp(value(k + 1), u),
                Interpolation::CubicSpline => {
                    let dt = t1 - t0;
                    let out_tangent = self.values[3 * k + 2].as_dvec4();
                    let in_tangent = self.values[3 * (k + 1)].as_dvec4();
                    let (u2, u3) = (u * u, u * u * u);
                    value(k) * (2.0 * u3 - 3.0 * u2 + 1.0)
                        + out_tangent * (dt * (u3 - 2.0 * u2 + u))
                        + value(k + 1) * (-2.0 * u3 + 3.0 * u2)
                        + in_tangent * (dt * (u3 - u2))
                }
            }
        };
        if self.target == ChannelTarget::Rotation {
            let n = out.length();
            if n > 1e-12 { out / n } else { DVec4::W }
        } else {
            out
        }
    }
}

fn quat(v: DVec4) -> DQuat {
    DQuat::from_xyzw(v.x, v.y, v.z, v.w)
}

/// A named set of channels.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedAnimation {
    /// Name (the file's, or `animation<INDEX>`).
    pub name: String,
    /// The channels, in file order.
    pub channels: Vec<AnimationChannel>,
}

impl ImportedAnimation {
    /// Time of the last keyframe of any channel, seconds (0 with no channels).
    pub fn duration(&self) -> f64 {
        self.channels
            .iter()
            .filter_map(|c| c.times.last())
            .map(|&t| f64::from(t))
            .fold(0.0, f64::max)
    }

    /// An estimate of the heap memory the animation holds (for the undo history's budget): the
    /// keyframe times and values of every channel, and the name.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.name.len()
            + self
                .channels
                .iter()
                .map(|c| {
                    size_of::<AnimationChannel>()
                        + c.times.len() * size_of::<f32>()
                        + c.values.len() * size_of::<Vec4>()
                })
                .sum::<usize>()
    }

    /// Writes the coordinates the channels animate at `time` into `q` (layout of `skeleton`):
    /// rotations into ball and free joints (in whatever chart the joint uses, nearest to the
    /// current values) and hinges (the twist about the axis), translations into free joints and
    /// sliders (the travel along the axis). Channels whose bone cannot take the property (a scale
    /// channel, or a joint without the coordinates) are skipped.
    pub fn sample_into(&self, skeleton: &Skeleton, time: f64, q: &mut [f64]) {
        let layout = skeleton.layout();
        for channel in &self.channels {
            let Some(bone) = skeleton.bones().get(channel.bone) else {
                continue;
            };
            let coords = &mut q[layout.bone_dofs(channel.bone)];
            let value = channel.sample(time);
            match (channel.target, &bone.joint) {
                (ChannelTarget::Rotation, Joint::Ball { chart, .. }) => {
                    write_rotation(*chart, bone.pre_rotation.as_dquat(), value, coords)
                }
                (ChannelTarget::Rotation, Joint::Free { chart }) => write_rotation(
                    *chart,
                    bone.pre_rotation.as_dquat(),
                    value,
                    &mut coords[3..],
                ),
                (ChannelTarget::Translation, Joint::Free { .. }) => {
                    coords[..3].copy_from_slice(&value.truncate().to_array())
                }
                (ChannelTarget::Rotation, Joint::Hinge { axis, .. }) => {
                    coords[0] = hinge_angle(bone.pre_rotation.as_dquat(), *axis, value, coords[0])
                }
                (ChannelTarget::Translation, Joint::Slider { axis, .. }) => {
                    coords[0] = slider_travel(bone.offset, *axis, value)
                }
                _ => {}
            }
        }
    }

    /// The same animation with every length multiplied by `factor`: translation values and
    /// tangents (rotations and scales are not lengths).
    pub fn scaled_lengths(&self, factor: f32) -> ImportedAnimation {
        let mut out = self.clone();
        for c in out
            .channels
            .iter_mut()
            .filter(|c| c.target == ChannelTarget::Translation)
        {
            for v in &mut c.values {
                *v = (v.truncate() * factor).extend(0.0);
            }
        }
        out
    }

    /// Each bone's scale at `time` (the rest scale where no channel drives it), or `None` when
    /// the animation has no scale channel. Scale is not a generalized coordinate: it goes into
    /// the skeleton ([`Skeleton::with_scales`]), so FK (`T·R·S` down the chain, glTF's local
    /// matrix) and skinning (LBS with the full matrix, DQS with the scale split off) use it.
    pub fn sample_scales(&self, skeleton: &Skeleton, time: f64) -> Option<Vec<glam::Vec3>> {
        let mut scales = Vec::new();
        self.sample_scales_into(skeleton, time, &mut scales)
            .then_some(scales)
    }

    /// [`ImportedAnimation::sample_scales`] into `out` (cleared first; no allocation once it has
    /// room for every bone). Returns whether the animation has a scale channel (`out` is left
    /// empty when not).
    pub fn sample_scales_into(
        &self,
        skeleton: &Skeleton,
        time: f64,
        out: &mut Vec<glam::Vec3>,
    ) -> bool {
        out.clear();
        for c in self
            .channels
            .iter()
            .filter(|c| c.target == ChannelTarget::Scale && c.bone < skeleton.len())
        {
            if out.is_empty() {
                out.extend(skeleton.bones().iter().map(|b| b.scale));
            }
            out[c.bone] = c.sample(time).truncate().as_vec3();
        }
        !out.is_empty()
    }

    /// Bone `bone`'s scale at `time`, if a scale channel of this animation drives it.
    pub fn scale_at(&self, bone: usize, time: f64) -> Option<glam::Vec3> {
        self.channels
            .iter()
            .find(|c| c.target == ChannelTarget::Scale && c.bone == bone)
            .map(|c| c.sample(time).truncate().as_vec3())
    }

    /// The pose at `time`: the skeleton's rest pose with the animated coordinates set.
    pub fn sample(&self, skeleton: &Skeleton, time: f64) -> Vec<f64> {
        let mut q = skeleton.rest_pose();
        self.sample_into(skeleton, time, &mut q);
        q
    }
}

/// The hinge angle about `axis` (joint frame) of the rotation `value` (x, y, z, w; the bone's
/// full rotation `R_pre · R(θ, a)`): the twist of `R_pre⁻¹ · value` about the axis, the one
/// nearest `near` (so a curve keyed from it stays continuous).
pub(crate) fn hinge_angle(pre_rotation: DQuat, axis: [f64; 3], value: DVec4, near: f64) -> f64 {
    let q = pre_rotation.inverse() * quat(value);
    let a = glam::DVec3::from(axis).normalize_or_zero();
    let angle = 2.0 * q.xyz().dot(a).atan2(q.w);
    let turn = std::f64::consts::TAU;
    angle + ((near - angle) / turn).round() * turn
}

/// The slider travel along `axis` of the node translation `value` (x, y, z) from `offset`.
pub(crate) fn slider_travel(offset: glam::Vec3, axis: [f64; 3], value: DVec4) -> f64 {
    (value.truncate() - offset.as_dvec3()).dot(glam::DVec3::from(axis).normalize_or_zero())
}

/// Writes the rotation `value` (x, y, z, w; the bone's full rotation `R_pre · R(joint)`) as
/// `chart` coordinates into `coords`, nearest to their current values.
fn write_rotation(chart: Chart, pre_rotation: DQuat, value: DVec4, coords: &mut [f64]) {
    let joint_rotation = pre_rotation.inverse() * quat(value);
    let mut reference = [0.0; 4];
    reference[..chart.len()].copy_from_slice(&coords[..chart.len()]);
    chart.from_quat_nearest(joint_rotation, &reference, coords);
}

/// The animation `spec` names: an exact name first, then an index.
pub fn find_animation(animations: &[ImportedAnimation], spec: &str) -> Option<usize> {
    animations.iter().position(|a| a.name == spec).or_else(|| {
        spec.trim()
            .parse::<usize>()
            .ok()
            .filter(|&i| i < animations.len())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(
        target: ChannelTarget,
        interpolation: Interpolation,
        times: &[f32],
        values: &[[f32; 4]],
    ) -> AnimationChannel {
        AnimationChannel::new(
            0,
            target,
            interpolation,
            times.to_vec(),
            values.iter().map(|v| Vec4::from_array(*v)).collect(),
        )
        .unwrap()
    }

    #[test]
    fn linear_step_and_clamping() {
        let c = channel(
            ChannelTarget::Translation,
            Interpolation::Linear,
            &[1.0, 3.0],
            &[[0.0, 0.0, 0.0, 0.0], [4.0, 2.0, -2.0, 0.0]],
        );
        assert_eq!(c.sample(2.0).truncate().to_array(), [2.0, 1.0, -1.0]);
        assert_eq!(c.sample(0.0).x, 0.0);
        assert_eq!(c.sample(9.0).x, 4.0);
        let s = channel(
            ChannelTarget::Translation,
            Interpolation::Step,
            &[1.0, 3.0],
            &[[1.0, 0.0, 0.0, 0.0], [4.0, 0.0, 0.0, 0.0]],
        );
        assert_eq!(s.sample(2.9).x, 1.0);
        assert_eq!(s.sample(3.0).x, 4.0);
    }

    #[test]
    fn rotations_slerp_along_the_short_arc() {
        let h = std::f32::consts::FRAC_1_SQRT_2;
        // Identity to 90° about Z, with the second key given in the far hemisphere.
        let c = channel(
            ChannelTarget::Rotation,
            Interpolation::Linear,
            &[0.0, 1.0],
            &[[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, -h, -h]],
        );
        let q = c.sample(0.5);
        let angle = 2.0 * q.z.atan2(q.w);
        assert!(
            (angle.abs() - std::f64::consts::FRAC_PI_4).abs() < 1e-6,
            "{q:?}"
        );
    }

    #[test]
    fn cubic_spline_matches_hermite_and_hits_keys() {
        // x(t) = t³ on [0, 1]: values 0, 1; tangents (derivatives) 0 and 3.
        let c = channel(
            ChannelTarget::Translation,
            Interpolation::CubicSpline,
            &[0.0, 1.0],
            &[
                [9.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 0.0],
                [3.0, 0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0, 0.0],
                [9.0, 0.0, 0.0, 0.0],
            ],
        );
        for t in [0.0, 0.25, 0.5, 0.9, 1.0] {
            assert!((c.sample(t).x - t * t * t).abs() < 1e-9, "t = {t}");
        }
    }

    #[test]
    fn bad_channels_are_refused() {
        let v = vec![Vec4::ZERO; 2];
        let unordered = AnimationChannel::new(
            0,
            ChannelTarget::Scale,
            Interpolation::Linear,
            vec![0.5, 0.25],
            v.clone(),
        );
        assert_eq!(
            unordered.map_err(|e| e.to_string()),
            Err("keyframe times are not increasing (time 1 is 0.25 after 0.5)".to_string())
        );
        assert!(
            AnimationChannel::new(
                0,
                ChannelTarget::Scale,
                Interpolation::Linear,
                vec![1.0, 1.0],
                v.clone()
            )
            .is_err()
        );
        assert!(
            AnimationChannel::new(
                0,
                ChannelTarget::Scale,
                Interpolation::CubicSpline,
                vec![0.0, 1.0],
                v.clone()
            )
            .is_err()
        );
        assert!(
            AnimationChannel::new(
                0,
                ChannelTarget::Scale,
                Interpolation::Linear,
                vec![0.0, f32::NAN],
                v
            )
            .is_err()
        );
        assert!(
            AnimationChannel::new(
                0,
                ChannelTarget::Scale,
                Interpolation::Linear,
                vec![],
                vec![]
            )
            .is_err()
        );
    }
}
