//! Baking what glTF cannot express exactly (hinges, Euler charts, sliders, squad, mixed
//! interpolation, long-way spins): the clip sampled at every frame of its range and at every
//! key time, as LINEAR keys, so re-importing reproduces q(t) at those times.

use glam::Quat;

use super::ExportError;
use super::animation::{BakedBone, Motion, Sampler};
use super::nodes::bone_trs;
use crate::gltf::import::MAX_TOTAL_VALUES;

impl Motion<'_> {
    /// Samplers for the baked channels of `bones` (quaternions kept in consecutive hemispheres).
    pub(super) fn bake(&self, bones: &[BakedBone]) -> Result<Vec<Sampler>, ExportError> {
        let (skeleton, clip) = (self.skeleton, self.clip);
        let frames = clip.frame_count()?;
        let per_frame: usize = bones
            .iter()
            .map(|b| 3 * usize::from(b.translation) + 4 * usize::from(b.rotation))
            .sum();
        let values = frames.saturating_mul(per_frame + 1);
        if values > MAX_TOTAL_VALUES {
            return Err(ExportError::TooManyValues {
                values,
                frames,
                limit: MAX_TOTAL_VALUES,
            });
        }
        let (times_f32, kept) = self.bake_times(frames);
        let layout = skeleton.layout();
        let mut translations = vec![Vec::with_capacity(kept.len() * 3); bones.len()];
        let mut rotations = vec![Vec::with_capacity(kept.len() * 4); bones.len()];
        let mut previous: Vec<Option<Quat>> = vec![None; bones.len()];
        let mut q = self.base.to_vec();
        for &t in &kept {
            clip.sample_into(t, &mut q);
            for (i, baked) in bones.iter().enumerate() {
                let coords = &q[layout.bone_dofs(baked.bone)];
                let (translation, rotation, _) = bone_trs(skeleton, baked.bone, coords, self.scale);
                if baked.translation {
                    translations[i].extend_from_slice(&translation.to_array());
                }
                if baked.rotation {
                    let r = match previous[i] {
                        Some(p) if p.dot(rotation) < 0.0 => -rotation,
                        _ => rotation,
                    };
                    previous[i] = Some(r);
                    rotations[i].extend_from_slice(&r.to_array());
                }
            }
        }
        let mut samplers = Vec::new();
        for (i, baked) in bones.iter().enumerate() {
            let sampler = |path, values| Sampler {
                node: baked.bone,
                path,
                interpolation: "LINEAR",
                times: times_f32.clone(),
                values,
            };
            if baked.translation {
                samplers.push(sampler("translation", std::mem::take(&mut translations[i])));
            }
            if baked.rotation {
                samplers.push(sampler("rotation", std::mem::take(&mut rotations[i])));
            }
        }
        Ok(samplers)
    }

    /// The times to sample: every one of the `frames` frames of the clip's range and every key time from 0 on, in
    /// order, as f32 (strictly increasing) and as the f64 times they came from.
    fn bake_times(&self, frames: usize) -> (Vec<f32>, Vec<f64>) {
        let clip = self.clip;
        let mut times: Vec<f64> = (0..frames as i64).map(|f| clip.time_of_frame(f)).collect();
        times.extend(clip.key_times(None).into_iter().filter(|&t| t >= 0.0));
        times.sort_by(f64::total_cmp);
        let mut times_f32: Vec<f32> = Vec::with_capacity(times.len());
        let mut kept: Vec<f64> = Vec::with_capacity(times.len());
        for t in times {
            let f = t as f32;
            if times_f32.last().is_none_or(|&last| f > last) {
                times_f32.push(f);
                kept.push(t);
            }
        }
        (times_f32, kept)
    }
}
