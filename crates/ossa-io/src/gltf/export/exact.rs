//! Channels glTF can express exactly: free-joint translations with constant, linear or
//! third-handle Bézier keys (STEP, LINEAR, CUBICSPLINE), and quaternion tracks with constant,
//! slerp (short way) or Hermite keys. Anything else returns `None` and is baked.

use glam::DQuat;

use super::animation::{Motion, Sampler};
use ossa_model::animation::{Channel, Clip, Interpolation, RotationInterpolation};
use ossa_model::joint::Joint;

/// Key times as f32, strictly increasing and non-negative; `None` if rounding merges two keys
/// or a key lies before 0 (then the channel is baked).
fn key_times_f32(times: &[f64]) -> Option<Vec<f32>> {
    let out: Vec<f32> = times.iter().map(|&t| t as f32).collect();
    let ok = out.first().is_some_and(|&t| t >= 0.0) && out.windows(2).all(|p| p[1] > p[0]);
    ok.then_some(out)
}

/// The glTF interpolation of scalar segments, if every key of every curve uses the same one and
/// Bézier segments have their handles at thirds (so they are Hermite cubics).
fn uniform_scalar_interpolation(clip: &Clip, dofs: &[usize]) -> Option<&'static str> {
    let mut found: Option<Interpolation> = None;
    for &d in dofs {
        let curve = clip.curve(d)?;
        for (k, key) in curve
            .keys()
            .iter()
            .enumerate()
            .take(curve.len().saturating_sub(1))
        {
            match found {
                None => found = Some(key.interpolation),
                Some(f) if f != key.interpolation => return None,
                _ => {}
            }
            if key.interpolation == Interpolation::Bezier && !curve.segment(k).has_uniform_time() {
                return None;
            }
        }
    }
    Some(match found.unwrap_or(Interpolation::Linear) {
        Interpolation::Constant => "STEP",
        Interpolation::Linear => "LINEAR",
        Interpolation::Bezier => "CUBICSPLINE",
    })
}

impl Motion<'_> {
    /// A free joint's translation written exactly: its animated curves share their key times.
    pub(super) fn exact_translation(&self, bone: usize) -> Option<Sampler> {
        let (skeleton, clip, base, scale) = (self.skeleton, self.clip, self.base, self.scale);
        let b = &skeleton.bones()[bone];
        if !matches!(b.joint, Joint::Free { .. }) {
            return None;
        }
        let start = skeleton.layout().bone_dofs(bone).start;
        let dofs: Vec<usize> = (start..start + 3)
            .filter(|&d| clip.is_animated(d))
            .collect();
        let times = clip.channel_times(Channel::Curve(dofs[0])).to_vec();
        if dofs
            .iter()
            .any(|&d| clip.channel_times(Channel::Curve(d)) != times.as_slice())
        {
            return None;
        }
        let interpolation = uniform_scalar_interpolation(clip, &dofs)?;
        let times_f32 = key_times_f32(&times)?;
        let n = times.len();
        let cubic = interpolation == "CUBICSPLINE";
        let mut values = Vec::with_capacity(n * 3 * if cubic { 3 } else { 1 });
        for k in 0..n {
            let mut in_t = [0.0f32; 3];
            let mut value = [0.0f32; 3];
            let mut out_t = [0.0f32; 3];
            for axis in 0..3 {
                let d = start + axis;
                match clip.curve(d).filter(|c| !c.is_empty()) {
                    Some(curve) => {
                        value[axis] = (curve.keys()[k].value as f32) * scale;
                        if cubic {
                            if k + 1 < n {
                                let s = curve.segment(k);
                                out_t[axis] =
                                    (3.0 * (s.v[1] - s.v[0]) / (s.t[3] - s.t[0])) as f32 * scale;
                            }
                            if k > 0 {
                                let s = curve.segment(k - 1);
                                in_t[axis] =
                                    (3.0 * (s.v[3] - s.v[2]) / (s.t[3] - s.t[0])) as f32 * scale;
                            }
                        }
                    }
                    None => value[axis] = base[d] as f32 * scale,
                }
            }
            if cubic {
                values.extend_from_slice(&in_t);
            }
            values.extend_from_slice(&value);
            if cubic {
                values.extend_from_slice(&out_t);
            }
        }
        Some(Sampler {
            node: bone,
            path: "translation",
            interpolation,
            times: times_f32,
            values,
        })
    }

    /// A quaternion track written exactly: one interpolation throughout, slerp keys in
    /// consecutive hemispheres (glTF slerps the short way).
    pub(super) fn exact_rotation(&self, bone: usize) -> Option<Sampler> {
        let clip = self.clip;
        let track = &clip.tracks()[clip.track_of_bone(bone)?].track;
        let keys = track.keys();
        let mut found: Option<RotationInterpolation> = None;
        for k in &keys[..keys.len().saturating_sub(1)] {
            match found {
                None => found = Some(k.interpolation),
                Some(f) if f != k.interpolation => return None,
                _ => {}
            }
        }
        let interpolation = match found.unwrap_or(RotationInterpolation::Linear) {
            RotationInterpolation::Constant => "STEP",
            RotationInterpolation::Linear => {
                if keys.windows(2).any(|p| p[0].quat().dot(p[1].quat()) < 0.0) {
                    return None;
                }
                "LINEAR"
            }
            RotationInterpolation::CubicSpline => "CUBICSPLINE",
            RotationInterpolation::Squad => return None,
        };
        let times: Vec<f64> = keys.iter().map(|k| k.time).collect();
        let times_f32 = key_times_f32(&times)?;
        let pre = self.skeleton.bones()[bone].pre_rotation.as_dquat();
        let as_xyzw = |c: [f64; 4]| {
            let q = pre * DQuat::from_xyzw(c[1], c[2], c[3], c[0]);
            [q.x as f32, q.y as f32, q.z as f32, q.w as f32]
        };
        let unit = |c: [f64; 4]| {
            let q = (pre * DQuat::from_xyzw(c[1], c[2], c[3], c[0]))
                .normalize()
                .as_quat()
                .normalize();
            q.to_array()
        };
        let mut values = Vec::new();
        for k in keys {
            if interpolation == "CUBICSPLINE" {
                values.extend_from_slice(&as_xyzw(k.in_tangent));
                values.extend_from_slice(&unit(k.rotation));
                values.extend_from_slice(&as_xyzw(k.out_tangent));
            } else {
                values.extend_from_slice(&unit(k.rotation));
            }
        }
        Some(Sampler {
            node: bone,
            path: "rotation",
            interpolation,
            times: times_f32,
            values,
        })
    }
}
